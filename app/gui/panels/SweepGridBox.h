#pragma once
#include "koopman/evaluation/Sweep.h"

#include <QGroupBox>

#include <nlohmann/json.hpp>

#include <utility>

class QCheckBox;
class QDoubleSpinBox;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace kw {

class ElidedLabel;
class PluginRegistry;

/// @brief The sweep box of the Model setup dock: the grid of Algorithm 1 — bases, models,
/// degree range, delay range, the SSM baseline and the validation fraction F. The ranges'
/// bounds are what every listed plugin's metadata allows ("degree" of the bases, "delays"
/// of the models); the lists start with every loaded plugin.
class SweepGridBox : public QGroupBox {
    Q_OBJECT
public:
    explicit SweepGridBox(const PluginRegistry& registry, QWidget* parent = nullptr);

    /// The grid; `common` (ridge, rollout, seed, …) is the caller's.
    [[nodiscard]] koopman::SweepRequest request(const koopman::ModelConfig& common) const;

    /// {"bases", "models", "degrees": [from, to], "delays": [from, to], "baseline",
    /// "validation_fraction"}: what a workspace saves.
    [[nodiscard]] nlohmann::json state() const;
    /// Restores a state(); returns "" or a message naming the field ("sweep.degrees: …").
    [[nodiscard]] QString setState(const nlohmann::json& state);

    void setBases(const QStringList& ids);
    void setModels(const QStringList& ids);
    void setDegrees(int from, int to);
    void setDelays(int from, int to);
    /// The guard's word on the sweep: `refusal` non-empty disables the Sweep button and says
    /// why (in its tooltip and the box's guard line); else `summary` (cells, work) is shown.
    void setVerdict(const QString& refusal, const QString& summary);
    /// The guard line's text, for tests.
    [[nodiscard]] QString verdictText() const;

signals:
    void sweepRequested();
    /// Any field of the grid changed.
    void changed();

private:
    [[nodiscard]] QStringList ids(const QLineEdit* list) const;
    /// The range of integer parameter `name` every plugin of `kind` in `ids` allows (all
    /// loaded plugins of that kind when none of `ids` is loaded).
    [[nodiscard]] std::pair<int, int> commonBounds(const std::string& kind, const QStringList& ids,
                                                   const std::string& name) const;
    void updateBounds();

    const PluginRegistry& registry_;
    QLineEdit* bases_;
    QLineEdit* models_;
    QSpinBox* degreeFrom_;
    QSpinBox* degreeTo_;
    QSpinBox* delaysFrom_;
    QSpinBox* delaysTo_;
    QCheckBox* baseline_;
    QDoubleSpinBox* validation_;
    QPushButton* sweep_;
    ElidedLabel* verdict_;
};

} // namespace kw
