#include "koopman/models/KernelKoopmanModel.h"

#include "koopman/Error.h"
#include "koopman/models/BatchRollout.h"
#include "koopman/models/KoopmanParameters.h"
#include "koopman/models/MatrixJson.h"
#include "koopman/models/MinNormSolver.h"
#include "koopman/prep/SnapshotPairs.h"

#include <algorithm>
#include <string>

namespace koopman {

namespace {

/// Rows of the K x K form (and training points of a prediction) taken at a time.
constexpr Index kBlock = 512;

void throwIfCancelled(CancelFlag cancel) {
    if (cancel && cancel->load())
        throw CancelledError("cancelled");
}

/// ŷ = W r(ζ, u), ζ ← shift: the one-step map of every kernel-route model (KNM, and KLM/KBM
/// relifted, whose steps read only the outputs).
class KernelStepper : public BatchStepper {
public:
    KernelStepper(const KernelKoopmanModel& model, const DelayEmbedding& embedding)
        : model_(model), embedding_(embedding) {}
    void start(const Matrix& zeta) override { zeta_ = zeta; }
    bool step(const Matrix& u, Matrix& yNext) override {
        points_.resize(zeta_.rows(), zeta_.cols() + u.cols());
        points_ << zeta_, u;
        model_.predict(points_, yNext);
        zeta_ = shiftRows(embedding_, zeta_, yNext, u);
        return true; // the state is ζ: inputs and the outputs the rollout checks
    }

private:
    const KernelKoopmanModel& model_;
    const DelayEmbedding& embedding_;
    Matrix zeta_;
    Matrix points_;
};

} // namespace

bool KernelKoopmanModel::supports(KoopmanKind kind, Rollout rollout) {
    return kind == KoopmanKind::Nonlinear || rollout == Rollout::Relifted;
}

KernelKoopmanModel::KernelKoopmanModel(KoopmanKind kind, ModelConfig config,
                                       std::shared_ptr<const LiftedKernel> kernel)
    : kind_(kind),
      config_(std::move(config)), embedding_{config_.outputs, config_.inputs, config_.delays},
      kernel_(std::move(kernel)) {
    const std::string name = toString(kind_);
    if (!kernel_)
        throw InputError("model '" + name +
                         "' (kernel route) needs a basis with a closed-form "
                         "kernel");
    if (!supports(kind_, config_.rollout))
        throw InputError("model '" + name +
                         "': the kernel route predicts only the outputs, so "
                         "it needs the 'relifted' rollout (parameter 'rollout')");
    const int p = koopmanBasisVariables(kind_, config_.outputs, config_.inputs, config_.delays);
    if (kernel_->variables() != p)
        throw InputError("model '" + name + "': the basis kernel has " +
                         std::to_string(kernel_->variables()) +
                         " variables, expected p = " + std::to_string(p));
    config_.model = name;
    config_.basis = kernel_->id();
}

std::string KernelKoopmanModel::id() const {
    return toString(kind_);
}

ModelDimensions KernelKoopmanModel::dimensions() const {
    return koopmanDimensions(kind_, config_, kernel_->basisSize(), kernel_->containsLinearTerms());
}

void KernelKoopmanModel::prepare(const Matrix& points, Matrix& prepared) const {
    // KNM: the basis variables are [ζ; u]; KLM and KBM: ζ alone.
    const Index variables = kernel_->variables();
    kernel_->prepare(points.leftCols(variables), prepared);
}

void KernelKoopmanModel::regressionKernel(const Eigen::Ref<const Matrix>& pointsA,
                                          const Eigen::Ref<const Matrix>& preparedA,
                                          const Eigen::Ref<const Matrix>& pointsB,
                                          const Eigen::Ref<const Matrix>& preparedB,
                                          Eigen::Ref<Matrix> out) const {
    kernel_->evaluate(preparedA, preparedB, out); // ψ·ψ'
    if (kind_ == KoopmanKind::Nonlinear)
        return;
    const Index m = config_.inputs;
    const Matrix inputs = pointsA.rightCols(m) * pointsB.rightCols(m).transpose(); // uᵀu'
    if (kind_ == KoopmanKind::Linear)
        out += inputs;
    else
        out.array() *= inputs.array() + 1.0;
}

void KernelKoopmanModel::fit(const std::vector<Part>& scaledTrain, CancelFlag cancel) {
    for (const auto& part : scaledTrain)
        checkPartShape(part, config_.outputs, config_.inputs, toString(kind_));
    const SnapshotPairs pairs = snapshotPairs(scaledTrain, embedding_);
    const Index k = pairs.count();
    if (k <= 0)
        throw InputError("no snapshot pairs to fit: every training part needs at least "
                         "d + 2 samples");
    Matrix points(k, pairs.zeta.cols() + pairs.input.cols());
    points << pairs.zeta, pairs.input;
    Matrix prepared;
    prepare(points, prepared);

    // The lower triangle of R Rᵀ, block by block (METHOD.md §6's K x K form); the solver
    // reads only the lower triangle.
    Matrix gram = Matrix::Zero(k, k);
    for (Index i0 = 0; i0 < k; i0 += kBlock) {
        const Index ni = std::min(kBlock, k - i0);
        for (Index j0 = 0; j0 <= i0; j0 += kBlock) {
            throwIfCancelled(cancel);
            const Index nj = std::min(kBlock, k - j0);
            regressionKernel(points.middleRows(i0, ni), prepared.middleRows(i0, ni),
                             points.middleRows(j0, nj), prepared.middleRows(j0, nj),
                             gram.block(i0, j0, ni, nj));
        }
    }
    throwIfCancelled(cancel);
    // X = (R Rᵀ)⁺ T with the truncation rule of the feature route (or the ridge form).
    Matrix weights = solveGram(gram, pairs.yNext, config_.ridge);
    gram.resize(0, 0);
    points_ = std::move(points);
    prepared_ = std::move(prepared);
    weights_ = std::move(weights);
    fitted_ = true;
}

void KernelKoopmanModel::predict(const Matrix& points, Matrix& y) const {
    requireFitted();
    if (points.cols() != points_.cols())
        throw InputError("model '" + id() + "' (kernel route): a prediction needs rows of " +
                         std::to_string(points_.cols()) + " values [zeta; u], got " +
                         std::to_string(points.cols()));
    Matrix prepared;
    prepare(points, prepared);
    y = Matrix::Zero(points.rows(), weights_.cols());
    Matrix kernel;
    // W r = Xᵀ R r: the kernel against the training points a block at a time.
    for (Index j0 = 0; j0 < points_.rows(); j0 += kBlock) {
        const Index nj = std::min(kBlock, points_.rows() - j0);
        kernel.resize(points.rows(), nj);
        regressionKernel(points, prepared, points_.middleRows(j0, nj), prepared_.middleRows(j0, nj),
                         kernel);
        y.noalias() += kernel * weights_.middleRows(j0, nj);
    }
}

void KernelKoopmanModel::requireFitted() const {
    if (!fitted_)
        throw InputError("model '" + id() + "' is not fitted yet");
}

Trajectory KernelKoopmanModel::simulate(const Part& scaledPart) const {
    requireFitted();
    checkPartShape(scaledPart, config_.outputs, config_.inputs, toString(kind_));
    KernelStepper stepper(*this, embedding_);
    return simulateBatch(stepper, scaledPart, embedding_);
}

Trajectory KernelKoopmanModel::predictAhead(const Part& scaledPart, int horizon) const {
    requireFitted();
    checkPartShape(scaledPart, config_.outputs, config_.inputs, toString(kind_));
    KernelStepper stepper(*this, embedding_);
    return predictAheadBatch(stepper, scaledPart, embedding_, horizon);
}

nlohmann::json KernelKoopmanModel::toJson() const {
    requireFitted();
    const ModelDimensions d = dimensions();
    return {{"model", id()},
            {"route", "kernel"},
            {"parameters", koopmanParametersJson(config_)},
            {"basis", kernel_->toJson()},
            {"lifted_dim", d.liftedDim.value_or(0)},
            {"points", matrixToJson(points_)},
            {"weights", matrixToJson(weights_)}};
}

std::unique_ptr<KernelKoopmanModel>
KernelKoopmanModel::fromJson(KoopmanKind kind, const nlohmann::json& saved,
                             std::shared_ptr<const LiftedKernel> kernel) {
    auto model = std::make_unique<KernelKoopmanModel>(kind, koopmanConfigFromJson(kind, saved),
                                                      std::move(kernel));
    Matrix points = matrixField(saved, "points");
    Matrix weights = matrixField(saved, "weights");
    const Index columns = model->embedding_.dimension() + model->config_.inputs;
    if (points.cols() != columns || points.rows() < 1)
        throw InputError("saved model: matrix 'points' is " + std::to_string(points.rows()) +
                         " x " + std::to_string(points.cols()) + ", expected K x " +
                         std::to_string(columns) + " (rows [zeta; u])");
    if (weights.rows() != points.rows() || weights.cols() != model->config_.outputs)
        throw InputError("saved model: matrix 'weights' is " + std::to_string(weights.rows()) +
                         " x " + std::to_string(weights.cols()) + ", expected " +
                         std::to_string(points.rows()) + " x " +
                         std::to_string(model->config_.outputs));
    model->prepare(points, model->prepared_);
    model->points_ = std::move(points);
    model->weights_ = std::move(weights);
    model->fitted_ = true;
    return model;
}

} // namespace koopman
