/// The armed mode switch (issue 10): continuous CBF (control_period, 1 kHz) <-> discrete CBF
/// (Ts, 50 Hz) while armed and balancing, with the FirmwareApp over the FakeHal driving the
/// virtual rig of the SIL/QEMU images (firmware/rig). The target's timer is modelled both ways a
/// target may follow a period change: the next tick at the new period (SIL, QEMU) or one more
/// tick at the old one first (Teensy's IntervalTimer::update()).
///
/// Asserted across each switch: no fault, the velocity estimate equals the finite difference of
/// the true angle over the interval that really elapsed (no spike from dividing by the wrong
/// period), |alpha| inside alpha_max (well inside fallen_alpha), the barrier of the active mode
/// non-negative, a bounded step in u, and the loop-time bookkeeping restarted for the new period.
/// Run with both estimators: backward Euler on the ideal rig (the estimate is then exactly the
/// difference of the angle over the true interval), and the default Kalman filter on the
/// realistic rig (quantized encoders, dead zone), whose gains follow the period in force: its
/// estimate stays near the true velocity across each switch (the filter restarts at the new
/// period, no transient from gains of the wrong period).

#include "firmware/app/firmware_app.hpp"
#include "firmware/hal/fake_hal.hpp"
#include "firmware/rig/virtual_rig.hpp"

#include "core/protocol/params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <tuple>
#include <vector>

namespace {

using namespace rwp::fw;
namespace proto = rwp::protocol;

constexpr double kTwoPi = 6.283185307179586;

enum class Timer { NextAtNewPeriod, OneMoreAtOldPeriod };

struct Sample {
    proto::TelemetryMsg t;
    double trueAlpha = 0.0;    ///< rig angle at this tick's sensor sample [rad]
    double intervalS = 0.0;    ///< time since the previous tick [s]
    double trueAlphaPrev = 0.0;
    double trueTheta = 0.0, trueThetaPrev = 0.0; ///< wheel angle (relative) [rad]
    double trueAlphaDot = 0.0; ///< rig angular rate at the sample [rad/s]
};

class ModeSwitch : public ::testing::TestWithParam<std::tuple<Timer, bool>> {
protected:
    [[nodiscard]] static Timer timer() { return std::get<0>(GetParam()); }
    [[nodiscard]] static bool kalman() { return std::get<1>(GetParam()); }
    void SetUp() override {
        RigOptions o;
        // backward Euler: high-resolution encoders, so the estimate can be compared tightly;
        // Kalman: the realistic rig the default gains are designed for
        o.ideal = !kalman();
        o.alpha0 = 0.03;
        m_rig = std::make_unique<VirtualRig>(o);
        FirmwareConfig c;
        c.pendulumCountsPerRev = static_cast<float>(m_rig->pendulumCountsPerRev());
        c.wheelCountsPerRev = static_cast<float>(m_rig->wheelCountsPerRev());
        m_app = std::make_unique<FirmwareApp>(m_hal, c);
        m_app->begin();
        m_timerUs = m_app->tickPeriodUs();
        if (!kalman()) {
            proto::ParamSetMsg m;
            m.id = static_cast<std::uint16_t>(proto::ParamId::Estimator);
            m.value = 0.0f;
            ASSERT_TRUE(m_hal.injectMessage(m));
            for (int i = 0; i < 3; ++i) {
                step();
            }
            ASSERT_EQ(m_app->runtimeConfig().estimator, rwp::control::Estimator::BackwardEuler);
        } else {
            ASSERT_EQ(m_app->runtimeConfig().estimator, rwp::control::Estimator::Kalman);
        }
    }

    /// One tick of the target: sample, tick, motor, then hold the duty over the interval the
    /// timer really waits.
    void step() {
        if (m_now - m_lastHb >= 20000U) {
            m_lastHb = m_now;
            proto::HeartbeatMsg hb;
            hb.timeUs = m_now;
            ASSERT_TRUE(m_hal.injectMessage(hb));
        }
        m_hal.nowUs = m_now;
        m_app->poll();
        m_hal.encoders = m_rig->sample();
        const double alpha = m_rig->state()(0);
        const double theta = m_rig->state()(2);
        const double alphaDot = m_rig->state()(1);
        m_app->tick();
        m_app->poll();
        m_rig->setDuty(m_hal.lastDuty);
        m_hal.drainTx([&](const proto::FrameView& f) {
            if (f.id == proto::MsgId::Telemetry) {
                Sample s;
                ASSERT_TRUE(proto::decodePayload(f.payload, f.length, s.t));
                s.trueAlpha = alpha;
                s.trueTheta = theta;
                s.trueAlphaDot = alphaDot;
                s.trueAlphaPrev = m_prevAlpha;
                s.trueThetaPrev = m_prevTheta;
                s.intervalS = m_lastIntervalUs * 1e-6;
                m_samples.push_back(s);
            } else if (f.id == proto::MsgId::CommandAck) {
                proto::CommandAckMsg a;
                ASSERT_TRUE(proto::decodePayload(f.payload, f.length, a));
                m_acks.push_back(a);
            } else if (f.id == proto::MsgId::ParamValue) {
                proto::ParamValueMsg v;
                ASSERT_TRUE(proto::decodePayload(f.payload, f.length, v));
                m_values.push_back(v);
            }
        });
        m_prevAlpha = alpha;
        m_prevTheta = theta;
        // The timer: SIL/QEMU restart at the new period; the Teensy finishes the old one first.
        std::uint32_t interval = m_app->tickPeriodUs();
        if (timer() == Timer::OneMoreAtOldPeriod) {
            interval = m_timerUs;
            m_timerUs = m_app->tickPeriodUs();
        }
        m_rig->advance(interval * 1e-6);
        m_now += interval;
        m_lastIntervalUs = interval;
    }
    void runFor(std::uint32_t us) {
        const std::uint32_t end = m_now + us;
        while (m_now < end) {
            step();
            if (HasFatalFailure()) {
                return;
            }
        }
    }
    proto::CommandAckMsg command(std::uint16_t token, proto::MsgId id, proto::ControlMode mode) {
        bool ok = false;
        if (id == proto::MsgId::Arm) {
            ok = m_hal.injectMessage(proto::ArmMsg{token});
        } else {
            proto::ModeSetMsg m;
            m.token = token;
            m.mode = mode;
            ok = m_hal.injectMessage(m);
        }
        EXPECT_TRUE(ok);
        for (int i = 0; i < 5; ++i) {
            step();
        }
        for (const auto& a : m_acks) {
            if (a.token == token) {
                return a;
            }
        }
        ADD_FAILURE() << "no COMMAND_ACK for token " << token;
        return {};
    }

    /// Checks the samples from index `from` on: the properties of a safe transient.
    void checkTransient(std::size_t from, std::uint32_t switchTick, const char* what) {
        const float alphaMax = m_app->params().get(proto::ParamId::AlphaMax);
        const float fallen = m_app->params().get(proto::ParamId::FallenAlpha);
        float worstDot = 0.0f;
        float worstJump = 0.0f;
        float amax = 0.0f;
        float bmin = 1.0f;
        for (std::size_t i = from; i < m_samples.size(); ++i) {
            const Sample& s = m_samples[i];
            EXPECT_EQ(s.t.faultFlags, 0U) << what << " tick " << s.t.tick;
            EXPECT_EQ(s.t.supervisorState, proto::SupervisorState::Armed) << what;
            amax = std::fmax(amax, std::fabs(s.t.alpha));
            bmin = std::fmin(bmin, s.t.barrier);
            if (kalman()) {
                // Kalman: near the true rate (backward Euler on these encoders: +-3 rad/s noise).
                // The filter restarts at zero velocity on the period change, so right after a
                // switch the error is up to the true |alpha_dot| (~0.6 rad/s here).
                const float err = std::fabs(s.t.alphaDot - static_cast<float>(s.trueAlphaDot));
                worstDot = std::fmax(worstDot, err);
                EXPECT_LT(err, 0.75f) << what << ": alpha_dot estimate off at tick " << s.t.tick
                                     << " (est " << s.t.alphaDot << ", true " << s.trueAlphaDot
                                     << ")";
                if (i > from && s.t.tick >= switchTick && s.t.tick <= switchTick + 3U) {
                    worstJump = std::fmax(worstJump, std::fabs(s.t.u - m_samples[i - 1].t.u));
                }
                continue;
            }
            // velocity estimate = difference of the (quantized) angle over the true interval
            const double cpr = m_rig->pendulumCountsPerRev();
            const double q = kTwoPi / cpr;
            const double trueDot = (std::floor(s.trueAlpha / q) - std::floor(s.trueAlphaPrev / q)) *
                                   q / s.intervalS;
            const float err = std::fabs(s.t.alphaDot - static_cast<float>(trueDot));
            worstDot = std::fmax(worstDot, err);
            EXPECT_LT(err, 1e-3f + 1e-4f * std::fabs(static_cast<float>(trueDot)))
                << what << ": alpha_dot estimate off at tick " << s.t.tick << " (est "
                << s.t.alphaDot << ", true " << trueDot << ", interval " << s.intervalS << " s)";
            const double wq = kTwoPi / m_rig->wheelCountsPerRev();
            const double trueWheel = (std::floor(s.trueTheta / wq) - std::floor(s.trueThetaPrev / wq)) *
                                     wq / s.intervalS;
            EXPECT_LT(std::fabs(s.t.thetaDot - static_cast<float>(trueWheel)),
                      1e-2f + 1e-4f * std::fabs(static_cast<float>(trueWheel)))
                << what << ": theta_dot estimate off at tick " << s.t.tick;
            if (i > from && s.t.tick >= switchTick && s.t.tick <= switchTick + 3U) {
                worstJump = std::fmax(worstJump, std::fabs(s.t.u - m_samples[i - 1].t.u));
            }
        }
        EXPECT_LT(amax, alphaMax) << what;
        EXPECT_LT(amax, 0.25f * fallen) << what;
        EXPECT_GE(bmin, -1e-4f) << what << ": barrier violated";
        // The step across the switch is between two control laws (K, K_d) and two barriers
        // whose admissible sets differ at the state of the switch; in both forms it stays below
        // 0.3 (exponential CBF: ~0.18 at most, the discrete form's onset push is capped).
        EXPECT_LT(worstJump, 0.3f) << what << ": |u| step across the switch";
        std::printf("%s, %s (%s): |alpha| max %.4f rad, min barrier %.5f, max |u| step %.4f, "
                    "max alpha_dot error %.2e rad/s\n",
                    kalman() ? "kalman" : "backward_euler", what,
                    timer() == Timer::NextAtNewPeriod ? "next tick at new period"
                                                              : "one more at old period",
                    static_cast<double>(amax), static_cast<double>(bmin),
                    static_cast<double>(worstJump), static_cast<double>(worstDot));
    }

    FakeHal m_hal;
    std::unique_ptr<VirtualRig> m_rig;
    std::unique_ptr<FirmwareApp> m_app;
    std::uint32_t m_now = 1000;
    std::uint32_t m_lastHb = 0;
    std::uint32_t m_timerUs = 1000;
    std::uint32_t m_lastIntervalUs = 1000;
    double m_prevAlpha = 0.0, m_prevTheta = 0.0;
    std::vector<Sample> m_samples;
    std::vector<proto::CommandAckMsg> m_acks;
    std::vector<proto::ParamValueMsg> m_values;
};

TEST_P(ModeSwitch, ContinuousToDiscreteAndBackWhileArmed) {
    runFor(600000); // healthy link, pendulum held at alpha0 while disarmed
    ASSERT_EQ(command(1, proto::MsgId::ModeSet, proto::ControlMode::LqrContinuousCbf).result,
              proto::CommandResult::Ok);
    ASSERT_EQ(command(2, proto::MsgId::Arm, proto::ControlMode::LqrOnly).result,
              proto::CommandResult::Ok);
    // Keep the pendulum moving: alternating reference pulses of 0.05 rad (alpha_max 0.087).
    proto::ReferenceProgramMsg p;
    p.token = 3;
    p.flags = proto::reference_flag::kPeriodic | proto::reference_flag::kAlternate;
    p.periodicStart = 0.1f;
    p.periodicPeriod = 0.6f;
    p.periodicWidth = 0.3f;
    p.periodicAmplitude = 0.05f;
    ASSERT_TRUE(m_hal.injectMessage(p));
    runFor(1000000); // balance in the continuous mode
    ASSERT_EQ(m_app->supervisorState(), proto::SupervisorState::Armed);
    ASSERT_EQ(m_app->tickPeriodUs(), 1000U);

    for (int round = 0; round < 4; ++round) {
        runFor(static_cast<std::uint32_t>(round) * 157000U); // switch at another phase
        // continuous -> discrete
        std::size_t from = m_samples.size();
        const auto toDiscrete = command(static_cast<std::uint16_t>(10 + round),
                                        proto::MsgId::ModeSet, proto::ControlMode::LqrDiscreteCbf);
        ASSERT_EQ(toDiscrete.result, proto::CommandResult::Ok);
        EXPECT_EQ(toDiscrete.state, proto::SupervisorState::Armed);
        EXPECT_EQ(toDiscrete.mode, proto::ControlMode::LqrDiscreteCbf);
        EXPECT_EQ(m_app->tickPeriodUs(), 20000U);
        runFor(1500000);
        ASSERT_FALSE(HasFatalFailure());
        checkTransient(from == 0 ? 0 : from - 1, toDiscrete.tick, "ccbf -> dcbf");
        // the loop-time maximum restarted with the new period (this host is fast: < 1 period)
        EXPECT_LT(m_app->loopTimeMaxUs(), 20000U);
        EXPECT_EQ(m_samples.back().t.mode, proto::ControlMode::LqrDiscreteCbf);

        // discrete -> continuous
        from = m_samples.size();
        const auto toContinuous = command(static_cast<std::uint16_t>(20 + round),
                                          proto::MsgId::ModeSet,
                                          proto::ControlMode::LqrContinuousCbf);
        ASSERT_EQ(toContinuous.result, proto::CommandResult::Ok);
        EXPECT_EQ(toContinuous.state, proto::SupervisorState::Armed);
        EXPECT_EQ(m_app->tickPeriodUs(), 1000U);
        runFor(1500000);
        ASSERT_FALSE(HasFatalFailure());
        checkTransient(from - 1, toContinuous.tick, "dcbf -> ccbf");
        EXPECT_EQ(m_samples.back().t.mode, proto::ControlMode::LqrContinuousCbf);
    }
    // Telemetry time stamps follow the clock across both period changes.
    for (std::size_t i = 1; i < m_samples.size(); ++i) {
        EXPECT_GT(m_samples[i].t.timeUs, m_samples[i - 1].t.timeUs);
    }
}

TEST_P(ModeSwitch, ReferenceProgramKeepsWallClockTimeAcrossASwitch) {
    runFor(600000);
    ASSERT_EQ(command(1, proto::MsgId::ModeSet, proto::ControlMode::LqrContinuousCbf).result,
              proto::CommandResult::Ok);
    ASSERT_EQ(command(2, proto::MsgId::Arm, proto::ControlMode::LqrOnly).result,
              proto::CommandResult::Ok);
    runFor(1000000);
    proto::ReferenceProgramMsg p;
    p.token = 3;
    p.pulseCount = 1;
    p.pulses[0] = {0.5f, 0.2f, 0.02f}; // on [0.5, 0.7) s
    ASSERT_TRUE(m_hal.injectMessage(p));
    runFor(5000);
    std::uint32_t startTick = 0;
    for (const auto& a : m_acks) {
        if (a.token == 3) {
            startTick = a.tick;
        }
    }
    ASSERT_NE(startTick, 0U);
    std::uint64_t startUs = 0;
    for (const auto& s : m_samples) {
        if (s.t.tick == startTick) {
            startUs = s.t.timeUs;
        }
    }
    ASSERT_NE(startUs, 0U);
    runFor(195000); // ~0.2 s into the program: switch to the discrete mode
    ASSERT_EQ(command(4, proto::MsgId::ModeSet, proto::ControlMode::LqrDiscreteCbf).result,
              proto::CommandResult::Ok);
    runFor(1000000);
    bool sawPulse = false;
    for (const auto& s : m_samples) {
        if (s.t.tick < startTick) {
            continue;
        }
        const double t = static_cast<double>(s.t.timeUs - startUs) * 1e-6;
        const bool inPulse = t >= 0.5 - 1e-9 && t < 0.7 - 1e-9;
        EXPECT_EQ(s.t.alphaRef != 0.0f, inPulse) << "t = " << t << " s, tick " << s.t.tick;
        sawPulse = sawPulse || s.t.alphaRef != 0.0f;
        EXPECT_EQ((s.t.flags & proto::telemetry_flag::kReferenceActive) != 0U, t < 0.7 - 1e-9)
            << "t = " << t;
    }
    EXPECT_TRUE(sawPulse);
    EXPECT_EQ(m_app->faults(), 0U);
}

INSTANTIATE_TEST_SUITE_P(Timers, ModeSwitch,
                         ::testing::Combine(::testing::Values(Timer::NextAtNewPeriod,
                                                              Timer::OneMoreAtOldPeriod),
                                            ::testing::Bool()),
                         [](const ::testing::TestParamInfo<std::tuple<Timer, bool>>& i) {
                             return std::string(std::get<0>(i.param) == Timer::NextAtNewPeriod
                                                    ? "NewPeriodFirst"
                                                    : "OldPeriodFirst") +
                                    (std::get<1>(i.param) ? "Kalman" : "BackwardEuler");
                         });

} // namespace
