#pragma once
/// @file ModelChooser.h
/// @brief The run setup's model row (Excitation page; the Control tab has one too): which saved
/// model (MODEL.json) to overlay on the live outputs — "None", the fit selected in the Results
/// table, or a file — the horizon h of the h-step prediction, and why a model was refused. Only
/// widgets: ModelOverlay decides; the running NRMSE is a line of the Live page.
#include <QWidget>

class QComboBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace kw {

class ModelChooser : public QWidget {
    Q_OBJECT
public:
    explicit ModelChooser(QWidget* parent = nullptr);

    /// Adds `path` to the list (once) and selects it, as the file dialog does.
    void chooseFile(const QString& path);
    /// Selects "None".
    void chooseNone();
    /// Offers the fit selected in the main window as the entry `label` (empty: no such
    /// entry). When that entry is chosen, a new fit offered is taken at once.
    void setFitted(const QString& label);
    /// Selects the fitted entry (when offered).
    void chooseFitted();
    /// The data of the fitted entry, as modelChanged() reports it.
    static const QString kFitted;
    /// The chosen MODEL.json, empty for "None".
    [[nodiscard]] QString modelFile() const;
    [[nodiscard]] int horizon() const;
    /// For another use than the overlay (the Control tab: the horizon is N_p): object names
    /// `<prefix>Chooser` (the overlay's is `overlayChooser`), `<prefix>Model`, `<prefix>Open`,
    /// `<prefix>Horizon`, `<prefix>Problem`, and the tooltips.
    void configure(const QString& prefix, const QString& modelTip, const QString& horizonPrefix,
                   const QString& horizonTip);
    /// Why the chosen model is not drawn (empty: it is, or none is chosen).
    void setProblem(const QString& text);

signals:
    /// The user chose a file or "None" (empty path).
    void modelChanged(const QString& path);
    void horizonChanged(int h);

private:
    void browse();

    QComboBox* model_ = nullptr;
    QPushButton* open_ = nullptr;
    QSpinBox* horizon_ = nullptr;
    QLabel* problem_ = nullptr;
};

} // namespace kw
