#include "cli/CliSupport.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/data/SessionIo.h"

#include <QDir>
#include <QRegularExpression>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>

namespace kwcli {

void addPluginDirOption(QCommandLineParser& parser) {
    parser.addOption({QStringLiteral("plugin-dir"),
                      QStringLiteral("Search DIR for plugins first (repeatable)."),
                      QStringLiteral("DIR")});
}

void addModelCommandArguments(QCommandLineParser& parser, const QString& command,
                              const QString& description) {
    parser.setApplicationDescription(description);
    parser.addPositionalArgument(command, QStringLiteral("The command."));
    parser.addPositionalArgument(QStringLiteral("MODEL.json"), QStringLiteral("A saved model."));
}

void addJsonOption(QCommandLineParser& parser) {
    parser.addOption({QStringLiteral("json"),
                      QStringLiteral("Print one JSON document on stdout.")});
}

void addCsvColumnOptions(QCommandLineParser& parser) {
    parser.addOption({QStringLiteral("inputs"),
                      QStringLiteral("For a CSV session: input column names (comma-separated)."),
                      QStringLiteral("NAMES")});
    parser.addOption({QStringLiteral("outputs"),
                      QStringLiteral("For a CSV session: output column names (comma-separated)."),
                      QStringLiteral("NAMES")});
}

void parseOrThrow(QCommandLineParser& parser, const QStringList& arguments, int minPositional,
                  int maxPositional) {
    parser.setSingleDashWordOptionMode(QCommandLineParser::ParseAsLongOptions);
    const QCommandLineOption help = parser.addHelpOption();
    if (!parser.parse(arguments))
        throw CliError(parser.errorText().toStdString());
    if (parser.isSet(help)) {
        std::fputs(qPrintable(parser.helpText()), stdout);
        std::exit(0);
    }
    // positionalArguments() holds the command name first (arguments = program, command, …).
    const QStringList positional = parser.positionalArguments().mid(1);
    if (positional.size() < minPositional)
        throw CliError(minPositional == 1 ? "missing argument (see --help)"
                                          : "missing arguments (see --help)");
    if (positional.size() > maxPositional)
        throw CliError("unexpected argument '" + positional.value(maxPositional).toStdString() +
                       "'");
}

std::unique_ptr<kw::PluginRegistry> makeRegistry(const QCommandLineParser& parser) {
    return makeRegistry(parser.values(QStringLiteral("plugin-dir")));
}

std::unique_ptr<kw::PluginRegistry> makeRegistry(const QStringList& dirs) {
    QStringList absolute;
    for (const QString& d : dirs)
        absolute << QDir(d).absolutePath();
    auto registry = std::make_unique<kw::PluginRegistry>(absolute);
    registry->load();
    for (const QString& w : registry->warnings())
        printError(QStringLiteral("warning: ") + w);
    return registry;
}

QStringList pluginDirsOf(const QStringList& arguments) {
    QStringList dirs;
    for (int i = 0; i < arguments.size(); ++i) {
        QString a = arguments[i];
        if (a.startsWith(QLatin1String("--")))
            a.remove(0, 1); // single-dash long options are accepted too (parseOrThrow)
        if (a == QLatin1String("-plugin-dir") && i + 1 < arguments.size())
            dirs << arguments[++i];
        else if (a.startsWith(QLatin1String("-plugin-dir=")))
            dirs << a.mid(int(sizeof("-plugin-dir=")) - 1);
    }
    return dirs;
}

koopman::SavedModel loadModelArgument(const QString& path, const kw::PluginRegistry& registry,
                                      nlohmann::json* document) {
    try {
        return koopman::loadSavedModelFile(path.toStdString(), registry.lookup(), document);
    } catch (const koopman::InputError& e) {
        throw CliError(e.what());
    }
}

koopman::Session loadSessionArgument(const QString& path, const QCommandLineParser& parser) {
    koopman::CsvColumns columns;
    auto split = [](const QString& s) {
        std::vector<std::string> out;
        for (const QString& part : s.split(QLatin1Char(','), Qt::SkipEmptyParts))
            out.push_back(part.trimmed().toStdString());
        return out;
    };
    if (parser.isSet(QStringLiteral("inputs")))
        columns.inputs = split(parser.value(QStringLiteral("inputs")));
    if (parser.isSet(QStringLiteral("outputs")))
        columns.outputs = split(parser.value(QStringLiteral("outputs")));
    try {
        koopman::Session session = koopman::loadSession(path.toStdString(), columns);
        for (const std::string& w : session.warnings)
            printError(QStringLiteral("warning: ") + QString::fromStdString(w));
        return session;
    } catch (const koopman::InputError& e) {
        throw CliError(e.what());
    } catch (const std::exception& e) {
        throw CliError(path.toStdString() + ": " + e.what());
    }
}

int intOption(const QCommandLineParser& parser, const QString& name, int fallback, int min,
              int max) {
    if (!parser.isSet(name))
        return fallback;
    bool ok = false;
    const QString text = parser.value(name);
    const int v = text.toInt(&ok);
    if (!ok || v < min || v > max)
        throw CliError("--" + name.toStdString() + ": expected an integer in [" +
                       std::to_string(min) + ", " + std::to_string(max) + "], got '" +
                       text.toStdString() + "'");
    return v;
}

double doubleOption(const QCommandLineParser& parser, const QString& name, double fallback,
                    double min, double max) {
    if (!parser.isSet(name))
        return fallback;
    bool ok = false;
    const QString text = parser.value(name);
    const double v = text.toDouble(&ok);
    if (!ok || !std::isfinite(v) || v < min || v > max)
        throw CliError("--" + name.toStdString() + ": expected a number in [" +
                       QString::number(min).toStdString() + ", " +
                       QString::number(max).toStdString() + "], got '" + text.toStdString() +
                       "'");
    return v;
}

double bytesOption(const QCommandLineParser& parser, const QString& name, double fallback) {
    if (!parser.isSet(name))
        return fallback;
    const QString text = parser.value(name).trimmed();
    static const QRegularExpression re(QStringLiteral("^([0-9]+(?:\\.[0-9]+)?)\\s*([KMGT]?)(i?B)?$"),
                                       QRegularExpression::CaseInsensitiveOption);
    const auto m = re.match(text);
    if (!m.hasMatch())
        throw CliError("--" + name.toStdString() + ": expected bytes like 8000000000 or 8G, got '" +
                       text.toStdString() + "'");
    double v = m.captured(1).toDouble();
    const QString unit = m.captured(2).toUpper();
    const QString units = QStringLiteral("KMGT");
    if (!unit.isEmpty())
        v *= std::pow(1024.0, units.indexOf(unit) + 1);
    if (v <= 0)
        throw CliError("--" + name.toStdString() + ": must be positive, got '" +
                       text.toStdString() + "'");
    return v;
}

std::pair<int, int> rangeOption(const QCommandLineParser& parser, const QString& name,
                                std::pair<int, int> fallback) {
    if (!parser.isSet(name))
        return fallback;
    const QString text = parser.value(name).trimmed();
    static const QRegularExpression re(QStringLiteral("^([0-9]+)(?:-([0-9]+))?$"));
    const auto m = re.match(text);
    auto fail = [&]() {
        return CliError("--" + name.toStdString() + ": expected N or N1-N2 with N1 <= N2, got '" +
                        text.toStdString() + "'");
    };
    if (!m.hasMatch())
        throw fail();
    bool okLo = false, okHi = true;
    const int lo = m.captured(1).toInt(&okLo);
    const int hi = m.captured(2).isEmpty() ? lo : m.captured(2).toInt(&okHi);
    if (!okLo || !okHi || lo > hi)
        throw fail();
    return {lo, hi};
}

void ValueOptions::operator()(const char* name, const char* help, const char* valueName) const {
    parser.addOption({QString::fromLatin1(name), QString::fromLatin1(help),
                      QString::fromLatin1(valueName)});
}

std::vector<double> numberListOption(const QCommandLineParser& parser, const QString& name,
                                     bool allowOpen) {
    std::vector<double> values;
    for (const QString& item : listOption(parser, name)) {
        if (allowOpen && item == QLatin1String("-")) {
            values.push_back(std::numeric_limits<double>::infinity());
            continue;
        }
        bool ok = false;
        const double v = item.toDouble(&ok);
        if (!ok || !std::isfinite(v))
            throw CliError("--" + name.toStdString() + ": '" + item.toStdString() +
                           "' is not a number" + (allowOpen ? " (or - for none)" : ""));
        values.push_back(v);
    }
    return values;
}

QStringList listOption(const QCommandLineParser& parser, const QString& name) {
    QStringList out;
    for (const QString& value : parser.values(name))
        for (const QString& item : value.split(QLatin1Char(','))) {
            const QString t = item.trimmed();
            if (t.isEmpty())
                throw CliError("--" + name.toStdString() + ": empty entry in '" +
                               value.toStdString() + "'");
            out << t;
        }
    return out;
}

void printJson(const nlohmann::json& document) {
    // A name read from a file need not be UTF-8: replaced, never an exception mid-output.
    std::cout << document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    std::cout.flush();
}

void printError(const QString& line) {
    std::fprintf(stderr, "%s\n", koopman::printable(line.toStdString()).c_str());
    std::fflush(stderr);
}

QString commandLine(const QStringList& arguments) {
    QStringList quoted;
    for (const QString& a : arguments)
        quoted << (a.contains(QLatin1Char(' ')) ? QLatin1Char('\'') + a + QLatin1Char('\'') : a);
    return quoted.join(QLatin1Char(' '));
}

} // namespace kwcli
