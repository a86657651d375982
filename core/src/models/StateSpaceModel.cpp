#include "koopman/models/StateSpaceModel.h"

#include "koopman/Error.h"
#include "koopman/models/MatrixJson.h"
#include "koopman/models/N4sid.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace koopman {

namespace {

constexpr int kBlockRows = 10;           // METHOD.md §6: s = 10
constexpr double kDivergenceLimit = 1e6; // METHOD.md §7: |scaled output| beyond this diverges
constexpr double kRelativeRank = 1e-10;  // as in N4sid.cpp: drops only rounding-level directions

/// Pseudo-inverse of the observability matrix [C; CA; …; CA^{len-1}] (truncated SVD).
Matrix observabilityPinv(const LtiSystem& sys, Index len) {
    const Index n = sys.outputs(), nx = sys.order();
    Matrix obs(len * n, nx);
    Matrix row = sys.C;
    for (Index k = 0; k < len; ++k) {
        obs.middleRows(k * n, n) = row;
        row = row * sys.A;
    }
    if (nx == 0 || !obs.allFinite())
        return Matrix::Zero(nx, len * n);
    const Eigen::BDCSVD<Matrix> svd(obs, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Vector& sigma = svd.singularValues();
    Vector inverse = Vector::Zero(sigma.size());
    if (sigma.size() > 0 && sigma(0) > 0.0)
        for (Index i = 0; i < sigma.size(); ++i)
            if (sigma(i) > kRelativeRank * sigma(0))
                inverse(i) = 1.0 / sigma(i);
    return svd.matrixV() * inverse.asDiagonal() * svd.matrixU().transpose();
}

/// @brief One step of the system without allocating: the free run and the h-step windows
/// take tens of thousands of steps per part.
class Stepper {
public:
    explicit Stepper(const LtiSystem& sys)
        : sys_(sys), next_(sys.order()), output_(sys.outputs()) {}

    /// y = C x + D u (into an internal buffer).
    const Vector& output(const Vector& x, const Eigen::Ref<const Vector>& u) {
        output_.noalias() = sys_.C * x;
        output_.noalias() += sys_.D * u;
        return output_;
    }
    /// x <- A x + B u.
    void advance(Vector& x, const Eigen::Ref<const Vector>& u) {
        next_.noalias() = sys_.A * x;
        next_.noalias() += sys_.B * u;
        x = next_; // a copy of n_x doubles; swapping buffers trips GCC 12's -Wuse-after-free
    }

private:
    const LtiSystem& sys_;
    Vector next_;
    Vector output_;
};

/// x_w from samples [w, w+len) of the deviation data, one sample a column (ut: m x K,
/// yt: n x K): pinv · (y − zero-state response), stacked.
Vector stateFromWindow(const LtiSystem& sys, const Matrix& pinv, const Matrix& ut, const Matrix& yt,
                       Index w, Index len) {
    const Index n = sys.outputs();
    Vector residual(len * n);
    Vector x = Vector::Zero(sys.order());
    Stepper step(sys);
    for (Index k = 0; k < len; ++k) {
        residual.segment(k * n, n) = yt.col(w + k) - step.output(x, ut.col(w + k));
        step.advance(x, ut.col(w + k));
    }
    return pinv * residual;
}

bool beyondLimit(const Vector& yk) {
    return !yk.allFinite() || yk.cwiseAbs().maxCoeff() > kDivergenceLimit;
}

int requireInt(const nlohmann::json& j, const char* key, int minimum) {
    if (!j.contains(key) || !j[key].is_number_integer() || j[key].get<long long>() < minimum)
        throw InputError(std::string("saved model: field '") + key +
                         "' must be an integer >= " + std::to_string(minimum));
    return j[key].get<int>();
}

} // namespace

Matrix LtiSystem::simulate(const Vector& x0, const Matrix& u) const {
    const Matrix ut = u.transpose();
    Matrix yt(outputs(), u.rows());
    Vector x = x0;
    Stepper step(*this);
    for (Index k = 0; k < u.rows(); ++k) {
        yt.col(k) = step.output(x, ut.col(k));
        step.advance(x, ut.col(k));
    }
    return yt.transpose();
}

Vector LtiSystem::advance(const Vector& x0, const Matrix& u, Index steps) const {
    const Matrix ut = u.topRows(steps).transpose();
    Vector x = x0;
    Stepper step(*this);
    for (Index k = 0; k < steps; ++k)
        step.advance(x, ut.col(k));
    return x;
}

Index initialStateWindow(Index samples, Index order) {
    return std::min<Index>(samples, std::max<Index>(50, 10 * order));
}

Vector fitInitialState(const LtiSystem& sys, const Matrix& u, const Matrix& y, Index samples) {
    const Index len = std::min<Index>(samples, u.rows());
    if (len <= 0)
        return Vector::Zero(sys.order());
    return stateFromWindow(sys, observabilityPinv(sys, len), u.topRows(len).transpose(),
                           y.topRows(len).transpose(), 0, len);
}

int StateSpaceModel::requestedOrder(const ModelConfig& config) {
    const nlohmann::json& params = config.modelParams;
    if (!params.is_object() || !params.contains("order") || params["order"].is_null())
        return 0;
    const nlohmann::json& order = params["order"];
    if (!order.is_number_integer() || order.get<long long>() < 0 ||
        order.get<long long>() > 1000000)
        throw InputError("ssm: order (n_x) must be an integer >= 0 (0 = by the singular-value "
                         "gap), got " +
                         order.dump());
    return order.get<int>();
}

StateSpaceModel::StateSpaceModel(ModelConfig config) : config_(std::move(config)) {
    config_.model = "ssm";
    config_.basis.clear();
    (void)requestedOrder(config_);
    if (config_.delays < 0)
        throw InputError("ssm: delays (d) must be >= 0, got " + std::to_string(config_.delays));
}

ModelDimensions StateSpaceModel::dimensionsFor(const ModelConfig& config,
                                               std::optional<int> fittedOrder) {
    ModelDimensions dims;
    dims.variables = 0;
    const int requested = requestedOrder(config);
    if (fittedOrder)
        dims.order = fittedOrder;
    else if (requested > 0)
        dims.order = requested;
    if (dims.order) {
        // The regression of one step is [x_k; u_k] -> [x_{k+1}; y_k]: n_x + m columns.
        dims.regressorDim = static_cast<std::uint64_t>(*dims.order + config.inputs);
        dims.targetDim = static_cast<std::uint64_t>(*dims.order + config.outputs);
    }
    return dims;
}

ResourceEstimate StateSpaceModel::estimateFor(const ModelConfig& config,
                                              std::uint64_t trainingPairs,
                                              std::uint64_t evaluatedSamples) {
    const double s = kBlockRows;
    const double m = std::max(1, config.inputs), n = std::max(1, config.outputs);
    const int requested = requestedOrder(config);
    const double nx =
        requested > 0
            ? requested
            : std::min(9.0, static_cast<double>(maximalOrder(kBlockRows, static_cast<int>(n))));
    const double width = 2.0 * s * (m + n);
    const double columns = static_cast<double>(trainingPairs);
    const double block = 2048.0;
    // Streamed LQ: one block of Hankel rows stacked under the triangle, and its QR copy.
    const double hankelBytes = 8.0 * (2.0 * (block + width) * width + width * width);
    const double hankelFlops = 2.0 * (columns + width * columns / block) * width * width;
    // B/D regression: each part's rows [x0 | vec B, vec D | y] are triangularized on their own
    // (its x0 eliminated), so its buffer does not grow with the number of parts.
    const double unknowns = nx * m + n * m + nx + 1.0;
    const double regressionBytes = 8.0 * 2.0 * (block + unknowns) * unknowns;
    const double regressionFlops =
        columns * (2.0 * (m + 1.0) * nx * nx * nx + 2.0 * n * unknowns * unknowns);
    const double stepFlops = 2.0 * (nx * nx + nx * m + n * nx + n * m);
    const double evaluationFlops = static_cast<double>(evaluatedSamples) * stepFlops * 2.0;

    // The mean-removed copy of the training data the fit holds, and the part copies (u, y and
    // their transposes) that a free run or an h-step prediction holds.
    const double dataBytes = 8.0 * columns * (m + n);
    const double evaluationBytes = 8.0 * 3.0 * static_cast<double>(evaluatedSamples) * (m + n);

    ResourceEstimate e;
    e.bytes = dataBytes + std::max({hankelBytes, regressionBytes, evaluationBytes});
    e.flops = hankelFlops + regressionFlops + evaluationFlops;
    std::ostringstream text;
    text << "N4SID: block-Hankel data " << width << " x " << columns
         << " columns, LQ streamed in blocks of " << block << " (" << hankelBytes / 1e6
         << " MB); B/D/x0 regression " << unknowns << " columns (" << regressionBytes / 1e6
         << " MB); n_x = " << nx << (requested > 0 ? "" : " (upper bound, automatic order)");
    e.breakdown = text.str();
    return e;
}

ModelDimensions StateSpaceModel::dimensions() const {
    ModelConfig c = config_;
    if (fitted_) {
        c.inputs = static_cast<int>(system_.inputs());
        c.outputs = static_cast<int>(system_.outputs());
        return dimensionsFor(c, static_cast<int>(system_.order()));
    }
    return dimensionsFor(c, std::nullopt);
}

void StateSpaceModel::fit(const std::vector<Part>& scaledTrain, CancelFlag cancel) {
    if (scaledTrain.empty())
        throw InputError("ssm: no training part to fit on");
    const Index m = scaledTrain.front().u.cols(), n = scaledTrain.front().y.cols();
    RowVector uSum = RowVector::Zero(m), ySum = RowVector::Zero(n);
    Index total = 0;
    for (const Part& part : scaledTrain) {
        if (part.u.cols() != m || part.y.cols() != n || part.u.rows() != part.y.rows())
            throw InputError("ssm: training part of run '" + part.run + "' (row " +
                             std::to_string(part.firstRow) + ") has " +
                             std::to_string(part.u.cols()) + " inputs and " +
                             std::to_string(part.y.cols()) + " outputs, expected " +
                             std::to_string(m) + " and " + std::to_string(n));
        uSum += part.u.colwise().sum();
        ySum += part.y.colwise().sum();
        total += part.u.rows();
    }
    if (total == 0)
        throw InputError("ssm: the training parts hold no samples");
    // An LTI model has no constant term: identify on deviations from the pooled means.
    const RowVector uMean = uSum / static_cast<double>(total);
    const RowVector yMean = ySum / static_cast<double>(total);
    std::vector<IoSegment> segments;
    segments.reserve(scaledTrain.size());
    for (const Part& part : scaledTrain)
        segments.push_back({part.u.rowwise() - uMean, part.y.rowwise() - yMean});

    N4sidOptions options;
    options.blockRows = kBlockRows;
    options.order = requestedOrder(config_);
    N4sidResult result = identifyN4sid(segments, options, cancel);
    system_ = std::move(result.system);
    singularValues_ = std::move(result.singularValues);
    inputMean_ = uMean;
    outputMean_ = yMean;
    config_.inputs = static_cast<int>(m);
    config_.outputs = static_cast<int>(n);
    fitted_ = true;
}

void StateSpaceModel::requireFitted(const Part& part) const {
    if (!fitted_)
        throw InputError("ssm: the model has not been fitted");
    if (part.u.cols() != system_.inputs() || part.y.cols() != system_.outputs() ||
        part.u.rows() != part.y.rows())
        throw InputError(
            "ssm: part of run '" + part.run + "' has " + std::to_string(part.u.cols()) +
            " inputs and " + std::to_string(part.y.cols()) + " outputs, the model " +
            std::to_string(system_.inputs()) + " and " + std::to_string(system_.outputs()));
}

Trajectory StateSpaceModel::simulate(const Part& scaledPart) const {
    requireFitted(scaledPart);
    const Matrix u = scaledPart.u.rowwise() - inputMean_;
    const Matrix y = scaledPart.y.rowwise() - outputMean_;
    const Matrix ut = u.transpose();
    const Index samples = u.rows();
    Trajectory out;
    out.y = scaledPart.y;
    out.first = 0;
    Vector x = fitInitialState(system_, u, y, initialStateWindow(samples, system_.order()));
    const Vector mean = outputMean_.transpose();
    Stepper step(system_);
    Vector yk(system_.outputs());
    for (Index k = 0; k < samples; ++k) {
        yk = step.output(x, ut.col(k)) + mean;
        if (beyondLimit(yk)) {
            out.diverged = true;
            out.divergedAt = k;
            return out;
        }
        out.y.row(k) = yk.transpose();
        step.advance(x, ut.col(k));
    }
    return out;
}

Trajectory StateSpaceModel::predictAhead(const Part& scaledPart, int horizon) const {
    requireFitted(scaledPart);
    if (horizon < 1)
        throw InputError("ssm: horizon must be >= 1, got " + std::to_string(horizon));
    const Matrix ut = (scaledPart.u.rowwise() - inputMean_).transpose();
    const Matrix yt = (scaledPart.y.rowwise() - outputMean_).transpose();
    const Index samples = ut.cols();
    const Index window = initialStateWindow(samples, system_.order());
    const Vector mean = outputMean_.transpose();
    Trajectory out;
    out.y = scaledPart.y;
    out.first = config_.delays + horizon;
    Matrix fullPinv; // the window of length L is the same for every j >= L-1: invert it once
    Stepper step(system_);
    Vector yk(system_.outputs());
    for (Index j = config_.delays; j + horizon < samples; ++j) {
        // The state at the start of the last L measured samples up to j, fitted on them, then
        // run forward on the measured inputs to j + h (docs/ssm.md).
        const Index start = std::max<Index>(0, j - window + 1);
        const Index len = j - start + 1;
        if (len == window && fullPinv.size() == 0)
            fullPinv = observabilityPinv(system_, window);
        Vector x = len == window ? stateFromWindow(system_, fullPinv, ut, yt, start, len)
                                 : stateFromWindow(system_, observabilityPinv(system_, len), ut, yt,
                                                   start, len);
        for (Index k = start; k < j + horizon; ++k)
            step.advance(x, ut.col(k));
        const Index k = j + horizon;
        yk = step.output(x, ut.col(k)) + mean;
        if (beyondLimit(yk)) {
            out.diverged = true;
            out.divergedAt = k;
            return out;
        }
        out.y.row(k) = yk.transpose();
    }
    return out;
}

nlohmann::json StateSpaceModel::toJson() const {
    if (!fitted_)
        throw InputError("ssm: an unfitted model cannot be saved");
    nlohmann::json j = config_.toJson();
    j["model"] = "ssm";
    j["order"] = system_.order();
    j["order_requested"] = requestedOrder(config_);
    j["block_rows"] = kBlockRows;
    j["inputs"] = system_.inputs();
    j["outputs"] = system_.outputs();
    j["A"] = matrixToJson(system_.A);
    j["B"] = matrixToJson(system_.B);
    j["C"] = matrixToJson(system_.C);
    j["D"] = matrixToJson(system_.D);
    j["input_mean"] = matrixToJson(inputMean_);
    j["output_mean"] = matrixToJson(outputMean_);
    j["singular_values"] = std::vector<double>(singularValues_.data(),
                                               singularValues_.data() + singularValues_.size());
    return j;
}

nlohmann::json StateSpaceModel::fitSummary() const {
    if (!fitted_)
        return nlohmann::json::object();
    return {
        {"ssm",
         {{"singular_values", std::vector<double>(singularValues_.data(),
                                                  singularValues_.data() + singularValues_.size())},
          {"order", system_.order()},
          {"order_rule", requestedOrder(config_) > 0 ? "user" : "sv-gap"}}}};
}

StateSpaceModel StateSpaceModel::fromJson(const nlohmann::json& saved) {
    if (!saved.is_object())
        throw InputError("saved model: the ssm model is not a JSON object");
    if (saved.contains("model") && saved["model"] != "ssm")
        throw InputError("saved model: field 'model' is " + saved["model"].dump() +
                         ", expected \"ssm\"");
    (void)requireInt(saved, "delays", 0);
    // The config the model was saved with (ModelConfig::toJson at the top level); the
    // requested order is the model's own "order_requested" ("order" is the fitted n_x).
    ModelConfig config = ModelConfig::fromJson(saved, "saved model");
    config.model = "ssm";
    config.basis.clear();
    config.basisParams = nlohmann::json::object();
    const int requested =
        saved.contains("order_requested") ? requireInt(saved, "order_requested", 0) : 0;
    if (requested > 0)
        config.modelParams["order"] = requested;
    else
        config.modelParams.erase("order");
    StateSpaceModel model(config);
    LtiSystem& sys = model.system_;
    sys.A = matrixField(saved, "A");
    sys.B = matrixField(saved, "B");
    sys.C = matrixField(saved, "C");
    sys.D = matrixField(saved, "D");
    const Matrix uMean = matrixField(saved, "input_mean");
    const Matrix yMean = matrixField(saved, "output_mean");
    const Index nx = sys.A.rows(), m = sys.B.cols(), n = sys.C.rows();
    const auto shape = [](const Matrix& x, Index r, Index c) {
        return x.rows() == r && x.cols() == c;
    };
    if (nx < 1 || !shape(sys.A, nx, nx) || !shape(sys.B, nx, m) || !shape(sys.C, n, nx) ||
        !shape(sys.D, n, m) || !shape(uMean, 1, m) || !shape(yMean, 1, n) || m < 1 || n < 1)
        throw InputError("saved model: ssm matrices A (" + std::to_string(sys.A.rows()) + "x" +
                         std::to_string(sys.A.cols()) + "), B, C, D, input_mean, output_mean " +
                         "have inconsistent shapes");
    if (saved.contains("order") && requireInt(saved, "order", 1) != nx)
        throw InputError("saved model: field 'order' does not match the size of A");
    model.inputMean_ = uMean;
    model.outputMean_ = yMean;
    model.config_.inputs = static_cast<int>(m);
    model.config_.outputs = static_cast<int>(n);
    if (saved.contains("singular_values") && saved["singular_values"].is_array()) {
        const auto& values = saved["singular_values"];
        model.singularValues_.resize(static_cast<Index>(values.size()));
        for (std::size_t i = 0; i < values.size(); ++i)
            model.singularValues_(static_cast<Index>(i)) =
                values[i].is_number() ? values[i].get<double>() : 0.0;
    }
    model.fitted_ = true;
    return model;
}

} // namespace koopman
