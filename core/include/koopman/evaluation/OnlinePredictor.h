#pragma once
/// @file OnlinePredictor.h
/// @brief A saved model run alongside a recording, one sample at a time: for every incoming
/// sample k it gives the one-step prediction ŷ_k (from the measured history up to k−1) and the
/// h-step prediction ŷ_k (from the measured history up to k−h), and a running NRMSE of each
/// (METHOD.md §7) over the samples seen so far — whether the model still describes the rig.
///
/// What is predicted, exactly (docs/user-guide.md, "Model overlay"): with d the model's delays,
/// ŷ_k^(h) is the model's own h-step-ahead prediction (Model::predictAhead, METHOD.md §7's
/// h-step rule) started from the measured ζ_{k−h} = [y_{k−h}; …; y_{k−h−d}; u_{k−h−1}; …;
/// u_{k−h−d}] and fed the applied inputs u_{k−h} … u_{k−1}; a lifted model relifts
/// z = ψ(ζ_{k−h}) and steps h times (its saved rollout), the KNM steps its ζ. The one-step
/// prediction is the same with h = 1. Lifting, scaling and delays are the model's own.
#include "koopman/Types.h"
#include "koopman/data/Channel.h"
#include "koopman/evaluation/SavedModel.h"

#include <deque>
#include <optional>
#include <vector>

namespace koopman {

/// @brief Running NRMSE of one prediction stream (METHOD.md §7): per output
/// sqrt(mean (y − ŷ)²) / (max y − min y) over the samples scored so far; null while an
/// output's measured range is 0 or no sample was scored — never NaN.
class RunningNrmse {
public:
    explicit RunningNrmse(Index outputs = 0);
    void add(const Vector& measured, const Vector& predicted);
    [[nodiscard]] std::vector<std::optional<double>> perOutput() const;
    [[nodiscard]] Index count() const { return count_; }

private:
    Index count_ = 0;
    Vector sse_, lo_, hi_;
};

/// @brief One sample's predictions, in the physical units of the outputs.
struct OnlinePrediction {
    Index sample = 0;              ///< k: the sample's index since the last reset() or cut()
    std::optional<Vector> oneStep; ///< ŷ_k from ζ_{k−1}; absent for k < d + 1 or if diverged
    std::optional<Vector> hStep;   ///< ŷ_k from ζ_{k−h}; absent for k < d + h or if diverged
    std::vector<std::optional<double>> oneStepNrmse; ///< running, per output
    std::vector<std::optional<double>> hStepNrmse;   ///< running, per output
};

/// @brief The predictor. Not thread-safe; one per recording, on whichever thread feeds it.
class OnlinePredictor {
public:
    /// Throws RefusedError for the SSM (it has no state to relift from measurements) and
    /// InputError for a horizon below 1.
    OnlinePredictor(SavedModel saved, int horizon = 10);

    /// Sample k: `u` the inputs applied during it, `y` the outputs measured (physical units).
    /// Throws InputError when the sizes are not the model's.
    OnlinePrediction push(const Vector& u, const Vector& y);
    /// Forgets the history and the NRMSE (a new run).
    void reset();
    /// Forgets the history but keeps the running NRMSE: dropped samples cut the run, and no
    /// prediction spans a cut (METHOD.md §1's parts). Sample numbers start again at 0.
    void cut();

    [[nodiscard]] int horizon() const { return horizon_; }
    [[nodiscard]] int delays() const { return delays_; }
    [[nodiscard]] const SavedModel& model() const { return saved_; }

private:
    /// ŷ of the newest row, `steps` ahead, in physical units; empty when it diverged.
    [[nodiscard]] std::optional<Vector> predictNewest(int steps) const;

    SavedModel saved_;
    int horizon_;
    int delays_;
    Index sample_ = 0;
    std::deque<Vector> u_, y_; ///< scaled, the last d + max(h, 1) + 1 samples
    RunningNrmse oneStepScore_, hStepScore_;
};

/// Checks that a rig's channels and sample period are the ones a saved model was fitted on
/// (names in order; Ts when the model saved one). Throws InputError naming the first input or
/// output channel that differs, or the two sample periods.
void checkRigMatchesModel(const SavedModel& saved, const ChannelList& inputs,
                          const ChannelList& outputs, double samplePeriod);

} // namespace koopman
