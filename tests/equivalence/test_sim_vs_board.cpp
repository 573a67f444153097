// One control step everywhere (issue 18): the batch simulator and the firmware application on
// the virtual rig run the same closed loop. The board is driven as a host would drive it
// (frames into its serial input: parameters from scenarioToParams(), MODE_SET,
// REFERENCE_PROGRAM, ARM, heartbeats); the simulator gets the same scenario with the virtual
// rig's sensor model (quantizing encoders of the rig's resolution, the rig's dead zone).
#include "core/protocol/frame.hpp"
#include "core/protocol/messages.hpp"
#include "core/sim/scenario.hpp"
#include "core/sim/scenario_params.hpp"
#include "core/sim/simulator.hpp"
#include "firmware/app/firmware_app.hpp"
#include "firmware/rig/rig_hal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <string>
#include <vector>

namespace {

namespace proto = rwp::protocol;
using rwp::sim::Scenario;

const std::vector<std::string> kDirs = {std::string(RWP_SOURCE_DIR) + "/resources/scenarios"};

/// The virtual rig with an in-memory serial port: bytes in from the test, bytes out dropped.
class MemoryRigHal final : public rwp::fw::RigHal {
public:
    explicit MemoryRigHal(const rwp::fw::RigOptions& o) : RigHal(o) {}

    template <typename Msg> void send(const Msg& m) {
        std::uint8_t payload[proto::kMaxPayload];
        const std::size_t n = proto::encodePayload(m, payload, sizeof payload);
        ASSERT_GT(n, 0U);
        std::uint8_t frame[proto::kMaxWireFrame];
        const std::size_t len = proto::encodeFrame(Msg::kId, m_seq.peek(), payload, n, frame, sizeof frame);
        ASSERT_GT(len, 0U);
        m_seq.advance();
        m_rx.insert(m_rx.end(), frame, frame + len);
    }

    std::size_t serialRead(std::uint8_t* buf, std::size_t max) override {
        const std::size_t n = std::min(max, m_rx.size() - m_pos);
        std::copy_n(m_rx.begin() + static_cast<std::ptrdiff_t>(m_pos), n, buf);
        m_pos += n;
        if (m_pos == m_rx.size()) {
            m_rx.clear();
            m_pos = 0;
        }
        return n;
    }
    [[nodiscard]] std::size_t serialTxSpace() const override { return 1U << 16; }
    bool serialWrite(const std::uint8_t* /*data*/, std::size_t /*n*/) override { return true; }

private:
    std::vector<std::uint8_t> m_rx;
    std::size_t m_pos = 0;
    proto::SeqCounter m_seq{};
};

struct BoardRun {
    std::vector<double> alpha; ///< true angle at each tick from ARM [rad]
    std::vector<float> u;      ///< duty written at each tick from ARM
};

/// One control period with the host's traffic of that period already queued.
void period(MemoryRigHal& hal, rwp::fw::FirmwareApp& app) {
    app.poll(); // decodes and posts the request
    (void)hal.step(app);
    app.poll(); // answers
}

BoardRun runOnBoard(const Scenario& s, const rwp::sim::BoardSettings& b, bool ideal, double alpha0,
                    long long ticks) {
    rwp::fw::RigOptions o;
    o.ideal = ideal;
    o.alpha0 = alpha0;
    MemoryRigHal hal(o);
    rwp::fw::FirmwareConfig fc;
    hal.configure(fc);
    rwp::fw::FirmwareApp app(hal, fc);
    app.begin();
    std::uint64_t lastHeartbeatUs = 0;
    const auto heartbeat = [&] { // every 50 ms of virtual time (link_timeout 200 ms)
        if (hal.nowUs() == 0 || hal.nowUs() - lastHeartbeatUs >= 50000) {
            lastHeartbeatUs = hal.nowUs();
            proto::HeartbeatMsg h;
            h.timeUs = static_cast<std::uint32_t>(hal.nowUs());
            hal.send(h);
        }
    };
    for (int i = 0; i < 600; ++i) { // the link becomes healthy (500 ms)
        heartbeat();
        period(hal, app);
    }
    std::uint16_t token = 1;
    for (const auto& [id, v] : b.values) {
        proto::ParamSetMsg m;
        m.id = static_cast<std::uint16_t>(id);
        m.value = v;
        m.token = token++;
        hal.send(m);
        heartbeat();
        period(hal, app);
        EXPECT_EQ(app.params().get(id), v) << "parameter " << m.id << " not in force";
    }
    proto::ModeSetMsg mode;
    mode.mode = b.mode;
    mode.token = token++;
    hal.send(mode);
    period(hal, app);
    EXPECT_EQ(static_cast<int>(app.params().get(proto::ParamId::Mode)), static_cast<int>(b.mode));
    // The experimenter holds the pendulum still for the hold time while the estimator runs. The
    // Kalman filter starts at a known tick (estimator off and on again), so that it has seen as
    // many held samples at ARM as the simulator's (initial_state.hold_s): its estimate of the
    // held pendulum is still settling (the slow mode of the filter), and ARM acts on it.
    if (b.params.get(proto::ParamId::Estimator) >= 0.5f) {
        for (const float v : {0.0f, 1.0f}) {
            proto::ParamSetMsg m;
            m.id = static_cast<std::uint16_t>(proto::ParamId::Estimator);
            m.value = v;
            m.token = token++;
            hal.send(m);
            heartbeat();
            period(hal, app);
        }
    }
    // Kalman updates before the ARM tick's reset: the board holdTicks - 1 + REFERENCE tick +
    // ARM tick; the simulator holdTicks + its tick 0.
    const auto holdTicks = static_cast<long long>(std::llround(s.holdS / s.controllerPeriodS));
    for (long long i = 0; i + 1 < holdTicks; ++i) {
        heartbeat();
        period(hal, app);
    }
    proto::ReferenceProgramMsg ref = b.reference;
    ref.token = token++;
    hal.send(ref); // takes effect one tick before ARM (the simulator's pulses are shifted by it)
    heartbeat();
    period(hal, app);
    proto::ArmMsg arm;
    arm.token = token++;
    hal.send(arm);
    BoardRun run;
    for (long long k = 0; k < ticks; ++k) {
        run.alpha.push_back(hal.rig().state()(0));
        heartbeat();
        period(hal, app);
        run.u.push_back(app.lastStep().output);
        if (k == 0) {
            EXPECT_EQ(app.supervisorState(), proto::SupervisorState::Armed);
        }
    }
    EXPECT_EQ(app.supervisorState(), proto::SupervisorState::Armed) << "faults " << app.faults();
    (void)s;
    return run;
}

struct Case {
    const char* scenario;
    bool ideal;
    double alpha0;
};

class SimVsBoard : public ::testing::TestWithParam<Case> {};

TEST_P(SimVsBoard, SameClosedLoopTickByTick) {
    const Case c = GetParam();
    Scenario s = rwp::sim::loadScenario(c.scenario, kDirs);
    s.durationS = 4.5; // the first two pulses
    s.x0.setZero();
    s.x0(0) = c.alpha0;
    s.holdS = 1.0; // held still for 1 s before ARM (the board: after its last parameter change)
    // the virtual rig's sensors and actuator
    s.sensor = rwp::sim::SensorModel::Quantize;
    s.pendulumCountsPerRev = c.ideal ? rwp::fw::VirtualRig::kIdealPendulumCpr : rwp::model::paper::kPendulumCountsPerRev;
    s.wheelCountsPerRev = c.ideal ? rwp::fw::VirtualRig::kIdealWheelCpr : rwp::model::paper::kWheelCountsPerRev;
    s.deadZone = c.ideal ? 0.0 : rwp::model::paper::kDeadZone;
    s.plant = rwp::model::PlantParams{};
    s.maxPlantStepS = 1e-3;
    // the board gets what the scenario says about the controller (a Kalman filter for the
    // ideal rig's encoders travels as the host gain set)
    const rwp::sim::BoardSettings b = rwp::sim::scenarioToParams(s);
    const double Ts = s.controllerPeriodS;
    const auto ticks = static_cast<long long>(std::llround(s.durationS / Ts));
    const BoardRun board = runOnBoard(s, b, c.ideal, c.alpha0, ticks);
    for (rwp::sim::PulseSpec& p : s.pulses) {
        p.startS -= Ts; // the board's program started one tick before ARM
    }
    const rwp::sim::RunResult r = rwp::sim::simulate(s, rwp::sim::buildRuntimeConfig(s));
    const int nSub = rwp::sim::substepsFor(Ts, s.maxPlantStepS);
    ASSERT_GE(r.log.size(), static_cast<std::size_t>(ticks * nSub));

    long long differentU = 0;
    double maxAlphaDiff = 0.0;
    for (long long k = 0; k < ticks; ++k) {
        const rwp::sim::Sample& smp = r.log[static_cast<std::size_t>(k * nSub)];
        maxAlphaDiff = std::max(maxAlphaDiff, std::fabs(smp.alpha - board.alpha[static_cast<std::size_t>(k)]));
        differentU += static_cast<float>(smp.u) != board.u[static_cast<std::size_t>(k)] ? 1 : 0;
    }
    // per-pulse peaks: |alpha| over each 2 s window from a pulse's start
    for (const rwp::sim::PulseSpec& p : s.pulses) {
        if (p.startS + 2.0 > s.durationS) {
            continue;
        }
        double simPeak = 0.0;
        double boardPeak = 0.0;
        for (long long k = 0; k < ticks; ++k) {
            const double t = static_cast<double>(k) * Ts;
            if (t >= p.startS && t < p.startS + 2.0) {
                simPeak = std::max(simPeak, std::fabs(r.log[static_cast<std::size_t>(k * nSub)].alpha));
                boardPeak = std::max(boardPeak, std::fabs(board.alpha[static_cast<std::size_t>(k)]));
            }
        }
        EXPECT_NEAR(simPeak, boardPeak, 2e-5) << "pulse at " << p.startS << " s";
    }
    EXPECT_LT(maxAlphaDiff, 2e-5);
    // one control step: the same float arithmetic on the same counts gives the same duty
    EXPECT_EQ(differentU, 0);
    RecordProperty("max_alpha_diff", std::to_string(maxAlphaDiff));
    RecordProperty("ticks_with_different_u", std::to_string(differentU));
    std::printf("%s %s alpha0=%.3f: max |alpha_sim - alpha_board| = %.3g rad, u differs on %lld of %lld ticks\n",
                c.scenario, c.ideal ? "ideal" : "realistic", c.alpha0, maxAlphaDiff, differentU, ticks);
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, SimVsBoard,
    ::testing::Values(Case{"paper-fig6", true, 0.069}, Case{"paper-fig6", false, 0.05},
                      Case{"paper-fig10", true, 0.069}, Case{"paper-fig10", false, -0.04},
                      Case{"bench-fig6", false, 0.069}, Case{"bench-fig6", true, -0.03},
                      Case{"bench-fig10", false, 0.06}, Case{"bench-fig10", true, 0.069}));

} // namespace
