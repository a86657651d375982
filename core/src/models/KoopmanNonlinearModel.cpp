#include "koopman/models/KoopmanNonlinearModel.h"

#include "KoopmanSteppers.h"
#include "koopman/Error.h"
#include "koopman/models/BatchRollout.h"
#include "koopman/models/KoopmanParameters.h"
#include "koopman/models/MatrixJson.h"
#include "koopman/models/MinNormSolver.h"
#include "koopman/models/ModelSizing.h"
#include "koopman/models/SnapshotRegression.h"
#include "koopman/prep/SnapshotPairs.h"

#include <string>

namespace koopman {

namespace {

std::shared_ptr<const Basis> checkedBasis(const ModelConfig& config,
                                          std::shared_ptr<const Basis> basis) {
    if (!basis)
        throw InputError("model 'nonlinear' needs a basis");
    const int p = koopmanBasisVariables(KoopmanKind::Nonlinear, config.outputs, config.inputs,
                                        config.delays);
    if (basis->variables() != p)
        throw InputError("model 'nonlinear': the basis has " + std::to_string(basis->variables()) +
                         " variables, expected p = q + m = " + std::to_string(p));
    return basis;
}

} // namespace

KoopmanNonlinearModel::KoopmanNonlinearModel(ModelConfig config, std::shared_ptr<const Basis> basis)
    : config_(std::move(config)),
      embedding_{config_.outputs, config_.inputs, config_.delays},
      lifted_(checkedBasis(config_, std::move(basis))) {
    config_.model = id();
    config_.basis = lifted_.basis().id();
}

ModelDimensions KoopmanNonlinearModel::dimensions() const {
    return koopmanDimensions(KoopmanKind::Nonlinear, config_,
                             static_cast<std::uint64_t>(lifted_.basis().size()),
                             lifted_.basis().containsLinearTerms());
}

void KoopmanNonlinearModel::fit(const std::vector<Part>& scaledTrain, CancelFlag cancel) {
    for (const auto& part : scaledTrain)
        checkPartShape(part, config_.outputs, config_.inputs, "nonlinear");
    const SnapshotPairs pairs = snapshotPairs(scaledTrain, embedding_);
    const OutputPredictionProblem problem(pairs, lifted_);
    LeastSquaresOptions options;
    options.ridge = config_.ridge;
    options.cancel = cancel;
    options.blockRows = static_cast<Index>(kFitBlockRows);
    RegressionDiagnostics diagnostics;
    options.diagnostics = &diagnostics;
    options.interceptColumn = lifted_.dimension() - 1; // ψ's constant (METHOD.md §5)
    w_ = fitLeastSquares(problem, options);
    diagnostics_ = diagnostics;
    fitted_ = true;
}

void KoopmanNonlinearModel::requireFitted() const {
    if (!fitted_)
        throw InputError("model 'nonlinear' is not fitted yet");
}

Trajectory KoopmanNonlinearModel::simulate(const Part& scaledPart) const {
    requireFitted();
    checkPartShape(scaledPart, config_.outputs, config_.inputs, "nonlinear");
    OutputStepper stepper(lifted_, embedding_, w_);
    return simulateBatch(stepper, scaledPart, embedding_);
}

Trajectory KoopmanNonlinearModel::predictAhead(const Part& scaledPart, int horizon) const {
    requireFitted();
    checkPartShape(scaledPart, config_.outputs, config_.inputs, "nonlinear");
    OutputStepper stepper(lifted_, embedding_, w_);
    return predictAheadBatch(stepper, scaledPart, embedding_, horizon);
}

nlohmann::json KoopmanNonlinearModel::toJson() const {
    requireFitted();
    return {{"model", id()},
            {"parameters", koopmanParametersJson(config_)},
            {"basis", lifted_.basis().toJson()},
            {"lifted_dim", lifted_.dimension()},
            {"W", matrixToJson(w_)}};
}

std::unique_ptr<KoopmanNonlinearModel>
KoopmanNonlinearModel::fromJson(const nlohmann::json& saved, std::shared_ptr<const Basis> basis) {
    auto model = std::make_unique<KoopmanNonlinearModel>(
        koopmanConfigFromJson(KoopmanKind::Nonlinear, saved), std::move(basis));
    Matrix w = matrixField(saved, "W");
    const Index n = model->config_.outputs;
    const Index lifted = model->lifted_.dimension();
    if (w.rows() != n || w.cols() != lifted)
        throw InputError("saved model: matrix 'W' is " + std::to_string(w.rows()) + " x " +
                         std::to_string(w.cols()) + ", expected " + std::to_string(n) + " x " +
                         std::to_string(lifted));
    model->w_ = std::move(w);
    model->fitted_ = true;
    return model;
}

} // namespace koopman
