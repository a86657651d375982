#pragma once
// Internal to koopman_evaluation: the plugins and the normalized config of one fit, shared
// by runFit and assessFit so that both see the same fit.
#include "koopman/evaluation/FitRunner.h"

namespace koopman::detail {

/// @brief A request's config resolved against the plugins.
struct PreparedFit {
    ModelConfig config; ///< inputs/outputs set, only declared parameters kept
    const ModelFactory* model = nullptr;
    const BasisFactory* basis = nullptr; ///< null for a model without a basis
};

/// Finds the plugins (InputError listing the known ids for an unknown one), requires a basis
/// where the model needs one and drops it where it does not, and, when the lookup knows the
/// metadata, validates every parameter against the schema and keeps only declared ones.
[[nodiscard]] PreparedFit prepareFit(const ModelConfig& config, int inputs, int outputs,
                                     const PluginLookup& plugins);

} // namespace koopman::detail
