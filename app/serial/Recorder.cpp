#include "serial/Recorder.h"

#include "koopman/Error.h"
#include "koopman/protocol/FrameWriter.h"

#include <QDateTime>

#include <cmath>
#include <stdexcept>

namespace kw::serial {

namespace proto = koopman::protocol;

namespace {
QByteArray bytesOf(const std::string& line) {
    return QByteArray::fromStdString(line);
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

// The session's view of the rig: pressures are its aux channels.
koopman::RecordingSource sourceOf(const proto::RigDescription& rig) {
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

std::unique_ptr<ByteTransport> checked(std::unique_ptr<ByteTransport> transport) {
    if (!transport)
        throw std::invalid_argument("Recorder: no transport");
    return transport;
}
} // namespace

Recorder::Recorder(RecordingPlan plan, std::unique_ptr<ByteTransport> transport, QObject* parent)
    : QObject(parent), plan_(std::move(plan)), transport_(checked(std::move(transport)).release()),
      helloTimer_(this), stallTimer_(this), stopTimer_(this) {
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
        end(true, "planned samples recorded (the rig did not confirm STOP within 1 s)");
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
    if (!(plan_.duration > 0.0) || !std::isfinite(plan_.duration)) {
        end(false, "record: --duration must be a positive number of seconds");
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
    if (state_ != State::Handshake)
        return;
    if (helloSent_ >= plan_.helloAttempts) {
        end(false, "no rig answered HELLO on " + transport_->name().toStdString() + " within " +
                       std::to_string(plan_.helloAttempts) + " s");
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
    if (state_ == State::Handshake) {
        try {
            if (handshake_.accept(m)) {
                helloTimer_.stop();
                rig_ = handshake_.description();
                outcome_.rigLine = rig_.rigLine;
                state_ = State::Ready;
                emit identified(QString::fromStdString(rig_.rigLine));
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
    case MessageKind::Error:
        if (m.errorCode == 3)
            ++outcome_.clampWarnings;
        emit rigReported(m.errorCode, QString::fromStdString(m.text));
        if (m.errorCode == 5 && state_ == State::Recording)
            outcome_.reason = "the rig's watchdog stopped it (E 5 " + m.text + ")";
        break;
    case MessageKind::Stopped:
        if (state_ == State::Stopping)
            end(true, "planned samples recorded");
        else if (state_ == State::Recording)
            end(false,
                outcome_.reason.empty() ? "the rig stopped sampling (STOPPED)" : outcome_.reason);
        break;
    default:
        break; // PONG, late handshake lines, unknown extensions: nothing to do
    }
}

void Recorder::beginRun() {
    const double ts = rig_.identity.samplePeriod;
    outcome_.plannedSamples =
        static_cast<std::size_t>(std::max(1.0, std::round(plan_.duration / ts)));
    try {
        std::vector<double> lo, hi;
        for (const proto::ChannelLine& ch : rig_.inputs) {
            lo.push_back(plan_.lo.value_or(ch.min));
            hi.push_back(plan_.hi.value_or(ch.max));
        }
        excitation_.emplace(lo, hi, plan_.transition, plan_.seed);
        const QString started =
            QDateTime::currentDateTimeUtc().toString(QStringLiteral("yyyy-MM-ddTHH:mm:ssZ"));
        store_ = std::make_unique<koopman::RecordingStore>(plan_.session, plan_.run, plan_.role,
                                                           sourceOf(rig_), started.toStdString());
    } catch (const std::exception& e) {
        end(false, e.what());
        return;
    }
    outcome_.runCreated = true;
    outcome_.runFile = store_->csvPath();
    state_ = State::Recording;
    malformedAtStart_ = parser_.counts().malformed;
    sendUpdate(0);
    transport_->send(bytesOf(proto::startLine()));
    lastSampleAt_ = transport_->now();
    stallTimer_.start(std::max(10, static_cast<int>(std::lround(ts * 1000.0))));
}

void Recorder::sendUpdate(std::uint32_t k) {
    // METHOD.md §9 at the rig time of sample k: t = k·ts (a product, never a running sum).
    const double t = static_cast<double>(k) * rig_.identity.samplePeriod;
    const koopman::Vector u = excitation_->at(t);
    transport_->send(
        bytesOf(proto::updateLine(k, std::vector<double>(u.data(), u.data() + u.size()))));
}

void Recorder::recordSample(const proto::Message& m) {
    proto::SampleValues values;
    if (!proto::splitSample(rig_, m, values)) {
        ++badSamples_;
        return;
    }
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
    store_->appendRow(m.tMs / 1000.0, values.duties, values.outputs, values.pressures);
    if (sequencer_.gaps().size() != gapsBefore)
        store_->update(sequencer_.gaps(), counts()); // a crash keeps the gap on record
    emit sampleRecorded(sequencer_.rows() - 1, m.tMs / 1000.0, qvector(values.duties),
                        qvector(values.pressures), qvector(values.outputs));
    if (m.k + 1 < outcome_.plannedSamples)
        sendUpdate(m.k + 1);
    else
        requestStop();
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
        end(false, "no sample from the rig for " +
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
        end(true, "stopped by the user after " + std::to_string(sequencer_.rows()) + " samples");
    else if (state_ != State::Done)
        end(false, "stopped before the rig was ready");
}

void Recorder::abort(const QString& reason) {
    if (state_ != State::Done)
        end(false, reason.toStdString());
}

koopman::RecordingCounts Recorder::counts() const {
    koopman::RecordingCounts c;
    c.received = sequencer_.rows();
    c.dropped = sequencer_.dropped();
    c.duplicates = sequencer_.duplicates();
    c.malformed = parser_.counts().malformed - malformedAtStart_ + badSamples_;
    return c;
}

void Recorder::end(bool complete, const std::string& reason) {
    if (state_ == State::Done)
        return;
    const bool hadRun = store_ != nullptr;
    state_ = State::Done;
    helloTimer_.stop();
    stallTimer_.stop();
    stopTimer_.stop();
    // Every way out leaves the rig safe (when the link still works).
    transport_->sendNow(bytesOf(proto::safeLine()));
    transport_->close();
    outcome_.complete = complete && hadRun;
    outcome_.reason = reason;
    outcome_.counts = counts();
    outcome_.gaps = sequencer_.gaps();
    if (hadRun) {
        try {
            store_->finish(outcome_.complete, outcome_.gaps, outcome_.counts);
        } catch (const std::exception& e) {
            outcome_.complete = false;
            outcome_.reason += std::string("; and session.json could not be written: ") + e.what();
        }
        store_.reset();
    }
    emit finished(outcome_.complete, QString::fromStdString(outcome_.reason));
}

} // namespace kw::serial
