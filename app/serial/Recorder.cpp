#include "serial/Recorder.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/protocol/FrameWriter.h"

#include <QDateTime>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace kw::serial {

namespace proto = koopman::protocol;

namespace {
QByteArray bytesOf(const std::string& line) {
    return QByteArray::fromStdString(line);
}

// A line from the rig as a message shows it: quoted, koopman::printable, short.
std::string shownLine(const std::string& line) {
    return "'" + koopman::printable(line, 80) + "'";
}

QVector<double> qvector(const std::vector<double>& v) {
    return QVector<double>(v.begin(), v.end());
}

koopman::ChannelList channelsOf(const std::vector<proto::ChannelLine>& lines) {
    koopman::ChannelList list;
    for (const proto::ChannelLine& l : lines)
        list.push_back({l.name, l.unit});
    return list;
}

std::unique_ptr<ByteTransport> checked(std::unique_ptr<ByteTransport> transport) {
    if (!transport)
        throw std::invalid_argument("Recorder: no transport");
    return transport;
}
} // namespace

koopman::RecordingSource recordingSourceOf(const proto::RigDescription& rig) {
    koopman::RecordingSource source;
    source.rigName = rig.identity.name;
    source.rigLine = rig.rigLine;
    source.description =
        "recorded from rig '" + rig.identity.name + "' over the serial protocol (PROTOCOL.md v1)";
    source.samplePeriod = rig.identity.samplePeriod;
    source.inputs = channelsOf(rig.inputs);
    source.outputs = channelsOf(rig.outputs);
    source.aux = channelsOf(rig.pressures);
    return source;
}

Recorder::Recorder(RecordingPlan plan, std::unique_ptr<ByteTransport> transport, QObject* parent)
    : QObject(parent), plan_(std::move(plan)), transport_(checked(std::move(transport)).release()),
      helloTimer_(this), stallTimer_(this), stopTimer_(this), ackTimer_(this) {
    transport_->setParent(this);
    connect(transport_, &ByteTransport::opened, this, &Recorder::onOpened);
    connect(transport_, &ByteTransport::openFailed, this,
            [this](const QString& reason) { end(false, reason.toStdString()); });
    connect(transport_, &ByteTransport::bytesArrived, this, &Recorder::onBytes);
    connect(transport_, &ByteTransport::failed, this, &Recorder::onLinkFailed);
    helloTimer_.setInterval(1000);
    connect(&helloTimer_, &QTimer::timeout, this, &Recorder::onHelloTimer);
    connect(&stallTimer_, &QTimer::timeout, this, &Recorder::onStallTimer);
    stopTimer_.setSingleShot(true);
    stopTimer_.setInterval(1000);
    connect(&stopTimer_, &QTimer::timeout, this, [this] {
        endRun(true, "planned samples recorded (the rig did not confirm STOP within 1 s)");
    });
    ackTimer_.setSingleShot(true);
    ackTimer_.setInterval(1000);
    connect(&ackTimer_, &QTimer::timeout, this, [this] {
        if (!safeAckPending_)
            return;
        safeAckPending_ = false;
        emit safeReported(false);
    });
}

Recorder::~Recorder() {
    if (state_ != State::Idle && state_ != State::Done)
        end(false, "recorder destroyed");
}

void Recorder::setPlan(const RecordingPlan& plan) {
    if (state_ == State::Idle || state_ == State::Handshake || state_ == State::Ready)
        plan_ = plan;
}

void Recorder::connectRig() {
    if (state_ != State::Idle)
        return;
    state_ = State::Handshake;
    transport_->open();
}

void Recorder::start() {
    if (state_ != State::Idle && state_ != State::Ready)
        return;
    runRequested_ = true;
    outcome_.run = plan_.run;
    if (!(plan_.duration > 0.0) || !std::isfinite(plan_.duration)) {
        endRun(false, "record: --duration must be a positive number of seconds");
        return;
    }
    // Before the rig is woken: a name that can not be a run file ends here, with nothing made.
    try {
        koopman::checkRecordingRunName(plan_.run);
    } catch (const std::exception& e) {
        endRun(false, e.what());
        return;
    }
    if (state_ == State::Ready) {
        beginRun();
        return;
    }
    startWhenReady_ = true;
    connectRig();
}

void Recorder::onOpened() {
    // SAFE first: a rig left sampling by an earlier host restarts from k = 0 at our START.
    transport_->send(bytesOf(proto::safeLine()));
    onHelloTimer();
    helloTimer_.start();
}

void Recorder::onHelloTimer() {
    if (state_ == State::Settling) {
        onSettleTimer();
        return;
    }
    if (state_ != State::Handshake)
        return;
    if (helloSent_ >= plan_.helloAttempts) {
        std::string reason = "no rig answered HELLO on " + transport_->name().toStdString() +
                             " within " + std::to_string(plan_.helloAttempts) + " s";
        // A rig that did answer, with lines this host could not read, is named as such.
        if (const auto& rejected = parser_.lastRejected())
            reason += " (" + std::to_string(parser_.counts().malformed) +
                      " lines rejected, the last one: " + shownLine(rejected->first) + ", " +
                      proto::describe(rejected->second) + ")";
        end(false, reason);
        return;
    }
    ++helloSent_;
    transport_->send(bytesOf(proto::helloLine(1)));
}

void Recorder::onBytes(const QByteArray& bytes, double receivedAt) {
    // One line at a time: the run's start (and with it the count of lines rejected from START
    // on) falls between two lines even when both came in one chunk.
    std::string_view rest(bytes.constData(), static_cast<std::size_t>(bytes.size()));
    while (!rest.empty() && state_ != State::Done) {
        const std::size_t end = rest.find('\n');
        const std::size_t take = end == std::string_view::npos ? rest.size() : end + 1;
        onLine(rest.substr(0, take), receivedAt);
        rest.remove_prefix(take);
    }
    if (state_ == State::Recording || state_ == State::Stopping)
        emit progress(sequencer_.rows(), sequencer_.dropped(), sequencer_.duplicates(),
                      counts().malformed, outcome_.plannedSamples);
}

void Recorder::onLine(std::string_view bytes, double receivedAt) {
    for (const proto::Message& m : parser_.feed(bytes, receivedAt)) {
        if (state_ == State::Done)
            return;
        handle(m);
    }
}

void Recorder::handle(const proto::Message& m) {
    using proto::MessageKind;
    if (m.kind == MessageKind::Stopped && safeAckPending_) {
        safeAckPending_ = false; // the rig confirmed the emergency SAFE
        ackTimer_.stop();
        emit safeReported(true);
    }
    if (state_ == State::Handshake) {
        try {
            if (handshake_.accept(m)) {
                helloTimer_.stop();
                rig_ = handshake_.description();
                outcome_.rigLine = rig_.rigLine;
                state_ = State::Ready;
                emit identified(QString::fromStdString(rig_.rigLine));
                emit ready();
                if (startWhenReady_)
                    start();
            }
        } catch (const koopman::InputError& e) {
            end(false, e.what());
        }
        return;
    }
    switch (m.kind) {
    case MessageKind::Sample:
        if (state_ == State::Recording)
            recordSample(m);
        break;
    case MessageKind::Pong:
        if (state_ == State::Settling) { // every line of the last run has been read
            helloTimer_.stop();
            state_ = State::Ready;
            emit ready();
        }
        break;
    case MessageKind::Error:
        if (m.errorCode == 3)
            ++outcome_.clampWarnings;
        emit rigReported(m.errorCode, QString::fromStdString(m.text));
        if (m.errorCode == 5 && state_ == State::Recording)
            outcome_.reason = "the rig's watchdog stopped it (E 5 " + m.text + ")";
        break;
    case MessageKind::Stopped:
        if (state_ == State::Stopping)
            endRun(true, "planned samples recorded");
        else if (state_ == State::Recording)
            endRun(false, outcome_.reason.empty() ? "the rig stopped sampling (STOPPED)"
                                                  : outcome_.reason);
        break;
    default:
        break; // late handshake lines, unknown extensions: nothing to do
    }
}

void Recorder::beginRun() {
    const double ts = rig_.identity.samplePeriod;
    outcome_.plannedSamples =
        static_cast<std::size_t>(std::max(1.0, std::round(plan_.duration / ts)));
    try {
        inputs_ = plan_.inputs ? plan_.inputs
                               : std::make_shared<ExcitationPolicy>(plan_.lo, plan_.hi,
                                                                    plan_.transition, plan_.seed);
        // Before anything is written: a policy that refuses this rig leaves no session or run.
        inputs_->begin(rig_, outcome_.plannedSamples);
        const QString started =
            QDateTime::currentDateTimeUtc().toString(QStringLiteral("yyyy-MM-ddTHH:mm:ssZ"));
        koopman::RecordingSource source = recordingSourceOf(rig_);
        for (const koopman::Channel& c : inputs_->extraAux())
            source.aux.push_back(c);
        store_ = std::make_unique<koopman::RecordingStore>(plan_.session, plan_.run, plan_.role,
                                                           source, started.toStdString(),
                                                           inputs_->excitationEntry());
        if (const nlohmann::json note = inputs_->annotation(false); !note.empty())
            store_->annotate(note);
    } catch (const std::exception& e) {
        endRun(false, e.what());
        return;
    }
    outcome_.runCreated = true;
    outcome_.runFile = store_->csvPath();
    state_ = State::Recording;
    malformedAtStart_ = parser_.counts().malformed;
    sendUpdate(0, inputs_->first());
    transport_->send(bytesOf(proto::startLine()));
    lastSampleAt_ = transport_->now();
    stallTimer_.start(std::max(10, static_cast<int>(std::lround(ts * 1000.0))));
}

void Recorder::sendUpdate(std::uint32_t k, const std::vector<double>& duties) {
    transport_->send(bytesOf(proto::updateLine(k, duties)));
}

bool Recorder::plausible(const proto::Message& m) {
    // The sample stream must be one the session can hold: the rig's time strictly increasing,
    // its sample index moving as its clock does. Anything else ends the run here, before the
    // sample is written: what is on disk stays a valid run.
    const std::string at =
        "sample k=" + std::to_string(m.k) + " t_ms=" + proto::formatNumber(m.tMs);
    if (sequencer_.rows() == 0) {
        if (m.k >= outcome_.plannedSamples) {
            endRun(false, at + ": the first sample's index is beyond the " +
                              std::to_string(outcome_.plannedSamples) +
                              " planned samples (a rig starts at k=0): the rig's sample index is "
                              "not plausible");
            return false;
        }
        return true;
    }
    if (m.k < sequencer_.expected())
        return true; // a duplicate: counted, not recorded
    const double t = m.tMs / 1000.0;
    if (!(t > lastT_)) {
        endRun(false, at + ": the rig's clock " +
                          std::string(t == lastT_ ? "repeats" : "goes backwards") + " (sample k=" +
                          std::to_string(lastK_) + " had t_ms=" + proto::formatNumber(lastTms_) +
                          "); rig time must increase strictly");
        return false;
    }
    const std::uint64_t step = static_cast<std::uint64_t>(m.k) - lastK_;
    if (step > 1) {
        // A gap of dropped samples: the rig's clock must have moved on by about as many periods.
        const double periods = (m.tMs - lastTms_) / (rig_.identity.samplePeriod * 1000.0);
        if (std::abs(periods - static_cast<double>(step)) > 1.0 + 0.1 * static_cast<double>(step)) {
            endRun(false, at + ": the index jumps " + std::to_string(step) +
                              " samples ahead of k=" + std::to_string(lastK_) +
                              " while the rig's clock moved " +
                              proto::formatNumber(std::round(periods * 10.0) / 10.0) +
                              " sample periods: the rig's sample index is not plausible");
            return false;
        }
    }
    return true;
}

void Recorder::recordSample(const proto::Message& m) {
    proto::SampleValues values;
    if (!proto::splitSample(rig_, m, values)) {
        ++badSamples_;
        return;
    }
    if (!plausible(m))
        return;
    if (m.k >= outcome_.plannedSamples) {
        // Past the plan: the last planned samples were lost, or STOP is on its way.
        if (state_ == State::Recording)
            requestStop();
        return;
    }
    lastSampleAt_ = m.receivedAt;
    stallReported_ = false;
    const std::size_t gapsBefore = sequencer_.gaps().size();
    if (sequencer_.next(m.k) == proto::SampleVerdict::Duplicate)
        return;
    lastK_ = m.k;
    lastTms_ = m.tMs;
    lastT_ = m.tMs / 1000.0;
    try {
        std::vector<double> aux = values.pressures;
        for (double v : inputs_->extraAuxAt(m.k))
            aux.push_back(v);
        store_->appendRow(m.tMs / 1000.0, values.duties, values.outputs, aux);
        if (sequencer_.gaps().size() != gapsBefore)
            store_->update(sequencer_.gaps(), counts()); // a crash keeps the gap on record
    } catch (const std::exception& e) {
        // The first failed write ends the run: the rig is made safe, the entry says what is on
        // disk and why.
        endRun(false, e.what());
        return;
    }
    emit sampleRecorded(sequencer_.rows() - 1, m.tMs / 1000.0, qvector(values.duties),
                        qvector(values.pressures), qvector(values.outputs));
    std::vector<double> duties;
    try {
        inputs_->recorded(m.k, values);
        if (m.k + 1 >= outcome_.plannedSamples) {
            requestStop();
            return;
        }
        duties = inputs_->next(m.k, values);
    } catch (const std::exception& e) {
        endRun(false, "sample k=" + std::to_string(m.k) + ": no input for the next sample: " +
                          e.what());
        return;
    }
    sendUpdate(static_cast<std::uint32_t>(m.k + 1), duties);
}

void Recorder::requestStop() {
    state_ = State::Stopping;
    transport_->send(bytesOf(proto::stopLine()));
    stopTimer_.start();
}

void Recorder::onStallTimer() {
    const double silent = transport_->now() - lastSampleAt_;
    const double ts = rig_.identity.samplePeriod;
    if (silent >= plan_.silenceLimit) {
        endRun(false, "no sample from the rig for " +
                          proto::formatNumber(std::round(silent * 10) / 10) + " s");
        return;
    }
    if (silent >= 3.0 * ts && !stallReported_) {
        stallReported_ = true;
        ++outcome_.stalls;
        emit stalled(silent);
    }
}

void Recorder::onLinkFailed(const QString& reason) {
    if (state_ == State::Done)
        return;
    end(false, "disconnected: " + reason.toStdString());
}

void Recorder::stop() {
    if (state_ == State::Recording || state_ == State::Stopping)
        endRun(true, "stopped by the user after " + std::to_string(sequencer_.rows()) + " samples");
    else if (plan_.keepLink && (state_ == State::Ready || state_ == State::Settling))
        return; // connected and idle: nothing to stop
    else if (state_ != State::Done)
        end(false, "stopped before the rig was ready");
}

void Recorder::abort(const QString& reason) {
    if (state_ != State::Done)
        end(false, reason.toStdString());
}

void Recorder::emergencyStop() {
    if (!plan_.keepLink || !transport_->isOpen()) {
        abort(QStringLiteral("emergency stop"));
        return;
    }
    if (state_ == State::Done)
        return;
    // Armed before the SAFE leaves: its STOPPED may come back within the same event.
    safeAckPending_ = true;
    ackTimer_.start();
    if (state_ == State::Recording || state_ == State::Stopping) {
        endRun(false, "emergency stop"); // sends SAFE first
        return;
    }
    transport_->sendNow(bytesOf(proto::safeLine()));
    if (state_ == State::Ready || state_ == State::Settling)
        settle(); // a START right after must not meet this SAFE's STOPPED
}

koopman::RecordingCounts Recorder::counts() const {
    koopman::RecordingCounts c;
    c.received = sequencer_.rows();
    c.dropped = sequencer_.dropped();
    c.duplicates = sequencer_.duplicates();
    c.malformed = parser_.counts().malformed - malformedAtStart_ + badSamples_;
    return c;
}

void Recorder::closeRun(bool complete, const std::string& reason) {
    const bool hadRun = store_ != nullptr;
    outcome_.complete = complete && hadRun;
    outcome_.reason = reason;
    outcome_.counts = counts();
    outcome_.gaps = sequencer_.gaps();
    if (!hadRun)
        return;
    const bool writeFailed = store_->failed();
    try {
        if (inputs_)
            if (const nlohmann::json note = inputs_->annotation(true); !note.empty())
                store_->annotate(note); // a control run's results, also when cut short
        store_->finish(outcome_.complete, outcome_.gaps, outcome_.counts,
                       outcome_.complete ? std::string() : outcome_.reason);
    } catch (const std::exception& e) {
        outcome_.complete = false;
        outcome_.reason += std::string("; and the run could not be finished: ") + e.what();
    }
    if (store_->failed() && !writeFailed)
        outcome_.complete = false; // the last sync failed: finish() said so in the entry
    outcome_.onDisk = store_->rowsWritten();
    store_.reset();
}

void Recorder::end(bool complete, const std::string& reason) {
    if (state_ == State::Done)
        return;
    state_ = State::Done;
    helloTimer_.stop();
    stallTimer_.stop();
    stopTimer_.stop();
    // Every way out leaves the rig safe (when the link still works).
    transport_->sendNow(bytesOf(proto::safeLine()));
    transport_->close();
    closeRun(complete, reason);
    if (runRequested_) {
        runRequested_ = false;
        emit runFinished(outcome_);
    }
    if (safeAckPending_) { // the link is gone: no answer can come
        safeAckPending_ = false;
        ackTimer_.stop();
        emit safeReported(false);
    }
    emit finished(outcome_.complete, QString::fromStdString(outcome_.reason));
}

void Recorder::endRun(bool complete, const std::string& reason) {
    if (!plan_.keepLink || !transport_->isOpen()) {
        end(complete, reason);
        return;
    }
    if (state_ == State::Done)
        return;
    stallTimer_.stop();
    stopTimer_.stop();
    // The rig safe before anything else, as when the link closes.
    transport_->sendNow(bytesOf(proto::safeLine()));
    closeRun(complete, reason);
    if (runRequested_) {
        runRequested_ = false;
        emit runFinished(outcome_);
    }
    if (state_ != State::Done) // a receiver of runFinished may have ended everything
        settle();
}

void Recorder::settle() {
    // Forget the run; the rig's identity stays (it is the same rig on the same open link).
    inputs_.reset();
    sequencer_ = proto::SampleSequencer();
    badSamples_ = 0;
    lastK_ = 0;
    lastTms_ = lastT_ = 0.0;
    stallReported_ = false;
    const std::string rigLine = outcome_.rigLine;
    outcome_ = RecordingOutcome();
    outcome_.rigLine = rigLine;
    // SAFE (again: a no-op for an idle rig, which answers STOPPED), then PING: its PONG comes
    // after the STOPPED and any late S line of the run, so a START sent after it starts clean.
    state_ = State::Settling;
    pingSent_ = 0;
    transport_->send(bytesOf(proto::safeLine()));
    onSettleTimer();
    helloTimer_.start();
}

void Recorder::onSettleTimer() {
    if (pingSent_ >= plan_.helloAttempts) {
        end(false, "the rig on " + transport_->name().toStdString() +
                       " stopped answering after the run (no PONG to " +
                       std::to_string(plan_.helloAttempts) + " PINGs)");
        return;
    }
    ++pingSent_;
    transport_->send(bytesOf(proto::pingLine()));
}

} // namespace kw::serial
