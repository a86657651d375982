#pragma once
/// @file CliSupport.h
/// @brief What every koopman-cli command shares: argument parsing that fails with one line,
/// session loading, the plugin registry, JSON output.
#include "koopman/data/Session.h"
#include "koopman/evaluation/SavedModel.h"
#include "registry/PluginRegistry.h"

#include <QCommandLineParser>
#include <QStringList>
#include <nlohmann/json.hpp>

#include <memory>
#include <vector>
#include <stdexcept>
#include <string>

namespace kwcli {

/// A bad argument or input: main prints "koopman-cli: <message>" on one line and exits 2.
class CliError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The help header of a command that reads a saved model: its description and the positional
/// arguments `<command> MODEL.json` (analyze, predict, export).
void addModelCommandArguments(QCommandLineParser& parser, const QString& command,
                              const QString& description);
/// Adds options that take a value: `add("port", "Serial port …", "PATH")` for each.
struct ValueOptions {
    QCommandLineParser& parser;
    void operator()(const char* name, const char* help, const char* valueName) const;
};
/// Adds `--plugin-dir DIR` (repeatable) to a command's parser.
void addPluginDirOption(QCommandLineParser& parser);
/// Adds `--json`.
void addJsonOption(QCommandLineParser& parser);
/// Adds `--inputs NAMES` and `--outputs NAMES` (for a plain CSV session).
void addCsvColumnOptions(QCommandLineParser& parser);

/// parser.parse(arguments) with -h/--help handled (prints help, exits 0); an unknown option,
/// a missing value or a wrong count of positional arguments becomes a CliError naming it.
void parseOrThrow(QCommandLineParser& parser, const QStringList& arguments,
                  int minPositional = 0, int maxPositional = 0);

/// A loaded registry honouring --plugin-dir.
[[nodiscard]] std::unique_ptr<kw::PluginRegistry> makeRegistry(const QCommandLineParser& parser);
/// A loaded registry searching `dirs` first.
[[nodiscard]] std::unique_ptr<kw::PluginRegistry> makeRegistry(const QStringList& dirs);
/// The values of every `--plugin-dir DIR` / `--plugin-dir=DIR` in raw arguments: what a
/// command whose options come from the plugins needs before it can build its parser.
[[nodiscard]] QStringList pluginDirsOf(const QStringList& arguments);

/// Loads SESSION (folder, session.json, .csv with --inputs/--outputs, .mat); an InputError
/// becomes a CliError with the same one-line message. Warnings go to stderr.
[[nodiscard]] koopman::Session loadSessionArgument(const QString& path,
                                                   const QCommandLineParser& parser);

/// Loads the saved model MODEL.json through the registry's plugins; an InputError becomes a
/// CliError with the same one-line message. `document` receives the JSON as read.
[[nodiscard]] koopman::SavedModel loadModelArgument(const QString& path,
                                                  const kw::PluginRegistry& registry,
                                                  nlohmann::json* document = nullptr);

/// Integer / double / byte-size option with range checks; a bad value → CliError naming it.
[[nodiscard]] int intOption(const QCommandLineParser& parser, const QString& name, int fallback,
                            int min, int max);
[[nodiscard]] double doubleOption(const QCommandLineParser& parser, const QString& name,
                                  double fallback, double min, double max);
/// Bytes with optional K/M/G/T suffix (powers of 1024).
[[nodiscard]] double bytesOption(const QCommandLineParser& parser, const QString& name,
                                 double fallback);
/// "2-5" or "3" → [lo, hi] with lo <= hi; bad → CliError naming the option. The bounds of
/// the values are the caller's (the plugins' schemas).
[[nodiscard]] std::pair<int, int> rangeOption(const QCommandLineParser& parser, const QString& name,
                                              std::pair<int, int> fallback);
/// "a,b,c" → list (empty entries rejected).
[[nodiscard]] QStringList listOption(const QCommandLineParser& parser, const QString& name);

/// "1.5,-2,3" → numbers, one per entry; with `allowOpen`, an entry "-" is +infinity (the
/// caller reads it as "no bound"). A non-number or NaN → CliError naming the option.
[[nodiscard]] std::vector<double> numberListOption(const QCommandLineParser& parser,
                                                   const QString& name, bool allowOpen = false);

/// One JSON document on stdout (pretty, 2 spaces), then a newline.
void printJson(const nlohmann::json& document);
/// A line on stderr (warnings, progress).
void printError(const QString& line);

/// The command line as the user typed it (for provenance blocks).
[[nodiscard]] QString commandLine(const QStringList& arguments);

} // namespace kwcli
