#pragma once
#include "koopman/Types.h"
#include "koopman/data/Part.h"
#include "koopman/models/ModelConfig.h"
#include "koopman/models/RegressionDiagnostics.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <string>
#include <vector>

namespace koopman {

/// @brief Predicted (scaled) outputs over one part.
///
/// `y` has one row per row of the part; rows before `first` are not predicted (they hold
/// the measured outputs). When `diverged`, the run stopped at row `divergedAt` (a
/// non-finite value or |scaled output| > 1e6, METHOD.md §7) and no row is to be scored.
struct Trajectory {
    Matrix y;
    Index first = 0;
    bool diverged = false;
    Index divergedAt = -1;
};

/// Lets a long fit give up early when the user cancels (checked between blocks).
using CancelFlag = const std::atomic<bool>*;

/// @brief A fitted (or to-be-fitted) discrete-time model on scaled data.
///
/// Plain C++ (no Qt): model plugins are thin factories returning one of these. All data it
/// sees are scaled (METHOD.md §2); the caller owns the Scaling.
class Model {
public:
    virtual ~Model() = default;

    [[nodiscard]] virtual std::string id() const = 0;
    [[nodiscard]] virtual const ModelConfig& config() const = 0;
    /// Dimensions; for ssm `order` is known only after fit().
    [[nodiscard]] virtual ModelDimensions dimensions() const = 0;

    /// Fits on the scaled training parts (snapshot pairs inside each part only).
    /// Throws InputError / NumericalError; returns early (throwing) when cancelled.
    virtual void fit(const std::vector<Part>& scaledTrain, CancelFlag cancel = nullptr) = 0;

    /// Free run on one scaled part (METHOD.md §7): starts from the measured ζ_{d}
    /// (the SSM from its fitted initial state at k = 0), fed the measured inputs only.
    [[nodiscard]] virtual Trajectory simulate(const Part& scaledPart) const = 0;

    /// h-step-ahead prediction: row k of the result is ŷ_k predicted from the measured
    /// ζ_{k−h}; valid rows k = d + h … K − 1 (`first = d + h`).
    [[nodiscard]] virtual Trajectory predictAhead(const Part& scaledPart, int horizon) const = 0;

    /// CONTRACT.md's saved model, minus the scaling and channel names that the caller adds:
    /// parameters, the basis (toJson), matrices as {rows, cols, data (row-major)}.
    [[nodiscard]] virtual nlohmann::json toJson() const = 0;

    /// What the last fit()'s least squares learned about its regressor (rank, eigenvalue
    /// spread, constant and dependent columns); null for a model fitted otherwise (the SSM)
    /// or read back from a saved model.
    [[nodiscard]] virtual const RegressionDiagnostics* regressionDiagnostics() const {
        return nullptr;
    }
};

} // namespace koopman
