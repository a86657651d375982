#pragma once
#include <QString>
#include <nlohmann/json.hpp>

namespace kw {

/// @brief A saved workspace: what each panel says of itself (its state() JSON), kept as it
/// came. Workspace only reads and writes the file; the panels know their own fields.
/// Format "koopman-workspace", version 2:
/// `{"format", "version", "session", "setup", "results", "plots"}`.
struct WorkspaceState {
    nlohmann::json
        session; ///< SessionPanel::state(): path, CSV columns, every run's role and split
    nlohmann::json
        setup; ///< ModelSetupPanel::state(): model, basis, their parameters, the sweep grid
    nlohmann::json
        results; ///< ResultsPanel::state(): rows, the sweep's results.json, selection, sort
    nlohmann::json plots; ///< PlotsPanel::state(): tab, trace role, residual
};

namespace workspace {

constexpr int kVersion = 2;

/// Writes the state; returns "" or a message naming the file.
[[nodiscard]] QString write(const WorkspaceState& state, const QString& path);
/// Reads a workspace into `state`; returns "" or a one-line message naming the file. A file
/// that is no workspace (a session.json, a CSV, …) is reported as such. A version 1 file
/// comes back with its session path and results rows; its setup and plots stay null (a
/// null part is left as it is).
[[nodiscard]] QString read(const QString& path, WorkspaceState& state);

/// True when `path` is a regular file that names itself a workspace near its start (its
/// "format" field), whatever its file name ends in: a workspace saved as "study.json" or
/// "walk.ws" opens as one from the command line and Recent.
[[nodiscard]] bool looksLikeWorkspace(const QString& path);
/// `path` with ".kwworkspace" added when it has no suffix at all ("" stays ""), so that a
/// name typed without one is found again by the Open dialog's filter.
[[nodiscard]] QString withSuffix(const QString& path);

} // namespace workspace
} // namespace kw
