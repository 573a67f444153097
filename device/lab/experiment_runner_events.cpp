// ExperimentRunner (experiment.hpp), what the link says: samples (waits, settling, the end of a
// recording), parameter write and command answers (each completes its step, or prepares and
// retries), link state and the watchdog. experiment_runner.cpp drives the plan.
#include "device/lab/experiment.hpp"

#include "device/lab/experiment_values.hpp"
#include "device/links/texts.hpp"

#include <cmath>
#include <optional>

namespace rwp::lab {

namespace {
constexpr int kArmRetryDelayMs = 100;
} // namespace

using detail::number;
using detail::paramName;

void ExperimentRunner::onSamples(const recording::SampleBatch& batch) {
    if (!m_running || batch.isEmpty()) {
        return;
    }
    m_sampleClock.restart();
    for (const recording::Sample& s : batch) {
        if (m_haveSample && s.supervisor == protocol::SupervisorState::FaultLatched &&
            m_supervisor != protocol::SupervisorState::FaultLatched) {
            m_supervisor = s.supervisor;
            m_faults = s.faults;
            m_lastT_s = s.t_s;
            abortRun(QStringLiteral("the board latched a fault at t = %1 s: %2")
                         .arg(s.t_s, 0, 'f', 3)
                         .arg(links::faultNames(s.faults)));
            return;
        }
        // samples from before an answered ARM/DISARM are older news; and after an answered
        // DISARM only our next ARM arms the board (a sample of the same chunk that still says
        // armed is from the ticks before)
        const bool staleArmed = m_stateAt_s >= 0.0 && s.supervisor == protocol::SupervisorState::Armed &&
                                m_supervisor != protocol::SupervisorState::Armed;
        if (s.t_s >= m_stateAt_s && !staleArmed) {
            m_supervisor = s.supervisor;
            m_faults = s.faults;
        }
        m_haveSample = true;
        m_lastAlpha = s.alpha;
        m_lastAlphaDot = s.alphaDot;
    }
    m_lastT_s = batch.back().t_s;
    if (m_phase == Phase::Step && m_prep == Prep::Settle && m_index >= 0) {
        for (const recording::Sample& s : batch) {
            const float lo = std::min(m_stillMin, s.alpha);
            const float hi = std::max(m_stillMax, s.alpha);
            if (m_stillSince_s >= 0.0 && static_cast<double>(hi - lo) <= m_options.settleBand) {
                m_stillMin = lo;
                m_stillMax = hi;
                if (s.t_s - m_stillSince_s >= m_options.settleHold_s) {
                    m_prep = Prep::None;
                    m_prepNote = QStringLiteral("started once the pendulum was still, after %1 s")
                                     .arg(s.t_s - m_settleFrom_s, 0, 'f', 2);
                    startRecording();
                    return;
                }
            } else {
                m_stillSince_s = s.t_s; // a new window from this sample
                m_stillMin = s.alpha;
                m_stillMax = s.alpha;
            }
            if (s.t_s - m_settleFrom_s > m_options.settleTimeout_s) {
                endStep(false, QStringLiteral("the pendulum did not come to rest within %1 s of board time "
                                              "(still means alpha within %2 rad for %3 s; now alpha = %4 rad)")
                                   .arg(m_options.settleTimeout_s, 0, 'g', 3)
                                   .arg(m_options.settleBand, 0, 'g', 3)
                                   .arg(m_options.settleHold_s, 0, 'g', 3)
                                   .arg(static_cast<double>(s.alpha), 0, 'f', 4));
                return;
            }
        }
    }
    if (m_phase == Phase::Disarming && m_disarmAcked && m_supervisor != protocol::SupervisorState::Armed) {
        m_disarmAcked = false;
        // after the other receivers of this batch (the recorder) have it
        QMetaObject::invokeMethod(this, [this] {
            if (m_running && m_phase == Phase::Disarming) {
                finishRun();
            }
        }, Qt::QueuedConnection);
        return;
    }
    if (m_runStart_s < 0.0) {
        m_runStart_s = batch.front().t_s;
    }
    if (m_phase == Phase::Step && m_index >= 0) {
        const ExperimentStepKind k = m_experiment.steps[m_index].kind;
        if ((k == ExperimentStepKind::Wait || k == ExperimentStepKind::WaitReference) &&
            m_stepClock.isValid() && m_lastT_s >= m_waitUntil_s) {
            // the wait ends with the first sample at or after its target (a batch may go on)
            double at = m_lastT_s;
            for (const recording::Sample& s : batch) {
                if (s.t_s >= m_waitUntil_s) {
                    at = s.t_s;
                    break;
                }
            }
            endRecordingAtWait(at);
            endStep(true, QStringLiteral("done at t = %1 s").arg(at, 0, 'f', 3));
            return;
        }
    }
    emitProgress(false);
}

void ExperimentRunner::onParamWrite(std::uint32_t id, const links::ParamWriteResult& r) {
    if (!m_running || m_phase != Phase::Step || id != m_pending || id == 0) {
        return;
    }
    if (!r.ok && m_prepNote.isEmpty() && m_supervisor == protocol::SupervisorState::Armed) {
        // a value that changes only while disarmed: the experiment disarms first (its arm step
        // arms again), instead of failing on a rule the board states
        for (const links::ParamResult& p : r.results) {
            if (p.status == protocol::ParamStatus::NotAllowedInState) {
                m_prep = Prep::DisarmForWrite;
                m_prepNote = QStringLiteral("disarmed first: %1 changes only while disarmed").arg(paramName(p.id));
                m_pending = m_link.disarm();
                return;
            }
        }
    }
    if (!r.ok) {
        endStep(false, r.message); // names the one parameter and the reason, not the whole group
        return;
    }
    QStringList back;
    for (const links::ParamResult& p : r.results) {
        back << QStringLiteral("%1 = %2").arg(paramName(p.id),
                                              p.haveInForce ? number(p.inForce) : QStringLiteral("?"));
    }
    QString msg = QStringLiteral("read back ") + back.join(QStringLiteral(", "));
    if (!m_prepNote.isEmpty()) {
        msg += QStringLiteral(" (%1)").arg(m_prepNote);
    }
    endStep(true, msg);
}

void ExperimentRunner::onCommand(std::uint32_t id, const links::CommandOutcome& o) {
    if (!m_running || id != m_pending || id == 0) {
        return;
    }
    if (m_phase == Phase::Disarming) {
        m_pending = 0;
        if (o.ok() && o.state != protocol::SupervisorState::Armed) {
            m_result.disarmConfirmed = true;
            m_faults = o.faults;
            m_disarmAcked = true;
            if (m_supervisor != protocol::SupervisorState::Armed) {
                finishRun();
            }
            // else: finish once the telemetry shows it, so the recording ends with the disarm
            return;
        }
        // not delivered (link lost, no answer): again while the link is up, else once it is
        // back (onState), until disarmTimeoutMs
        if (m_link.state() == links::LinkState::Connected) {
            QTimer::singleShot(50, this, [this] {
                if (m_running && m_phase == Phase::Disarming && m_pending == 0 &&
                    !m_result.disarmConfirmed && m_link.state() == links::LinkState::Connected) {
                    m_pending = m_link.disarm();
                }
            });
        }
        return;
    }
    const ExperimentStep& s = m_experiment.steps[m_index];
    const QString state = o.state == protocol::SupervisorState::Armed        ? QStringLiteral("armed")
                          : o.state == protocol::SupervisorState::FaultLatched ? QStringLiteral("fault latched")
                                                                              : QStringLiteral("disarmed");
    if (m_prep == Prep::DisarmForWrite) {
        m_prep = Prep::None;
        if (!o.ok() || o.state == protocol::SupervisorState::Armed) {
            endStep(false, QStringLiteral("disarming before the write: %1").arg(o.message));
            return;
        }
        noteAnsweredState(o);
        m_pending = m_link.writeParams(m_group);
        return;
    }
    switch (s.kind) {
    case ExperimentStepKind::Arm:
        if (m_prep == Prep::ResetBeforeArm) {
            m_prep = Prep::None;
            if (o.ok()) {
                m_prepNote = QStringLiteral("the virtual pendulum was stood up first");
            }
            sendArm();
            return;
        }
        if (m_prep == Prep::PlantReset) {
            if (o.ok()) {
                m_prep = Prep::ClearFault;
                m_pending = m_link.clearFault();
            } else if (o.result == protocol::CommandResult::Unsupported) {
                // a real board: a person has to do it
                endStep(false, QStringLiteral("the pendulum is down or a fault is latched (%1): stand the pendulum up "
                                              "by hand and hold it still, press Clear fault, then run the experiment "
                                              "again")
                                   .arg(m_faults != 0 ? links::faultNames(m_faults) : QStringLiteral("arm refused")));
            } else {
                endStep(false, QStringLiteral("standing the virtual pendulum up: %1").arg(o.message));
            }
            return;
        }
        if (m_prep == Prep::ClearFault) {
            if (!o.ok()) {
                endStep(false, QStringLiteral("clearing the fault after standing the pendulum up: %1").arg(o.message));
                return;
            }
            m_prep = Prep::Rearm;
            m_prepNote = QStringLiteral("the virtual pendulum was stood up and the fault cleared first");
            sendArm();
            return;
        }
        if (!o.ok() && !o.timedOut && m_prep == Prep::None &&
            (o.result == protocol::CommandResult::FaultLatched || o.result == protocol::CommandResult::FaultActive)) {
            // the pendulum fell (a fault latched, or its condition is present): a virtual board
            // stands it up (PLANT_RESET), a real one says what the student must do
            m_faults = o.faults != 0 ? o.faults : m_faults;
            m_prep = Prep::PlantReset;
            m_pending = m_link.plantReset();
            return;
        }
        if (o.result == protocol::CommandResult::LinkNotHealthy && !o.timedOut &&
            m_stepClock.elapsed() < m_options.armRetryMs) {
            // the board wants 500 ms of healthy link first: ask again shortly
            m_pending = 0;
            QTimer::singleShot(kArmRetryDelayMs, this, [this, index = m_index] {
                if (m_running && m_phase == Phase::Step && m_index == index && m_pending == 0) {
                    sendArm();
                }
            });
            return;
        }
        if (o.ok()) {
            noteAnsweredState(o);
        }
        endStep(o.ok() && o.state == protocol::SupervisorState::Armed,
                o.ok() ? (m_prepNote.isEmpty() ? state : QStringLiteral("%1 (%2)").arg(state, m_prepNote)) : o.message);
        return;
    case ExperimentStepKind::Disarm:
        if (o.ok()) {
            noteAnsweredState(o);
        }
        endStep(o.ok() && o.state != protocol::SupervisorState::Armed, o.ok() ? state : o.message);
        return;
    case ExperimentStepKind::SetMode: {
        const bool ok = o.ok() && o.mode == s.mode;
        endStep(ok, ok ? QStringLiteral("mode in force: %1").arg(static_cast<int>(o.mode)) : o.message);
        return;
    }
    case ExperimentStepKind::SetReference:
        if (o.ok()) {
            const double from = o.at_s >= 0.0 ? o.at_s : m_lastT_s;
            const double end = referenceEndSeconds(s.reference);
            m_referenceEnd_s = end >= 0.0 ? from + end : -1.0;
            endStep(true, end >= 0.0 ? QStringLiteral("in force from t = %1 s, ends at t = %2 s")
                                           .arg(from, 0, 'f', 3)
                                           .arg(m_referenceEnd_s, 0, 'f', 3)
                                     : QStringLiteral("in force from t = %1 s").arg(from, 0, 'f', 3));
        } else {
            endStep(false, o.message);
        }
        return;
    case ExperimentStepKind::ClearFault:
        endStep(o.ok(), o.ok() ? state : o.message);
        return;
    default:
        return;
    }
}

void ExperimentRunner::onState(links::LinkState s, const QString& reason) {
    if (!m_running) {
        return;
    }
    if (m_phase == Phase::Disarming) {
        // the link is back while the disarm was not confirmed: send it again
        if (s == links::LinkState::Connected && !m_result.disarmConfirmed && m_pending == 0) {
            m_pending = m_link.disarm();
        }
        return;
    }
    if (s == links::LinkState::Connected) {
        return;
    }
    // the DISARM waits in the link's queue; if the link does not come back within
    // disarmTimeoutMs the run ends unconfirmed (the board fails safe by its own link timeout)
    abortRun(QStringLiteral("the link was lost (%1): %2")
                 .arg(QString::fromLatin1(toString(s)), reason));
}

void ExperimentRunner::onWatchdog() {
    if (!m_running) {
        return;
    }
    if (m_phase == Phase::Disarming) {
        if (m_stepClock.elapsed() > m_options.disarmTimeoutMs) {
            finishRun(); // disarmConfirmed stays as it is (an answer without the telemetry)
        }
        return;
    }
    if (m_index < 0) {
        return;
    }
    const ExperimentStepKind k = m_experiment.steps[m_index].kind;
    const bool waiting = k == ExperimentStepKind::Wait || k == ExperimentStepKind::WaitReference ||
                         (k == ExperimentStepKind::RecordStart && m_prep == Prep::Settle);
    if (waiting) {
        if (m_options.stallTimeoutMs > 0 && m_sampleClock.elapsed() > m_options.stallTimeoutMs) {
            abortRun(QStringLiteral("no telemetry for %1 s").arg(m_options.stallTimeoutMs / 1000.0));
        }
    } else if (m_stepClock.elapsed() > m_options.requestTimeoutMs &&
               k != ExperimentStepKind::RecordStart && k != ExperimentStepKind::RecordStop) {
        abortRun(QStringLiteral("no answer to \"%1\" within %2 s")
                     .arg(m_experiment.steps[m_index].text())
                     .arg(m_options.requestTimeoutMs / 1000.0));
    }
}

} // namespace rwp::lab
