/// Issue 11: the firmware with its default parameters balances the realistic rig (quantized
/// encoders of 2048 and 237.6 counts/rev, actuator dead zone 0.13) without chatter, in each of
/// the three modes; the same with the paper's backward-Euler velocities does not (so these
/// assertions can fail). FirmwareApp over the FakeHal driving the virtual rig of the SIL and
/// QEMU images (firmware/rig/virtual_rig.hpp), the timer at the period in force.
///
/// Per mode: arm from the held initial angle, then alternating reference pulses of 0.1 rad
/// (beyond alpha_max = 0.087 rad, so both barriers must act). Between pulses (from 2.5 s after a
/// pulse ends, the overshoot and the slow wheel-speed mode, to the next pulse) the true angle stays within +-5 mrad of the reference and
/// |u| < 0.3; in the CBF modes the true |alpha| stays inside alpha_max throughout.

#include "firmware/app/firmware_app.hpp"
#include "firmware/hal/fake_hal.hpp"
#include "firmware/rig/virtual_rig.hpp"

#include "core/protocol/params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

namespace {

using namespace rwp::fw;
namespace proto = rwp::protocol;

struct Figures {
    double maxAlphaDevBetween = 0.0; ///< max |alpha - ref| between pulses [rad]
    double maxAbsUBetween = 0.0;     ///< max |u| between pulses [duty]
    double meanAbsDuBetween = 0.0;   ///< mean |u_k - u_{k-1}| between pulses [duty]
    double maxAbsAlpha = 0.0;        ///< max true |alpha| after arming [rad]
    bool armedThroughout = true;
};

constexpr double kPulseStart = 1.0, kPulsePeriod = 6.0, kPulseWidth = 1.0, kAmplitude = 0.1;
constexpr double kSettleS = 2.5; ///< after a pulse: the overshoot and the slow wheel mode
constexpr double kRunS = 19.0;

class Balance {
public:
    explicit Balance(proto::ControlMode mode, bool kalman) {
        RigOptions o; // realistic: quantized encoders, dead zone
        m_rig = std::make_unique<VirtualRig>(o);
        m_app = std::make_unique<FirmwareApp>(m_hal, FirmwareConfig{});
        m_app->begin();
        run(0.6); // healthy link
        if (!kalman) {
            setParam(proto::ParamId::Estimator, 0.0f);
        }
        proto::ModeSetMsg m;
        m.token = 2;
        m.mode = mode;
        EXPECT_TRUE(m_hal.injectMessage(m));
        run(0.05);
        EXPECT_TRUE(m_hal.injectMessage(proto::ArmMsg{3}));
        run(0.05);
        EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::Armed);
        run(2.0); // the initial transient from alpha0
        proto::ReferenceProgramMsg p;
        p.token = 4;
        p.flags = proto::reference_flag::kPeriodic | proto::reference_flag::kAlternate;
        p.periodicStart = static_cast<float>(kPulseStart);
        p.periodicPeriod = static_cast<float>(kPulsePeriod);
        p.periodicWidth = static_cast<float>(kPulseWidth);
        p.periodicAmplitude = static_cast<float>(kAmplitude);
        EXPECT_TRUE(m_hal.injectMessage(p));
        m_measure = true;
        m_t0 = m_t;
        run(kRunS);
        f.meanAbsDuBetween = m_nDu > 0 ? m_sumDu / static_cast<double>(m_nDu) : 0.0;
    }
    Figures f;

private:
    void setParam(proto::ParamId id, float v) {
        proto::ParamSetMsg m;
        m.id = static_cast<std::uint16_t>(id);
        m.value = v;
        m.token = 1;
        EXPECT_TRUE(m_hal.injectMessage(m));
        run(0.01);
    }
    void run(double seconds) {
        const double end = m_t + seconds;
        while (m_t < end) {
            step();
        }
    }
    void step() {
        if (m_now - m_lastHb >= 20000U) {
            m_lastHb = m_now;
            proto::HeartbeatMsg hb;
            hb.timeUs = m_now;
            EXPECT_TRUE(m_hal.injectMessage(hb));
        }
        m_hal.nowUs = m_now;
        m_app->poll();
        m_hal.encoders = m_rig->sample();
        const double alpha = m_rig->state()(0);
        m_app->tick();
        m_app->poll();
        m_hal.discardTx();
        const double u = m_hal.lastDuty;
        m_rig->setDuty(m_hal.lastDuty);
        if (m_measure) {
            const double tr = m_t - m_t0; // time since the program was sent (+- one tick)
            const double ref = m_app->lastStep().alphaRef;
            f.maxAbsAlpha = std::fmax(f.maxAbsAlpha, std::fabs(alpha));
            f.armedThroughout = f.armedThroughout &&
                                m_app->supervisorState() == proto::SupervisorState::Armed;
            const double phase = std::fmod(tr - kPulseStart + kPulsePeriod, kPulsePeriod);
            const bool between = tr > kPulseStart + kPulseWidth && phase > kPulseWidth + kSettleS &&
                                 phase < kPulsePeriod - 0.05;
            if (std::getenv("RWP_BALANCE_TRACE") != nullptr && (m_trace++ % 50) == 0) {
                std::printf("t %.3f ref %.3f alpha %.4f est %.4f u %.3f\n", tr, ref, alpha,
                            static_cast<double>(m_app->lastStep().alpha), u);
            }
            if (between) {
                f.maxAlphaDevBetween = std::fmax(f.maxAlphaDevBetween, std::fabs(alpha - ref));
                f.maxAbsUBetween = std::fmax(f.maxAbsUBetween, std::fabs(u));
                m_sumDu += std::fabs(u - m_prevU);
                ++m_nDu;
            }
        }
        m_prevU = u;
        const std::uint32_t interval = m_app->tickPeriodUs();
        m_rig->advance(interval * 1e-6);
        m_now += interval;
        m_t += interval * 1e-6;
    }

    FakeHal m_hal;
    std::unique_ptr<VirtualRig> m_rig;
    std::unique_ptr<FirmwareApp> m_app;
    std::uint32_t m_now = 1000;
    std::uint32_t m_lastHb = 0;
    double m_t = 0.0, m_t0 = 0.0;
    bool m_measure = false;
    double m_prevU = 0.0, m_sumDu = 0.0;
    long m_nDu = 0;
    unsigned m_trace = 0;
};

const char* name(proto::ControlMode m) {
    return m == proto::ControlMode::LqrOnly            ? "lqr"
           : m == proto::ControlMode::LqrContinuousCbf ? "lqr+ccbf"
                                                       : "lqr+dcbf";
}

void print(const char* est, proto::ControlMode m, const Figures& f) {
    std::printf("%s %s: between pulses max|alpha-ref| %.4f rad, max|u| %.3f, mean|du| %.4f; "
                "max|alpha| %.4f rad\n",
                est, name(m), f.maxAlphaDevBetween, f.maxAbsUBetween, f.meanAbsDuBetween,
                f.maxAbsAlpha);
}

class BalanceDefaults : public ::testing::TestWithParam<proto::ControlMode> {};

TEST_P(BalanceDefaults, KalmanBalancesTheRealisticRigWithoutChatter) {
    const proto::ControlMode mode = GetParam();
    const Balance b(mode, true);
    print("kalman", mode, b.f);
    EXPECT_TRUE(b.f.armedThroughout);
    EXPECT_LT(b.f.maxAlphaDevBetween, 0.005) << "limit cycle";
    EXPECT_LT(b.f.maxAbsUBetween, 0.3) << "chatter";
    if (mode != proto::ControlMode::LqrOnly) {
        EXPECT_LT(b.f.maxAbsAlpha, 0.087) << "pulse beyond alpha_max";
    }
}

INSTANTIATE_TEST_SUITE_P(Modes, BalanceDefaults,
                         ::testing::Values(proto::ControlMode::LqrOnly,
                                           proto::ControlMode::LqrContinuousCbf,
                                           proto::ControlMode::LqrDiscreteCbf),
                         [](const ::testing::TestParamInfo<proto::ControlMode>& i) {
                             return std::string(i.param == proto::ControlMode::LqrOnly ? "Lqr"
                                                : i.param == proto::ControlMode::LqrContinuousCbf
                                                    ? "ContinuousCbf"
                                                    : "DiscreteCbf");
                         });

// The 1 ms modes with the paper's backward Euler on the same rig: the chatter of issue 11.
TEST(BalanceBackwardEuler, ChattersAtTheOneMillisecondPeriod) {
    for (proto::ControlMode mode :
         {proto::ControlMode::LqrOnly, proto::ControlMode::LqrContinuousCbf}) {
        const Balance b(mode, false);
        print("backward_euler", mode, b.f);
        EXPECT_GT(b.f.maxAbsUBetween, 0.3) << name(mode);
        EXPECT_GT(b.f.meanAbsDuBetween, 0.2) << name(mode);
    }
}

} // namespace
