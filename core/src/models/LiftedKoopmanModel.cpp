#include "koopman/models/LiftedKoopmanModel.h"

#include "KoopmanSteppers.h"
#include "koopman/Error.h"
#include "koopman/models/BatchRollout.h"
#include "koopman/models/KoopmanParameters.h"
#include "koopman/models/MatrixJson.h"
#include "koopman/models/MinNormSolver.h"
#include "koopman/models/SnapshotRegression.h"
#include "koopman/prep/SnapshotPairs.h"

#include <string>

namespace koopman {

namespace {

DelayEmbedding embeddingOf(const ModelConfig& config) {
    return DelayEmbedding{config.outputs, config.inputs, config.delays};
}

std::shared_ptr<const Basis> checkedBasis(KoopmanKind kind, const ModelConfig& config,
                                          std::shared_ptr<const Basis> basis) {
    if (kind == KoopmanKind::Nonlinear)
        throw InputError("LiftedKoopmanModel is the linear or bilinear model, not 'nonlinear'");
    if (!basis)
        throw InputError(std::string("model '") + toString(kind) + "' needs a basis");
    const int p = koopmanBasisVariables(kind, config.outputs, config.inputs, config.delays);
    if (basis->variables() != p)
        throw InputError(std::string("model '") + toString(kind) + "': the basis has " +
                         std::to_string(basis->variables()) + " variables, expected p = q = " +
                         std::to_string(p));
    return basis;
}

Matrix shapedField(const nlohmann::json& saved, const std::string& key, Index rows, Index cols) {
    Matrix m = matrixField(saved, key);
    if (m.rows() != rows || m.cols() != cols)
        throw InputError("saved model: matrix '" + key + "' is " + std::to_string(m.rows()) +
                         " x " + std::to_string(m.cols()) + ", expected " +
                         std::to_string(rows) + " x " + std::to_string(cols));
    return m;
}

} // namespace

LiftedKoopmanModel::LiftedKoopmanModel(KoopmanKind kind, ModelConfig config,
                                       std::shared_ptr<const Basis> basis)
    : kind_(kind), config_(std::move(config)), embedding_(embeddingOf(config_)),
      lifted_(checkedBasis(kind, config_, std::move(basis))) {
    config_.model = toString(kind_);
    config_.basis = lifted_.basis().id();
}

std::string LiftedKoopmanModel::id() const { return toString(kind_); }

ModelDimensions LiftedKoopmanModel::dimensions() const {
    return koopmanDimensions(kind_, config_, static_cast<std::uint64_t>(lifted_.basis().size()),
                             lifted_.basis().containsLinearTerms());
}

void LiftedKoopmanModel::fit(const std::vector<Part>& scaledTrain, CancelFlag cancel) {
    for (const auto& part : scaledTrain)
        checkPartShape(part, config_.outputs, config_.inputs, toString(kind_));
    const SnapshotPairs pairs = snapshotPairs(scaledTrain, embedding_);
    const LiftedTransitionProblem problem(pairs, lifted_, kind_ == KoopmanKind::Bilinear);
    LeastSquaresOptions options;
    options.ridge = config_.ridge;
    options.cancel = cancel;
    options.blockRows = static_cast<Index>(kFitBlockRows);
    RegressionDiagnostics diagnostics;
    options.diagnostics = &diagnostics;
    options.interceptColumn = lifted_.dimension() - 1; // ψ's constant (METHOD.md §5)
    assemble(fitLeastSquares(problem, options));
    diagnostics_ = diagnostics;
}

// `fittedRows` (targetDim x regressorDim) holds the rows of [A H_1 … H_m B] for the target
// [y_{k+1}; h̃(ζ_{k+1})]: rows 0 … n−1 and q … q+|h̃|−1 of z.
void LiftedKoopmanModel::assemble(const Matrix& fittedRows) {
    const Index n = lifted_.dimension();
    const Index m = config_.inputs;
    const Index outputs = config_.outputs;
    const Index q = embedding_.dimension();
    a_ = Matrix::Zero(n, n);
    b_ = Matrix::Zero(n, m);
    h_.assign(kind_ == KoopmanKind::Bilinear ? static_cast<std::size_t>(m) : 0,
              Matrix::Zero(n, n));
    for (Index t = 0; t < fittedRows.rows(); ++t) {
        const Index row = t < outputs ? t : q + (t - outputs);
        const auto w = fittedRows.row(t);
        a_.row(row) = w.head(n);
        for (std::size_t i = 0; i < h_.size(); ++i) // last column stays 0: z̄ has no constant
            h_[i].row(row).head(n - 1) = w.segment(n + static_cast<Index>(i) * (n - 1), n - 1);
        b_.row(row) = w.tail(m);
    }
    setExactRows();
    c_ = Matrix::Zero(outputs, n);
    c_.leftCols(outputs).setIdentity();
    fitted_ = true;
}

// The rows of ψ(ζ_{k+1}) known exactly (METHOD.md §6): ζ_{k+1} = [y_{k+1}; y_k … y_{k+1−d};
// u_k; u_{k−1} … u_{k+1−d}], so the delayed outputs are ζ_k's outputs moved down one block,
// the newest delayed input is u_k, the older ones ζ_k's inputs moved down one block, and the
// constant stays 1.
void LiftedKoopmanModel::setExactRows() {
    const Index n = embedding_.outputs;
    const Index m = embedding_.inputs;
    const Index d = embedding_.delays;
    const Index inputBase = n * (d + 1);
    for (Index row = n; row < inputBase; ++row)
        a_(row, row - n) = 1.0;
    for (Index j = 0; j < d; ++j)
        for (Index c = 0; c < m; ++c) {
            const Index row = inputBase + j * m + c;
            if (j == 0)
                b_(row, c) = 1.0;
            else
                a_(row, row - m) = 1.0;
        }
    a_(a_.rows() - 1, a_.cols() - 1) = 1.0;
}

void LiftedKoopmanModel::requireFitted() const {
    if (!fitted_)
        throw InputError("model '" + id() + "' is not fitted yet");
}

std::unique_ptr<BatchStepper> LiftedKoopmanModel::makeStepper() const {
    if (config_.rollout == Rollout::Relifted)
        return std::make_unique<ReliftedStepper>(lifted_, embedding_, a_, b_, h_);
    return std::make_unique<LiftedStepper>(lifted_, a_, b_, h_, config_.outputs);
}

Trajectory LiftedKoopmanModel::simulate(const Part& scaledPart) const {
    requireFitted();
    checkPartShape(scaledPart, config_.outputs, config_.inputs, toString(kind_));
    auto stepper = makeStepper();
    return simulateBatch(*stepper, scaledPart, embedding_);
}

Trajectory LiftedKoopmanModel::predictAhead(const Part& scaledPart, int horizon) const {
    requireFitted();
    checkPartShape(scaledPart, config_.outputs, config_.inputs, toString(kind_));
    auto stepper = makeStepper();
    return predictAheadBatch(*stepper, scaledPart, embedding_, horizon);
}

nlohmann::json LiftedKoopmanModel::toJson() const {
    requireFitted();
    nlohmann::json j{{"model", id()},
                     {"parameters", koopmanParametersJson(config_)},
                     {"basis", lifted_.basis().toJson()},
                     {"lifted_dim", lifted_.dimension()},
                     {"A", matrixToJson(a_)},
                     {"B", matrixToJson(b_)},
                     {"C", matrixToJson(c_)}};
    if (kind_ == KoopmanKind::Bilinear) {
        nlohmann::json h = nlohmann::json::array();
        for (const auto& hi : h_)
            h.push_back(matrixToJson(hi));
        j["H"] = std::move(h);
    }
    return j;
}

std::unique_ptr<LiftedKoopmanModel> LiftedKoopmanModel::fromJson(KoopmanKind kind,
                                                                 const nlohmann::json& saved,
                                                                 std::shared_ptr<const Basis> basis) {
    auto model = std::make_unique<LiftedKoopmanModel>(kind, koopmanConfigFromJson(kind, saved),
                                                      std::move(basis));
    const Index n = model->lifted_.dimension();
    const Index m = model->config_.inputs;
    model->a_ = shapedField(saved, "A", n, n);
    model->b_ = shapedField(saved, "B", n, m);
    model->c_ = shapedField(saved, "C", model->config_.outputs, n);
    if (kind == KoopmanKind::Bilinear) {
        if (!saved.contains("H") || !saved["H"].is_array() ||
            saved["H"].size() != static_cast<std::size_t>(m))
            throw InputError("saved model: 'H' must be a list of " + std::to_string(m) +
                             " matrices (one per input)");
        for (std::size_t i = 0; i < saved["H"].size(); ++i) {
            const std::string name = "H[" + std::to_string(i) + "]";
            Matrix hi = matrixFromJson(saved["H"][i], name);
            if (hi.rows() != n || hi.cols() != n)
                throw InputError("saved model: matrix '" + name + "' is " +
                                 std::to_string(hi.rows()) + " x " + std::to_string(hi.cols()) +
                                 ", expected " + std::to_string(n) + " x " + std::to_string(n));
            model->h_.push_back(std::move(hi));
        }
    }
    model->fitted_ = true;
    return model;
}

} // namespace koopman
