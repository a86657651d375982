#pragma once
/// @file ElidedLabel.h
/// @brief One line of text that never asks for more width than it gets: too long, it is cut
/// with "…" (the whole text in the tooltip). Its height is fixed, so changing text never
/// moves the widgets around it (the Serial panel's counters during a run).
#include <QFrame>
#include <QString>

namespace kw {

class ElidedLabel : public QFrame {
    Q_OBJECT
public:
    explicit ElidedLabel(QWidget* parent = nullptr);

    void setText(const QString& text);
    [[nodiscard]] const QString& text() const { return text_; }

    [[nodiscard]] QSize sizeHint() const override;
    [[nodiscard]] QSize minimumSizeHint() const override;

protected:
    void paintEvent(QPaintEvent* event) override;

private:
    QString text_;
};

} // namespace kw
