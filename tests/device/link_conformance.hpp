#pragma once
// The Link conformance suite: what every firmware-backed link must do, whatever is behind it
// (the in-process simulated board, rwp-fw-sil over its PTY, rwp-fw-qemu over its PTY). A
// target type provides: start() the firmware, makeLink(), the expected identity target, and,
// where it can, breakLink()/restoreLink() (silence the line) and corrupt() (bytes in the pipe).
// Instantiated in test_conformance.cpp (simulated, SIL) and test_conformance_qemu.cpp (qemu).
#include "core/protocol/version.hpp"
#include "device/links/simulated_link.hpp"
#include "serial_test_common.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <memory>

namespace rwp::test {

namespace proto = rwp::protocol;

/// The simulated board in this process, paced to real time.
struct SimulatedTarget {
    static constexpr proto::FirmwareTarget kTarget = proto::FirmwareTarget::Simulated;
    static constexpr int kStopLatencyMs = 60;
    bool start(QString* /*why*/) { return true; }
    std::unique_ptr<links::Link> makeLink() {
        links::SimulatedLinkOptions o;
        o.applyScenario = false; // a fresh board, like a process just started
        o.autoArm = false;
        auto link = std::make_unique<links::SimulatedLink>(o);
        m_link = link.get();
        return link;
    }
    bool breakLink() {
        links::FaultInjection f;
        f.stallProbability = 1e6; // certain at the next frame
        f.stallMs = 600;
        m_link->setFaultInjection(f);
        return true;
    }
    void restoreLink() { m_link->setFaultInjection({}); }
    bool corrupt(double probability, std::uint64_t seed) {
        links::FaultInjection f;
        f.corruptProbability = probability;
        f.seed = seed;
        m_link->setFaultInjection(f);
        return true;
    }
    links::SimulatedLink* m_link = nullptr;
};

/// A firmware process over its PTY (SIL or QEMU).
template <typename Self> struct ProcessTarget {
    bool start(QString* why) {
        if (!m_fw.exists()) {
            *why = QStringLiteral("firmware binary not built: %1").arg(Self::binary());
            return false;
        }
        if (!m_fw.start(Self::args(), Self::kStartTimeoutMs)) {
            *why = m_fw.error();
            return false;
        }
        return true;
    }
    /// Lenient host timeouts: the contract is checked, not the timeouts (a loaded or
    /// sanitized host can be late by more than the 250 ms default).
    std::unique_ptr<links::Link> makeLink() {
        links::SerialLinkOptions o;
        o.livenessTimeoutMs = 1500;
        o.requestTimeoutMs = 1500;
        return std::make_unique<links::SerialLink>(m_fw.path(), o);
    }
    bool corrupt(double /*probability*/, std::uint64_t /*seed*/) { return false; }
    FirmwareProcess m_fw{binaryPath(Self::binary())};
};

struct SilTarget : ProcessTarget<SilTarget> {
    static constexpr proto::FirmwareTarget kTarget = proto::FirmwareTarget::HostSil;
    static constexpr int kStopLatencyMs = 60;
    static constexpr int kStartTimeoutMs = 10000;
    static const char* binary() { return "rwp-fw-sil"; }
    static QStringList args() { return {QStringLiteral("--quiet"), QStringLiteral("--ideal")}; }
    /// The firmware process stops (SIGSTOP): the line goes silent, the port stays.
    bool breakLink() {
        m_fw.process().signal(SIGSTOP);
        return true;
    }
    void restoreLink() { m_fw.process().signal(SIGCONT); }
};

struct QemuTarget : ProcessTarget<QemuTarget> {
    static constexpr proto::FirmwareTarget kTarget = proto::FirmwareTarget::QemuMps2;
    static constexpr int kStopLatencyMs = 150;
    static constexpr int kStartTimeoutMs = 30000;
    static const char* binary() { return "rwp-fw-qemu"; }
    static QStringList args() { return {}; }
    /// The emulator runs in a child of the launcher: no way to silence it from here.
    bool breakLink() { return false; }
    void restoreLink() {}
};

struct TargetName {
    template <typename T> static std::string GetName(int /*i*/) {
        if (std::is_same_v<T, SimulatedTarget>) {
            return "SimulatedLink";
        }
        if (std::is_same_v<T, SilTarget>) {
            return "SerialLinkSil";
        }
        return "SerialLinkQemu";
    }
};

template <typename T> class LinkConformance : public ::testing::Test {
protected:
    void SetUp() override {
        QString why;
        if (!m_target.start(&why)) {
            GTEST_SKIP() << why.toStdString();
        }
        m_link = m_target.makeLink();
        m_probe = std::make_unique<LinkProbe>(*m_link);
        m_link->open();
        ASSERT_TRUE(waitUntil([&] { return m_link->state() == links::LinkState::Connected; }, 15000))
            << m_link->stateReason().toStdString();
    }
    void TearDown() override {
        if (m_link) {
            m_link->close();
        }
    }
    links::Link& link() { return *m_link; }
    LinkProbe& probe() { return *m_probe; }
    /// Mode and ARM (retried until the firmware's healthy-link rule allows it).
    void armIn(proto::ControlMode mode) {
        const links::CommandOutcome m = probe().waitCommand(link().setMode(mode), 10000);
        ASSERT_TRUE(m.ok()) << m.message.toStdString();
        const links::CommandOutcome a = probe().armWhenHealthy(link(), 10000);
        ASSERT_TRUE(a.ok()) << a.message.toStdString();
        ASSERT_EQ(a.state, proto::SupervisorState::Armed);
    }
    /// Waits for a sample newer than those seen so far that satisfies pred.
    bool waitSample(const std::function<bool(const recording::Sample&)>& pred, int ms,
                    std::size_t from = 0) {
        return waitUntil([&] {
            for (std::size_t i = from; i < probe().samples.size(); ++i) {
                if (pred(probe().samples[i])) {
                    return true;
                }
            }
            return false;
        }, ms);
    }

    T m_target;
    std::unique_ptr<links::Link> m_link;
    std::unique_ptr<LinkProbe> m_probe;
};

TYPED_TEST_SUITE_P(LinkConformance);

TYPED_TEST_P(LinkConformance, HandshakeAndIdentity) {
    const links::FirmwareIdentity id = this->link().identity();
    EXPECT_TRUE(id.valid);
    EXPECT_EQ(id.target, TypeParam::kTarget);
    EXPECT_EQ(id.protocolVersion, proto::kProtocolVersion);
    EXPECT_EQ(id.schemaHash, proto::kSchemaHash);
    EXPECT_EQ(id.paramCount, proto::kParamCount);
    EXPECT_FALSE(id.name.isEmpty());
    // telemetry streams, stamped by the board's clock, one tick after another
    ASSERT_TRUE(waitUntil([&] { return this->probe().samples.size() > 200; }, 5000));
    const auto& s = this->probe().samples;
    for (std::size_t i = 1; i < s.size(); ++i) {
        ASSERT_GT(s[i].t_s, s[i - 1].t_s);
        ASSERT_GT(s[i].tick, s[i - 1].tick);
    }
    EXPECT_EQ(s.back().supervisor, proto::SupervisorState::Disarmed) << "boots disarmed";
    EXPECT_EQ(s.back().u, 0.0f);
}

TYPED_TEST_P(LinkConformance, EveryParameterIsReadBack) {
    ASSERT_TRUE(waitUntil([&] { return this->link().paramValues().complete(); }, 5000));
    for (const proto::ParamInfo& p : proto::kParamTable) {
        EXPECT_EQ(this->link().paramValues().value(p.id).value_or(-1e9f), p.defaultValue) << p.name;
    }
    for (const proto::ParamInfo& p : proto::kParamTable) {
        const float v = otherValue(p);
        // The default Kalman estimator has gains for 1 ms and 20 ms only (docs/firmware.md): any
        // other control period goes with backward Euler (or a host gain set) in the same batch.
        const bool period = p.id == proto::ParamId::ControlPeriod;
        links::ParamGroupWrite write{{pid(p.id), v}};
        links::ParamGroupWrite restore{{pid(p.id), p.defaultValue}};
        if (period) {
            write.prepend({pid(proto::ParamId::Estimator), 0.0f});
            restore.append({pid(proto::ParamId::Estimator),
                            proto::findParam(proto::ParamId::Estimator)->defaultValue});
        }
        const links::ParamWriteResult r = this->probe().waitWrite(this->link().writeParams(write), 10000);
        EXPECT_TRUE(r.ok) << p.name << "=" << v << ": " << r.message.toStdString();
        ASSERT_EQ(r.results.size(), write.size());
        const auto& mine = r.results[write.size() - 1];
        EXPECT_TRUE(mine.haveInForce) << p.name;
        EXPECT_EQ(mine.inForce, v) << p.name;
        EXPECT_EQ(this->link().paramValues().value(p.id).value_or(-1e9f), v) << p.name;
        const links::ParamWriteResult back = this->probe().waitWrite(this->link().writeParams(restore), 10000);
        EXPECT_TRUE(back.ok) << p.name << ": " << back.message.toStdString();
    }
}

TYPED_TEST_P(LinkConformance, RefusalsComeBackWithReasonsAndChangeNothing) {
    links::Link& link = this->link();
    LinkProbe& probe = this->probe();
    links::ParamWriteResult r = probe.waitWrite(link.writeParams({{pid(proto::ParamId::Gamma), -5.0f}}), 10000);
    EXPECT_FALSE(r.ok);
    EXPECT_FALSE(r.timedOut);
    EXPECT_EQ(r.results.value(0).status, proto::ParamStatus::OutOfRange);
    EXPECT_TRUE(r.results.value(0).error.contains(QStringLiteral("out of range")))
        << r.results.value(0).error.toStdString();
    EXPECT_EQ(r.results.value(0).inForce, proto::kParamTable[static_cast<std::size_t>(
                                              proto::paramIndex(pid(proto::ParamId::Gamma)))]
                                              .defaultValue);
    r = probe.waitWrite(link.writeParams({{pid(proto::ParamId::C2), std::nanf("")}}), 10000);
    EXPECT_EQ(r.results.value(0).status, proto::ParamStatus::NonFinite);
    r = probe.waitWrite(link.writeParams({{4242, 1.0f}}), 10000);
    EXPECT_EQ(r.results.value(0).status, proto::ParamStatus::UnknownId);
    r = probe.waitWrite(link.writeParams({{pid(proto::ParamId::TelemetryDecimation), 2.5f}}), 10000);
    EXPECT_EQ(r.results.value(0).status, proto::ParamStatus::NotIntegral);
    // a group is all-or-nothing: the good member is not applied with a refused one
    r = probe.waitWrite(link.writeParams({{pid(proto::ParamId::Gamma), 30.0f},
                                          {pid(proto::ParamId::AlphaMax), 9.0f}}), 10000);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.results.value(1).status, proto::ParamStatus::OutOfRange);
    EXPECT_EQ(r.results.value(0).status, proto::ParamStatus::BadBatch);
    EXPECT_NE(r.results.value(0).inForce, 30.0f);
    EXPECT_TRUE(r.message.contains(QStringLiteral("alpha_max"))) << r.message.toStdString();
    // a parameter that needs the board disarmed is refused while armed
    this->armIn(proto::ControlMode::LqrOnly);
    r = probe.waitWrite(link.writeParams({{pid(proto::ParamId::ControlPeriod), 0.002f}}), 10000);
    EXPECT_EQ(r.results.value(0).status, proto::ParamStatus::NotAllowedInState);
    EXPECT_EQ(r.results.value(0).inForce, 0.001f);
    EXPECT_TRUE(probe.waitCommand(link.disarm()).ok());
}

TYPED_TEST_P(LinkConformance, ArmRules) {
    links::Link& link = this->link();
    LinkProbe& probe = this->probe();
    // the pendulum rests at alpha0 = 0.069 rad: a fallen limit of 0.05 rad is a present fault
    links::ParamWriteResult r = probe.waitWrite(link.writeParams({{pid(proto::ParamId::FallenAlpha), 0.05f}}), 10000);
    ASSERT_TRUE(r.ok) << r.message.toStdString();
    // past the healthy-link time, so the refusal is about the fault
    links::CommandOutcome a = probe.armWhenHealthy(link, 10000);
    EXPECT_EQ(a.result, proto::CommandResult::FaultActive) << a.message.toStdString();
    EXPECT_FALSE(a.message.isEmpty());
    EXPECT_EQ(a.state, proto::SupervisorState::Disarmed);
    r = probe.waitWrite(link.writeParams({{pid(proto::ParamId::FallenAlpha), 0.5f}}), 10000);
    ASSERT_TRUE(r.ok);
    a = probe.armWhenHealthy(link, 10000);
    EXPECT_TRUE(a.ok()) << a.message.toStdString();
    EXPECT_EQ(a.state, proto::SupervisorState::Armed);
    // arming an armed board is fine; DISARM always is
    EXPECT_TRUE(probe.waitCommand(link.arm(), 10000).ok());
    a = probe.waitCommand(link.disarm(), 10000);
    EXPECT_TRUE(a.ok());
    EXPECT_EQ(a.state, proto::SupervisorState::Disarmed);
}

TYPED_TEST_P(LinkConformance, StopActsWithinALatencyBound) {
    this->armIn(proto::ControlMode::LqrContinuousCbf);
    ASSERT_TRUE(this->waitSample([](const recording::Sample& s) {
        return s.supervisor == proto::SupervisorState::Armed;
    }, 3000));
    spin(300);
    const std::size_t from = this->probe().samples.size();
    QElapsedTimer clock;
    clock.start();
    const std::uint32_t id = this->link().disarm();
    ASSERT_TRUE(this->waitSample([](const recording::Sample& s) {
        return s.supervisor == proto::SupervisorState::Disarmed;
    }, 2000, from));
    const qint64 latency = clock.elapsed();
    EXPECT_LT(latency, TypeParam::kStopLatencyMs) << "STOP to the first disarmed sample [ms]";
    std::printf("[ STOP ] %s: first disarmed sample after %lld ms\n",
                ::testing::UnitTest::GetInstance()->current_test_info()->type_param(),
                static_cast<long long>(latency));
    const links::CommandOutcome o = this->probe().waitCommand(id);
    EXPECT_TRUE(o.ok());
    spin(100);
    bool disarmed = false;
    for (std::size_t i = from; i < this->probe().samples.size(); ++i) {
        const recording::Sample& s = this->probe().samples[i];
        disarmed = disarmed || s.supervisor == proto::SupervisorState::Disarmed;
        if (disarmed) {
            EXPECT_EQ(s.supervisor, proto::SupervisorState::Disarmed) << "stays disarmed";
            EXPECT_EQ(s.u, 0.0f) << "output exactly 0 once disarmed";
        }
    }
}

TYPED_TEST_P(LinkConformance, ModeSwitchChangesThePeriodWhileArmed) {
    links::Link& link = this->link();
    LinkProbe& probe = this->probe();
    this->armIn(proto::ControlMode::LqrContinuousCbf);
    spin(300);
    const float ts = link.paramValues().value(proto::ParamId::Ts).value_or(0.0f);
    ASSERT_GT(ts, 0.001f);
    // continuous 1 kHz -> discrete Ts, armed: one MODE_SET, applied at a tick
    links::CommandOutcome o = probe.waitCommand(link.setMode(proto::ControlMode::LqrDiscreteCbf), 10000);
    ASSERT_TRUE(o.ok()) << o.message.toStdString();
    EXPECT_EQ(o.state, proto::SupervisorState::Armed);
    EXPECT_EQ(o.mode, proto::ControlMode::LqrDiscreteCbf);
    spin(600);
    o = probe.waitCommand(link.setMode(proto::ControlMode::LqrContinuousCbf), 10000);
    ASSERT_TRUE(o.ok()) << o.message.toStdString();
    EXPECT_EQ(o.state, proto::SupervisorState::Armed);
    const std::uint32_t back = o.tick;
    ASSERT_TRUE(waitUntil([&] {
        return !probe.samples.empty() && probe.samples.back().tick > back + 300;
    }, 10000));
    const auto& s = probe.samples;
    // the tick spacing in board time: exact on the simulated boards, with some jitter in QEMU
    // (its clock follows the host's: on a loaded host a late timer is caught up with a short
    // interval after a long one); every interval within one period (QEMU: all but 2 %, each
    // one counted), the mean within 2 %
    constexpr bool kHostClock = TypeParam::kTarget == proto::FirmwareTarget::QemuMps2;
    std::size_t offPeriod = 0;
    std::size_t intervals = 0;
    auto spacing = [&](double dt, double expected, double tol, const char* what) {
        ++intervals;
        if (std::fabs(dt - expected) > tol) {
            ++offPeriod;
            if (!kHostClock) {
                ADD_FAILURE() << what << ": interval " << dt << " s, expected " << expected;
            }
        }
    };
    std::size_t discrete = 0;
    std::size_t continuousAfter = 0;
    double discreteDt = 0.0;
    double discreteTicks = 0.0;
    double continuousDt = 0.0;
    double continuousTicks = 0.0;
    bool seenDiscrete = false;
    for (std::size_t i = 1; i < s.size(); ++i) {
        if (s[i - 1].supervisor != proto::SupervisorState::Armed) {
            continue;
        }
        EXPECT_EQ(s[i].supervisor, proto::SupervisorState::Armed) << "armed across the switches, tick " << s[i].tick;
        EXPECT_EQ(s[i].faults & ~proto::fault::kLoopOverrun, 0u) << "tick " << s[i].tick;
        EXPECT_LT(std::fabs(s[i].alpha), 0.2f);
        const double dt = s[i].t_s - s[i - 1].t_s;
        const auto dticks = static_cast<double>(s[i].tick - s[i - 1].tick);
        if (s[i].mode == proto::ControlMode::LqrDiscreteCbf && s[i - 1].mode == s[i].mode) {
            seenDiscrete = true;
            ++discrete;
            discreteDt += dt;
            discreteTicks += dticks;
            spacing(dt, static_cast<double>(ts) * dticks, 0.95 * static_cast<double>(ts),
                    "the tick is Ts in the discrete mode");
        } else if (seenDiscrete && s[i].mode == proto::ControlMode::LqrContinuousCbf &&
                   s[i - 1].mode == s[i].mode) {
            ++continuousAfter;
            continuousDt += dt;
            continuousTicks += dticks;
            spacing(dt, 0.001 * dticks, 0.00095, "the tick is 1 ms in the continuous mode");
        }
    }
    EXPECT_LE(static_cast<double>(offPeriod), 0.02 * static_cast<double>(intervals))
        << offPeriod << " of " << intervals << " intervals off their period";
    ASSERT_GT(discreteTicks, 0.0);
    ASSERT_GT(continuousTicks, 0.0);
    EXPECT_NEAR(discreteDt / discreteTicks, static_cast<double>(ts), 0.02 * static_cast<double>(ts));
    EXPECT_NEAR(continuousDt / continuousTicks, 0.001, 0.00002);
    EXPECT_GT(discrete, 10u);
    EXPECT_GT(continuousAfter, 100u);
}

TYPED_TEST_P(LinkConformance, FaultsLatchZeroTheOutputAndNeedAClear) {
    links::Link& link = this->link();
    LinkProbe& probe = this->probe();
    this->armIn(proto::ControlMode::LqrOnly);
    const std::size_t from = probe.samples.size();
    // |alpha| is still about 0.069 rad right after arming: a 0.05 rad limit trips at once
    ASSERT_TRUE(probe.waitWrite(link.writeParams({{pid(proto::ParamId::FallenAlpha), 0.05f}}), 10000).ok);
    ASSERT_TRUE(this->waitSample([](const recording::Sample& x) {
        return x.supervisor == proto::SupervisorState::FaultLatched;
    }, 3000, from));
    spin(100);
    const recording::Sample& last = probe.samples.back();
    EXPECT_EQ(last.supervisor, proto::SupervisorState::FaultLatched);
    EXPECT_NE(last.faults & proto::fault::kPendulumFallen, 0u);
    EXPECT_EQ(last.u, 0.0f) << "output exactly 0 when a fault is latched";
    links::CommandOutcome a = probe.waitCommand(link.arm(), 10000);
    EXPECT_EQ(a.result, proto::CommandResult::FaultLatched);
    EXPECT_NE(a.faults & proto::fault::kPendulumFallen, 0u);
    // a lax limit again, then the clear decides on the present condition
    ASSERT_TRUE(probe.waitWrite(link.writeParams({{pid(proto::ParamId::FallenAlpha), 1.5f}}), 10000).ok);
    const links::CommandOutcome c = probe.waitCommand(link.clearFault(), 10000);
    if (c.ok()) {
        EXPECT_EQ(c.state, proto::SupervisorState::Disarmed);
        EXPECT_EQ(c.faults & proto::fault::kPendulumFallen, 0u);
    } else {
        EXPECT_EQ(c.result, proto::CommandResult::FaultActive) << c.message.toStdString();
    }
}

TYPED_TEST_P(LinkConformance, LinkLossIsSeenAndTheLinkComesBack) {
    if (!this->m_target.breakLink()) {
        GTEST_SKIP() << "this target's line cannot be silenced from the test";
    }
    links::Link& link = this->link();
    ASSERT_TRUE(waitUntil([&] { return link.state() == links::LinkState::Lost; }, 3000))
        << link.stateReason().toStdString();
    const std::uint32_t lastTick = this->probe().samples.empty() ? 0 : this->probe().samples.back().tick;
    const std::size_t from = this->probe().samples.size();
    spin(200);
    this->m_target.restoreLink();
    ASSERT_TRUE(waitUntil([&] { return link.state() == links::LinkState::Connected; }, 5000))
        << link.stateReason().toStdString();
    ASSERT_TRUE(waitUntil([&] { return this->probe().samples.size() > from + 50; }, 3000));
    EXPECT_GT(this->probe().samples[from].tick, lastTick) << "the same board goes on";
    spin(600); // stats are published a few times a second
    EXPECT_GE(link.stats().reconnects, 1u);
    // requests work again
    EXPECT_TRUE(this->probe().waitWrite(link.writeParams({{pid(proto::ParamId::Gamma), 20.0f}}), 10000).ok);
}

TYPED_TEST_P(LinkConformance, CorruptedBytesInThePipeAreBadFrames) {
    if (!this->m_target.corrupt(0.1, 11)) {
        GTEST_SKIP() << "no in-process pipe on this target (covered by tests/protocol)";
    }
    links::Link& link = this->link();
    spin(400);
    const links::LinkStats before = link.stats();
    spin(1500);
    const links::LinkStats after = link.stats();
    // 10 % of about 1500 frames: each one reaches the decoder and is rejected by its CRC/COBS
    EXPECT_GT(after.badFrames - before.badFrames, 60u);
    EXPECT_LT(after.badFrames - before.badFrames, 300u);
    EXPECT_EQ(link.state(), links::LinkState::Connected);
    this->m_target.corrupt(0.0, 11);
    // nothing corrupt is delivered: every sample is a plausible tick of the board
    for (const recording::Sample& s : this->probe().samples) {
        ASSERT_EQ(s.supervisor, proto::SupervisorState::Disarmed);
        ASSERT_TRUE(std::isfinite(s.alpha));
    }
}

REGISTER_TYPED_TEST_SUITE_P(LinkConformance, HandshakeAndIdentity, EveryParameterIsReadBack,
                            RefusalsComeBackWithReasonsAndChangeNothing, ArmRules,
                            StopActsWithinALatencyBound, ModeSwitchChangesThePeriodWhileArmed,
                            FaultsLatchZeroTheOutputAndNeedAClear,
                            LinkLossIsSeenAndTheLinkComesBack,
                            CorruptedBytesInThePipeAreBadFrames);

} // namespace rwp::test
