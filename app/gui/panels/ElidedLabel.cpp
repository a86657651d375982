#include "gui/panels/ElidedLabel.h"

#include <QPainter>
#include <QStyle>
#include <QTextLayout>

namespace kw {

ElidedLabel::ElidedLabel(int lines, QWidget* parent) : QLabel(parent), lines_(std::max(1, lines)) {
    // Width from the layout, height fixed: the lines are reserved whatever the text says.
    setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
    setTextFormat(Qt::PlainText);
}

void ElidedLabel::setFullText(const QString& text) {
    setText(text);
    updateToolTip();
}

QSize ElidedLabel::sizeHint() const {
    const QMargins m = contentsMargins();
    return {fontMetrics().averageCharWidth() * 30 + m.left() + m.right(),
            minimumSizeHint().height()};
}

QSize ElidedLabel::minimumSizeHint() const {
    const QMargins m = contentsMargins();
    return {fontMetrics().averageCharWidth() * 8 + m.left() + m.right(),
            fontMetrics().lineSpacing() * lines_ + m.top() + m.bottom()};
}

QStringList ElidedLabel::layoutLines(int width, bool* elided) const {
    QStringList shown;
    if (elided)
        *elided = false;
    if (width <= 0)
        return shown;
    const QFontMetrics metrics = fontMetrics();
    // Newlines become spaces: the label's lines are for wrapping, not for the text's breaks.
    const QString text = QLabel::text().simplified();
    QTextLayout layout(text, font());
    QTextOption option;
    option.setWrapMode(QTextOption::WrapAtWordBoundaryOrAnywhere);
    layout.setTextOption(option);
    layout.beginLayout();
    for (;;) {
        QTextLine line = layout.createLine();
        if (!line.isValid())
            break;
        line.setLineWidth(width);
        if (shown.size() == lines_ - 1) {
            // The last line takes the rest of the text, elided.
            const QString rest = text.mid(line.textStart());
            const QString last = metrics.elidedText(rest, Qt::ElideRight, width);
            if (elided)
                *elided = last != rest;
            shown << last;
            break;
        }
        shown << text.mid(line.textStart(), line.textLength()).trimmed();
    }
    layout.endLayout();
    return shown;
}

bool ElidedLabel::isElided() const {
    bool elided = false;
    (void)layoutLines(contentsRect().width(), &elided);
    return elided;
}

void ElidedLabel::updateToolTip() {
    // The whole text when it is cut; a tooltip set by the caller is left alone otherwise.
    if (isElided())
        setToolTip(QLabel::text());
}

void ElidedLabel::resizeEvent(QResizeEvent* event) {
    QLabel::resizeEvent(event);
    updateToolTip();
}

void ElidedLabel::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.setPen(palette().color(foregroundRole()));
    const QRect area = contentsRect();
    const int spacing = fontMetrics().lineSpacing();
    int y = area.top();
    for (const QString& line : layoutLines(area.width())) {
        painter.drawText(QRect(area.left(), y, area.width(), spacing),
                         Qt::AlignLeft | Qt::AlignVCenter | Qt::TextSingleLine, line);
        y += spacing;
    }
}

} // namespace kw
