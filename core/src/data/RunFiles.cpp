#include "RunFiles.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"

#include <cctype>
#include <set>

namespace fs = std::filesystem;

namespace koopman::detail {

fs::path runFilePath(const fs::path& folder, const Run& run) {
    const fs::path relative = fs::path(run.file).lexically_normal();
    const std::string session = printable((folder / "session.json").generic_string()) +
                                ": run '" + printable(run.name) + "': ";
    const std::string place = session + "file '" + printable(run.file) + "' ";
    if (run.file.empty())
        throw InputError(session + "no file given");
    if (relative.is_absolute() || relative.has_root_name() || relative.has_root_directory())
        throw InputError(place + "is an absolute path; run files must be relative to the "
                                 "session folder and stay inside it");
    if (relative.empty() || relative == "." || *relative.begin() == "..")
        throw InputError(place + "lies outside the session folder; run files must stay inside it");
    return resolveInside(folder, relative, place);
}

void markUnusable(const Session& session, Run& run, const std::string& reason) {
    run.problem = printable(reason);
    run.t.resize(0);
    run.u.resize(0, session.inputCount());
    run.y.resize(0, session.outputCount());
    run.aux.resize(0, static_cast<Index>(session.aux.size()));
}

bool isIncompleteRecording(const Run& run) {
    if (!run.extra.is_object() || !run.extra.contains("recording"))
        return false;
    const nlohmann::json& rec = run.extra.at("recording");
    return rec.is_object() && rec.contains("complete") && rec.at("complete").is_boolean() &&
           !rec.at("complete").get<bool>();
}

std::string runPlace(const Session& session, const Run& run) {
    if (!run.file.empty())
        return printable((session.folder / run.file).generic_string()) + ": run '" +
               printable(run.name) + "'";
    const std::string source = printable(session.source.generic_string());
    return (source.empty() ? std::string() : source + ": ") + "run '" + printable(run.name) + "'";
}

std::vector<std::string> assignRunFiles(const Session& session) {
    std::vector<std::string> files;
    std::set<std::string> taken;
    for (const Run& run : session.runs)
        if (!run.file.empty())
            taken.insert(fs::path(run.file).lexically_normal().generic_string());
    for (const Run& run : session.runs) {
        if (!run.file.empty()) {
            files.push_back(run.file);
            continue;
        }
        std::string stem;
        for (char c : run.name)
            stem +=
                (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')
                    ? c
                    : '_';
        if (stem.empty() || stem.find_first_not_of('.') == std::string::npos)
            stem = "run";
        std::string file = "runs/" + stem + ".csv";
        for (int i = 2; taken.count(file); ++i)
            file = "runs/" + stem + "-" + std::to_string(i) + ".csv";
        taken.insert(file);
        files.push_back(file);
    }
    return files;
}

} // namespace koopman::detail
