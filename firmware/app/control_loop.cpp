#include "firmware/app/control_loop.hpp"

namespace rwp::fw {

using protocol::CommandResult;
using protocol::ControlMode;
namespace fault = protocol::fault;

namespace {

[[nodiscard]] std::uint16_t saturateU16(std::uint32_t v) {
    return v > 0xFFFFU ? std::uint16_t{0xFFFF} : static_cast<std::uint16_t>(v);
}

} // namespace

ControlLoop::ControlLoop(Hal& hal, float pendulumCountsPerRev, float wheelCountsPerRev,
                         std::uint32_t bootFaults)
    : m_hal(hal), m_step(pendulumCountsPerRev, wheelCountsPerRev), m_bootFaults(bootFaults) {}

void ControlLoop::begin(runtime::RuntimeConfig* inForce, runtime::RuntimeConfig* spare) {
    m_cfgp = inForce;
    m_mail.slot().config = spare;
    m_step.setKalmanGains(m_cfgp->kalman);
    m_status.periodUs.store(m_cfgp->periodUs, std::memory_order_relaxed);
    m_prevIntervalUs = m_cfgp->periodUs;
    m_transitionFromUs = 0;
    m_supervisor.report(m_bootFaults);
    m_lastMicros = m_hal.micros();
    m_timeUs = m_lastMicros; // low 32 bits of TELEMETRY.time_us == HAL micros() at the sample
    m_lastPollSeenUs = m_lastMicros;
    m_prevStartUs = m_lastMicros;
    m_hal.writeMotor(0.0f);
}

void ControlLoop::tick() {
    const std::uint32_t startUs = m_hal.micros();
    m_timeUs += static_cast<std::uint32_t>(startUs - m_lastMicros);
    m_lastMicros = startUs;
    // Nominal interval since the previous tick: the period in force. On the first tick after a
    // period change the target may have scheduled this tick at the old period (Teensy's
    // IntervalTimer::update) or at the new one (SIL, QEMU): take whichever of the two is
    // nearer to the clock, so the differences below never divide by the wrong interval.
    std::uint32_t intervalUs = m_prevIntervalUs;
    if (m_transitionFromUs != 0U) {
        const std::uint32_t measured = startUs - m_prevStartUs;
        const auto dist = [](std::uint32_t a, std::uint32_t b) { return a > b ? a - b : b - a; };
        if (dist(measured, m_transitionFromUs) < dist(measured, intervalUs)) {
            intervalUs = m_transitionFromUs;
        }
        m_transitionFromUs = 0;
    }
    m_prevStartUs = startUs;
    ++m_tick;
    m_step.advanceReference(intervalUs); // reference time runs on the nominal tick clock
    if (m_host.plantWasReset.exchange(false, std::memory_order_acq_rel)) {
        m_step.restartEstimation(); // the virtual plant jumped: no difference across the jump
    }

    // 1. Sensors -> state estimate (core/runtime/control_step.hpp).
    StepSnapshot s;
    const runtime::Supervised sup = m_step.sense(m_hal.readEncoders(), intervalUs, *m_cfgp, s);
    const auto supervised = [&] {
        return stateConditions(sup.alpha, s.alphaDot, sup.thetaDot, m_cfgp->limits);
    };
    std::uint32_t conditions = supervised();

    // 2. Link health from the time of the last valid host frame.
    const std::uint32_t frames = m_host.rxFrames.load(std::memory_order_acquire);
    m_link.update(startUs, frames != 0U, m_host.lastRxUs.load(std::memory_order_acquire), m_cfgp->limits);

    // 3. A request from poll() takes effect at this tick, before the control step uses it.
    if (m_mail.posted()) {
        applyRequest(m_mail.slot(), conditions);
        m_mail.markDone();
        conditions = supervised();
    }

    // 4-5. Reference, CBF schedule, control law (core/runtime/control_step.hpp).
    const bool cbfOn = runtime::ControlStep::cbfScheduled(*m_cfgp, m_supervisor.armed(),
                                                          m_timeUs - m_armedAtUs);
    float command = m_step.control(*m_cfgp, cbfOn, s);
    if (s.result.status == control::QpStatus::NonFinite && conditions == 0U) {
        // finite state but the filter met non-finite data: treat as a bad command
        command = __builtin_nanf("");
    }

    // 6. Supervisor, then the motor: exactly 0 unless armed and healthy.
    s.output = m_supervisor.gate(conditions, command, m_link.alive());
    m_hal.writeMotor(s.output);
    m_step.applied(s.output); // what the motor gets until the next tick (0 unless armed)

    // 7. Loop time (sensor read to motor write).
    // Budget: the time to the next tick. Across a period change that is the shorter of the old
    // and the new period (the target may still schedule the next tick at either).
    const std::uint32_t loopUs = m_hal.micros() - startUs;
    const std::uint32_t nextPeriodUs = m_status.periodUs.load(std::memory_order_relaxed);
    const std::uint32_t budgetUs = intervalUs < nextPeriodUs ? intervalUs : nextPeriodUs;
    if (loopUs > m_loopMaxUs) {
        m_loopMaxUs = loopUs;
    }
    if (loopUs > budgetUs) {
        ++m_loopOverruns;
        m_supervisor.report(fault::kLoopOverrun);
    }
    m_last = s;

    // 8. Telemetry every telemetry_decimation ticks; never blocks.
    if (m_telemetryCountdown <= 1U) {
        m_telemetryCountdown = m_cfgp->telemetryDecimation;
        postTelemetry(s, saturateU16(loopUs));
    } else {
        --m_telemetryCountdown;
    }

    // 9. Watchdog: only while the main loop is alive too.
    const std::uint32_t polls = m_host.pollCounter.load(std::memory_order_relaxed);
    if (polls != m_lastPollSeen) {
        m_lastPollSeen = polls;
        m_lastPollSeenUs = startUs;
    }
    if (startUs - m_lastPollSeenUs <= kPollWatchdogUs) {
        m_hal.kickWatchdog();
    }
    if (nextPeriodUs != m_prevIntervalUs) {
        m_transitionFromUs = m_prevIntervalUs;
        m_prevIntervalUs = nextPeriodUs;
    }
}

void ControlLoop::applyRequest(Request& r, std::uint32_t conditions) {
    r.result = CommandResult::Ok;
    switch (r.kind) {
    case RequestKind::Config: {
        // poll() built the new configuration in the other slot: swap the slots (no copy).
        const bool cbf = m_cfgp->controller.config().cbfEnabled;
        runtime::RuntimeConfig* const previous = m_cfgp;
        m_cfgp = r.config;
        r.config = previous; // poll() builds the next request there
        if (r.resetKalman) {
            if (r.keepKalmanState) {
                // the same estimator on the same rig at another period: the estimate carries over
                // (a restart at zero velocity would step u through the barrier rows, issue 21)
                m_step.changeKalmanGainsKeepingState(m_cfgp->kalman);
            } else {
                m_step.setKalmanGains(m_cfgp->kalman); // estimator or gain source changed: start afresh
            }
        }
        m_cfgp->controller.setCbfEnabled(cbf); // re-evaluated by the step below
        const bool decimationChanged = r.decimationChanged;
        const bool periodChanged = r.periodChanged;
        m_status.periodUs.store(m_cfgp->periodUs, std::memory_order_relaxed);
        if (decimationChanged) {
            m_telemetryCountdown = 0;
        }
        if (periodChanged) {
            // loop_time_max is measured against one period: start it again for the new one
            // (a latched loop_overrun stays latched).
            m_loopMaxUs = 0;
        }
        m_status.paramEpoch.store(static_cast<std::uint16_t>(m_status.paramEpoch.load() + 1U),
                           std::memory_order_relaxed);
        break;
    }
    case RequestKind::Arm: {
        r.result = m_supervisor.arm(m_link.healthy(), conditions);
        if (r.result == CommandResult::Ok) {
            m_armedAtUs = m_timeUs;
            m_step.arm(); // the estimate starts again from the next sample
        }
        break;
    }
    case RequestKind::Disarm:
        r.result = m_supervisor.disarm();
        break;
    case RequestKind::ClearFault:
        r.result = m_supervisor.clearFault(r.mask, conditions);
        if (r.result == CommandResult::Ok) {
            m_loopMaxUs = 0;
        }
        break;
    case RequestKind::Reference:
        m_step.startReference(r.reference); // t = 0 at this tick (COMMAND_ACK.tick)
        break;
    case RequestKind::PlantReset:
        break; // done by poll inside the critical section; the ack carries this tick
    case RequestKind::None:
        break;
    }
    r.tick = m_tick;
    r.epoch = m_status.paramEpoch.load(std::memory_order_relaxed);
    // a refused CLEAR_FAULT or ARM names the conditions present now (COMMAND_ACK.fault_flags):
    // among the bits asked for CLEAR_FAULT, all of them for ARM
    if (r.result == CommandResult::FaultActive &&
        (r.kind == RequestKind::ClearFault || r.kind == RequestKind::Arm)) {
        r.faults = conditions & (r.kind == RequestKind::ClearFault ? r.mask : ~0U) & kTrippingFaults;
    } else {
        r.faults = m_supervisor.faults();
    }
    r.state = m_supervisor.state();
    r.mode = m_cfgp->mode;
}

void ControlLoop::postTelemetry(const StepSnapshot& s, std::uint16_t loopUs) {
    std::uint32_t head = 0;
    protocol::TelemetryMsg* const slot = m_telemetry.claim(head);
    if (slot == nullptr) {
        return; // poll is behind: dropped and counted
    }
    protocol::TelemetryMsg& t = *slot;
    t.tick = m_tick;
    t.timeUs = m_timeUs;
    t.alpha = s.alpha;
    t.alphaDot = s.alphaDot;
    t.theta = s.theta;
    t.thetaDot = s.thetaDot;
    t.alphaRef = s.alphaRef;
    t.u = s.output;
    t.uNom = s.result.uNom;
    t.barrier = s.result.barrier;
    t.faultFlags = m_supervisor.faults();
    t.loopTimeUs = loopUs;
    t.loopTimeMaxUs = saturateU16(m_loopMaxUs);
    t.paramEpoch = m_status.paramEpoch.load(std::memory_order_relaxed);
    t.mode = m_cfgp->mode;
    std::uint8_t flags = 0;
    if (s.result.active) {
        flags |= protocol::telemetry_flag::kConstraintActive;
    }
    if (m_cfgp->controller.config().cbfEnabled && m_cfgp->mode != ControlMode::LqrOnly) {
        flags |= protocol::telemetry_flag::kCbfEnabled;
    }
    if (m_step.referenceActive()) {
        flags |= protocol::telemetry_flag::kReferenceActive;
    }
    t.flags = flags;
    t.qpIterations = static_cast<std::uint8_t>(s.result.iterations > 255 ? 255 : s.result.iterations);
    t.qpStatus = static_cast<protocol::QpStatus>(static_cast<std::uint8_t>(s.result.status));
    t.supervisorState = m_supervisor.state();
    t.alphaMeasured = s.alphaMeasured;
    t.alphaDotMeasured = s.alphaDotMeasured;
    m_telemetry.publish(head);
}

} // namespace rwp::fw
