#include "gui/Workspace.h"

#include "koopman/data/SessionIo.h"

#include <QObject>

#include <fstream>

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

QString read(const QString& path, WorkspaceState& state) {
    nlohmann::json doc;
    {
        std::ifstream in(path.toStdString());
        if (!in)
            return QObject::tr("%1: cannot open").arg(path);
        doc = nlohmann::json::parse(in, nullptr, false);
    }
    if (doc.is_discarded())
        return notAWorkspace(path, QObject::tr("it is not JSON"));
    if (!doc.is_object() || !doc.contains("format") || !doc["format"].is_string())
        return notAWorkspace(path, QObject::tr("it has no \"format\" field"));
    const std::string format = doc["format"].get<std::string>();
    if (format != "koopman-workspace")
        return notAWorkspace(
            path, QObject::tr("its format is \"%1\"").arg(QString::fromStdString(format)));
    const int version = doc.value("version", 0);
    if (version == 1) {
        state = fromVersion1(doc);
        return {};
    }
    if (version != kVersion)
        return QObject::tr(
                   "%1: field 'version': %2 is not a version this workbench reads (1 or %3)")
            .arg(path)
            .arg(QString::fromStdString(doc.value("version", nlohmann::json()).dump()))
            .arg(kVersion);
    for (const char* part : {"session", "setup", "results", "plots"})
        if (!doc.contains(part))
            return QObject::tr("%1: field '%2' is missing").arg(path, QLatin1String(part));
    state = WorkspaceState{doc["session"], doc["setup"], doc["results"], doc["plots"]};
    return {};
}

} // namespace kw::workspace
