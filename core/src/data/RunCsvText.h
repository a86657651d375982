#pragma once
/// @file RunCsvText.h
/// @brief The text of a run file (private to koopman_data): its columns, its header line and
/// its rows. The session writer (writeRunCsv) and the recorder's RecordingStore both write
/// through these, so a run saved and a run recorded are the same bytes for the same samples.
#include "koopman/data/Session.h"

#include <cstddef>
#include <string>
#include <vector>

namespace koopman::detail {

/// The columns of a session's run files: `t`, the inputs, the outputs, the aux channels.
[[nodiscard]] std::vector<std::string> runCsvColumns(const Session& session);

/// The header line of a run file, with its '\n'.
[[nodiscard]] std::string runCsvHeaderLine(const Session& session);

/// Appends one row: `t`, then `count` values in column order, each in the shortest text that
/// reads back to the same double (NumberText), separated by ',', ended by '\n'.
void appendRunCsvRow(std::string& out, double t, const double* values, std::size_t count);

} // namespace koopman::detail
