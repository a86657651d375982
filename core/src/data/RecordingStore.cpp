#include "koopman/data/RecordingStore.h"

#include "NumberText.h"
#include "RunCsvText.h"
#include "koopman/Error.h"
#include "koopman/data/SessionIo.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace fs = std::filesystem;

namespace koopman {

namespace {

void checkChannels(const ChannelList& have, const ChannelList& rig, const char* kind,
                   const std::string& place) {
    const auto describe = [](const ChannelList& l) {
        std::string s;
        for (const auto& c : l)
            s += (s.empty() ? "" : ", ") + c.name + " [" + c.unit + "]";
        return s.empty() ? std::string("none") : s;
    };
    if (have != rig)
        throw InputError(place + ": the session's " + kind + " (" + describe(have) +
                         ") are not the rig's (" + describe(rig) + ")");
}

void checkRunName(const std::string& run) {
    if (run.empty())
        throw InputError("run name: empty; a recorded run needs a name");
    for (const char c : run)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
            throw InputError("run name '" + run +
                             "' may hold only letters, digits, '-', '_' and '.'");
    if (run.find_first_not_of('.') == std::string::npos)
        throw InputError("run name '" + run + "' is not a file name");
}

void checkWidth(const std::vector<double>& values, const ChannelList& channels, const char* kind) {
    if (values.size() != channels.size())
        throw std::invalid_argument(std::string("RecordingStore::appendRow: ") +
                                    std::to_string(values.size()) + " " + kind + " values for " +
                                    std::to_string(channels.size()) + " channels");
}

} // namespace

RecordingStore::RecordingStore(const fs::path& folder, const std::string& run, RunRole role,
                               const RecordingSource& source, const std::string& startedUtc)
    : folder_(folder), rigLine_(source.rigLine), started_(startedUtc) {
    checkRunName(run);
    const std::string place = (folder / "session.json").generic_string();
    if (fs::exists(folder / "session.json")) {
        session_ = loadSessionFolder(folder);
        checkChannels(session_.inputs, source.inputs, "inputs", place);
        checkChannels(session_.outputs, source.outputs, "outputs", place);
        checkChannels(session_.aux, source.aux, "aux channels (pressures)", place);
        if (std::abs(session_.samplePeriod - source.samplePeriod) > 1e-9 * source.samplePeriod)
            throw InputError(place + ": sample_period " +
                             detail::formatNumber(session_.samplePeriod) +
                             " s is not the rig's ts=" + detail::formatNumber(source.samplePeriod));
        for (const Run& r : session_.runs)
            if (r.name == run)
                throw InputError(place + ": a run named '" + run + "' exists already");
    } else {
        std::error_code ec;
        fs::create_directories(folder, ec);
        if (ec)
            throw InputError(folder.generic_string() +
                             ": cannot create the session folder: " + ec.message());
        created_ = true;
        session_.name = folder.filename().empty() ? folder.parent_path().filename().string()
                                                  : folder.filename().string();
        session_.rig = {
            {"kind", "serial-rig"}, {"name", source.rigName}, {"description", source.description}};
        session_.samplePeriod = source.samplePeriod;
        session_.inputs = source.inputs;
        session_.outputs = source.outputs;
        session_.aux = source.aux;
    }
    session_.folder = folder;
    Run entry;
    entry.name = run;
    entry.file = "runs/" + run + ".csv";
    entry.role = role;
    const fs::path csv = folder / entry.file;
    if (fs::exists(csv))
        throw InputError(csv.generic_string() +
                         " exists already: choose another run name (a recording never "
                         "overwrites a file)");
    session_.runs.push_back(std::move(entry));
    runIndex_ = session_.runs.size() - 1;

    std::error_code ec;
    fs::create_directories(csv.parent_path(), ec);
    csv_ = std::fopen(csv.c_str(), "wx");
    if (!csv_)
        throw InputError(csv.generic_string() + ": cannot be created: " + std::strerror(errno));
    const std::string header = detail::runCsvHeaderLine(session_);
    std::fwrite(header.data(), 1, header.size(), csv_);
    std::fflush(csv_);
    // The run is in session.json from the moment recording starts, marked incomplete.
    writeJson(false, {}, {});
}

RecordingStore::~RecordingStore() {
    if (csv_)
        std::fclose(csv_);
}

fs::path RecordingStore::csvPath() const {
    return folder_ / session_.runs[runIndex_].file;
}

void RecordingStore::appendRow(double t, const std::vector<double>& inputs,
                               const std::vector<double>& outputs, const std::vector<double>& aux) {
    if (!csv_)
        return;
    checkWidth(inputs, session_.inputs, "input");
    checkWidth(outputs, session_.outputs, "output");
    checkWidth(aux, session_.aux, "aux");
    // The session's column order (inputs, outputs, aux), through the session writer's
    // formatter: one text for run files whoever writes them.
    std::vector<double> row;
    row.reserve(inputs.size() + outputs.size() + aux.size());
    for (const auto* list : {&inputs, &outputs, &aux})
        row.insert(row.end(), list->begin(), list->end());
    line_.clear();
    detail::appendRunCsvRow(line_, t, row.data(), row.size());
    std::fwrite(line_.data(), 1, line_.size(), csv_);
    std::fflush(csv_);
    ++rows_;
}

void RecordingStore::update(const std::vector<std::size_t>& gaps, const RecordingCounts& counts) {
    writeJson(false, gaps, counts);
}

void RecordingStore::finish(bool complete, const std::vector<std::size_t>& gaps,
                            const RecordingCounts& counts) {
    if (csv_) {
        std::fclose(csv_);
        csv_ = nullptr;
    }
    writeJson(complete, gaps, counts);
}

void RecordingStore::writeJson(bool complete, const std::vector<std::size_t>& gaps,
                               const RecordingCounts& counts) {
    Run& run = session_.runs[runIndex_];
    run.gaps = gaps;
    run.extra["recording"] = {{"rig", rigLine_},
                              {"started", started_},
                              {"complete", complete},
                              {"received", counts.received},
                              {"dropped", counts.dropped},
                              {"duplicates", counts.duplicates},
                              {"malformed", counts.malformed}};
    saveSessionJson(session_, folder_);
}

} // namespace koopman
