/// Session folders on disk: session.json plus one CSV per run (CONTRACT.md "Session on disk").
#include "CsvTable.h"
#include "RunCsvText.h"
#include "RunFiles.h"
#include "SessionJson.h"
#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/data/SessionIo.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

namespace fs = std::filesystem;

namespace koopman {

namespace {

std::string joined(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names)
        s += (s.empty() ? "" : ",") + n;
    return printable(s, 4 * kMaxQuotedChars);
}

void checkHeader(const std::vector<std::string>& header, const std::vector<std::string>& expected,
                 const detail::CsvReadOptions& where) {
    if (header == expected)
        return;
    std::string why;
    for (std::size_t c = 0; c < std::min(header.size(), expected.size()) && why.empty(); ++c)
        if (header[c] != expected[c])
            why = "column " + std::to_string(c + 1) + " is '" +
                  printable(header[c], kMaxQuotedChars) + "' where '" + printable(expected[c]) +
                  "' is expected";
    if (why.empty())
        why = std::to_string(header.size()) + " columns where the session's channels give " +
              std::to_string(expected.size());
    throw InputError(detail::placeOf(where) + "header '" + joined(header) +
                     "' does not match the session's channels '" + joined(expected) + "' (" + why +
                     ")");
}

void loadRunData(Session& s, Run& run, const std::vector<std::string>& expected) {
    const fs::path file = detail::runFilePath(s.folder, run);
    detail::CsvReadOptions options;
    options.displayName = file.generic_string();
    options.run = run.name;
    options.tolerateTornLastLine = detail::isIncompleteRecording(run);
    options.allowNoRows = options.tolerateTornLastLine;
    options.unterminatedLastLineIsTorn = true;
    detail::CsvTable table = detail::readCsvTable(file, options);
    checkHeader(table.header, expected, options);
    const Index m = s.inputCount(), n = s.outputCount();
    const Index a = static_cast<Index>(s.aux.size());
    run.t = table.values.col(0);
    run.u = table.values.middleCols(1, m);
    run.y = table.values.middleCols(1 + m, n);
    run.aux = table.values.middleCols(1 + m + n, a);
    for (std::string& w : table.warnings)
        s.warnings.push_back(std::move(w));
    // session.json of a run being recorded is rewritten now and then, its CSV line by line:
    // a gap it lists may follow a row that is not in the file (yet, or any more once a torn
    // line is dropped). Such a gap cuts nothing and is dropped with a warning.
    if (options.tolerateTornLastLine) {
        const std::size_t k = static_cast<std::size_t>(run.samples());
        const auto beyond = std::find_if(run.gaps.begin(), run.gaps.end(),
                                         [k](std::size_t g) { return g + 1 >= k; });
        if (beyond != run.gaps.end()) {
            s.warnings.push_back(detail::placeOf(options) + "ignored gaps after row index " +
                                 std::to_string(*beyond) + " of an incomplete recording (" +
                                 std::to_string(k) + " samples in the file)");
            run.gaps.erase(beyond, run.gaps.end());
        }
    }
}

} // namespace

Session loadSessionFolder(const fs::path& folderOrJson) {
    std::error_code ec;
    if (!fs::exists(folderOrJson, ec))
        throw InputError(folderOrJson.string() + ": no such session folder or file");
    const bool isFolder = fs::is_directory(folderOrJson, ec);
    const fs::path folder = isFolder ? folderOrJson : folderOrJson.parent_path();
    const fs::path json = isFolder ? folderOrJson / "session.json" : folderOrJson;
    if (!fs::exists(json, ec))
        throw InputError(folder.string() + ": not a session folder (no session.json in it)");

    const std::string display = json.generic_string();
    const fs::path absolute = fs::absolute(folder, ec).lexically_normal();
    std::string defaultName = absolute.filename().string();
    if (defaultName.empty())
        defaultName = absolute.parent_path().filename().string();
    Session s = detail::sessionFromJson(
        readJsonFile(json, kMaxSessionJsonBytes, display), display, defaultName);
    s.folder = folder;
    s.source = folderOrJson;
    const std::vector<std::string> expected = detail::runCsvColumns(s);
    // One bad run file does not close the session: the run is marked unusable with its
    // reason and the others load (validateSession refuses a session with no usable run).
    for (Run& run : s.runs) {
        try {
            loadRunData(s, run, expected);
        } catch (const InputError& e) {
            detail::markUnusable(s, run, e.what());
        }
    }
    validateSession(s);
    return s;
}

void writeFileAtomically(const fs::path& file, const std::string& text) {
    static std::atomic<unsigned> counter{0};
    const fs::path folder = file.has_parent_path() ? file.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(folder, ec))
        throw InputError(file.string() + ": can not be written, folder '" + folder.string() +
                         "' does not exist");
    // The temporary sits in the same folder so that the rename never crosses file systems,
    // which is what makes it atomic: a reader sees the old file or the new one, never half.
    const fs::path temp =
        folder / ("." + file.filename().string() + ".tmp-" +
                  std::to_string(std::random_device{}()) + "-" + std::to_string(counter++));
    {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        if (!out)
            throw InputError(file.string() + ": can not be written (" + std::strerror(errno) + ")");
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.flush();
        if (!out) {
            out.close();
            fs::remove(temp, ec);
            throw InputError(file.string() + ": writing failed (disk full?)");
        }
    }
    fs::rename(temp, file, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(temp, ignored);
        throw InputError(file.string() + ": can not replace it (" + ec.message() + ")");
    }
}

void writeRunCsv(const Session& session, const Run& run, const fs::path& file) {
    const Index k = run.samples();
    const Index m = session.inputCount(), n = session.outputCount();
    const Index a = static_cast<Index>(session.aux.size());
    if (run.u.rows() != k || run.y.rows() != k || run.u.cols() != m || run.y.cols() != n ||
        (a > 0 && (run.aux.rows() != k || run.aux.cols() != a)) || (a == 0 && run.aux.cols() > 0))
        throw InputError("run '" + run.name + "': its data (" + std::to_string(k) + " samples, " +
                         std::to_string(run.u.cols()) + " inputs, " + std::to_string(run.y.cols()) +
                         " outputs, " + std::to_string(run.aux.cols()) +
                         " aux) do not match the session's channels");
    std::string text = detail::runCsvHeaderLine(session);
    text.reserve(text.size() + static_cast<std::size_t>(k * (1 + m + n + a)) * 20);
    std::vector<double> row;
    for (Index r = 0; r < k; ++r) {
        row.clear();
        for (const Matrix* block : {&run.u, &run.y, &run.aux})
            for (Index c = 0; c < block->cols(); ++c)
                row.push_back((*block)(r, c));
        detail::appendRunCsvRow(text, run.t(r), row.data(), row.size());
    }
    writeFileAtomically(file, text);
}

void saveSessionJson(const Session& session, const fs::path& folder) {
    std::error_code ec;
    fs::create_directories(folder, ec);
    const std::vector<std::string> files = detail::assignRunFiles(session);
    writeFileAtomically(folder / "session.json",
                        detail::sessionToJson(session, files).dump(2) + "\n");
}

void saveSession(const Session& session, const fs::path& folder) {
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (!fs::is_directory(folder, ec))
        throw InputError(folder.string() + ": can not create the session folder");
    const std::vector<std::string> files = detail::assignRunFiles(session);
    for (std::size_t i = 0; i < session.runs.size(); ++i) {
        Run placed = session.runs[i];
        placed.file = files[i];
        const fs::path file = detail::runFilePath(folder, placed);
        fs::create_directories(file.parent_path(), ec);
        writeRunCsv(session, session.runs[i], file);
    }
    // session.json last: if a run file could not be written, the old session stays intact.
    saveSessionJson(session, folder);
}

} // namespace koopman
