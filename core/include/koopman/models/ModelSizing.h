#pragma once
/// @file ModelSizing.h
/// @brief Dimensions and cost of the Koopman models, known before anything is built: what the
/// model factories answer for ModelFactory::dimensions / estimate (the memory guard's input).
#include "koopman/models/ModelConfig.h"

#include <cstdint>

namespace koopman {

/// The three Koopman models of METHOD.md §6.
enum class KoopmanKind { Linear, Bilinear, Nonlinear };

/// "linear", "bilinear", "nonlinear" (the plugin ids).
[[nodiscard]] const char* toString(KoopmanKind kind);

/// p: q = n(d+1) + m·d for KLM and KBM, q + m for KNM (METHOD.md §3).
[[nodiscard]] int koopmanBasisVariables(KoopmanKind kind, int outputs, int inputs, int delays);

/// Dimensions from N_h (`basisDim`, as BasisFactory::basisDimension gives it, possibly
/// saturated) and whether ψ leaves the degree-one terms out. All sums and products saturate.
[[nodiscard]] ModelDimensions koopmanDimensions(KoopmanKind kind, const ModelConfig& config,
                                                std::uint64_t basisDim, bool containsLinearTerms);

/// Peak memory and work of streaming the fit over `trainingPairs` snapshot pairs and
/// simulating `evaluatedSamples` samples. In doubles throughout, so a saturated dimension
/// gives a huge finite number, never an overflow. See the breakdown string for the terms.
[[nodiscard]] ResourceEstimate koopmanEstimate(KoopmanKind kind, const ModelConfig& config,
                                               const ModelDimensions& dims,
                                               std::uint64_t trainingPairs,
                                               std::uint64_t evaluatedSamples);

/// The same for the kernel route (docs/kernel-route.md): the K x K form computed from the
/// closed-form kernel at `kernelFlopsPerEntry` flops an entry (LiftedKernel::flopsPerEntry),
/// its eigen-decomposition, and a rollout that evaluates K kernel entries a predicted sample;
/// nothing of size N is ever held.
[[nodiscard]] ResourceEstimate koopmanKernelEstimate(KoopmanKind kind, const ModelConfig& config,
                                                     double kernelFlopsPerEntry,
                                                     std::uint64_t preparedColumns,
                                                     std::uint64_t trainingPairs,
                                                     std::uint64_t evaluatedSamples);

/// Rows of R built at a time by the fits (the lift block of the estimate).
inline constexpr std::uint64_t kFitBlockRows = 512;

} // namespace koopman
