#include "gui/Workspace.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/data/SessionIo.h"

#include <QFile>
#include <QFileInfo>
#include <QObject>

namespace kw::workspace {

namespace {

QString notAWorkspace(const QString& path, const QString& why) {
    return QObject::tr("%1 is not a Koopman workspace (%2); open a .kwworkspace file saved by "
                       "File ▸ Save workspace as…")
        .arg(path, why);
}

// Version 1 kept the session path and the fits' `fit --json` objects; its setup held only
// the model, basis, degree and delays, so it is not restored.
WorkspaceState fromVersion1(const nlohmann::json& doc) {
    WorkspaceState s;
    const std::string session = doc.value("session", std::string());
    s.session = {{"path", session.empty() ? nlohmann::json(nullptr) : nlohmann::json(session)},
                 {"runs", nlohmann::json::array()}};
    nlohmann::json rows = nlohmann::json::array();
    for (const nlohmann::json& fit : doc.value("fits", nlohmann::json::array()))
        rows.push_back({{"fit", fit}});
    s.results = {{"rows", rows}, {"sweep", nullptr}, {"selected", nullptr}, {"sort", nullptr}};
    return s;
}

/// `path` as messages show it: one line (koopman::printable).
QString shown(const QString& path) {
    return QString::fromStdString(koopman::printable(path.toStdString()));
}

QString readChecked(const QString& path, WorkspaceState& state) {
    std::string text;
    nlohmann::json doc;
    try {
        // Regular files only (a FIFO would block the GUI), size cap (SafeInput.h).
        text = koopman::readRegularFile(path.toStdString(), koopman::kMaxDocumentBytes,
                                        path.toStdString());
    } catch (const koopman::InputError& e) {
        return QString::fromStdString(e.what());
    }
    try {
        doc = koopman::parseJsonDocument(text, path.toStdString());
    } catch (const koopman::InputError& e) {
        // Nested too deep or a number out of range: say so (with line and column); a plain
        // syntax error means the file is not a workspace at all.
        const std::string why = e.what();
        if (why.find("not valid JSON") != std::string::npos)
            return notAWorkspace(shown(path), QObject::tr("it is not JSON"));
        return QString::fromStdString(why);
    }
    if (!doc.is_object() || !doc.contains("format") || !doc["format"].is_string())
        return notAWorkspace(shown(path), QObject::tr("it has no \"format\" field"));
    const std::string format = doc["format"].get<std::string>();
    if (format != "koopman-workspace")
        return notAWorkspace(shown(path),
                             QObject::tr("its format is \"%1\"")
                                 .arg(QString::fromStdString(koopman::printable(format, 80))));
    if (!doc.contains("version") || !doc["version"].is_number_integer())
        return QObject::tr("%1: field 'version' must be a whole number").arg(shown(path));
    const long long version = doc["version"].get<long long>();
    if (version == 1) {
        state = fromVersion1(doc);
        return {};
    }
    if (version != kVersion)
        return QObject::tr(
                   "%1: field 'version': %2 is not a version this workbench reads (1 or %3)")
            .arg(shown(path))
            .arg(version)
            .arg(kVersion);
    for (const char* part : {"session", "setup", "results", "plots"})
        if (!doc.contains(part))
            return QObject::tr("%1: field '%2' is missing").arg(shown(path), QLatin1String(part));
    state = WorkspaceState{doc["session"], doc["setup"], doc["results"], doc["plots"]};
    return {};
}

} // namespace

QString write(const WorkspaceState& state, const QString& path) {
    const nlohmann::json doc{{"format", "koopman-workspace"}, {"version", kVersion},
                             {"session", state.session},      {"setup", state.setup},
                             {"results", state.results},      {"plots", state.plots}};
    try {
        koopman::writeFileAtomically(path.toStdString(), doc.dump(2) + "\n");
    } catch (const std::exception& e) {
        return QString::fromStdString(e.what());
    }
    return {};
}

bool looksLikeWorkspace(const QString& path) {
    const QFileInfo info(path);
    if (!info.isFile() || info.size() > qint64(koopman::kMaxDocumentBytes))
        return false;
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly))
        return false;
    // write() puts "format" first; 4 KiB leaves room for a hand-edited file's indentation.
    return file.read(4096).contains("\"koopman-workspace\"");
}

QString withSuffix(const QString& path) {
    if (path.isEmpty() || !QFileInfo(path).suffix().isEmpty())
        return path;
    return path + QStringLiteral(".kwworkspace");
}

QString read(const QString& path, WorkspaceState& state) {
    try {
        return readChecked(path, state);
    } catch (const nlohmann::json::exception& e) {
        // A field of the wrong type that no check of readChecked names (fromVersion1).
        return QObject::tr("%1: malformed workspace (%2)")
            .arg(shown(path), QString::fromStdString(koopman::printable(e.what())));
    }
}

} // namespace kw::workspace
