#pragma once
/// @file StateMatrices.h
/// @brief The linear part of a fitted model, as the analysis reads it (docs/analysis.md):
/// x_{k+1} = A x_k + B u_k, y_k = C x_k + D u_k on the scaled data of METHOD.md §2.
///
/// KLM: the lifted A, B, C (D = 0), an exact LTI system in z = ψ(ζ) under the lifted rollout.
/// KBM: A at u = 0 (the bilinear H_i dropped): eigenvalues, but no frequency response, since
/// the response depends on the input level. SSM: its A, B, C, D (means removed). KNM: none —
/// its step re-lifts W ψ([ζ; u]) every sample, a nonlinear map with no state matrix.
#include "koopman/Types.h"
#include "koopman/models/Model.h"

#include <string>

namespace koopman {

struct StateMatrices {
    bool hasStateMatrix = false; ///< false: `reason` says why (the KNM, an unfitted model)
    bool isLinear = false;       ///< the frequency response applies (KLM, SSM)
    std::string source;          ///< "lifted A of the KLM", "A of the KBM at u = 0", …
    std::string reason;          ///< why there is no state matrix / no frequency response
    Matrix A;
    Matrix B;
    Matrix C;
    Matrix D;
};

/// The state matrices of `model` (the core's KLM/KBM/KNM/SSM classes, found by type; a
/// plugin's own model class has none and says so).
[[nodiscard]] StateMatrices stateMatricesOf(const Model& model);

} // namespace koopman
