#include "device/simulated_link.hpp"

#include "core/control/safety_filter.hpp"
#include "core/design/design.hpp"
#include "core/protocol/version.hpp"
#include "core/sim/plant.hpp"
#include "device/task_queue.hpp"
#include "device/texts.hpp"

#include <QElapsedTimer>
#include <QMetaObject>
#include <QObject>
#include <QTimer>

#include <chrono>
#include <cmath>
#include <deque>

namespace rwp::device {

namespace {

constexpr float kTwoPi = 6.283185307179586f;
constexpr double kIdealPendulumCpr = 1048576.0; // 2^20, like the SIL rig's --ideal
constexpr double kIdealWheelCpr = 65536.0;      // 2^16
constexpr std::uint32_t kLinkHealthyUs = 500000;

/// floor(angle / resolution) as a wrapping 32-bit counter (like firmware/rig).
std::int32_t toCounts(double angle, double cpr) {
    const double c = std::floor(angle * cpr / (2.0 * 3.14159265358979323846));
    if (!(c == c)) {
        return 0;
    }
    const double wrapped = c - 4294967296.0 * std::floor(c / 4294967296.0);
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(wrapped));
}

float compensateDeadZone(float u, float comp, float uMax) {
    if (!(comp > 0.0f) || u == 0.0f) {
        return u;
    }
    const float v = u > 0.0f ? u + comp : u - comp;
    return v > uMax ? uMax : (v < -uMax ? -uMax : v);
}

std::uint32_t periodToUs(float seconds) {
    const float us = seconds * 1.0e6f + 0.5f;
    return us < 1.0f ? 1U : static_cast<std::uint32_t>(us);
}

} // namespace


/// The simulation thread's object: the controller, the plant, the supervisor and the pacing.
class SimWorker final : public QObject {
    Q_OBJECT
public:
    /// Runs the closures the link posted (see task_queue.hpp).
    Q_INVOKABLE void drainInbox() {
        if (m_inbox != nullptr) {
            m_inbox->runAll();
        }
    }
    TaskQueue* m_inbox = nullptr;

    explicit SimWorker(const SimulatedLinkOptions& o) : m_o(o), m_rng(o.faults.seed ^ 0x5A5A5A5AULL) {}

    void start() {
        m_timer = new QTimer(this);
        m_timer->setTimerType(Qt::PreciseTimer);
        connect(m_timer, &QTimer::timeout, this, &SimWorker::onTick);
        emit stateChanged(LinkState::Connecting, QStringLiteral("starting the simulated plant"));
        emit stateChanged(LinkState::Handshaking, QStringLiteral("simulated handshake"));
        const std::uint16_t fwProtocol =
            m_o.protocolVersion == 0 ? protocol::kProtocolVersion : m_o.protocolVersion;
        if (fwProtocol != protocol::kProtocolVersion) {
            protocol::IdentityMsg idm;
            idm.protocolVersion = fwProtocol;
            idm.paramCount = static_cast<std::uint16_t>(protocol::kParamCount);
            idm.schemaHash = protocol::kSchemaHash;
            char buf[200];
            (void)protocol::formatCompatibility(protocol::checkCompatible(idm), buf, sizeof(buf));
            emit stateChanged(LinkState::VersionMismatch, QString::fromLatin1(buf));
            return;
        }
        reset();
        for (std::size_t i = 0; i < protocol::kParamCount; ++i) {
            emit paramValue(static_cast<std::uint16_t>(protocol::kParamTable[i].id),
                            m_params.at(i), m_epoch, -1.0);
        }
        emit stateChanged(LinkState::Connected, QStringLiteral("simulated plant running"));
        m_wall.start();
        m_wallBaseMs = 0;
        m_simBaseUs = m_timeUs;
        m_paused = m_o.startPaused;
        m_timer->start(m_o.freeRun ? 0 : std::max(1, m_o.batchIntervalMs));
    }

    void shutdown() {
        if (m_timer != nullptr) {
            m_timer->stop();
        }
        thread()->quit();
        if (m_inbox != nullptr) {
            m_inbox->sync(); // last access of this object in the worker thread
        }
    }

    void setSpeed(double f) {
        if (!(f > 0.0) || !std::isfinite(f)) {
            return;
        }
        rebase();
        m_o.speed = f;
    }
    void setPaused(bool p) {
        rebase();
        m_paused = p;
    }
    void step(int n) {
        if (!m_paused) {
            return;
        }
        SampleBatch batch;
        for (int i = 0; i < n; ++i) {
            tick(batch);
        }
        deliver(batch);
        rebase();
    }
    void resetPlant(const model::FullState& x) {
        m_plant.setState(x);
        m_held = true;
        m_havePrev = false;
    }
    void setFaults(const FaultInjection& f) {
        m_o.faults = f;
        m_rng.reseed(f.seed ^ 0x5A5A5A5AULL);
    }

    void writeParams(std::uint32_t requestId, const ParamGroupWrite& group) {
        m_pending.push_back(Pending{Pending::Kind::Params, requestId, group, {}, Command::Arm, 0});
    }
    void command(std::uint32_t requestId, Command c, std::uint32_t arg,
                 const ReferenceProgram& program) {
        m_pending.push_back(Pending{Pending::Kind::Command, requestId, {}, program, c, arg});
        if (c == Command::Disarm || m_paused) {
            applyPending(); // STOP acts at once, even while paused
        }
    }
    void refresh() {
        for (std::size_t i = 0; i < protocol::kParamCount; ++i) {
            emit paramValue(static_cast<std::uint16_t>(protocol::kParamTable[i].id),
                            m_params.at(i), m_epoch, -1.0);
        }
    }

signals:
    void stateChanged(rwp::device::LinkState state, const QString& reason);
    void samples(const rwp::device::SampleBatch& batch, const rwp::device::LinkStats& stats);
    void paramValue(std::uint16_t id, float value, std::uint16_t epoch, double t_s);
    void paramWriteDone(std::uint32_t requestId, const rwp::device::ParamWriteResult& r);
    void commandDone(std::uint32_t requestId, const rwp::device::CommandOutcome& o);

private:
    struct Pending {
        enum class Kind : std::uint8_t { Params, Command } kind;
        std::uint32_t requestId;
        ParamGroupWrite group;
        ReferenceProgram program;
        Command command;
        std::uint32_t arg;
    };

    void reset() {
        m_params = protocol::ParamSet{};
        (void)m_params.set(protocol::ParamId::Mode, static_cast<float>(m_o.mode));
        (void)m_params.set(protocol::ParamId::CbfStartDelay, m_o.cbfStartDelay);
        const model::LinearModel lm = model::linearize(model::PlantParams{}); // like the firmware
        m_A = lm.A.cast<float>();
        m_B = lm.B.cast<float>();
        m_A64 = lm.A;
        m_B64 = lm.B;
        buildConfig(m_params, m_cfg);
        m_controller.configure(m_cfg.filter);
        m_plant = sim::VirtualPlant(m_o.plant, m_o.x0, m_o.seed);
        m_plant.pendulumEncoder.model = sim::SensorModel::Exact;
        m_plant.wheelEncoder.model = sim::SensorModel::Exact;
        m_plant.actuator.deadZone = m_o.ideal ? 0.0 : m_o.deadZone;
        m_pendulumCpr = m_o.ideal ? kIdealPendulumCpr : 2048.0;
        m_wheelCpr = m_o.ideal ? kIdealWheelCpr : 237.6;
        m_radPerCountP = kTwoPi / static_cast<float>(m_pendulumCpr);
        m_radPerCountW = kTwoPi / static_cast<float>(m_wheelCpr);
        m_held = true;
        setReferenceProgram(m_o.reference);
        if (m_o.autoArm) {
            m_state = protocol::SupervisorState::Armed;
            m_armedAtUs = 0;
        }
    }

    struct Config {
        control::FilterConfig<float> filter{};
        protocol::ControlMode mode = protocol::ControlMode::LqrOnly;
        std::uint32_t periodUs = 1000;
        std::uint32_t decimation = 1;
        float cbfStartDelay = 0.0f;
        float deadZoneComp = 0.0f;
        float fallenAlpha = 0.5f;
        float overspeed = 300.0f;
    };

    /// Mirrors firmware/app/runtime_config.cpp (ConfigBuilder::build).
    bool buildConfig(const protocol::ParamSet& p, Config& out) {
        using protocol::ParamId;
        const float ts = p.get(ParamId::Ts);
        if (ts != m_cachedTs) {
            const design::DiscreteModel d = design::c2dZoh(m_A64, m_B64, static_cast<double>(ts));
            m_G = d.G.cast<float>();
            m_H = d.H.cast<float>();
            m_cachedTs = ts;
        }
        Config c;
        c.mode = static_cast<protocol::ControlMode>(static_cast<std::uint8_t>(p.get(ParamId::Mode)));
        control::FilterConfig<float>& f = c.filter;
        switch (c.mode) {
        case protocol::ControlMode::LqrOnly:
            f.mode = control::Mode::LqrOnly;
            f.nominal = control::Nominal::Continuous;
            break;
        case protocol::ControlMode::LqrContinuousCbf:
            f.mode = control::Mode::LqrContinuousCbf;
            f.nominal = control::Nominal::Continuous;
            break;
        case protocol::ControlMode::LqrDiscreteCbf:
            f.mode = control::Mode::LqrDiscreteCbf;
            f.nominal = control::Nominal::Discrete;
            break;
        }
        f.cbfEnabled = false;
        f.gamma = p.get(ParamId::Gamma);
        f.c1 = p.get(ParamId::C1);
        f.c2 = p.get(ParamId::C2);
        f.alphaMax = p.get(ParamId::AlphaMax);
        f.gammaD = p.get(ParamId::GammaD);
        f.uMax = p.get(ParamId::UMax);
        f.K << p.get(ParamId::K1), p.get(ParamId::K2), p.get(ParamId::K3);
        f.k1 = p.get(ParamId::KRef);
        f.Kd << p.get(ParamId::Kd1), p.get(ParamId::Kd2), p.get(ParamId::Kd3);
        f.kd1 = p.get(ParamId::KdRef);
        f.A = m_A;
        f.B = m_B;
        f.G = m_G;
        f.H = m_H;
        f.maxIterations = static_cast<int>(p.get(ParamId::QpMaxIterations));
        f.tolerance = p.get(ParamId::QpTolerance);
        if (f.firstInvalidField() != nullptr) {
            return false;
        }
        c.periodUs = periodToUs(c.mode == protocol::ControlMode::LqrDiscreteCbf
                                    ? ts
                                    : p.get(ParamId::ControlPeriod));
        c.decimation = static_cast<std::uint32_t>(p.get(ParamId::TelemetryDecimation));
        c.cbfStartDelay = p.get(ParamId::CbfStartDelay);
        c.deadZoneComp = p.get(ParamId::DeadZoneComp);
        c.fallenAlpha = p.get(ParamId::FallenAlpha);
        c.overspeed = p.get(ParamId::WheelOverspeed);
        out = c;
        return true;
    }

    void setReferenceProgram(const ReferenceProgram& prog) {
        const protocol::ReferenceProgramMsg m = prog.toMessage();
        m_reference = m;
        m_referenceActive = m.pulseCount > 0 || (m.flags & protocol::reference_flag::kPeriodic) != 0;
        m_referenceStartUs = m_timeUs;
    }

    [[nodiscard]] std::uint32_t conditions(float alpha, float alphaDot, float thetaDot) const {
        if (!std::isfinite(alpha) || !std::isfinite(alphaDot) || !std::isfinite(thetaDot)) {
            return protocol::fault::kNonFiniteState;
        }
        std::uint32_t c = 0;
        if (std::fabs(alpha) > m_cfg.fallenAlpha) {
            c |= protocol::fault::kPendulumFallen;
        }
        if (std::fabs(thetaDot) > m_cfg.overspeed) {
            c |= protocol::fault::kWheelOverspeed;
        }
        return c;
    }

    CommandOutcome outcome(const Pending& p, protocol::CommandResult r) const {
        CommandOutcome o;
        o.requestId = p.requestId;
        o.command = p.command;
        o.result = r;
        o.attempts = 1;
        o.faults = m_faults;
        o.state = m_state;
        o.mode = m_cfg.mode;
        o.at_s = static_cast<double>(m_timeUs) * 1e-6;
        o.message = commandResultText(r);
        return o;
    }

    /// Applies queued requests at a tick boundary (like the firmware's mailbox).
    void applyPending() {
        while (!m_pending.empty()) {
            Pending p = std::move(m_pending.front());
            m_pending.pop_front();
            if (p.kind == Pending::Kind::Params) {
                applyParams(p);
            } else {
                applyCommand(p);
            }
        }
    }

    void applyParams(const Pending& p) {
        ParamWriteResult r;
        r.requestId = p.requestId;
        r.attempts = 1;
        protocol::ParamSet proposed = m_params;
        protocol::ParamStatus status = protocol::ParamStatus::Ok;
        int failed = -1;
        if (p.group.isEmpty() || p.group.size() > protocol::kMaxBatchEntries) {
            status = protocol::ParamStatus::BadBatch;
        }
        for (qsizetype i = 0; i < p.group.size() && status == protocol::ParamStatus::Ok; ++i) {
            for (qsizetype j = 0; j < i; ++j) {
                if (p.group[j].id == p.group[i].id) {
                    status = protocol::ParamStatus::BadBatch;
                    failed = static_cast<int>(i);
                }
            }
            if (status != protocol::ParamStatus::Ok) {
                break;
            }
            status = protocol::validateParamWrite(p.group[i].id, p.group[i].value, m_state);
            if (status == protocol::ParamStatus::Ok) {
                status = proposed.set(p.group[i].id, p.group[i].value);
            }
            if (status != protocol::ParamStatus::Ok) {
                failed = static_cast<int>(i);
            }
        }
        Config next;
        if (status == protocol::ParamStatus::Ok && !buildConfig(proposed, next)) {
            status = protocol::ParamStatus::OutOfRange; // a combination the filter rejects
            failed = 0;
        }
        const double t = static_cast<double>(m_timeUs) * 1e-6;
        if (status == protocol::ParamStatus::Ok) {
            m_params = proposed;
            const bool decimationChanged = next.decimation != m_cfg.decimation;
            m_cfg = next;
            const bool cbf = m_controller.config().cbfEnabled;
            m_controller.configure(m_cfg.filter);
            m_controller.setCbfEnabled(cbf);
            if (decimationChanged) {
                m_countdown = 0;
            }
            ++m_epoch;
            r.appliedAt_s = t;
        }
        r.ok = status == protocol::ParamStatus::Ok;
        for (qsizetype i = 0; i < p.group.size(); ++i) {
            ParamResult pr;
            pr.id = p.group[i].id;
            pr.requested = p.group[i].value;
            const protocol::ParamInfo* info = protocol::findParam(pr.id);
            if (info != nullptr) {
                pr.inForce = m_params.get(info->id);
                pr.haveInForce = true;
            }
            if (!r.ok) {
                pr.status = (static_cast<int>(i) == failed) ? status
                                                            : protocol::ParamStatus::BadBatch;
                pr.error = paramStatusText(pr.status, info);
            }
            r.results.push_back(pr);
            if (info != nullptr) {
                emit paramValue(pr.id, pr.inForce, m_epoch, r.ok ? t : -1.0);
            }
        }
        if (r.ok) {
            r.message = QStringLiteral("applied");
        } else {
            const qsizetype fi = failed >= 0 && failed < p.group.size() ? failed : 0;
            const protocol::ParamInfo* info =
                p.group.isEmpty() ? nullptr : protocol::findParam(p.group[fi].id);
            r.message = QStringLiteral("%1: %2")
                            .arg(info != nullptr ? QString::fromLatin1(info->name)
                                                 : QStringLiteral("group"),
                                 paramStatusText(status, info));
        }
        emit paramWriteDone(p.requestId, r);
    }

    void applyCommand(const Pending& p) {
        using protocol::CommandResult;
        using protocol::SupervisorState;
        CommandResult res = CommandResult::Ok;
        const std::uint32_t cond = conditions(m_last.alpha, m_last.alphaDot, m_last.thetaDot);
        switch (p.command) {
        case Command::SetMode: {
            if (p.arg >= protocol::kControlModeCount) {
                res = CommandResult::InvalidArgument;
                break;
            }
            protocol::ParamSet proposed = m_params;
            Config next;
            if (proposed.set(protocol::ParamId::Mode, static_cast<float>(p.arg)) !=
                    protocol::ParamStatus::Ok ||
                !buildConfig(proposed, next)) {
                res = CommandResult::InvalidArgument;
                break;
            }
            if (next.periodUs != m_cfg.periodUs && m_state == SupervisorState::Armed) {
                res = CommandResult::NotAllowedInState; // a period change needs Disarmed
                break;
            }
            m_params = proposed;
            m_cfg = next;
            const bool cbf = m_controller.config().cbfEnabled;
            m_controller.configure(m_cfg.filter);
            m_controller.setCbfEnabled(cbf);
            ++m_epoch;
            emit paramValue(static_cast<std::uint16_t>(protocol::ParamId::Mode),
                            static_cast<float>(p.arg), m_epoch,
                            static_cast<double>(m_timeUs) * 1e-6);
            break;
        }
        case Command::SetReference: {
            const protocol::ReferenceProgramMsg m = p.program.toMessage();
            res = p.program.pulses.size() > protocol::kMaxPulses
                      ? CommandResult::InvalidArgument
                      : protocol::validateReferenceProgram(m);
            if (res == CommandResult::Ok) {
                setReferenceProgram(p.program);
            }
            break;
        }
        case Command::Arm:
            if (m_state == SupervisorState::FaultLatched || (m_faults & kTripping) != 0) {
                res = CommandResult::FaultLatched;
            } else if (cond != 0) {
                res = CommandResult::FaultActive;
            } else if (m_timeUs < kLinkHealthyUs && !m_o.autoArm) {
                res = CommandResult::LinkNotHealthy;
            } else if (m_state != SupervisorState::Armed) {
                m_state = SupervisorState::Armed;
                m_armedAtUs = m_timeUs;
            }
            break;
        case Command::Disarm:
            if (m_state == SupervisorState::Armed) {
                m_state = SupervisorState::Disarmed;
            }
            break;
        case Command::ClearFault:
            if ((cond & p.arg & kTripping) != 0) {
                res = CommandResult::FaultActive;
            } else {
                m_faults &= ~p.arg;
                if ((m_faults & kTripping) == 0 && m_state == SupervisorState::FaultLatched) {
                    m_state = SupervisorState::Disarmed;
                }
                if ((p.arg & protocol::fault::kLoopOverrun) != 0) {
                    m_loopMaxUs = 0;
                }
            }
            break;
        }
        emit commandDone(p.requestId, outcome(p, res));
    }

    /// One control tick; mirrors FirmwareApp::tick().
    void tick(SampleBatch& out) {
        const auto wallStart = std::chrono::steady_clock::now();
        const std::uint32_t interval = m_cfg.periodUs;
        ++m_tick;
        // 1. sensors (encoder counts, backward Euler on the counts)
        const std::int32_t cp = toCounts(m_plant.state()(0), m_pendulumCpr);
        const std::int32_t cw = toCounts(m_plant.state()(2), m_wheelCpr);
        Sample s;
        s.alpha = static_cast<float>(cp) * m_radPerCountP;
        s.theta = static_cast<float>(cw) * m_radPerCountW;
        if (m_havePrev && m_prevInterval > 0U) {
            const float invDt = 1.0e6f / static_cast<float>(m_prevInterval);
            const auto dp = static_cast<std::int32_t>(static_cast<std::uint32_t>(cp) -
                                                      static_cast<std::uint32_t>(m_prevP));
            const auto dw = static_cast<std::int32_t>(static_cast<std::uint32_t>(cw) -
                                                      static_cast<std::uint32_t>(m_prevW));
            s.alphaDot = static_cast<float>(dp) * m_radPerCountP * invDt;
            s.thetaDot = static_cast<float>(dw) * m_radPerCountW * invDt;
        }
        m_prevP = cp;
        m_prevW = cw;
        m_havePrev = true;
        std::uint32_t cond = conditions(s.alpha, s.alphaDot, s.thetaDot);
        m_last = s;
        // 3. requests take effect at this tick
        applyPending();
        cond = conditions(s.alpha, s.alphaDot, s.thetaDot);
        // 4. reference and CBF schedule
        if (m_referenceActive) {
            const float t = static_cast<float>(m_timeUs - m_referenceStartUs) * 1.0e-6f;
            s.alphaRef = protocol::evaluateReference(m_reference, t);
        }
        const bool armed = m_state == protocol::SupervisorState::Armed;
        const bool cbfMode = m_cfg.mode != protocol::ControlMode::LqrOnly;
        const bool cbfOn = cbfMode && (!armed || static_cast<float>(m_timeUs - m_armedAtUs) *
                                                         1.0e-6f >=
                                                     m_cfg.cbfStartDelay);
        if (cbfOn != m_controller.config().cbfEnabled) {
            m_controller.setCbfEnabled(cbfOn);
        }
        // 5. control law
        control::Vec3<float> x;
        x << s.alpha, s.alphaDot, s.thetaDot;
        const control::FilterResult<float> r = m_controller.step(x, s.alphaRef);
        float command = r.u;
        bool badCommand = false;
        if (r.status == control::QpStatus::NonFinite && cond == 0U) {
            badCommand = true;
        }
        command = compensateDeadZone(command, m_cfg.deadZoneComp, m_cfg.filter.uMax);
        // 6. supervisor gate
        if (armed) {
            std::uint32_t latch = cond;
            if (badCommand) {
                latch |= protocol::fault::kNonFiniteCommand;
            }
            if ((latch & kTripping) != 0) {
                m_faults |= latch;
                m_state = protocol::SupervisorState::FaultLatched;
            }
        }
        const float output =
            (m_state == protocol::SupervisorState::Armed && !badCommand) ? command : 0.0f;
        if (output != 0.0f) {
            m_held = false; // the experimenter lets go once the motor drives
        }
        // 7. loop time
        const auto loopNs = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::steady_clock::now() - wallStart)
                                .count();
        const auto loopUs = static_cast<std::uint32_t>(loopNs / 1000);
        m_loopMaxUs = std::max(m_loopMaxUs, loopUs);
        // 8. telemetry
        s.t_s = static_cast<double>(m_timeUs) * 1e-6;
        s.tick = m_tick;
        s.u = output;
        s.uNom = r.uNom;
        s.barrier = r.barrier;
        s.faults = m_faults;
        s.loopTimeUs = static_cast<std::uint16_t>(std::min<std::uint32_t>(loopUs, 0xFFFF));
        s.loopTimeMaxUs = static_cast<std::uint16_t>(std::min<std::uint32_t>(m_loopMaxUs, 0xFFFF));
        s.paramEpoch = m_epoch;
        s.mode = m_cfg.mode;
        s.cbfActive = r.active;
        s.cbfEnabled = cbfOn;
        s.referenceActive = m_referenceActive;
        s.qpIterations = static_cast<std::uint8_t>(std::clamp(r.iterations, 0, 255));
        s.qpStatus = static_cast<protocol::QpStatus>(r.status);
        s.supervisor = m_state;
        if (m_countdown <= 1U) {
            m_countdown = m_cfg.decimation;
            out.push_back(s);
        } else {
            --m_countdown;
        }
        // the plant runs until the next tick with the output held (ZOH)
        m_plant.actuator.uMax = 1.0;
        if (!m_held) {
            const double dt = static_cast<double>(m_cfg.periodUs) * 1e-6;
            const int n = sim::substepsFor(dt, 1e-3);
            (void)m_plant.advance(static_cast<double>(output), dt / n, n);
            applyStop();
        }
        m_prevInterval = m_cfg.periodUs;
        m_timeUs += m_cfg.periodUs;
        (void)interval;
    }

    /// The mechanical stop: a fallen pendulum rests at +-stopAngle.
    void applyStop() {
        model::FullState x = m_plant.state();
        if (m_o.stopAngle > 0.0 && std::fabs(x(0)) > m_o.stopAngle) {
            x(0) = std::copysign(m_o.stopAngle, x(0));
            x(1) = 0.0;
            m_plant.setState(x);
        }
    }

    void rebase() {
        m_simBaseUs = m_timeUs;
        m_wallBaseMs = m_wall.isValid() ? m_wall.elapsed() : 0;
    }

    void onTick() {
        if (m_paused) {
            flushDelayed();
            return;
        }
        SampleBatch batch;
        if (m_o.freeRun) {
            for (int i = 0; i < 50; ++i) {
                tick(batch);
            }
        } else {
            const double wallMs = static_cast<double>(m_wall.elapsed() - m_wallBaseMs);
            const auto targetUs =
                m_simBaseUs + static_cast<std::uint64_t>(wallMs * 1000.0 * m_o.speed);
            int guard = 0;
            while (m_timeUs <= targetUs && guard < 20000) {
                tick(batch);
                ++guard;
            }
            if (guard >= 20000) {
                rebase(); // cannot keep up: drop the backlog of time rather than spiral
            }
        }
        deliver(batch);
    }

    /// Fault injection, statistics, then (maybe delayed) emission.
    void deliver(SampleBatch& batch) {
        const FaultInjection& f = m_o.faults;
        const qint64 now = m_wall.isValid() ? m_wall.elapsed() : 0;
        if (f.stallProbability > 0.0 && now >= m_stallUntilMs && !batch.isEmpty()) {
            const double seconds = static_cast<double>(batch.size() * static_cast<qsizetype>(
                                                                          m_cfg.periodUs)) *
                                   1e-6;
            if (m_rng.uniform01() < f.stallProbability * seconds) {
                m_stallUntilMs = now + f.stallMs;
            }
        }
        SampleBatch kept;
        kept.reserve(batch.size());
        for (const Sample& s : batch) {
            if (now < m_stallUntilMs) {
                ++m_stats.lostBySeqGap;
                continue;
            }
            if (f.dropProbability > 0.0 && m_rng.uniform01() < f.dropProbability) {
                ++m_stats.lostBySeqGap;
                continue;
            }
            if (f.corruptProbability > 0.0 && m_rng.uniform01() < f.corruptProbability) {
                ++m_stats.badFrames;
                continue;
            }
            kept.push_back(s);
        }
        // liveness as a real link would see it
        if (now < m_stallUntilMs) {
            if (now - m_lastDeliveryMs > 250 && !m_lost) {
                m_lost = true;
                emit stateChanged(LinkState::Lost,
                                  QStringLiteral("no valid frame for 250 ms (injected stall)"));
            }
        } else if (!kept.isEmpty()) {
            if (m_lost) {
                m_lost = false;
                ++m_stats.reconnects;
                emit stateChanged(LinkState::Connected, QStringLiteral("simulated link back"));
            }
            m_lastDeliveryMs = now;
        }
        if (kept.isEmpty() && m_delayed.empty()) {
            return;
        }
        m_stats.samples += static_cast<std::uint64_t>(kept.size());
        m_stats.framesReceived += static_cast<std::uint64_t>(kept.size());
        m_rate.push_back({now, static_cast<std::uint64_t>(kept.size())});
        while (!m_rate.empty() && m_rate.front().first < now - 1000) {
            m_rate.pop_front();
        }
        std::uint64_t n = 0;
        for (const auto& e : m_rate) {
            n += e.second;
        }
        const double span = m_o.freeRun ? std::max<double>(1.0, static_cast<double>(
                                                                     now - m_rate.front().first))
                                        : 1000.0;
        m_stats.framesPerSecond = static_cast<double>(n) * 1000.0 / span;
        m_stats.rttMs = 0.0;
        m_stats.rttMaxMs = 0.0;
        if (!kept.isEmpty()) {
            m_stats.loopTimeUs = kept.back().loopTimeUs;
            m_stats.loopTimeMaxUs = kept.back().loopTimeMaxUs;
        }
        m_stats.lastFrameAgeMs = static_cast<double>(now - m_lastDeliveryMs);
        if (f.delayMs > 0) {
            if (!kept.isEmpty()) {
                m_delayed.push_back({now + f.delayMs, kept});
            }
            flushDelayed();
            return;
        }
        flushDelayed();
        if (!kept.isEmpty()) {
            emit samples(kept, m_stats);
        }
    }

    void flushDelayed() {
        const qint64 now = m_wall.isValid() ? m_wall.elapsed() : 0;
        while (!m_delayed.empty() && m_delayed.front().first <= now) {
            emit samples(m_delayed.front().second, m_stats);
            m_delayed.pop_front();
        }
    }

    static constexpr std::uint32_t kTripping =
        protocol::fault::kLinkLost | protocol::fault::kPendulumFallen |
        protocol::fault::kWheelOverspeed | protocol::fault::kNonFiniteState |
        protocol::fault::kNonFiniteCommand;

    SimulatedLinkOptions m_o;
    QTimer* m_timer = nullptr;
    QElapsedTimer m_wall;
    qint64 m_wallBaseMs = 0;
    std::uint64_t m_simBaseUs = 0;
    bool m_paused = false;

    protocol::ParamSet m_params{};
    Config m_cfg{};
    control::SafetyController<float> m_controller{};
    control::Mat3<float> m_A = control::Mat3<float>::Zero();
    control::Vec3<float> m_B = control::Vec3<float>::Zero();
    Eigen::Matrix3d m_A64 = Eigen::Matrix3d::Zero();
    Eigen::Vector3d m_B64 = Eigen::Vector3d::Zero();
    control::Mat3<float> m_G = control::Mat3<float>::Zero();
    control::Vec3<float> m_H = control::Vec3<float>::Zero();
    float m_cachedTs = -1.0f;
    sim::VirtualPlant m_plant{};
    double m_pendulumCpr = 2048.0;
    double m_wheelCpr = 237.6;
    float m_radPerCountP = 0.0f;
    float m_radPerCountW = 0.0f;
    bool m_held = true;
    bool m_havePrev = false;
    std::int32_t m_prevP = 0;
    std::int32_t m_prevW = 0;
    std::uint32_t m_prevInterval = 0;
    Sample m_last{};

    protocol::SupervisorState m_state = protocol::SupervisorState::Disarmed;
    std::uint32_t m_faults = 0;
    std::uint64_t m_armedAtUs = 0;
    std::uint32_t m_tick = 0;
    std::uint64_t m_timeUs = 0;
    std::uint32_t m_countdown = 0;
    std::uint32_t m_loopMaxUs = 0;
    std::uint16_t m_epoch = 0;
    protocol::ReferenceProgramMsg m_reference{};
    bool m_referenceActive = false;
    std::uint64_t m_referenceStartUs = 0;
    std::deque<Pending> m_pending;

    sim::Rng m_rng;
    qint64 m_stallUntilMs = 0;
    qint64 m_lastDeliveryMs = 0;
    bool m_lost = false;
    std::deque<std::pair<qint64, SampleBatch>> m_delayed;
    std::deque<std::pair<qint64, std::uint64_t>> m_rate;
    LinkStats m_stats{};
};

// ---------------------------------------------------------------------------------------------

SimulatedLink::SimulatedLink(const SimulatedLinkOptions& options, QObject* parent)
    : Link(parent), m_options(options), m_paused(options.startPaused) {}

SimulatedLink::~SimulatedLink() { close(); }

QString SimulatedLink::description() const {
    return QStringLiteral("simulated plant (%1%2)")
        .arg(m_options.ideal ? QStringLiteral("ideal") : QStringLiteral("realistic"))
        .arg(m_options.freeRun ? QStringLiteral(", free-running")
                               : QStringLiteral(", %1x").arg(m_options.speed));
}

void SimulatedLink::open() {
    if (m_thread != nullptr) {
        return;
    }
    FirmwareIdentity id;
    id.valid = true;
    id.name = QStringLiteral("rwp-sim");
    const QStringList v = QStringLiteral(RWP_APP_VERSION).split(QLatin1Char('.'));
    id.major = v.value(0).toInt();
    id.minor = v.value(1).toInt();
    id.patch = v.value(2).toInt();
    id.target = protocol::FirmwareTarget::Simulated;
    id.protocolVersion =
        m_options.protocolVersion == 0 ? protocol::kProtocolVersion : m_options.protocolVersion;
    id.paramCount = static_cast<std::uint16_t>(protocol::kParamCount);
    id.schemaHash = protocol::kSchemaHash;
    id.paramHash = protocol::ParamSet{}.hash();

    m_thread = new QThread();
    m_thread->setObjectName(QStringLiteral("rwp-sim"));
    m_toWorker = std::make_unique<TaskQueue>();
    m_toLink = std::make_unique<TaskQueue>();
    m_worker = new SimWorker(m_options);
    m_worker->m_inbox = m_toWorker.get();
    m_worker->moveToThread(m_thread);
    connect(m_thread, &QThread::started, m_worker, &SimWorker::start);
    // Worker signals run these lambdas in the worker thread (direct); they hand the payload over
    // through m_toLink, which drainWorker() runs in this thread (task_queue.hpp).
    TaskQueue* q = m_toLink.get();
    connect(m_worker, &SimWorker::stateChanged, m_worker,
            [this, q](LinkState s, const QString& why) {
                q->post([this, s, why] { onWorkerState(s, why); }, this, "drainWorker");
            }, Qt::DirectConnection);
    connect(m_worker, &SimWorker::samples, m_worker,
            [this, q](const SampleBatch& b, const LinkStats& st) {
                q->post([this, b, st] { onWorkerSamples(b, st); }, this, "drainWorker");
            }, Qt::DirectConnection);
    connect(m_worker, &SimWorker::paramValue, m_worker,
            [this, q](std::uint16_t pid, float value, std::uint16_t e, double t) {
                q->post([this, pid, value, e, t] { onWorkerParam(pid, value, e, t); }, this, "drainWorker");
            }, Qt::DirectConnection);
    connect(m_worker, &SimWorker::paramWriteDone, m_worker,
            [this, q](std::uint32_t rid, const ParamWriteResult& r) {
                q->post([this, rid, r] { onWorkerParamWrite(rid, r); }, this, "drainWorker");
            }, Qt::DirectConnection);
    connect(m_worker, &SimWorker::commandDone, m_worker,
            [this, q](std::uint32_t rid, const CommandOutcome& o) {
                q->post([this, rid, o] { onWorkerCommand(rid, o); }, this, "drainWorker");
            }, Qt::DirectConnection);
    if (id.protocolVersion == protocol::kProtocolVersion) {
        setIdentity(id);
    }
    m_thread->start();
}

void SimulatedLink::close() {
    if (m_thread == nullptr) {
        return;
    }
    SimWorker* w = m_worker;
    m_toWorker->post([w] { w->shutdown(); }, w, "drainInbox");
    if (!m_thread->wait(1000)) {
        qWarning("SimulatedLink: simulation thread did not stop within 1 s");
        m_thread->quit();
        (void)m_thread->wait(1000);
    }
    m_toWorker->sync(); // pairs with the worker's last action (see TaskQueue::sync)
    delete m_worker; // its thread has finished: safe to delete from here
    m_worker = nullptr;
    delete m_thread;
    m_thread = nullptr;
    drainWorker(); // results still in flight (e.g. failed requests) are delivered
    m_toWorker->clear();
    setState(LinkState::Disconnected, QStringLiteral("closed"));
}

std::uint32_t SimulatedLink::writeParams(const ParamGroupWrite& group) {
    const std::uint32_t id = nextRequestId();
    if (m_worker == nullptr) {
        ParamWriteResult r;
        r.requestId = id;
        r.message = QStringLiteral("not connected");
        QMetaObject::invokeMethod(this, [this, id, r] { emit paramWriteFinished(id, r); },
                                  Qt::QueuedConnection);
        return id;
    }
    SimWorker* w = m_worker;
    m_toWorker->post([w, id, group] { w->writeParams(id, group); }, w, "drainInbox");
    return id;
}

void SimulatedLink::refreshParams() {
    if (m_worker != nullptr) {
        SimWorker* w = m_worker;
        m_toWorker->post([w] { w->refresh(); }, w, "drainInbox");
    }
}

namespace {
std::uint32_t simCommand(SimulatedLink* self, SimWorker* w, TaskQueue* q, std::uint32_t id, Command c,
                         std::uint32_t arg, const ReferenceProgram& prog) {
    if (w == nullptr) {
        CommandOutcome o;
        o.requestId = id;
        o.command = c;
        o.result = protocol::CommandResult::NotAllowedInState;
        o.message = QStringLiteral("not connected");
        QMetaObject::invokeMethod(self, [self, id, o] { emit self->commandFinished(id, o); },
                                  Qt::QueuedConnection);
        return id;
    }
    q->post([w, id, c, arg, prog] { w->command(id, c, arg, prog); }, w, "drainInbox");
    return id;
}
} // namespace

std::uint32_t SimulatedLink::setMode(protocol::ControlMode mode) {
    return simCommand(this, m_worker, m_toWorker.get(), nextRequestId(), Command::SetMode,
                      static_cast<std::uint32_t>(mode), {});
}
std::uint32_t SimulatedLink::setReference(const ReferenceProgram& program) {
    return simCommand(this, m_worker, m_toWorker.get(), nextRequestId(), Command::SetReference, 0, program);
}
std::uint32_t SimulatedLink::arm() {
    return simCommand(this, m_worker, m_toWorker.get(), nextRequestId(), Command::Arm, 0, {});
}
std::uint32_t SimulatedLink::disarm() {
    return simCommand(this, m_worker, m_toWorker.get(), nextRequestId(), Command::Disarm, 0, {});
}
std::uint32_t SimulatedLink::clearFault(std::uint32_t mask) {
    return simCommand(this, m_worker, m_toWorker.get(), nextRequestId(), Command::ClearFault, mask, {});
}

void SimulatedLink::setSpeed(double factor) {
    m_options.speed = factor;
    if (m_worker != nullptr) {
        SimWorker* w = m_worker;
        m_toWorker->post([w, factor] { w->setSpeed(factor); }, w, "drainInbox");
    }
}

void SimulatedLink::pause() {
    m_paused = true;
    if (m_worker != nullptr) {
        SimWorker* w = m_worker;
        m_toWorker->post([w] { w->setPaused(true); }, w, "drainInbox");
    }
}

void SimulatedLink::resume() {
    m_paused = false;
    if (m_worker != nullptr) {
        SimWorker* w = m_worker;
        m_toWorker->post([w] { w->setPaused(false); }, w, "drainInbox");
    }
}

void SimulatedLink::step(int ticks) {
    if (m_worker != nullptr && ticks > 0) {
        SimWorker* w = m_worker;
        m_toWorker->post([w, ticks] { w->step(ticks); }, w, "drainInbox");
    }
}

bool SimulatedLink::isPaused() const { return m_paused; }

void SimulatedLink::resetPlant() { resetPlant(m_options.x0); }

void SimulatedLink::resetPlant(const model::FullState& x) {
    if (m_worker != nullptr) {
        SimWorker* w = m_worker;
        m_toWorker->post([w, x] { w->resetPlant(x); }, w, "drainInbox");
    }
}

void SimulatedLink::setFaultInjection(const FaultInjection& f) {
    m_options.faults = f;
    if (m_worker != nullptr) {
        SimWorker* w = m_worker;
        m_toWorker->post([w, f] { w->setFaults(f); }, w, "drainInbox");
    }
}

void SimulatedLink::drainWorker() {
    if (m_toLink) {
        m_toLink->runAll();
    }
}

void SimulatedLink::onWorkerState(LinkState state, const QString& reason) {
    if (m_worker == nullptr) {
        return; // closed meanwhile
    }
    setState(state, reason);
}

void SimulatedLink::onWorkerSamples(const SampleBatch& batch, const LinkStats& stats) {
    if (m_worker == nullptr) {
        return; // closed meanwhile
    }
    setStats(stats);
    if (!batch.isEmpty()) {
        setLastSampleTime(batch.back().t_s);
    }
    emit samplesReady(batch);
}

void SimulatedLink::onWorkerParam(std::uint16_t id, float value, std::uint16_t epoch, double t_s) {
    setParamValue(id, value, epoch, t_s);
}

void SimulatedLink::onWorkerParamWrite(std::uint32_t requestId, const ParamWriteResult& r) {
    emit paramWriteFinished(requestId, r);
}

void SimulatedLink::onWorkerCommand(std::uint32_t requestId, const CommandOutcome& o) {
    emit commandFinished(requestId, o);
}

} // namespace rwp::device

#include "simulated_link.moc"
