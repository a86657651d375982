#pragma once
/// @file Recorder.h
/// @brief Drives a rig over the serial protocol with METHOD.md §9's excitation (or another
/// InputPolicy: a controller) and records the run into a session (shared/PROTOCOL.md "Behaviour", CONTRACT.md `recording`).
#include "serial/ByteTransport.h"
#include "serial/InputPolicy.h"

#include "koopman/data/RecordingStore.h"
#include "koopman/data/Run.h"
#include "koopman/protocol/FrameParser.h"
#include "koopman/protocol/RigDescription.h"
#include "koopman/protocol/SampleSequencer.h"

#include <QMetaType>
#include <QObject>
#include <QString>
#include <QTimer>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kw::serial {

/// @brief What to record (the options of `koopman-cli record` but the port: the link to the
/// rig is the transport the Recorder is given).
struct RecordingPlan {
    std::filesystem::path
        session; ///< folder; created from the rig's identity if it has no session.json
    std::string run;
    double duration = 0.0;    ///< s of rig time: round(duration / ts) samples
    double transition = 3.0;  ///< T of the excitation, s
    std::optional<double> lo; ///< excitation range; unset: each `in` channel's MIN…MAX
    std::optional<double> hi;
    std::uint64_t seed = 0;
    /// Where the duties come from; unset: METHOD.md §9's excitation of lo, hi, transition and
    /// seed (ExcitationPolicy). A policy is begun afresh for each run it is given to.
    std::shared_ptr<InputPolicy> inputs;
    koopman::RunRole role = koopman::RunRole::Train;
    int helloAttempts = 5;     ///< HELLO every second until READY (an Arduino resets on open)
    double silenceLimit = 5.0; ///< s without any S line before the run is given up
    /// After a run, keep the link open and go back to Ready for the next start() (the Serial
    /// panel's runs in a row); false: a run's end closes the link (`koopman-cli record`).
    bool keepLink = false;
};

/// @brief How a recording ended.
struct RecordingOutcome {
    bool complete = false;   ///< the run ended well (planned samples or a user stop)
    bool runCreated = false; ///< a run entry exists in session.json (kept even when incomplete)
    std::string reason;      ///< why it ended, one line
    koopman::RecordingCounts counts;
    std::size_t onDisk = 0; ///< rows safely in the run's CSV (received minus a failed write)
    std::vector<std::size_t> gaps;
    std::size_t plannedSamples = 0;
    std::size_t stalls = 0;        ///< times no S came for 3 sample periods
    std::size_t clampWarnings = 0; ///< `E 3` answers from the rig
    std::string rigLine;
    std::filesystem::path runFile;
    std::string run; ///< the plan's run name
};

/// The session's view of a rig: its identity, sample period and channels (pressures are the
/// session's aux channels). What a recording from `rig` writes or checks a session against.
[[nodiscard]] koopman::RecordingSource
recordingSourceOf(const koopman::protocol::RigDescription& rig);

/// @brief The recording's state machine. Lives on one thread (never the GUI's) together with
/// the transport it is given (a RecorderThread owns both); drive it with queued calls of
/// start(), stop() and abort().
///
/// Open the transport → `SAFE`, `HELLO 1` (repeated each second until `READY`) → the session and
/// the run entry (complete: false) → `U 0` → `START` → for each `S k`: record it (or count it as
/// duplicate / dropped), send `U k+1` from the plan's InputPolicy (the excitation at
/// t = (k+1)·ts, or a controller's decision) → after the planned samples
/// `STOP`. Every way out sends `SAFE` while the link is open, closes it, and finishes the run
/// entry with its counts. The run name is checked before the link is opened; the handshake
/// (names, ranges, protocol version, ts) and the sample stream (rig time strictly increasing,
/// plausible k) are checked as they arrive, and the first failed write of the run ends it: each
/// ends the run with its reason, keeping every sample already on disk (docs/protocol.md).
/// Received bytes are parsed one line at a time, so what the run counts never depends on how
/// the transport cut them.
///
/// With RecordingPlan::keepLink a run's end does not close the link: `SAFE` and `PING` are
/// sent, and once the rig's `PONG` shows that every line of the run has been read (its
/// `STOPPED`, late `S` lines) the recorder is Ready again (ready() emitted) for the next
/// start(). The identity is kept; no new `HELLO` is needed (PROTOCOL.md: `START` samples from
/// k = 0 whenever the rig is idle). Only a failed link, abort() or destruction close it.
class Recorder : public QObject {
    Q_OBJECT
public:
    /// Takes `transport` (its parent becomes the Recorder: they live and move together).
    /// Throws std::invalid_argument for a null transport.
    Recorder(RecordingPlan plan, std::unique_ptr<ByteTransport> transport,
             QObject* parent = nullptr);
    ~Recorder() override;

    /// The rig's channel table; set before identified() is emitted and unchanged after, so a
    /// receiver of that (queued) signal may read it from its own thread.
    [[nodiscard]] const koopman::protocol::RigDescription& rig() const { return rig_; }
    /// True between identified() (or, with keepLink, ready()) and the start of a run.
    [[nodiscard]] bool isReady() const { return state_ == State::Ready; }
    /// Valid once finished() was emitted.
    [[nodiscard]] const RecordingOutcome& outcome() const { return outcome_; }
    [[nodiscard]] const RecordingPlan& plan() const { return plan_; }
    /// The link the Recorder talks through (owned by it).
    [[nodiscard]] ByteTransport& transport() const { return *transport_; }

public slots:
    /// Replaces the plan (only before the run begins: Idle or Ready).
    void setPlan(const kw::serial::RecordingPlan& plan);
    /// Opens the transport and does the handshake, then waits in Ready (identified() emitted) for
    /// start(). What a panel's Connect does.
    void connectRig();
    /// Begins the run: from Idle it connects first; from Ready at once.
    void start();
    /// Ends the run early as a good (complete) run.
    void stop();
    /// Ends the run at once, incomplete (Ctrl-C, the panel's Disconnect), and closes the link.
    void abort(const QString& reason = QStringLiteral("aborted"));
    /// Sends `SAFE` now, whatever the state: a run in progress ends, incomplete ("emergency
    /// stop"). With keepLink the link stays open and safeReported() says whether the rig
    /// answered `STOPPED` within 1 s; without it this is abort("emergency stop").
    void emergencyStop();

signals:
    /// The handshake completed: the rig's `RIG` line.
    void identified(const QString& rigLine);
    /// A sample was recorded (row `row`): for live plots.
    void sampleRecorded(qulonglong row, double t, const QVector<double>& duties,
                        const QVector<double>& pressures, const QVector<double>& outputs);
    /// No S line for 3 sample periods.
    void stalled(double silentSeconds);
    /// An `E` line from the rig.
    void rigReported(int code, const QString& text);
    /// Counts changed (once per sample).
    void progress(qulonglong received, qulonglong dropped, qulonglong duplicates,
                  qulonglong malformed, qulonglong planned);
    /// Ready for start(): after the handshake (just after identified()) and, with keepLink,
    /// after each run once the rig is idle again.
    void ready();
    /// A run start() asked for is over — recorded, ended early, or refused before it began
    /// (`outcome.runCreated` false). With keepLink the link may still be open (ready() follows)
    /// and the recorder already prepares the next run: use this copy, not outcome().
    void runFinished(const kw::serial::RecordingOutcome& outcome);
    /// After emergencyStop() with keepLink: true when the rig answered `STOPPED` within 1 s.
    void safeReported(bool acknowledged);
    /// The recorder is done and the link closed; see outcome(). Without keepLink this is the
    /// end of the one run; with keepLink it is the end of the connection.
    void finished(bool complete, const QString& reason);

private:
    /// Settling: after a run with keepLink, `SAFE` and `PING` sent, waiting for `PONG`.
    enum class State { Idle, Handshake, Ready, Recording, Stopping, Settling, Done };

    void onOpened();
    void onBytes(const QByteArray& bytes, double receivedAt);
    void onLine(std::string_view bytes, double receivedAt);
    void onLinkFailed(const QString& reason);
    void onHelloTimer();
    void onStallTimer();
    void handle(const koopman::protocol::Message& message);
    void beginRun();
    void recordSample(const koopman::protocol::Message& message);
    /// Checks a new sample against the last recorded one (time strictly increasing, index
    /// moving with the rig's clock); ends the run with the reason and returns false if not.
    bool plausible(const koopman::protocol::Message& message);
    void sendUpdate(std::uint32_t k, const std::vector<double>& duties);
    void requestStop();
    /// Ends the run (with keepLink: only the run, the link stays; otherwise end()).
    void endRun(bool complete, const std::string& reason);
    /// Ends everything: `SAFE`, the link closed, the run (if any) finished, finished().
    void end(bool complete, const std::string& reason);
    /// Finishes the run's store and fills outcome_ (complete, reason, counts).
    void closeRun(bool complete, const std::string& reason);
    /// keepLink: forgets the finished run and waits, through `SAFE` + `PING`, for an idle rig.
    void settle();
    void onSettleTimer();
    [[nodiscard]] koopman::RecordingCounts counts() const;

    RecordingPlan plan_;
    ByteTransport* transport_; ///< a child: destroyed with the Recorder
    QTimer helloTimer_;
    QTimer stallTimer_;
    QTimer stopTimer_;
    QTimer ackTimer_; ///< 1 s for the rig to answer an emergency SAFE
    State state_ = State::Idle;
    int helloSent_ = 0;
    int pingSent_ = 0;
    bool startWhenReady_ = false;
    bool runRequested_ = false; ///< start() was called and runFinished() not yet emitted
    bool safeAckPending_ = false;
    koopman::protocol::FrameParser parser_;
    koopman::protocol::HandshakeCollector handshake_;
    koopman::protocol::RigDescription rig_;
    std::shared_ptr<InputPolicy> inputs_; ///< the run's, from begin() to the run's end
    std::unique_ptr<koopman::RecordingStore> store_;
    koopman::protocol::SampleSequencer sequencer_;
    std::size_t malformedAtStart_ = 0;
    std::size_t badSamples_ = 0; ///< S lines with a valid CRC but the wrong number of values
    double lastSampleAt_ = 0.0;
    std::uint64_t lastK_ = 0; ///< the last recorded sample: its k, t_ms and t
    double lastTms_ = 0.0;
    double lastT_ = 0.0;
    bool stallReported_ = false;
    RecordingOutcome outcome_;
};

} // namespace kw::serial

Q_DECLARE_METATYPE(kw::serial::RecordingOutcome)
