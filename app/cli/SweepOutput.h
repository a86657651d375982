#pragma once
/// @file SweepOutput.h
/// @brief What `sweep` and `merge` print and write for a finished sweep: the table or the
/// JSON document on stdout and, with --report DIR, the report (the same code for both, so a
/// merged sharded sweep writes what the unsharded one writes). Also the identity of a
/// session that a sweep part records and a merge checks (docs/cluster.md).
#include "koopman/data/Session.h"
#include "koopman/evaluation/Sweep.h"

#include <QCommandLineParser>
#include <QStringList>
#include <nlohmann/json.hpp>

namespace kwcli {

/// Prints `result` (table, or with --json the document) and writes the --report folder.
/// `arguments` go into the report's provenance. Returns the exit code (0).
int writeSweepOutcome(const koopman::SweepResult& result, const koopman::Session& session,
                      const QCommandLineParser& parser, const QStringList& arguments);

/// {"path": the SESSION argument made absolute, "name", "inputs", "outputs" (channel names),
/// "files": [{"name": file name, "sha256"}]} of the files the session was read from.
[[nodiscard]] nlohmann::json sessionIdentity(const koopman::Session& session,
                                             const QString& argument);

} // namespace kwcli
