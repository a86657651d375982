#pragma once
#include "koopman/data/Session.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/Sweep.h"

#include <QWidget>

#include <map>
#include <memory>

class QComboBox;
class QLabel;
class QPushButton;

namespace kw {

class ParameterForm;
class PluginRegistry;
class SweepGridBox;

/// @brief The Model setup dock: the model and its parameters, the basis and its parameters
/// (two namespaces, widgets built from each plugin's JSON metadata alone: bounds, defaults
/// and which parameters exist), and the sweep grid. N_h, the lifted dimension and the memory
/// estimate follow every edit, from the plugins' closed forms — nothing is lifted or fitted
/// here — and a fit the guard would refuse is flagged, and the Fit button disabled, before
/// it runs.
class ModelSetupPanel : public QWidget {
    Q_OBJECT
public:
    explicit ModelSetupPanel(const PluginRegistry& registry, QWidget* parent = nullptr);

    /// The fit the widgets describe (inputs/outputs are filled by runFit from the session).
    [[nodiscard]] koopman::FitRequest fitRequest() const;
    /// The sweep: the grid box's bases, models and ranges, with this setup's other parameters.
    [[nodiscard]] koopman::SweepRequest sweepRequest() const;

    /// {"model", "basis", "model_params", "basis_params", "run_params", "remembered",
    /// "sweep"}: every value of the dock, as a workspace saves it.
    [[nodiscard]] nlohmann::json state() const;
    /// Restores a state(); returns "" or a message naming the field ("setup.basis_params.degree:
    /// …").
    [[nodiscard]] QString setState(const nlohmann::json& state);

    /// Session shape for the dimension and memory labels: n, m and the training pairs.
    /// The session the guard measures a fit on (its training pairs, as runFit counts them).
    void setSession(std::shared_ptr<const koopman::Session> session);
    /// The rate the time estimate uses (the host's measured one once it is known; until then
    /// the nominal rate). Fits and sweeps are requested at it.
    void setMachineRate(const koopman::MachineRate& rate);
    void setBasis(const QString& id);
    void setModel(const QString& id);
    /// The basis parameter "degree" and the model parameter "delays".
    void setDegree(int degree);
    void setDelays(int delays);
    void setSweepBases(const QStringList& ids);
    void setSweepModels(const QStringList& ids);
    void setSweepDegrees(int from, int to);
    void setSweepDelays(int from, int to);
    /// The labels' text, for tests: "basisDim", "liftedDim", "regressorDim", "memory", "guard".
    [[nodiscard]] QString labelText(const QString& name) const;
    /// True when the guard would refuse the fit as set up.
    [[nodiscard]] bool wouldBeRefused() const { return refused_; }
    /// True when the sweep cannot run as set up: no session, a bad grid, or every cell
    /// refused by the guard (the Sweep button's tooltip says why).
    [[nodiscard]] bool sweepWouldBeRefused() const { return sweepRefused_; }
    [[nodiscard]] ParameterForm* modelParameters() const { return modelForm_; }
    [[nodiscard]] ParameterForm* basisParameters() const { return basisForm_; }
    /// The run's parameters: "horizon" and "max_memory" (GiB).
    [[nodiscard]] ParameterForm* runParameters() const { return runForm_; }
    [[nodiscard]] SweepGridBox* sweepGrid() const { return sweep_; }

signals:
    void fitRequested();
    void sweepRequested();
    /// The guard's verdict on the setup changed (the Fit button follows it).
    void refusalChanged(bool wouldBeRefused);
    /// The same for the sweep (the Sweep button and F6 follow it).
    void sweepRefusalChanged(bool wouldBeRefused);

private:
    void rebuildModelParameters();
    void rebuildBasisParameters();
    void updateEstimate();
    void showEstimate();
    void updateSweepVerdict();

    const PluginRegistry& registry_;
    QComboBox* model_;
    QComboBox* basis_;
    ParameterForm* modelForm_;
    ParameterForm* basisForm_;
    ParameterForm* runForm_;
    SweepGridBox* sweep_;
    QPushButton* fit_;
    std::map<QString, QLabel*> labels_;
    int outputs_ = 1;
    int inputs_ = 1;
    std::shared_ptr<const koopman::Session> session_;
    koopman::MachineRate rate_;
    bool refused_ = false;
    bool sweepRefused_ = true; ///< no session yet
};

} // namespace kw
