#include "koopman/models/ModelSizing.h"

#include "koopman/Error.h"
#include "koopman/lifting/Dimensions.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace koopman {

namespace {

std::string mebibytes(double bytes) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3g MiB", bytes / (1024.0 * 1024.0));
    return text;
}

double asDouble(std::uint64_t v) { return static_cast<double>(v); }

} // namespace

const char* toString(KoopmanKind kind) {
    switch (kind) {
    case KoopmanKind::Linear: return "linear";
    case KoopmanKind::Bilinear: return "bilinear";
    case KoopmanKind::Nonlinear: return "nonlinear";
    }
    return "?";
}

int koopmanBasisVariables(KoopmanKind kind, int outputs, int inputs, int delays) {
    if (outputs < 1 || inputs < 0 || delays < 0)
        throw InputError("model '" + std::string(toString(kind)) + "': needs n >= 1 outputs, m >= 0 "
                         "inputs and d >= 0 delays (got n = " + std::to_string(outputs) +
                         ", m = " + std::to_string(inputs) + ", d = " + std::to_string(delays) + ")");
    const int q = outputs * (delays + 1) + inputs * delays;
    return kind == KoopmanKind::Nonlinear ? q + inputs : q;
}

ModelDimensions koopmanDimensions(KoopmanKind kind, const ModelConfig& config,
                                  std::uint64_t basisDim, bool containsLinearTerms) {
    using namespace dims;
    const int p = koopmanBasisVariables(kind, config.outputs, config.inputs, config.delays);
    const auto pu = static_cast<std::uint64_t>(p);
    const auto m = static_cast<std::uint64_t>(config.inputs);
    const auto n = static_cast<std::uint64_t>(config.outputs);
    // |h̃|: the degree-one terms are ψ's leading v when the basis contains them (METHOD.md §5).
    const std::uint64_t extra =
        basisDim == saturated ? saturated
                              : (containsLinearTerms ? basisDim - std::min(basisDim, pu) : basisDim);
    const std::uint64_t lifted = add(add(pu, extra), 1);

    ModelDimensions d;
    d.variables = p;
    d.basisDim = basisDim;
    d.liftedDim = lifted;
    switch (kind) {
    case KoopmanKind::Linear:
        d.regressorDim = add(lifted, m);
        d.targetDim = add(n, extra);
        break;
    case KoopmanKind::Bilinear: // N + m(N − 1) + m
        d.regressorDim = add(lifted, mul(m, lifted));
        d.targetDim = add(n, extra);
        break;
    case KoopmanKind::Nonlinear:
        d.regressorDim = lifted;
        d.targetDim = n;
        break;
    }
    return d;
}

ResourceEstimate koopmanEstimate(KoopmanKind kind, const ModelConfig& config,
                                 const ModelDimensions& dims, std::uint64_t trainingPairs,
                                 std::uint64_t evaluatedSamples) {
    const double k = asDouble(trainingPairs);
    const double r = asDouble(dims.regressorDim);
    const double t = asDouble(dims.targetDim);
    const double nLift = asDouble(dims.liftedDim.value_or(0));
    const double p = dims.variables;
    const double m = config.inputs;
    const double n = config.outputs;
    const double eval = asDouble(evaluatedSamples);
    const double blockRows = std::min(k, asDouble(kFitBlockRows));
    const bool gramForm = r <= k;
    const double bytesPerDouble = 8.0;

    // The normal equations: r x r (Gram form) or K x K (kernel form), with the eigensolver's
    // eigenvectors and workspace (about twice the matrix).
    const double gramSide = gramForm ? r : k;
    const double gram = gramSide * gramSide;
    const double eigenWork = 2.0 * gram;
    // Gram form: RᵀT and the solution X (r x t each). Kernel form: T and X (K x t), then W.
    const double cross = gramForm ? 2.0 * r * t : 2.0 * k * t + r * t;
    // Model matrices: KLM A (N²) + B (N m) + C; KBM adds m H_i (m N²); KNM W (n N).
    double model = 0.0;
    switch (kind) {
    case KoopmanKind::Linear: model = nLift * nLift + nLift * m + n * nLift; break;
    case KoopmanKind::Bilinear: model = (1.0 + m) * nLift * nLift + nLift * m + n * nLift; break;
    case KoopmanKind::Nonlinear: model = n * nLift; break;
    }
    // One block of R and one of T being built (two R blocks in the kernel form).
    const double block = blockRows * ((gramForm ? 1.0 : 2.0) * r + t);
    const double bytes = bytesPerDouble * (gram + eigenWork + cross + model + block);

    // Work: building the normal equations, the eigensolver (~9 side³), the solution, the lifts
    // (≈ p flops per basis function per sample, twice for KLM/KBM targets), the rollout.
    const double gramFlops = gramForm ? k * r * r + k * r * t : k * k * r + 2.0 * k * r * t;
    const double eigenFlops = 9.0 * gramSide * gramSide * gramSide + 2.0 * gramSide * gramSide * t;
    const double liftsPerPair = (kind == KoopmanKind::Nonlinear ? 1.0 : 2.0) *
                                (gramForm ? 1.0 : (k / std::max(1.0, blockRows) + 3.0) / 2.0);
    const double liftFlops = k * liftsPerPair * nLift * std::max(1.0, p);
    double stepFlops = 0.0;
    switch (kind) {
    case KoopmanKind::Linear: stepFlops = 2.0 * nLift * (nLift + m); break;
    case KoopmanKind::Bilinear: stepFlops = 2.0 * nLift * ((1.0 + m) * nLift + m); break;
    case KoopmanKind::Nonlinear: stepFlops = 2.0 * n * nLift; break;
    }
    // Relifted KLM/KBM and KNM lift once per step as well.
    const bool liftsPerStep =
        kind == KoopmanKind::Nonlinear || config.rollout == Rollout::Relifted;
    const double rolloutFlops = eval * (stepFlops + (liftsPerStep ? nLift * std::max(1.0, p) : 0.0));
    const double flops = gramFlops + eigenFlops + liftFlops + rolloutFlops;

    ResourceEstimate e;
    e.bytes = bytes;
    e.flops = flops;
    e.breakdown = std::string(gramForm ? "Gram form (R^T R)" : "kernel form (R R^T)") + " " +
                  std::to_string(static_cast<long long>(std::min(gramSide, 9e18))) + "^2: " +
                  mebibytes(bytesPerDouble * gram) + "; eigensolver workspace " +
                  mebibytes(bytesPerDouble * eigenWork) + "; cross term and solution " +
                  mebibytes(bytesPerDouble * cross) + "; model matrices " +
                  mebibytes(bytesPerDouble * model) + "; lift block of " +
                  std::to_string(static_cast<long long>(blockRows)) + " rows " +
                  mebibytes(bytesPerDouble * block);
    return e;
}

ResourceEstimate koopmanKernelEstimate(KoopmanKind kind, const ModelConfig& config,
                                       double kernelFlopsPerEntry, std::uint64_t preparedColumns,
                                       std::uint64_t trainingPairs,
                                       std::uint64_t evaluatedSamples) {
    const double k = asDouble(trainingPairs);
    const double n = config.outputs;
    const double m = config.inputs;
    const double columns = asDouble(preparedColumns);
    const double eval = asDouble(evaluatedSamples);
    const double bytesPerDouble = 8.0;
    // The regression kernel adds uᵀu' (KLM) or multiplies by 1 + uᵀu' (KBM).
    const double entry = kernelFlopsPerEntry + (kind == KoopmanKind::Nonlinear ? 0.0 : 2.0 * m + 1.0);

    // K x K and the eigensolver's copy and eigenvectors, as in the feature route's kernel form.
    const double gram = k * k;
    const double eigenWork = 2.0 * gram;
    // The training points [ζ u], their prepared rows, targets and weights; one tile of kernel.
    const double pointsAndWeights =
        k * (asDouble(static_cast<std::uint64_t>(config.outputs * (config.delays + 1) +
                                                 config.inputs * (config.delays + 1))) +
             columns + 2.0 * n);
    const double block = asDouble(kFitBlockRows) * asDouble(kFitBlockRows);
    const double bytes = bytesPerDouble * (gram + eigenWork + pointsAndWeights + block);

    // The lower triangle of the kernel, the eigensolver (~9 K³, as the feature route counts
    // it), and a rollout that evaluates K entries and a K x n product per predicted sample.
    const double gramFlops = 0.5 * k * k * entry;
    const double eigenFlops = 9.0 * k * k * k + 2.0 * k * k * n;
    const double rolloutFlops = eval * k * (entry + 2.0 * n);

    ResourceEstimate e;
    e.bytes = bytes;
    e.flops = gramFlops + eigenFlops + rolloutFlops;
    e.breakdown = "kernel route (closed-form R R^T) " +
                  std::to_string(static_cast<long long>(std::min(k, 9e18))) + "^2: " +
                  mebibytes(bytesPerDouble * gram) + "; eigensolver workspace " +
                  mebibytes(bytesPerDouble * eigenWork) + "; training points and weights " +
                  mebibytes(bytesPerDouble * pointsAndWeights) + "; kernel tile " +
                  mebibytes(bytesPerDouble * block);
    return e;
}

} // namespace koopman
