// ExperimentRunner: executes a parsed experiment on a Link, one request at a time, each step
// complete on its readback (docs/experiments.md "Running"). This file drives the plan (steps,
// recordings, the end of a run); experiment_runner_events.cpp takes what the link answers.
#include "device/lab/experiment.hpp"
#include "device/links/link_recording.hpp"

#include "device/lab/experiment_values.hpp"
#include "device/links/texts.hpp"

#include <QDir>
#include <QFileInfo>

#include <cmath>
#include <optional>

namespace rwp::lab {

namespace {
/// A disarmed pendulum within these is at rest upright: ARM as it is [rad], [rad/s].
constexpr float kUprightAlpha = 0.1f;
constexpr float kUprightRate = 1.0f;
} // namespace

namespace {

constexpr double kRequestWeight_s = 0.2; ///< progress weight of a request step [s]
constexpr int kWatchdogMs = 100;

} // namespace

using detail::number;
using detail::paramName;

ExperimentRunner::ExperimentRunner(links::Link& link, QObject* parent) : QObject(parent), m_link(link) {
    static const bool registered = [] {
        qRegisterMetaType<ExperimentRecording>();
        qRegisterMetaType<ExperimentResult>();
        return true;
    }();
    (void)registered;
    m_watchdog.setInterval(kWatchdogMs);
    connect(&m_watchdog, &QTimer::timeout, this, &ExperimentRunner::onWatchdog);
}

ExperimentRunner::~ExperimentRunner() {
    if (m_running) {
        // no event loop will deliver the disarm's answer: send it and close the file now
        (void)m_link.disarm();
        closeRecording(false);
        for (const QMetaObject::Connection& c : m_connections) {
            disconnect(c);
        }
    }
}

double ExperimentRunner::stepWeight(int i) const {
    const ExperimentStep& s = m_experiment.steps[i];
    switch (s.kind) {
    case ExperimentStepKind::Wait:
        return s.seconds + 1e-3;
    case ExperimentStepKind::WaitReference: {
        double end = 0.0;
        for (int j = i - 1; j >= 0; --j) {
            if (m_experiment.steps[j].kind == ExperimentStepKind::SetReference) {
                end = std::max(0.0, referenceEndSeconds(m_experiment.steps[j].reference));
                break;
            }
        }
        return end + s.seconds + 1e-3;
    }
    default:
        return kRequestWeight_s;
    }
}

bool ExperimentRunner::start(const Experiment& experiment, const ExperimentRunnerOptions& options,
                             QString* error) {
    auto refuse = [&](const QString& why) {
        if (!m_running) {
            m_result = ExperimentResult{};
            m_result.refused = true;
            m_result.message = why;
        }
        if (error != nullptr) {
            *error = why;
        }
        return false;
    };
    if (m_running) {
        return refuse(QStringLiteral("an experiment is already running"));
    }
    if (experiment.steps.isEmpty()) {
        return refuse(QStringLiteral("the experiment has no steps"));
    }
    QStringList locked = experiment.locked;
    locked << options.locked;
    locked.removeDuplicates();
    const QStringList violations = lockedViolations(experiment, locked);
    if (!violations.isEmpty()) {
        return refuse(QStringLiteral("refused, nothing sent: ") + violations.join(QStringLiteral("; ")));
    }
    bool records = false;
    for (const ExperimentStep& s : experiment.steps) {
        records = records || s.kind == ExperimentStepKind::RecordStart;
    }
    if (records && options.outputDir.isEmpty()) {
        return refuse(QStringLiteral("the experiment records: an output directory is needed"));
    }
    // created before anything is sent, also when nothing is recorded (the results go there)
    if (!options.outputDir.isEmpty() && !QDir().mkpath(options.outputDir)) {
        return refuse(QStringLiteral("cannot create the output directory %1").arg(options.outputDir));
    }
    if (m_link.state() != links::LinkState::Connected) {
        return refuse(QStringLiteral("the link is not connected (%1)")
                          .arg(QString::fromLatin1(toString(m_link.state()))));
    }

    m_experiment = experiment;
    m_options = options;
    m_result = ExperimentResult{};
    m_current = ExperimentRecording{};
    m_recordingOpen = false;
    m_running = true;
    m_phase = Phase::Step;
    m_index = -1;
    m_pending = 0;
    m_referenceEnd_s = -1.0;
    m_lastT_s = m_link.lastSampleTime();
    m_runStart_s = m_lastT_s;
    m_stepDoneT_s = -1.0;
    m_haveSample = false;
    m_stateAt_s = -1.0;
    m_abortReason.clear();
    m_totalWeight = 0.0;
    for (int i = 0; i < m_experiment.steps.size(); ++i) {
        m_totalWeight += stepWeight(i);
    }
    m_doneWeight = 0.0;
    m_lastFraction = 0.0;
    m_disarmAcked = false;
    m_runClock.start();
    m_sampleClock.start();
    m_progressClock.start();
    m_connections.clear();
    m_connections << connect(&m_link, &links::Link::samplesReady, this, &ExperimentRunner::onSamples);
    m_connections << connect(&m_link, &links::Link::paramWriteFinished, this, &ExperimentRunner::onParamWrite);
    m_connections << connect(&m_link, &links::Link::commandFinished, this, &ExperimentRunner::onCommand);
    m_connections << connect(&m_link, &links::Link::stateChanged, this, &ExperimentRunner::onState);
    m_watchdog.start();
    emit started(static_cast<int>(m_experiment.steps.size()));
    QMetaObject::invokeMethod(this, [this] {
        if (m_running && m_phase == Phase::Step && m_index < 0) {
            m_index = 0;
            beginStep();
        }
    }, Qt::QueuedConnection);
    return true;
}

void ExperimentRunner::stop(const QString& why) { abortRun(why); }

void ExperimentRunner::beginStep() {
    const ExperimentStep& s = m_experiment.steps[m_index];
    m_stepClock.start();
    m_pending = 0;
    m_waitFrom_s = -1.0;
    m_waitUntil_s = -1.0;
    m_stepOpen = true;
    m_prep = Prep::None;
    m_prepNote.clear();
    emit stepStarted(m_index, s.text());
    switch (s.kind) {
    case ExperimentStepKind::SetParams: {
        // a value already in force is not written again: a scenario's control_period equal to
        // the one in force must not be refused while armed (issue 23)
        const recording::ParamTable inForce = m_link.paramValues();
        m_group.clear();
        QStringList same;
        for (const links::ParamWrite& w : s.params) {
            const std::optional<float> v = inForce.value(w.id);
            if (v && *v == w.value) {
                same << QStringLiteral("%1 = %2").arg(paramName(w.id), number(w.value));
            } else {
                m_group.push_back(w);
            }
        }
        if (m_group.isEmpty()) {
            endStep(true, QStringLiteral("already in force: %1").arg(same.join(QStringLiteral(", "))));
            return;
        }
        m_pending = m_link.writeParams(m_group);
        break;
    }
    case ExperimentStepKind::SetMode:
        m_pending = m_link.setMode(s.mode);
        break;
    case ExperimentStepKind::SetReference:
        m_pending = m_link.setReference(s.reference);
        break;
    case ExperimentStepKind::Arm:
        if (m_haveSample && m_supervisor == protocol::SupervisorState::Disarmed && // (a latched fault: below)
            (std::fabs(m_lastAlpha) > kUprightAlpha || std::fabs(m_lastAlphaDot) > kUprightRate)) {
            // a disarmed pendulum that is falling (or lies on its stop) is no start for a run:
            // a virtual board stands it up first; a real one answers unsupported and is armed
            // as it is (its student holds it)
            m_prep = Prep::ResetBeforeArm;
            m_pending = m_link.plantReset();
            break;
        }
        sendArm();
        break;
    case ExperimentStepKind::Disarm:
        m_pending = m_link.disarm();
        break;
    case ExperimentStepKind::ClearFault:
        m_pending = m_link.clearFault();
        break;
    case ExperimentStepKind::Wait:
        // board time from the end of the step before (the host's time to get here, which grows
        // with a simulated board's speed, is part of the wait, not added to it)
        m_waitFrom_s = m_stepDoneT_s >= 0.0 ? std::min(m_stepDoneT_s, m_lastT_s) : m_lastT_s;
        m_waitUntil_s = m_waitFrom_s + s.seconds;
        m_sampleClock.restart();
        if (s.seconds <= 0.0 || m_lastT_s >= m_waitUntil_s) {
            // (already there: the samples that came since the step before cover it)
            endRecordingAtWait(m_waitUntil_s + 1e-6); // (board time is whole microseconds)
            endStep(true, QStringLiteral("done"));
        }
        break;
    case ExperimentStepKind::WaitReference:
        if (m_referenceEnd_s < 0.0) {
            endStep(false, QStringLiteral("the reference in force never ends"));
            return;
        }
        m_waitFrom_s = m_lastT_s;
        m_waitUntil_s = m_referenceEnd_s + s.seconds;
        m_sampleClock.restart();
        if (m_lastT_s >= m_waitUntil_s) {
            endStep(true, QStringLiteral("the reference had already ended"));
        }
        break;
    case ExperimentStepKind::RecordStart:
        if (m_supervisor == protocol::SupervisorState::Armed && m_options.settleTimeout_s > 0.0) {
            // the run starts from rest, not from what the step before left moving
            m_prep = Prep::Settle;
            m_settleFrom_s = m_lastT_s;
            m_stillSince_s = -1.0;
            m_sampleClock.restart();
            return;
        }
        startRecording();
        break;
    case ExperimentStepKind::RecordStop: {
        closeRecording(true);
        const ExperimentRecording& r = m_result.recordings.isEmpty() ? m_current : m_result.recordings.back();
        if (!r.writeOk) {
            endStep(false, QStringLiteral("recording %1 failed: %2").arg(r.path, r.error));
        } else {
            endStep(true, QStringLiteral("%1: %2 rows").arg(r.path).arg(r.samples));
        }
        break;
    }
    }
}

void ExperimentRunner::startRecording() {
    const ExperimentStep& s = m_experiment.steps[m_index];
    const QString path = QDir(m_options.outputDir).filePath(s.fileName);
    recording::RecordingMetadata md = links::recordingMetadata(m_link);
    if (!m_options.appVersion.isEmpty()) {
        md.appVersion = m_options.appVersion;
    }
    md.extra.push_back({QStringLiteral("experiment"), m_experiment.name});
    md.extra.push_back({QStringLiteral("experiment_step"), s.where});
    if (s.iteration >= 0) {
        md.extra.push_back({QStringLiteral("experiment_iteration"), QString::number(s.iteration + 1)});
    }
    for (const auto& [name, value] : s.variables) {
        md.extra.push_back({QStringLiteral("experiment_") + name, number(value)});
    }
    m_recorder = std::make_unique<recording::Recorder>(m_options.recorder);
    connect(m_recorder.get(), &recording::Recorder::writeError, this,
            [this](const QString& why) {
                m_current.writeOk = false;
                m_current.error = why;
                abortRun(QStringLiteral("recording %1 failed: %2").arg(m_current.path, why));
            },
            Qt::QueuedConnection);
    links::followLink(*m_recorder, m_link);
    QString why;
    if (!m_recorder->start(path, md, &why)) {
        m_recorder->detach();
        m_recorder.reset();
        endStep(false, why);
        return;
    }
    m_current = ExperimentRecording{};
    m_current.path = path;
    m_current.iteration = s.iteration;
    m_current.variables = s.variables;
    m_current.startT_s = m_lastT_s;
    m_recordingOpen = true;
    emit recordingStarted(path);
    endStep(true, m_prepNote.isEmpty() ? QStringLiteral("recording to %1").arg(path)
                                       : QStringLiteral("recording to %1 (%2)").arg(path, m_prepNote));
}

void ExperimentRunner::sendArm() { m_pending = m_link.arm(); }

void ExperimentRunner::noteAnsweredState(const links::CommandOutcome& o) {
    // the answer is newer than the telemetry of the same read chunk (delivered after it)
    m_supervisor = o.state;
    m_faults = o.faults;
    m_stateAt_s = o.at_s >= 0.0 ? o.at_s : m_lastT_s;
}

void ExperimentRunner::endRecordingAtWait(double t_s) {
    const int next = m_index + 1;
    if (m_recordingOpen && m_recorder && next < m_experiment.steps.size() &&
        m_experiment.steps[next].kind == ExperimentStepKind::RecordStop) {
        // the recording ends where the wait does, not where the board had got to when the
        // batch came (a simulated board runs ahead by the host's reaction time x its speed)
        m_recorder->setEndTime(t_s);
    }
}

void ExperimentRunner::endStep(bool ok, const QString& message) {
    if (!m_running || m_phase != Phase::Step) {
        return;
    }
    const int index = m_index;
    m_pending = 0;
    m_stepOpen = false;
    emit stepFinished(index, ok, message);
    if (!ok) {
        m_abortReason = QStringLiteral("step %1 (%2) failed: %3")
                            .arg(index + 1)
                            .arg(m_experiment.steps[index].text(), message);
        abortRun(m_abortReason);
        return;
    }
    m_doneWeight += stepWeight(index);
    m_stepDoneT_s = m_lastT_s;
    emitProgress(true);
    if (index + 1 >= m_experiment.steps.size()) {
        m_result.ok = true;
        m_result.message = QStringLiteral("completed");
        m_phase = Phase::Disarming;
        m_stepClock.restart();
        m_pending = m_link.disarm();
        return;
    }
    // the next step from the event loop: a readback slot never recurses into the next request
    QMetaObject::invokeMethod(this, [this, index] {
        if (m_running && m_phase == Phase::Step && m_index == index) {
            m_index = index + 1;
            beginStep();
        }
    }, Qt::QueuedConnection);
}

void ExperimentRunner::abortRun(const QString& reason) {
    if (!m_running || m_phase == Phase::Disarming) {
        return;
    }
    m_result.ok = false;
    m_result.aborted = true;
    m_result.message = reason;
    m_result.failedStep = m_index;
    m_phase = Phase::Disarming; // before the signals: a slot calling stop() again is a no-op
    m_stepClock.restart();
    m_pending = m_link.disarm();
    emit aborting(reason);
    if (m_index >= 0 && m_stepOpen) {
        m_stepOpen = false;
        emit stepFinished(m_index, false, reason);
    }
}

void ExperimentRunner::closeRecording(bool complete) {
    if (!m_recordingOpen || !m_recorder) {
        return;
    }
    QString why;
    const bool ok = complete ? m_recorder->stop(&why)
                             : m_recorder->stopAborted(
                                   m_result.message.isEmpty()
                                       ? QStringLiteral("the run ended before this recording finished")
                                       : m_result.message,
                                   &why);
    m_recorder->detach();
    m_current.complete = complete && ok && m_current.writeOk;
    if (!ok) {
        m_current.writeOk = false;
        if (m_current.error.isEmpty()) {
            m_current.error = why;
        }
    }
    m_current.samples = m_recorder->samplesWritten();
    m_current.summary = m_recorder->summary();
    m_current.summaryText = QString::fromStdString(m_current.summary.toText());
    m_current.endT_s = m_lastT_s;
    m_recordingOpen = false;
    m_recorder.reset();
    m_result.recordings.push_back(m_current);
    emit recordingFinished(m_current);
}

void ExperimentRunner::finishRun() {
    m_watchdog.stop();
    closeRecording(m_result.ok);
    for (const QMetaObject::Connection& c : m_connections) {
        disconnect(c);
    }
    m_connections.clear();
    m_result.faults = m_faults;
    m_result.stats = m_link.stats();
    m_result.elapsedWall_s = static_cast<double>(m_runClock.elapsed()) * 1e-3;
    m_running = false;
    m_phase = Phase::Idle;
    m_pending = 0;
    m_index = -1;
    if (m_result.ok) {
        emit progress(1.0, m_lastT_s - m_runStart_s);
    }
    emit finished(m_result);
}

void ExperimentRunner::emitProgress(bool force) {
    if (!force && m_progressClock.elapsed() < 100) {
        return;
    }
    m_progressClock.restart();
    double partial = 0.0;
    if (m_phase == Phase::Step && m_index >= 0 && m_index < m_experiment.steps.size()) {
        const ExperimentStepKind k = m_experiment.steps[m_index].kind;
        if ((k == ExperimentStepKind::Wait || k == ExperimentStepKind::WaitReference) &&
            m_waitUntil_s > m_waitFrom_s) {
            const double f = (m_lastT_s - m_waitFrom_s) / (m_waitUntil_s - m_waitFrom_s);
            partial = std::clamp(f, 0.0, 1.0) * stepWeight(m_index);
        }
    }
    double frac = m_totalWeight > 0.0 ? std::clamp((m_doneWeight + partial) / m_totalWeight, 0.0, 1.0) : 0.0;
    frac = std::max(frac, m_lastFraction);
    m_lastFraction = frac;
    emit progress(frac, m_runStart_s >= 0.0 ? m_lastT_s - m_runStart_s : 0.0);
}

} // namespace rwp::lab
