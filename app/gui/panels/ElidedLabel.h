#pragma once
#include <QLabel>

namespace kw {

/// @brief A label of a fixed number of lines: a longer text wraps into them and the last
/// line ends in "…", the full text in the tooltip. Its size hint never depends on the text,
/// so a long refusal or status message can never widen a dock or resize the window.
class ElidedLabel : public QLabel {
    Q_OBJECT
public:
    explicit ElidedLabel(int lines, QWidget* parent = nullptr);

    /// Sets the text and, when it does not fit, the tooltip that shows all of it.
    void setFullText(const QString& text);
    /// True when the text as laid out at the current width does not fit the lines.
    [[nodiscard]] bool isElided() const;
    [[nodiscard]] int lines() const { return lines_; }

    [[nodiscard]] QSize sizeHint() const override;
    [[nodiscard]] QSize minimumSizeHint() const override;

protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;

private:
    /// The lines drawn at `width`: at most lines_, the last one elided when the text is longer.
    [[nodiscard]] QStringList layoutLines(int width, bool* elided = nullptr) const;
    void updateToolTip();

    int lines_;
};

} // namespace kw
