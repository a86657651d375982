#include "koopman/data/RecordingStore.h"

#include "NumberText.h"
#include "RunCsvText.h"
#include "RunFiles.h"
#include "SessionJson.h"
#include "koopman/Error.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace koopman {

namespace {

constexpr const char* kLockName = ".session.json.lock";
constexpr std::size_t kMaxSessionJsonBytes = 64u << 20; // what a merge reads, at most
constexpr auto kLockPatience = std::chrono::seconds(10);
constexpr auto kSyncEvery = std::chrono::seconds(1);

std::string errorText(int error) {
    return std::strerror(error);
}

// A name for a message: quoted when short and printable, otherwise described.
std::string shownName(const std::string& name) {
    const bool printable = std::all_of(name.begin(), name.end(), [](char c) {
        return static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f;
    });
    if (printable && name.size() <= 40)
        return "'" + name + "'";
    std::string shown;
    for (const char c : name.substr(0, 20)) {
        const auto b = static_cast<unsigned char>(c);
        if (b >= 0x20 && b < 0x7f) {
            shown += c;
        } else {
            char hex[8];
            std::snprintf(hex, sizeof hex, "\\x%02X", b);
            shown += hex;
        }
    }
    return "'" + shown + (name.size() > 20 ? "...'" : "'") + " (" + std::to_string(name.size()) +
           " characters)";
}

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

// The session in `place` must hold exactly the source's channels and sample period.
void checkSessionMatches(const Session& session, const RecordingSource& source,
                         const std::string& place) {
    checkChannels(session.inputs, source.inputs, "inputs", place);
    checkChannels(session.outputs, source.outputs, "outputs", place);
    checkChannels(session.aux, source.aux, "aux channels (pressures)", place);
    if (std::abs(session.samplePeriod - source.samplePeriod) > 1e-9 * source.samplePeriod)
        throw InputError(place + ": sample_period " + detail::formatNumber(session.samplePeriod) +
                         " s is not the rig's ts=" + detail::formatNumber(source.samplePeriod));
}

void checkWidth(std::size_t values, std::size_t channels, const char* kind) {
    if (values != channels)
        throw std::invalid_argument(std::string("RecordingStore::appendRow: ") +
                                    std::to_string(values) + " " + kind + " values for " +
                                    std::to_string(channels) + " channels");
}

// Writes all of `text` to `fd`; false (errno set) on the first failure.
bool writeAll(int fd, const std::string& text, std::size_t& done) {
    done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            return false;
        }
        if (n == 0) {
            errno = EIO;
            return false;
        }
        done += static_cast<std::size_t>(n);
    }
    return true;
}

/// Deletes every `runs/.<run>.reserve` that no recorder holds an flock on: a recorder killed
/// with kill -9 could not give its reserve back.
void removeStaleReserves(const fs::path& runsDir) {
    std::error_code ec;
    for (fs::directory_iterator it(runsDir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.size() < 9 || name.front() != '.' ||
            name.compare(name.size() - 8, 8, ".reserve") != 0 ||
            !it->is_regular_file(ec) || it->is_symlink(ec))
            continue;
        const int fd = ::open(it->path().c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
        if (fd < 0)
            continue;
        if (::flock(fd, LOCK_EX | LOCK_NB) == 0)
            ::unlink(it->path().c_str());
        ::close(fd);
    }
}

/// The session's advisory lock: flock on `.session.json.lock` in the folder, held for one
/// read-merge-write of session.json. Waits up to kLockPatience for another holder.
class SessionLock {
public:
    explicit SessionLock(const fs::path& folder) : path_(folder / kLockName) {
        fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
        if (fd_ < 0)
            throw InputError(path_.generic_string() +
                             ": can not open the session's lock file: " + errorText(errno));
        const auto deadline = std::chrono::steady_clock::now() + kLockPatience;
        while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
            const int error = errno;
            if ((error != EWOULDBLOCK && error != EINTR) ||
                std::chrono::steady_clock::now() > deadline) {
                ::close(fd_);
                throw InputError(path_.generic_string() +
                                 (error == EWOULDBLOCK
                                      ? ": session.json stayed locked by another process for 10 s"
                                      : ": can not lock the session: " + errorText(error)));
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
    }
    ~SessionLock() {
        ::flock(fd_, LOCK_UN);
        ::close(fd_);
    }
    SessionLock(const SessionLock&) = delete;
    SessionLock& operator=(const SessionLock&) = delete;

private:
    fs::path path_;
    int fd_ = -1;
};

/// session.json as it is on disk now (metadata and run entries, no run data). Only a regular
/// file is read.
Session readSessionJson(const fs::path& folder) {
    const fs::path json = folder / "session.json";
    const std::string display = json.generic_string();
    const int fd = ::open(json.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
    if (fd < 0)
        throw InputError(display + ": can not be read (" + errorText(errno) + ")");
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) ||
        static_cast<std::size_t>(st.st_size) > kMaxSessionJsonBytes) {
        ::close(fd);
        throw InputError(display + ": not a regular file of at most 64 MiB; a recording only "
                                   "updates a regular session.json");
    }
    std::string text(static_cast<std::size_t>(st.st_size), '\0');
    std::size_t got = 0;
    while (got < text.size()) {
        const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            break;
        got += static_cast<std::size_t>(n);
    }
    ::close(fd);
    text.resize(got);
    std::error_code ec;
    const fs::path absolute = fs::absolute(folder, ec).lexically_normal();
    std::string defaultName = absolute.filename().string();
    if (defaultName.empty())
        defaultName = absolute.parent_path().filename().string();
    Session s = detail::sessionFromJson(detail::parseJsonText(text, display), display, defaultName);
    s.folder = folder;
    return s;
}

/// Writes session.json through a temporary file in the folder: every write, the fsync and the
/// close checked, then the rename (atomic: a reader sees the old file or the new one), then
/// the folder synced. Throws RecordingWriteError naming session.json.
void writeSessionJsonAtomically(const fs::path& folder, const Session& session,
                                std::size_t rowsOnDisk) {
    static std::atomic<unsigned> counter{0};
    const fs::path json = folder / "session.json";
    const std::string text =
        detail::sessionToJson(session, detail::assignRunFiles(session)).dump(2) + "\n";
    const fs::path temp = folder / (".session.json.tmp-" + std::to_string(::getpid()) + "-" +
                                    std::to_string(counter++));
    const auto failed = [&](const std::string& what, int error, int fd) {
        if (fd >= 0)
            ::close(fd);
        ::unlink(temp.c_str());
        throw RecordingWriteError(
            json.generic_string() + ": " + what + " (" + errorText(error) + ")", rowsOnDisk);
    };
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0)
        failed("can not be written", errno, -1);
    std::size_t done = 0;
    if (!writeAll(fd, text, done))
        failed("writing it failed", errno, fd);
    if (::fsync(fd) != 0)
        failed("syncing it to disk failed", errno, fd);
    if (::close(fd) != 0)
        failed("closing it failed", errno, -1);
    if (::rename(temp.c_str(), json.c_str()) != 0)
        failed("can not replace it", errno, -1);
    const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
        ::fsync(dir); // the rename itself on disk; a folder that cannot be synced is no error
        ::close(dir);
    }
}

// Is `inner` (resolved) `outer` or inside it?
bool inside(const fs::path& inner, const fs::path& outer) {
    auto i = inner.begin();
    for (auto o = outer.begin(); o != outer.end(); ++o, ++i)
        if (i == inner.end() || *i != *o)
            return false;
    return true;
}

} // namespace

void checkRecordingRunName(const std::string& run) {
    if (run.empty())
        throw InputError("run name: empty; a recorded run needs a name");
    if (run.size() > kMaxRunNameLength)
        throw InputError("run name " + shownName(run) + " is longer than " +
                         std::to_string(kMaxRunNameLength) + " characters");
    for (const char c : run)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
            throw InputError("run name " + shownName(run) +
                             " may hold only letters, digits, '-', '_' and '.'");
    if (run.find_first_not_of('.') == std::string::npos)
        throw InputError("run name '" + run + "' is not a file name");
}

std::vector<std::string> checkRecordingTarget(const fs::path& folder,
                                              const RecordingSource& source) {
    const fs::path json = folder / "session.json";
    std::error_code ec;
    const fs::file_status status = fs::symlink_status(json, ec);
    if (!fs::exists(status))
        return {};
    if (fs::is_symlink(status))
        throw InputError(json.generic_string() + " is a symbolic link: a recording updates only "
                                                 "a regular session.json inside the session "
                                                 "folder");
    const Session session = readSessionJson(folder);
    checkSessionMatches(session, source, json.generic_string());
    std::vector<std::string> names;
    for (const Run& r : session.runs)
        names.push_back(r.name);
    return names;
}

RecordingStore::RecordingStore(const fs::path& folder, const std::string& run, RunRole role,
                               const RecordingSource& source, const std::string& startedUtc,
                               const nlohmann::json& excitation)
    : folder_(folder), run_(run), rigLine_(source.rigLine), started_(startedUtc),
      inputs_(source.inputs.size()), outputs_(source.outputs.size()), aux_(source.aux.size()) {
    checkRecordingRunName(run);
    const fs::path json = folder / "session.json";
    const std::string place = json.generic_string();

    // What this constructor makes, undone in reverse if it fails: nothing half-made is left.
    std::vector<fs::path> madeDirs, madeFiles;
    std::error_code ec;
    for (fs::path p = folder; !p.empty() && !fs::exists(fs::symlink_status(p, ec));
         p = p.parent_path()) {
        madeDirs.insert(madeDirs.begin(), p);
        if (p == p.parent_path())
            break;
    }
    const auto undo = [&] {
        std::error_code ignored;
        if (csv_ >= 0) {
            ::close(csv_);
            csv_ = -1;
        }
        if (reserveFd_ >= 0) {
            ::close(reserveFd_);
            reserveFd_ = -1;
        }
        for (auto f = madeFiles.rbegin(); f != madeFiles.rend(); ++f)
            fs::remove(*f, ignored);
        for (auto d = madeDirs.rbegin(); d != madeDirs.rend(); ++d)
            fs::remove(*d, ignored); // only removes what is empty
    };

    try {
        fs::create_directories(folder, ec);
        if (ec || !fs::is_directory(folder, ec))
            throw InputError(folder.generic_string() + ": can not create the session folder" +
                             (ec ? ": " + ec.message() : std::string()));
        const bool lockExisted = fs::exists(fs::symlink_status(folder / kLockName, ec));
        if (!lockExisted && !madeDirs.empty())
            madeFiles.push_back(folder / kLockName);
        SessionLock lock(folder);

        Session session;
        const fs::file_status jsonStatus = fs::symlink_status(json, ec);
        if (fs::is_symlink(jsonStatus))
            throw InputError(place + " is a symbolic link: a recording updates only a regular "
                                     "session.json inside the session folder");
        if (fs::exists(jsonStatus)) {
            session = readSessionJson(folder);
            checkSessionMatches(session, source, place);
            for (const Run& r : session.runs) {
                if (r.name == run)
                    throw InputError(place + ": a run named '" + run + "' exists already");
                if (fs::path(r.file).lexically_normal() == fs::path("runs/" + run + ".csv"))
                    throw InputError(place + ": run '" + r.name + "' uses runs/" + run +
                                     ".csv already");
            }
        } else {
            created_ = true;
            session.name = folder.filename().empty() ? folder.parent_path().filename().string()
                                                     : folder.filename().string();
            session.rig = {{"kind", "serial-rig"},
                           {"name", source.rigName},
                           {"description", source.description}};
            session.samplePeriod = source.samplePeriod;
            session.inputs = source.inputs;
            session.outputs = source.outputs;
            session.aux = source.aux;
        }
        session.folder = folder;
        entry_.name = run;
        entry_.file = "runs/" + run + ".csv";
        entry_.role = role;

        // runs/ must resolve inside the session folder: the CSV is never written elsewhere.
        const fs::path runsDir = folder / "runs";
        if (!fs::exists(fs::symlink_status(runsDir, ec))) {
            if (!fs::create_directory(runsDir, ec) || ec)
                throw InputError(runsDir.generic_string() +
                                 ": can not be created: " + ec.message());
            madeDirs.push_back(runsDir);
        }
        const fs::path base = fs::weakly_canonical(fs::absolute(folder, ec), ec);
        const fs::path resolved = fs::weakly_canonical(fs::absolute(runsDir, ec), ec);
        if (ec || !inside(resolved, base))
            throw InputError(runsDir.generic_string() + " resolves to " +
                             resolved.generic_string() +
                             ", outside the session folder: a recording writes only inside it");
        if (!fs::is_directory(runsDir, ec))
            throw InputError(runsDir.generic_string() + " is not a folder");

        csvPath_ = folder / entry_.file;
        csv_ = ::open(csvPath_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0644);
        if (csv_ < 0) {
            const int error = errno;
            if (error == EEXIST)
                throw InputError(csvPath_.generic_string() +
                                 " exists already: choose another run name (a recording never "
                                 "overwrites a file)");
            throw InputError(csvPath_.generic_string() +
                             ": can not be created: " + errorText(error));
        }
        madeFiles.push_back(csvPath_);

        // Room for the last session.json update, kept until the run ends: when the disk fills
        // during the run, the entry can still say what is on disk.
        // It is flock'ed for as long as the run records, so a reserve nobody holds is one a
        // killed recorder left: removed here, under the session lock.
        removeStaleReserves(runsDir);
        reservePath_ = runsDir / ("." + run + ".reserve");
        reserveFd_ = ::open(reservePath_.c_str(),
                            O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
        if (reserveFd_ < 0)
            throw InputError(reservePath_.generic_string() + ": can not be created: " +
                             errorText(errno));
        madeFiles.push_back(reservePath_);
        ::flock(reserveFd_, LOCK_EX | LOCK_NB);
        const std::uintmax_t jsonBytes =
            fs::exists(jsonStatus) ? fs::file_size(json, ec) : std::uintmax_t(0);
        const off_t reserveBytes = static_cast<off_t>(16384 + 2 * (ec ? 0 : jsonBytes));
        const int fallocated = ::posix_fallocate(reserveFd_, 0, reserveBytes);
        if (fallocated != 0)
            throw InputError(folder.generic_string() + ": no room to record (reserving " +
                             std::to_string(reserveBytes) +
                             " bytes for session.json: " + errorText(fallocated) + ")");

        const std::string header = detail::runCsvHeaderLine(session);
        std::size_t done = 0;
        if (!writeAll(csv_, header, done) || ::fsync(csv_) != 0)
            throw InputError(csvPath_.generic_string() + ": writing its header failed (" +
                             errorText(errno) + ")");
        offset_ = syncedOffset_ = static_cast<long long>(header.size());
        lastSync_ = std::chrono::steady_clock::now();

        // The run is in session.json from the moment recording starts, marked incomplete.
        Run placed = entry_;
        placed.extra = nlohmann::json::object();
        if (!excitation.is_null())
            placed.extra["excitation"] = excitation;
        placed.extra["recording"] = {{"rig", rigLine_}, {"started", started_}, {"complete", false},
                                     {"received", 0},   {"dropped", 0},        {"duplicates", 0},
                                     {"malformed", 0},  {"on_disk", 0}};
        session.runs.push_back(placed);
        try {
            writeSessionJsonAtomically(folder, session, 0);
        } catch (const RecordingWriteError& e) {
            throw InputError(e.what());
        }
    } catch (...) {
        undo();
        throw;
    }
}

RecordingStore::~RecordingStore() {
    closeCsv();
    releaseReserve();
}

fs::path RecordingStore::csvPath() const {
    return csvPath_;
}

void RecordingStore::closeCsv() {
    if (csv_ >= 0) {
        ::close(csv_);
        csv_ = -1;
    }
}

void RecordingStore::releaseReserve() {
    if (!reservePath_.empty()) {
        ::unlink(reservePath_.c_str());
        reservePath_.clear();
    }
    if (reserveFd_ >= 0) {
        ::close(reserveFd_); // and with it the flock
        reserveFd_ = -1;
    }
}

void RecordingStore::fail(const std::string& what, int error) {
    failure_ = csvPath_.generic_string() + ": " + what + " (" + errorText(error) + "); " +
               std::to_string(rows_) + " rows are safely on disk";
    throw RecordingWriteError(failure_, rows_);
}

void RecordingStore::writeCsv(const std::string& text, bool isRow) {
    std::size_t done = 0;
    if (writeAll(csv_, text, done)) {
        offset_ += static_cast<long long>(text.size());
        return;
    }
    const int error = errno;
    // The part of the line that made it is cut off again: the file holds whole lines only.
    if (done > 0 && ::ftruncate(csv_, static_cast<off_t>(offset_)) != 0) {
        // Left as a torn last line, which a loader drops from an incomplete run.
    }
    fail(isRow ? "writing row " + std::to_string(rows_ + 1) + " failed" : "writing failed", error);
}

void RecordingStore::syncCsv() {
    if (::fdatasync(csv_) != 0) {
        const int error = errno;
        // What is on the disk is what the last good sync left: claim no more than that.
        rows_ = syncedRows_;
        if (::ftruncate(csv_, static_cast<off_t>(syncedOffset_)) == 0)
            offset_ = syncedOffset_;
        fail("syncing it to disk failed", error);
    }
    syncedOffset_ = offset_;
    syncedRows_ = rows_;
    lastSync_ = std::chrono::steady_clock::now();
}

void RecordingStore::appendRow(double t, const std::vector<double>& inputs,
                               const std::vector<double>& outputs, const std::vector<double>& aux) {
    if (failed())
        throw RecordingWriteError(failure_, rows_);
    if (csv_ < 0)
        return;
    checkWidth(inputs.size(), inputs_, "input");
    checkWidth(outputs.size(), outputs_, "output");
    checkWidth(aux.size(), aux_, "aux");
    // The session's column order (inputs, outputs, aux), through the session writer's
    // formatter: one text for run files whoever writes them.
    std::vector<double> row;
    row.reserve(inputs.size() + outputs.size() + aux.size());
    for (const auto* list : {&inputs, &outputs, &aux})
        row.insert(row.end(), list->begin(), list->end());
    line_.clear();
    detail::appendRunCsvRow(line_, t, row.data(), row.size());
    writeCsv(line_, true);
    ++rows_;
    if (std::chrono::steady_clock::now() - lastSync_ >= kSyncEvery)
        syncCsv();
}

void RecordingStore::update(const std::vector<std::size_t>& gaps, const RecordingCounts& counts) {
    if (failed())
        throw RecordingWriteError(failure_, rows_);
    if (csv_ >= 0)
        syncCsv();
    writeEntry(false, gaps, counts, {});
}

void RecordingStore::annotate(const nlohmann::json& fields) {
    if (!fields.is_object())
        throw std::invalid_argument("RecordingStore::annotate: fields must be a JSON object");
    annotations_.update(fields);
}

void RecordingStore::finish(bool complete, const std::vector<std::size_t>& gaps,
                            const RecordingCounts& counts, const std::string& reason) {
    std::string why = reason;
    std::string syncFailure;
    if (csv_ >= 0 && !failed()) {
        try {
            syncCsv();
        } catch (const RecordingWriteError& e) {
            syncFailure = e.what();
        }
        if (syncFailure.empty() && ::close(csv_) != 0) {
            syncFailure =
                csvPath_.generic_string() + ": closing it failed (" + errorText(errno) + ")";
            failure_ = syncFailure;
        }
        csv_ = -1;
    }
    closeCsv();
    if (failed()) {
        complete = false;
        if (why.find(failure_) == std::string::npos)
            why += (why.empty() ? "" : "; ") + failure_;
    }
    // The room kept for this write is given back first: it is what a full disk needs.
    releaseReserve();
    writeEntry(complete, gaps, counts, why);
    if (!syncFailure.empty())
        throw RecordingWriteError(syncFailure, rows_);
}

void RecordingStore::writeEntry(bool complete, const std::vector<std::size_t>& gaps,
                                const RecordingCounts& counts, const std::string& reason) {
    SessionLock lock(folder_);
    // Merge: what other writers (another recorder on the same session) put there since is
    // kept; only this run's entry is this store's.
    Session session = readSessionJson(folder_);
    Run placed = entry_;
    // A gap after the last row on disk cuts nothing (the row that followed it is not there).
    for (const std::size_t g : gaps)
        if (g + 1 < rows_)
            placed.gaps.push_back(g);
    const auto mine = std::find_if(session.runs.begin(), session.runs.end(),
                                   [this](const Run& r) { return r.name == run_; });
    placed.extra = mine != session.runs.end() && mine->extra.is_object() ? mine->extra
                                                                         : nlohmann::json::object();
    nlohmann::json recording = {{"rig", rigLine_},
                                {"started", started_},
                                {"complete", complete},
                                {"received", counts.received},
                                {"dropped", counts.dropped},
                                {"duplicates", counts.duplicates},
                                {"malformed", counts.malformed},
                                {"on_disk", rows_}};
    if (!reason.empty())
        recording["reason"] = reason;
    for (auto it = annotations_.begin(); it != annotations_.end(); ++it)
        if (!recording.contains(it.key()))
            recording[it.key()] = it.value();
    placed.extra["recording"] = std::move(recording);
    if (mine != session.runs.end())
        *mine = std::move(placed);
    else
        session.runs.push_back(std::move(placed));
    writeSessionJsonAtomically(folder_, session, rows_);
}

} // namespace koopman
