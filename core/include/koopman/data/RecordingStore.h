#pragma once
/// @file RecordingStore.h
/// @brief Where a run being recorded goes: the session folder (created from the rig's
/// identity or checked against it), the run's CSV appended line by line in the session
/// writer's own format, and session.json rewritten atomically whenever the run's entry changes
/// (CONTRACT.md `recording`). Qt-free and protocol-free: the recorder tells it what the rig is.
#include "koopman/data/Channel.h"
#include "koopman/data/Run.h"
#include "koopman/data/Session.h"

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace koopman {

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

/// @brief One run being recorded into a session.
///
/// Guarantees: the run is in session.json, `recording.complete: false`, from the moment the
/// store exists; every row is one whole line, appended and flushed as it arrives (a crash loses
/// at most the line in flight); a recording never overwrites a file; rows are written by the
/// same formatter as writeRunCsv, so the CSV is byte-identical to the one saveSession writes
/// for the same samples.
class RecordingStore {
public:
    /// Opens the session in `folder` (or creates it from `source` when the folder has no
    /// session.json), checks that its channels and sample period are the source's, adds run
    /// `run` (file runs/<run>.csv, which must not exist yet) with `recording.complete: false`,
    /// writes session.json and the CSV header. Throws InputError naming the folder, run or
    /// channel.
    RecordingStore(const std::filesystem::path& folder, const std::string& run, RunRole role,
                   const RecordingSource& source, const std::string& startedUtc);
    ~RecordingStore();
    RecordingStore(const RecordingStore&) = delete;
    RecordingStore& operator=(const RecordingStore&) = delete;

    /// Appends one sample (the rig's time `t` in seconds, then each channel in the session's
    /// order) as a whole line and flushes it. Throws std::invalid_argument when a list's length
    /// is not its channel count.
    void appendRow(double t, const std::vector<double>& inputs, const std::vector<double>& outputs,
                   const std::vector<double>& aux);
    /// Rewrites session.json with the current gaps and counts (still incomplete).
    void update(const std::vector<std::size_t>& gaps, const RecordingCounts& counts);
    /// Closes the CSV and writes the final entry (complete or not).
    void finish(bool complete, const std::vector<std::size_t>& gaps, const RecordingCounts& counts);

    [[nodiscard]] const std::filesystem::path& folder() const { return folder_; }
    [[nodiscard]] std::filesystem::path csvPath() const;
    [[nodiscard]] bool createdSession() const { return created_; }
    [[nodiscard]] std::size_t rowsWritten() const { return rows_; }

private:
    void writeJson(bool complete, const std::vector<std::size_t>& gaps,
                   const RecordingCounts& counts);

    std::filesystem::path folder_;
    Session session_; ///< metadata of the session (run data is not needed to save it)
    std::size_t runIndex_ = 0;
    std::string rigLine_;
    std::string started_;
    std::FILE* csv_ = nullptr;
    std::string line_; ///< the row being written, kept to reuse its buffer
    std::size_t rows_ = 0;
    bool created_ = false;
};

} // namespace koopman
