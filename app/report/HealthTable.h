#pragma once
/// @file HealthTable.h
/// @brief The report's table of the sweep cells whose fit has numerical-health warnings
/// (docs/health.md): rank of the columns, condition number, spectral radius and the warnings
/// in words, so that a number in the paper's tables that means nothing is flagged beside them.
#include "report/Table.h"

#include "koopman/evaluation/Sweep.h"

#include <optional>

namespace kw {

/// One row per cell with a warning, in cell order; none when no cell has one.
[[nodiscard]] std::optional<Table> healthTable(const koopman::SweepResult& result);

} // namespace kw
