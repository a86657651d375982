#pragma once
/// @file ResultsCsv.h
/// @brief results.csv: one row per sweep cell, with per-output NRMSE columns named after
/// the session's output channels.
#include "koopman/data/Session.h"
#include "koopman/evaluation/Sweep.h"

#include <string>
#include <vector>

namespace kw {

/// The header: basis, model, degree, delays, best, status, reason, basis_dim, lifted_dim,
/// regressor_dim, order, then for each of validation/train/test: <set>_status, <set>_nrmse,
/// <set>_nrmse_<output>…, <set>_samples; improvement_train, improvement_test; with a
/// horizon H also train_h<H>_nrmse and test_h<H>_nrmse; fit_seconds; then the fit's health
/// (docs/health.md): health_rank, health_columns, health_condition_number,
/// health_spectral_radius, health_modes_outside, health_warnings ("; "-joined).
[[nodiscard]] std::vector<std::string> resultsCsvColumns(const koopman::SweepResult& result,
                                                         const koopman::Session& session);
/// The whole file (header and rows, '\n' line ends, RFC 4180 quoting where needed). Nulls
/// are empty fields, never "nan".
[[nodiscard]] std::string resultsCsv(const koopman::SweepResult& result,
                                     const koopman::Session& session);

} // namespace kw
