#include "report/Provenance.h"

#include "report/Table.h"

#include "koopman/BuildInfo.h"

#include <QCryptographicHash>
#include <QDateTime>
#include <QFile>

#include <filesystem>
#include <sstream>

namespace kw {

std::vector<std::string> sessionFiles(const koopman::Session& session) {
    std::vector<std::string> out;
    const auto absolute = [](const std::filesystem::path& p) {
        std::error_code error;
        const auto a = std::filesystem::absolute(p, error);
        return (error ? p : a).lexically_normal().string();
    };
    if (!session.folder.empty() && std::filesystem::exists(session.folder / "session.json")) {
        out.push_back(absolute(session.folder / "session.json"));
        // An unusable run's file may be a FIFO or a link out of the session: it is neither
        // read nor listed (docs/hardening.md).
        for (const auto& run : session.runs)
            if (!run.file.empty() && run.usable())
                out.push_back(absolute(session.folder / run.file));
    } else if (!session.source.empty()) {
        out.push_back(absolute(session.source));
    }
    return out;
}

std::string sha256OfFile(const std::string& path) {
    // Regular files only: opening a FIFO would wait for a writer forever.
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        return {};
    QFile file(QString::fromStdString(path));
    if (!file.open(QIODevice::ReadOnly))
        return {};
    QCryptographicHash hash(QCryptographicHash::Sha256);
    if (!hash.addData(&file))
        return {};
    return hash.result().toHex().toStdString();
}

Provenance makeProvenance(const koopman::Session& session, const koopman::SweepRequest& request,
                          const std::string& commandLine) {
    Provenance p;
    p.version = KW_VERSION;
    p.commit = KW_GIT_COMMIT;
    p.commandLine = commandLine;
    // METHOD.md §4: the seed defaults to 0; only the Gaussian centers draw from it.
    p.seeds = {{"basis", request.common.seed}};
    for (const auto& f : sessionFiles(session))
        p.files.push_back({f, sha256OfFile(f)});
    p.date = QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString();
    return p;
}

nlohmann::json Provenance::toJson() const {
    nlohmann::json files = nlohmann::json::array();
    for (const auto& f : this->files)
        files.push_back({{"path", f.path},
                         {"sha256", f.sha256.empty() ? nlohmann::json(nullptr)
                                                     : nlohmann::json(f.sha256)}});
    return {{"workbench_version", version}, {"commit", commit}, {"command_line", commandLine},
            {"seeds", seeds}, {"session_files", files}, {"date", date}};
}

std::string Provenance::toMarkdown() const {
    std::ostringstream s;
    s << "## Provenance\n\n"
      << "- Koopman Workbench " << version << ", commit `" << commit << "`\n"
      << "- Command: `" << commandLine << "`\n"
      << "- Seeds: `" << seeds.dump() << "`\n"
      << "- Date (UTC): " << date << "\n"
      << "- Session files (SHA-256):\n";
    for (const auto& f : files)
        s << "  - `" << (f.sha256.empty() ? "unreadable" : f.sha256) << "` " << f.path << '\n';
    return s.str();
}

std::string Provenance::toLatex() const {
    std::ostringstream s;
    s << "% Provenance: Koopman Workbench " << version << ", commit " << commit << "\n"
      << "% Date (UTC): " << date << "\n\\paragraph{Provenance.}\n\\begin{itemize}\n"
      << "  \\item Koopman Workbench " << latexEscape(version) << ", commit \\texttt{"
      << latexEscape(commit) << "}\n"
      << "  \\item Command: \\texttt{" << latexEscape(commandLine) << "}\n"
      << "  \\item Seeds: \\texttt{" << latexEscape(seeds.dump()) << "}\n"
      << "  \\item Date (UTC): " << latexEscape(date) << "\n";
    for (const auto& f : files)
        s << "  \\item \\texttt{" << latexEscape(f.path) << "}: SHA-256 \\texttt{"
          << (f.sha256.empty() ? "unreadable" : f.sha256) << "}\n";
    s << "\\end{itemize}\n";
    return s.str();
}

} // namespace kw
