#pragma once
/// @file RecordingStore.h
/// @brief Where a run being recorded goes: the session folder (created from the rig's
/// identity or checked against it), the run's CSV appended line by line in the session
/// writer's own format, every write checked, and session.json updated under an advisory lock
/// by merging this run's entry into what is on disk, atomically, whenever the entry changes
/// (CONTRACT.md `recording`, docs/protocol.md "Sessions"). Qt-free and protocol-free: the
/// recorder tells it what the rig is.
#include "koopman/data/Channel.h"
#include "koopman/data/Run.h"
#include "koopman/data/Session.h"

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace koopman {

/// Longest run name a recording accepts (its file is runs/<name>.csv).
inline constexpr std::size_t kMaxRunNameLength = 100;

/// Checks a name for a recorded run: 1…kMaxRunNameLength characters, only letters, digits,
/// '-', '_' and '.', not only dots. Throws InputError saying what is wrong (the name itself is
/// quoted only when it is short and printable). What the recorder checks before it connects.
void checkRecordingRunName(const std::string& run);

/// A write of the recording failed (disk full, I/O error): the message names the file, the
/// error and the rows safely on disk; the store takes no further rows.
class RecordingWriteError : public std::runtime_error {
public:
    RecordingWriteError(const std::string& what, std::size_t rowsOnDisk)
        : std::runtime_error(what), rowsOnDisk_(rowsOnDisk) {}
    [[nodiscard]] std::size_t rowsOnDisk() const { return rowsOnDisk_; }

private:
    std::size_t rowsOnDisk_;
};

/// The counts CONTRACT.md's `recording` entry carries.
struct RecordingCounts {
    std::size_t received = 0;   ///< samples recorded (rows)
    std::size_t dropped = 0;    ///< samples missing (gaps in k)
    std::size_t duplicates = 0; ///< repeated or older k, not recorded
    std::size_t malformed = 0;  ///< lines rejected (CRC, framing, arguments) while recording
};

/// What is being recorded from: the rig's identity and channel table as its handshake gave
/// them.
struct RecordingSource {
    std::string rigName;     ///< session `rig.name` when the session is created
    std::string rigLine;     ///< stored verbatim as `recording.rig`
    std::string description; ///< session `rig.description` when the session is created
    double samplePeriod = 0.0;
    ChannelList inputs;
    ChannelList outputs;
    ChannelList aux;
};

/// Checks, writing nothing, that a recording from `source` may go into `folder`: a folder
/// without session.json (the recording would create the session) or a session whose inputs,
/// outputs, aux channels and sample period are the source's. Returns the session's run names
/// (none for a new session). Throws InputError with the message the recording itself would
/// give (naming session.json and the channels). What a panel checks before it offers Start.
std::vector<std::string> checkRecordingTarget(const std::filesystem::path& folder,
                                              const RecordingSource& source);

/// @brief One run being recorded into a session.
///
/// Guarantees: the run is in session.json, `recording.complete: false`, from the moment the
/// store exists; every row is one whole line, written to the kernel as it arrives (a crash of
/// the recorder loses at most the line in flight) and synced to the disk at least once a
/// second; every write is checked: the first failure removes the part of a line it left,
/// throws RecordingWriteError with the rows safely on disk, and takes no further row; the CSV
/// is never written through a `runs/` that resolves outside the session folder; a recording
/// never overwrites a file; session.json is only changed under the session's lock
/// (`.session.json.lock`, flock), re-read and merged, so concurrent recorders keep each
/// other's runs; a failed construction leaves nothing it created behind. Rows are written by
/// the same formatter as writeRunCsv, so the CSV is byte-identical to the one saveSession
/// writes for the same samples.
class RecordingStore {
public:
    /// Opens the session in `folder` (or creates it from `source` when the folder has no
    /// session.json), checks that its channels and sample period are the source's, adds run
    /// `run` (file runs/<run>.csv, which must not exist yet) with `recording.complete: false`,
    /// writes session.json and the CSV header. Throws InputError naming the folder, run or
    /// channel (and leaves no folder or file it made). `excitation`, when not null, is stored
    /// as the run's `excitation` entry (the signal's lo, hi, transition and seed), so that the
    /// run says how it was excited and each run of a session can be told apart.
    RecordingStore(const std::filesystem::path& folder, const std::string& run, RunRole role,
                   const RecordingSource& source, const std::string& startedUtc,
                   const nlohmann::json& excitation = nullptr);
    ~RecordingStore();
    RecordingStore(const RecordingStore&) = delete;
    RecordingStore& operator=(const RecordingStore&) = delete;

    /// Appends one sample (the rig's time `t` in seconds, then each channel in the session's
    /// order) as a whole line, written and checked. Throws std::invalid_argument when a list's
    /// length is not its channel count, RecordingWriteError when the write fails (or failed
    /// before).
    void appendRow(double t, const std::vector<double>& inputs, const std::vector<double>& outputs,
                   const std::vector<double>& aux);
    /// Fields merged into this run's `recording` entry from the next session.json write on
    /// (a control run's model and weights: docs/control.md); the store's own fields win.
    void annotate(const nlohmann::json& fields);
    /// Syncs the CSV and merges the current gaps and counts into session.json (still
    /// incomplete). Throws RecordingWriteError or InputError naming the file.
    void update(const std::vector<std::size_t>& gaps, const RecordingCounts& counts);
    /// Syncs and closes the CSV and merges the final entry (complete or not, with `reason`
    /// when given). The entry also says `on_disk`, the rows in the file; gaps after the last
    /// row on disk are left out. Throws InputError naming session.json when it can not be
    /// written.
    void finish(bool complete, const std::vector<std::size_t>& gaps, const RecordingCounts& counts,
                const std::string& reason = {});

    [[nodiscard]] const std::filesystem::path& folder() const { return folder_; }
    [[nodiscard]] std::filesystem::path csvPath() const;
    [[nodiscard]] bool createdSession() const { return created_; }
    /// Rows safely written (whole lines in the file).
    [[nodiscard]] std::size_t rowsWritten() const { return rows_; }
    /// True once a write failed: the store takes no more rows.
    [[nodiscard]] bool failed() const { return !failure_.empty(); }

private:
    void writeEntry(bool complete, const std::vector<std::size_t>& gaps,
                    const RecordingCounts& counts, const std::string& reason);
    void writeCsv(const std::string& text, bool isRow);
    void syncCsv();
    [[noreturn]] void fail(const std::string& what, int error);
    void closeCsv();
    void releaseReserve();

    std::filesystem::path folder_;
    std::string run_;
    Run entry_; ///< this run's entry in session.json (without its `recording`)
    std::string rigLine_;
    std::string started_;
    nlohmann::json annotations_ = nlohmann::json::object();
    std::filesystem::path csvPath_;
    std::filesystem::path reservePath_; ///< space kept for the last session.json update
    int reserveFd_ = -1; ///< holds an flock on the reserve while the run records
    int csv_ = -1;
    long long offset_ = 0;       ///< bytes of whole lines in the CSV
    long long syncedOffset_ = 0; ///< of those, bytes known to be on the disk
    std::size_t syncedRows_ = 0;
    std::chrono::steady_clock::time_point lastSync_;
    std::string line_; ///< the row being written, kept to reuse its buffer
    std::size_t rows_ = 0;
    std::size_t inputs_ = 0, outputs_ = 0, aux_ = 0;
    std::string failure_; ///< the first write failure, once there was one
    bool created_ = false;
};

} // namespace koopman
