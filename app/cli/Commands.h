#pragma once
/// @file Commands.h
/// @brief The koopman-cli commands, one file each. `arguments` is the whole argv: program
/// name, command name, then the command's own arguments. Each returns the exit code and
/// throws kwcli::CliError for bad input (main prints it on one line and exits 2).
#include <QStringList>

namespace kwcli {

int runPluginsCommand(const QStringList& arguments);
int runSessionCommand(const QStringList& arguments);
int runExciteCommand(const QStringList& arguments);
int runSimulateCommand(const QStringList& arguments);
int runSweepCommand(const QStringList& arguments);
int runFitCommand(const QStringList& arguments);
int runPredictCommand(const QStringList& arguments);
int runAnalyzeCommand(const QStringList& arguments);
int runRigCommand(const QStringList& arguments);
int runRecordCommand(const QStringList& arguments);
int runExportCommand(const QStringList& arguments);
int runMergeCommand(const QStringList& arguments);
int runControlCommand(const QStringList& arguments);
int runReferenceCommand(const QStringList& arguments);

} // namespace kwcli
