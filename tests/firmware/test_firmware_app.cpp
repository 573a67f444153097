/// FirmwareApp over the FakeHal, in-process: supervisor rules, failsafe timing, fault outputs,
/// parameter handling, and the never-blocking telemetry. Time step: the default control period.

#include "firmware/app/firmware_app.hpp"
#include "firmware/app/supervisor.hpp"
#include "core/runtime/zoh.hpp"
#include "firmware/hal/fake_hal.hpp"

#include "core/control/paper_config.hpp"
#include "core/model/plant.hpp"
#include "core/protocol/cobs.hpp"
#include "core/protocol/crc32.hpp"
#include "core/protocol/version.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

namespace {

using namespace rwp::fw;
namespace proto = rwp::protocol;

constexpr std::uint32_t kDtUs = 1000; // 1 kHz, control_period default
constexpr std::uint32_t kLinkTimeoutUs = 200000;

/// Decoded firmware output of one drain.
struct Output {
    std::vector<proto::TelemetryMsg> telemetry;
    std::vector<proto::ParamValueMsg> paramValues;
    std::vector<proto::CommandAckMsg> acks;
    std::vector<proto::ParamBatchAckMsg> batchAcks;
    std::vector<proto::IdentityMsg> identities;
    std::vector<proto::StatsMsg> stats;
    std::vector<proto::HeartbeatMsg> heartbeats;
    std::vector<std::uint16_t> seqs;
};

class App : public ::testing::Test {
protected:
    void SetUp() override {
        m_app = std::make_unique<FirmwareApp>(m_hal, FirmwareConfig{});
        m_app->begin();
    }

    /// One control period: clock advances, poll, tick, poll, decode what was sent.
    void step(bool heartbeat = false) {
        m_now += m_app->tickPeriodUs();
        m_hal.nowUs = m_now;
        if (heartbeat && m_now - m_lastHb >= 20000U) {
            m_lastHb = m_now;
            proto::HeartbeatMsg hb;
            hb.timeUs = m_now;
            ASSERT_TRUE(m_hal.injectMessage(hb));
        }
        m_app->poll();
        m_app->tick();
        m_app->poll();
        drain();
    }
    void run(std::uint32_t us, bool heartbeat) {
        const std::uint32_t end = m_now + us;
        while (m_now < end) {
            step(heartbeat);
        }
    }
    void drain() {
        m_hal.drainTx([&](const proto::FrameView& f) {
            m_out.seqs.push_back(f.seq);
            switch (f.id) {
            case proto::MsgId::Telemetry: {
                proto::TelemetryMsg t;
                ASSERT_TRUE(proto::decodePayload(f.payload, f.length, t));
                m_out.telemetry.push_back(t);
                break;
            }
            case proto::MsgId::ParamValue: {
                proto::ParamValueMsg v;
                ASSERT_TRUE(proto::decodePayload(f.payload, f.length, v));
                m_out.paramValues.push_back(v);
                break;
            }
            case proto::MsgId::CommandAck: {
                proto::CommandAckMsg a;
                ASSERT_TRUE(proto::decodePayload(f.payload, f.length, a));
                m_out.acks.push_back(a);
                break;
            }
            case proto::MsgId::ParamBatchAck: {
                proto::ParamBatchAckMsg a;
                ASSERT_TRUE(proto::decodePayload(f.payload, f.length, a));
                m_out.batchAcks.push_back(a);
                break;
            }
            case proto::MsgId::Identity: {
                proto::IdentityMsg m;
                ASSERT_TRUE(proto::decodePayload(f.payload, f.length, m));
                m_out.identities.push_back(m);
                break;
            }
            case proto::MsgId::Stats: {
                proto::StatsMsg m;
                ASSERT_TRUE(proto::decodePayload(f.payload, f.length, m));
                m_out.stats.push_back(m);
                break;
            }
            case proto::MsgId::Heartbeat: {
                proto::HeartbeatMsg m;
                ASSERT_TRUE(proto::decodePayload(f.payload, f.length, m));
                m_out.heartbeats.push_back(m);
                break;
            }
            default:
                break;
            }
        });
    }
    proto::CommandAckMsg sendArm(std::uint16_t token, bool heartbeat) {
        EXPECT_TRUE(m_hal.injectMessage(proto::ArmMsg{token}));
        for (int i = 0; i < 5; ++i) {
            step(heartbeat);
        }
        EXPECT_FALSE(m_out.acks.empty());
        return m_out.acks.empty() ? proto::CommandAckMsg{} : m_out.acks.back();
    }
    proto::ParamValueMsg sendParam(proto::ParamId id, float value, std::uint16_t token) {
        proto::ParamSetMsg m;
        m.id = static_cast<std::uint16_t>(id);
        m.token = token;
        m.value = value;
        EXPECT_TRUE(m_hal.injectMessage(m));
        for (int i = 0; i < 3; ++i) {
            step(true);
        }
        for (const auto& v : m_out.paramValues) {
            if (v.token == token) {
                return v;
            }
        }
        ADD_FAILURE() << "no PARAM_VALUE for token " << token;
        return {};
    }
    proto::StatsMsg stats(std::uint16_t token) {
        EXPECT_TRUE(m_hal.injectMessage(proto::StatsRequestMsg{token}));
        step(true);
        EXPECT_FALSE(m_out.stats.empty());
        if (m_out.stats.empty() || m_out.stats.back().token != token) {
            ADD_FAILURE() << "no STATS for token " << token;
            return {};
        }
        return m_out.stats.back();
    }
    proto::CommandAckMsg ackFor(std::uint16_t token) {
        for (auto it = m_out.acks.rbegin(); it != m_out.acks.rend(); ++it) {
            if (it->token == token) {
                return *it;
            }
        }
        ADD_FAILURE() << "no COMMAND_ACK for token " << token;
        return {};
    }
    void armHealthy() {
        run(600000, true);
        ASSERT_EQ(sendArm(1, true).result, proto::CommandResult::Ok);
        ASSERT_EQ(m_app->supervisorState(), proto::SupervisorState::Armed);
    }

    FakeHal m_hal;
    std::unique_ptr<FirmwareApp> m_app;
    std::uint32_t m_now = 0;
    std::uint32_t m_lastHb = 0;
    Output m_out;
};

TEST_F(App, BootsDisarmedWithExactlyZeroOutput) {
    run(50000, false);
    EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::Disarmed);
    EXPECT_EQ(m_hal.lastDuty, 0.0f);
    m_hal.encoders.pendulum = 40; // the controller would act, but it is not armed
    run(10000, true);
    EXPECT_EQ(m_hal.lastDuty, 0.0f);
    EXPECT_NE(m_app->lastStep().result.uNom, 0.0f);
    EXPECT_EQ(m_hal.maxCriticalDepth, 1); // poll never nests critical sections
}

TEST_F(App, ArmRefusedWithoutALinkAndBeforeFiveHundredMilliseconds) {
    run(10000, false);
    // The ARM frame itself is the first host frame: alive, but not healthy.
    EXPECT_EQ(sendArm(1, false).result, proto::CommandResult::LinkNotHealthy);
    // 450 ms of heartbeats: still not 500 ms.
    run(440000, true);
    EXPECT_EQ(sendArm(2, true).result, proto::CommandResult::LinkNotHealthy);
    EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::Disarmed);
    run(60000, true);
    EXPECT_EQ(sendArm(3, true).result, proto::CommandResult::Ok);
    EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::Armed);
}

TEST_F(App, LinkGapResetsTheHealthyTimer) {
    run(400000, true);
    run(kLinkTimeoutUs + 20000, false); // gap longer than the timeout
    run(300000, true);                  // only 300 ms since the link came back
    EXPECT_EQ(sendArm(1, true).result, proto::CommandResult::LinkNotHealthy);
}

TEST_F(App, FailsafeWithinTimeoutPlusOneTickLatchedAndNeedsClearAndNewArm) {
    armHealthy();
    m_hal.encoders.pendulum = 10;
    // Last host frame exactly now.
    proto::HeartbeatMsg hb;
    ASSERT_TRUE(m_hal.injectMessage(hb));
    step(false);
    const std::uint32_t lastRx = m_now;
    std::uint32_t tripAt = 0;
    float outputAtTrip = 1.0f;
    for (int i = 0; i < 400 && tripAt == 0; ++i) {
        step(false);
        if ((m_app->faults() & proto::fault::kLinkLost) != 0U) {
            tripAt = m_now;
            outputAtTrip = m_hal.lastDuty;
        } else {
            EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::Armed);
        }
    }
    ASSERT_NE(tripAt, 0U);
    EXPECT_GT(tripAt - lastRx, kLinkTimeoutUs);
    EXPECT_LE(tripAt - lastRx, kLinkTimeoutUs + kDtUs);
    EXPECT_EQ(outputAtTrip, 0.0f);
    EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::FaultLatched);

    // The host returns: latched, output 0, ARM refused.
    run(600000, true);
    EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::FaultLatched);
    EXPECT_EQ(m_hal.lastDuty, 0.0f);
    EXPECT_EQ(sendArm(2, true).result, proto::CommandResult::FaultLatched);
    proto::ClearFaultMsg clear;
    clear.token = 3;
    ASSERT_TRUE(m_hal.injectMessage(clear));
    run(5000, true);
    ASSERT_FALSE(m_out.acks.empty());
    EXPECT_EQ(m_out.acks.back().result, proto::CommandResult::Ok);
    EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::Disarmed); // not re-armed
    EXPECT_EQ(m_hal.lastDuty, 0.0f);
    EXPECT_EQ(sendArm(4, true).result, proto::CommandResult::Ok);
}

TEST_F(App, FallenPendulumCutsOutputAndLatches) {
    armHealthy();
    m_hal.encoders.pendulum = 50;
    run(5000, true);
    EXPECT_NE(m_hal.lastDuty, 0.0f);
    // 0.5 rad = 163 counts of 2048/rev; 0.52 rad
    m_hal.encoders.pendulum = 170;
    step(true);
    EXPECT_EQ(m_hal.lastDuty, 0.0f);
    EXPECT_NE(m_app->faults() & proto::fault::kPendulumFallen, 0U);
    EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::FaultLatched);
    // CLEAR_FAULT refused while the pendulum is still down.
    proto::ClearFaultMsg clear;
    clear.token = 9;
    ASSERT_TRUE(m_hal.injectMessage(clear));
    run(3000, true);
    ASSERT_FALSE(m_out.acks.empty());
    EXPECT_EQ(m_out.acks.back().result, proto::CommandResult::FaultActive);
    EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::FaultLatched);
}

TEST_F(App, WheelOverspeedCutsOutputAndLatches) {
    armHealthy();
    // 300 rad/s at 237.6 counts/rev and 1 ms: 11.3 counts per tick; go to 12 per tick.
    for (int i = 0; i < 5; ++i) {
        m_hal.encoders.wheel += 12;
        step(true);
    }
    EXPECT_EQ(m_hal.lastDuty, 0.0f);
    EXPECT_NE(m_app->faults() & proto::fault::kWheelOverspeed, 0U);
    EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::FaultLatched);
}

TEST_F(App, NonFiniteStateCutsOutputAndLatches) {
    armHealthy();
    m_hal.encoders.pendulum = 30;
    run(3000, true);
    ASSERT_NE(m_hal.lastDuty, 0.0f);
    m_hal.encoders.valid = false; // unreadable encoders -> NaN state
    step(true);
    EXPECT_EQ(m_hal.lastDuty, 0.0f);
    EXPECT_TRUE(std::isnan(m_app->lastStep().alpha));
    EXPECT_NE(m_app->faults() & proto::fault::kNonFiniteState, 0U);
    EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::FaultLatched);
    // Telemetry of that tick carries the NaN and the fault, with u exactly 0.
    ASSERT_FALSE(m_out.telemetry.empty());
    EXPECT_TRUE(std::isnan(m_out.telemetry.back().alpha));
    EXPECT_EQ(m_out.telemetry.back().u, 0.0f);
}

TEST(Supervisor, NonFiniteCommandTripsWithExactlyZero) {
    Supervisor s;
    ASSERT_EQ(s.arm(true, 0U), proto::CommandResult::Ok);
    EXPECT_EQ(s.gate(0U, 0.3f, true), 0.3f);
    EXPECT_EQ(s.gate(0U, std::numeric_limits<float>::quiet_NaN(), true), 0.0f);
    EXPECT_NE(s.faults() & proto::fault::kNonFiniteCommand, 0U);
    EXPECT_EQ(s.state(), proto::SupervisorState::FaultLatched);
    EXPECT_EQ(s.gate(0U, 0.3f, true), 0.0f); // stays latched
    EXPECT_EQ(s.arm(true, 0U), proto::CommandResult::FaultLatched);
    EXPECT_EQ(s.clearFault(0xFFFFFFFFu, 0U), proto::CommandResult::Ok);
    EXPECT_EQ(s.state(), proto::SupervisorState::Disarmed);
}

TEST(Supervisor, StateConditionsAndNonTrippingReports) {
    SupervisorLimits lim;
    EXPECT_EQ(stateConditions(0.1f, 0.0f, 0.0f, lim), 0U);
    EXPECT_EQ(stateConditions(-0.51f, 0.0f, 0.0f, lim), proto::fault::kPendulumFallen);
    EXPECT_EQ(stateConditions(0.0f, 0.0f, 301.0f, lim), proto::fault::kWheelOverspeed);
    EXPECT_EQ(stateConditions(0.0f, std::numeric_limits<float>::infinity(), 0.0f, lim),
              proto::fault::kNonFiniteState);
    Supervisor s;
    ASSERT_EQ(s.arm(true, 0U), proto::CommandResult::Ok);
    s.report(proto::fault::kLoopOverrun | proto::fault::kLinkLost); // link bit is not reportable
    EXPECT_EQ(s.faults(), proto::fault::kLoopOverrun);
    EXPECT_EQ(s.state(), proto::SupervisorState::Armed);
}

TEST_F(App, TelemetryIsEncodedByPollFromARingOfSamples) {
    run(5000, false);
    const std::size_t before = m_out.telemetry.size();
    const std::uint32_t droppedBefore = m_app->txDropped();
    // Ticks without poll (a stalled main loop): the ring keeps the first samples, the rest are
    // dropped and counted; nothing is written from the tick.
    for (int i = 0; i < 50; ++i) {
        m_now += kDtUs;
        m_hal.nowUs = m_now;
        m_app->tick();
        EXPECT_EQ(m_hal.txQueued(), 0U) << "the tick wrote to the serial port";
    }
    const std::uint32_t lastTick = m_app->tickCount();
    m_app->poll();
    drain();
    const std::size_t got = m_out.telemetry.size() - before;
    EXPECT_GT(got, 0U);
    EXPECT_LT(got, 50U) << "a bounded ring";
    EXPECT_EQ(m_app->txDropped(), droppedBefore + (50U - got));
    for (std::size_t i = before + 1; i < m_out.telemetry.size(); ++i) {
        EXPECT_EQ(m_out.telemetry[i].tick, m_out.telemetry[i - 1].tick + 1U) << "in tick order";
    }
    EXPECT_EQ(m_out.telemetry[before].tick, lastTick - 49U) << "the oldest samples are kept";
}

TEST_F(App, TelemetryThatDoesNotFitIsDroppedWholeAndCounted) {
    run(5000, false);
    ASSERT_EQ(m_hal.txQueued(), 0U);
    const std::size_t telemetrySent = m_out.telemetry.size();
    ASSERT_GT(telemetrySent, 0U);
    const std::uint32_t droppedBefore = m_app->txDropped();
    // Room for less than one telemetry frame: nothing may be written.
    m_hal.txCapacity = 20;
    // (tick hands the sample over, poll encodes and queues it)
    for (int i = 0; i < 50; ++i) {
        m_now += kDtUs;
        m_hal.nowUs = m_now;
        m_app->tick();
        m_app->poll();
        EXPECT_EQ(m_hal.txQueued(), 0U) << "a partial frame was written";
    }
    EXPECT_EQ(m_app->txDropped(), droppedBefore + 50U);
    // Room for exactly one frame: one is sent, the rest dropped, never a fragment.
    m_hal.txCapacity = 100;
    for (int i = 0; i < 10; ++i) {
        m_now += kDtUs;
        m_hal.nowUs = m_now;
        m_app->tick();
        m_app->poll();
    }
    const std::size_t queued = m_hal.txQueued();
    EXPECT_GT(queued, 0U);
    EXPECT_LE(queued, 100U);
    m_hal.txCapacity = FakeHal::kTxSize - 1;
    drain();
    EXPECT_EQ(m_hal.txDecoderStats().rejected(), 0U) << "fragments on the wire";
    EXPECT_EQ(m_out.telemetry.size(), telemetrySent + 1U);
    EXPECT_EQ(m_app->txDropped(), droppedBefore + 59U);
    // Sequence numbers continue without a gap: dropped frames do not consume one.
    for (std::size_t i = 1; i < m_out.seqs.size(); ++i) {
        EXPECT_EQ(static_cast<std::uint16_t>(m_out.seqs[i] - m_out.seqs[i - 1]), 1U);
    }
}

TEST_F(App, ParameterWritesAreValidatedAndAnsweredWithTheValueInForce) {
    run(5000, true);
    auto ok = sendParam(proto::ParamId::Gamma, 20.0f, 1);
    EXPECT_EQ(ok.status, proto::ParamStatus::Ok);
    EXPECT_FLOAT_EQ(ok.value, 20.0f);
    EXPECT_FLOAT_EQ(m_app->runtimeConfig().filter.gamma, 20.0f);
    EXPECT_EQ(ok.paramEpoch, 1U);

    auto range = sendParam(proto::ParamId::Gamma, -3.0f, 2);
    EXPECT_EQ(range.status, proto::ParamStatus::OutOfRange);
    EXPECT_FLOAT_EQ(range.value, 20.0f);
    auto nan = sendParam(proto::ParamId::Gamma, std::numeric_limits<float>::quiet_NaN(), 3);
    EXPECT_EQ(nan.status, proto::ParamStatus::NonFinite);
    EXPECT_FLOAT_EQ(nan.value, 20.0f);
    proto::ParamSetMsg unknown;
    unknown.id = 4242;
    unknown.token = 4;
    unknown.value = 1.0f;
    ASSERT_TRUE(m_hal.injectMessage(unknown));
    run(3000, true);
    ASSERT_FALSE(m_out.paramValues.empty());
    EXPECT_EQ(m_out.paramValues.back().status, proto::ParamStatus::UnknownId);
    // u_max = 0 is inside the table's range but makes the filter invalid: refused.
    auto zero = sendParam(proto::ParamId::UMax, 0.0f, 5);
    EXPECT_EQ(zero.status, proto::ParamStatus::InvalidCombination) << "in range, but not a controller";
    EXPECT_FLOAT_EQ(zero.value, 1.0f);
    EXPECT_FLOAT_EQ(m_app->runtimeConfig().filter.gamma, 20.0f);
    EXPECT_EQ(m_app->params().get(proto::ParamId::Gamma), 20.0f);
}

TEST_F(App, RequiresDisarmedParametersAreRefusedWhileArmed) {
    armHealthy();
    auto v = sendParam(proto::ParamId::ControlPeriod, 0.002f, 7);
    EXPECT_EQ(v.status, proto::ParamStatus::NotAllowedInState);
    EXPECT_FLOAT_EQ(v.value, 0.001f);
    EXPECT_EQ(m_app->tickPeriodUs(), 1000U);
}

// Issue 24: a refusal names the parameter that decides and why, also when every value is in
// its range (a period without Kalman gains; a value in force that the new ones make invalid).
TEST_F(App, BatchRefusalsNameTheDecidingParameterAndTheReason) {
    run(5000, true);
    proto::ParamBatchMsg b;
    b.token = 20;
    b.count = 2;
    b.entries[0] = {static_cast<std::uint16_t>(proto::ParamId::Gamma), 30.0f};
    b.entries[1] = {static_cast<std::uint16_t>(proto::ParamId::ControlPeriod), 0.002f};
    ASSERT_TRUE(m_hal.injectMessage(b));
    run(3000, true);
    ASSERT_EQ(m_out.batchAcks.size(), 1U);
    EXPECT_EQ(m_out.batchAcks[0].status, proto::ParamStatus::NoEstimatorGains);
    EXPECT_EQ(m_out.batchAcks[0].failedId, static_cast<std::uint16_t>(proto::ParamId::ControlPeriod));
    EXPECT_EQ(m_out.batchAcks[0].failedIndex, 1U);
    EXPECT_EQ(m_app->tickPeriodUs(), 1000U) << "nothing applied";
    // backward Euler at 2 ms, then the Kalman estimator: the culprit is the period in force,
    // which is not in the batch (failed_index 0xFF)
    b.token = 21;
    b.count = 2;
    b.entries[0] = {static_cast<std::uint16_t>(proto::ParamId::Estimator), 0.0f};
    b.entries[1] = {static_cast<std::uint16_t>(proto::ParamId::ControlPeriod), 0.002f};
    ASSERT_TRUE(m_hal.injectMessage(b));
    run(3000, true);
    ASSERT_EQ(m_out.batchAcks.size(), 2U);
    ASSERT_EQ(m_out.batchAcks[1].status, proto::ParamStatus::Ok);
    b.token = 22;
    b.count = 1;
    b.entries[0] = {static_cast<std::uint16_t>(proto::ParamId::Estimator), 1.0f};
    ASSERT_TRUE(m_hal.injectMessage(b));
    run(3000, true);
    ASSERT_EQ(m_out.batchAcks.size(), 3U);
    EXPECT_EQ(m_out.batchAcks[2].status, proto::ParamStatus::NoEstimatorGains);
    EXPECT_EQ(m_out.batchAcks[2].failedId, static_cast<std::uint16_t>(proto::ParamId::ControlPeriod));
    EXPECT_EQ(m_out.batchAcks[2].failedIndex, 0xFFU);
    // in range, not a controller: u_max = 0 is named
    b.token = 23;
    b.count = 1;
    b.entries[0] = {static_cast<std::uint16_t>(proto::ParamId::UMax), 0.0f};
    ASSERT_TRUE(m_hal.injectMessage(b));
    run(3000, true);
    ASSERT_EQ(m_out.batchAcks.size(), 4U);
    EXPECT_EQ(m_out.batchAcks[3].status, proto::ParamStatus::InvalidCombination);
    EXPECT_EQ(m_out.batchAcks[3].failedId, static_cast<std::uint16_t>(proto::ParamId::UMax));
    EXPECT_EQ(m_out.batchAcks[3].failedIndex, 0U);
}

TEST_F(App, BatchIsAppliedAtOneTickOrNotAtAll) {
    run(5000, true);
    proto::ParamBatchMsg bad;
    bad.token = 10;
    bad.count = 3;
    bad.entries[0] = {static_cast<std::uint16_t>(proto::ParamId::Mode), 2.0f};
    bad.entries[1] = {static_cast<std::uint16_t>(proto::ParamId::GammaD), 0.1f};
    bad.entries[2] = {static_cast<std::uint16_t>(proto::ParamId::AlphaMax), 9.0f}; // out of range
    ASSERT_TRUE(m_hal.injectMessage(bad));
    run(3000, true);
    ASSERT_EQ(m_out.batchAcks.size(), 1U);
    EXPECT_EQ(m_out.batchAcks[0].status, proto::ParamStatus::OutOfRange);
    EXPECT_EQ(m_out.batchAcks[0].failedIndex, 2U);
    EXPECT_EQ(m_app->runtimeConfig().mode, proto::ControlMode::LqrOnly); // nothing applied
    EXPECT_FLOAT_EQ(m_app->runtimeConfig().filter.gammaD, 0.25f);

    proto::ParamBatchMsg good = bad;
    good.token = 11;
    good.entries[2].value = 0.07f;
    ASSERT_TRUE(m_hal.injectMessage(good));
    run(3000, true);
    ASSERT_EQ(m_out.batchAcks.size(), 2U);
    const auto& ack = m_out.batchAcks[1];
    EXPECT_EQ(ack.status, proto::ParamStatus::Ok);
    EXPECT_EQ(ack.paramHash, m_app->params().hash());
    // Every telemetry frame from ack.tick on has all three values; none before has any.
    for (const auto& t : m_out.telemetry) {
        if (t.tick >= ack.tick) {
            EXPECT_EQ(t.mode, proto::ControlMode::LqrDiscreteCbf);
            EXPECT_EQ(t.paramEpoch, ack.paramEpoch);
        } else {
            EXPECT_EQ(t.mode, proto::ControlMode::LqrOnly);
        }
    }
    EXPECT_FLOAT_EQ(m_app->runtimeConfig().filter.gammaD, 0.1f);
    EXPECT_FLOAT_EQ(m_app->runtimeConfig().filter.alphaMax, 0.07f);
    EXPECT_EQ(m_app->tickPeriodUs(), 20000U); // discrete mode runs at Ts
}

TEST_F(App, HandshakeAnswersIdentity) {
    proto::HelloMsg hello;
    hello.protocolVersion = proto::kProtocolVersion;
    hello.nonce = 0xABCD1234u;
    ASSERT_TRUE(m_hal.injectMessage(hello));
    step(false);
    ASSERT_EQ(m_out.identities.size(), 1U);
    const auto& id = m_out.identities[0];
    EXPECT_EQ(id.nonce, 0xABCD1234u);
    EXPECT_EQ(id.protocolVersion, proto::kProtocolVersion);
    EXPECT_EQ(id.schemaHash, proto::kSchemaHash);
    EXPECT_EQ(id.paramHash, proto::ParamSet{}.hash());
}

TEST_F(App, GarbageOnTheLineIsSkippedAndCounted) {
    const std::uint8_t junk[] = {0x12, 0x34, 0x00, 0xFF, 0xFF, 0x01, 0x00, 0x05, 0x00};
    ASSERT_TRUE(m_hal.injectBytes(junk, sizeof junk));
    proto::HelloMsg hello;
    hello.nonce = 5;
    ASSERT_TRUE(m_hal.injectMessage(hello));
    step(false);
    EXPECT_EQ(m_out.identities.size(), 1U);
    EXPECT_GE(m_app->rxStats().rejected(), 2U);
}

TEST(Zoh, MatchesPaperEq33) {
    const auto lm = rwp::model::linearize(rwp::model::PlantParams{});
    const auto d = rwp::runtime::zohDiscretize<double>(lm.A, lm.B, 0.02);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            const double printed = rwp::control::paper::kG[i][j];
            EXPECT_NEAR(d.G(i, j), printed, 2e-3 * std::fabs(printed) + 2e-4) << i << "," << j;
        }
        const double printedH = rwp::control::paper::kH[i];
        EXPECT_NEAR(d.H(i), printedH, 5e-3 * std::fabs(printedH) + 2e-4) << i;
    }
}

// --- docs/protocol.md vs firmware (issue 10) ------------------------------------------------

TEST_F(App, EmptyOrMiscountedBatchIsAnsweredBadBatchWithItsTokenAndCounted) {
    run(5000, true);
    // count = 0: the header alone (the frame layer accepts it: it is the minimum length)
    const std::uint8_t empty[] = {0x34, 0x12, 0x00, 0x00};
    ASSERT_TRUE(m_hal.injectPayload(proto::MsgId::ParamBatch, empty, sizeof empty));
    run(3000, true);
    ASSERT_EQ(m_out.batchAcks.size(), 1U);
    EXPECT_EQ(m_out.batchAcks[0].token, 0x1234U);
    EXPECT_EQ(m_out.batchAcks[0].status, proto::ParamStatus::BadBatch);
    // count = 2 but one entry's bytes
    const std::uint8_t miscounted[] = {0x35, 0x12, 0x02, 0x00, 0x1E, 0x00, 0x00, 0x00, 0xA0, 0x41};
    ASSERT_TRUE(m_hal.injectPayload(proto::MsgId::ParamBatch, miscounted, sizeof miscounted));
    run(3000, true);
    ASSERT_EQ(m_out.batchAcks.size(), 2U);
    EXPECT_EQ(m_out.batchAcks[1].token, 0x1235U);
    EXPECT_EQ(m_out.batchAcks[1].status, proto::ParamStatus::BadBatch);
    EXPECT_EQ(m_out.batchAcks[1].paramEpoch, 0U);
    EXPECT_FLOAT_EQ(m_app->runtimeConfig().filter.gamma, 55.0f) << "nothing applied";
    EXPECT_EQ(stats(77).rxBadPayload, 2U);
}

TEST_F(App, ModeSetOutOfRangeIsAnsweredInvalidArgument) {
    run(5000, true);
    const std::uint8_t bad[] = {0x21, 0x00, 0x03, 0x00}; // token 33, mode 3
    ASSERT_TRUE(m_hal.injectPayload(proto::MsgId::ModeSet, bad, sizeof bad));
    run(3000, true);
    const auto ack = ackFor(33);
    EXPECT_EQ(ack.command, proto::MsgId::ModeSet);
    EXPECT_EQ(ack.result, proto::CommandResult::InvalidArgument);
    EXPECT_EQ(m_app->runtimeConfig().mode, proto::ControlMode::LqrOnly);
    EXPECT_EQ(stats(78).rxBadPayload, 1U);
}

TEST_F(App, StatsCountRuntsRepeatedSequenceNumbersAndFirmwareIdsFromTheHost) {
    run(5000, true);
    const proto::StatsMsg before = stats(1);
    EXPECT_EQ(before.rxRunts, 0U);
    // A runt: a 2-byte body (COBS 03 01 02, delimiter).
    const std::uint8_t runt[] = {0x03, 0x01, 0x02, 0x00};
    ASSERT_TRUE(m_hal.injectBytes(runt, sizeof runt));
    // The same HEARTBEAT frame twice (same seq): processed twice, counted once as repeated.
    std::uint8_t frame[proto::kMaxWireFrame];
    proto::HeartbeatMsg hb;
    hb.timeUs = 4242;
    std::uint8_t payload[16];
    const std::size_t pn = proto::encodePayload(hb, payload, sizeof payload);
    const std::size_t fn = proto::encodeFrame(proto::MsgId::Heartbeat, m_hal.nextHostSeq(), payload,
                                              pn, frame, sizeof frame);
    ASSERT_GT(fn, 0U);
    m_hal.consumeHostSeq();
    ASSERT_TRUE(m_hal.injectBytes(frame, fn));
    ASSERT_TRUE(m_hal.injectBytes(frame, fn));
    m_out.heartbeats.clear();
    step(false);
    std::size_t echoes = 0;
    for (const auto& h : m_out.heartbeats) {
        echoes += h.echoUs == 4242U ? 1U : 0U;
    }
    EXPECT_EQ(echoes, 2U) << "a repeated sequence number is processed";
    // A firmware-to-host id sent by the host: not rx_ok, counted as rx_not_host.
    proto::TelemetryMsg echo;
    ASSERT_TRUE(m_hal.injectMessage(echo));
    step(false);
    const proto::StatsMsg after = stats(2);
    EXPECT_EQ(after.rxRunts, before.rxRunts + 1U);
    EXPECT_EQ(after.rxBadLength, before.rxBadLength) << "runts have their own counter";
    EXPECT_EQ(after.rxSeqRepeated, before.rxSeqRepeated + 1U);
    EXPECT_EQ(after.rxNotHost, before.rxNotHost + 1U);
    // rx_ok: the two heartbeats and this STATS_REQUEST, not the TELEMETRY nor the runt
    EXPECT_EQ(after.rxOk - before.rxOk, 3U);
}

TEST_F(App, FirmwareIdsFromTheHostDoNotKeepTheLinkAlive) {
    // 600 ms of TELEMETRY-id frames only: never a healthy link.
    for (int i = 0; i < 30; ++i) {
        proto::TelemetryMsg t;
        ASSERT_TRUE(m_hal.injectMessage(t));
        run(20000, false);
    }
    EXPECT_EQ(sendArm(5, false).result, proto::CommandResult::LinkNotHealthy);
}

TEST_F(App, RetryWithTheSameTokenIsAnsweredAgainWithoutApplyingAgain) {
    run(5000, true);
    proto::ParamSetMsg m;
    m.id = static_cast<std::uint16_t>(proto::ParamId::Gamma);
    m.token = 70;
    m.value = 20.0f;
    ASSERT_TRUE(m_hal.injectMessage(m));
    run(3000, true);
    ASSERT_EQ(m_out.paramValues.size(), 1U);
    const proto::ParamValueMsg first = m_out.paramValues[0];
    EXPECT_EQ(first.paramEpoch, 1U);
    run(10000, true);
    ASSERT_TRUE(m_hal.injectMessage(m)); // the retry (its answer was lost, say)
    run(3000, true);
    ASSERT_EQ(m_out.paramValues.size(), 2U);
    const proto::ParamValueMsg again = m_out.paramValues[1];
    EXPECT_EQ(again.token, first.token);
    EXPECT_EQ(again.paramEpoch, 1U) << "a retry must not bump param_epoch";
    EXPECT_EQ(again.tick, first.tick) << "the same answer";
    EXPECT_EQ(m_out.telemetry.back().paramEpoch, 1U);
    // A new token is a new write.
    m.token = 71;
    ASSERT_TRUE(m_hal.injectMessage(m));
    run(3000, true);
    ASSERT_EQ(m_out.paramValues.size(), 3U);
    EXPECT_EQ(m_out.paramValues[2].paramEpoch, 2U);
    // Same for a command: MODE_SET retried.
    proto::ModeSetMsg ms;
    ms.token = 72;
    ms.mode = proto::ControlMode::LqrContinuousCbf;
    ASSERT_TRUE(m_hal.injectMessage(ms));
    run(3000, true);
    ASSERT_TRUE(m_hal.injectMessage(ms));
    run(3000, true);
    std::vector<proto::CommandAckMsg> acks;
    for (const auto& a : m_out.acks) {
        if (a.token == 72) {
            acks.push_back(a);
        }
    }
    ASSERT_EQ(acks.size(), 2U);
    EXPECT_EQ(acks[0].tick, acks[1].tick);
    EXPECT_EQ(m_out.telemetry.back().paramEpoch, 3U);
}

TEST_F(App, AHandshakeEndsRetryDetection) {
    run(5000, true);
    proto::ParamSetMsg m;
    m.id = static_cast<std::uint16_t>(proto::ParamId::Gamma);
    m.token = 1;
    m.value = 20.0f;
    ASSERT_TRUE(m_hal.injectMessage(m));
    run(3000, true);
    // a new host process: HELLO, then its first request happens to repeat token 1
    proto::HelloMsg hello;
    hello.protocolVersion = proto::kProtocolVersion;
    ASSERT_TRUE(m_hal.injectMessage(hello));
    ASSERT_TRUE(m_hal.injectMessage(m));
    run(3000, true);
    ASSERT_EQ(m_out.paramValues.size(), 2U);
    EXPECT_EQ(m_out.paramValues[1].paramEpoch, 2U) << "a new session's request is applied";
}

/// Ticks (counted from the program's COMMAND_ACK.tick) on which alpha_ref is non-zero, and the
/// last tick with the "reference running" flag.
struct ReferenceTrace {
    std::vector<std::uint32_t> nonZero;
    std::uint32_t lastRunning = 0;
    std::uint32_t observedUntil = 0;
};

class AppReference : public App {
protected:
    ReferenceTrace runProgram(const proto::ReferenceProgramMsg& prog, std::uint32_t forUs) {
        m_out.telemetry.clear();
        EXPECT_TRUE(m_hal.injectMessage(prog));
        run(forUs, true);
        const auto ack = ackFor(prog.token);
        EXPECT_EQ(ack.result, proto::CommandResult::Ok);
        ReferenceTrace r;
        for (const auto& t : m_out.telemetry) {
            if (t.tick < ack.tick) {
                continue;
            }
            const std::uint32_t k = t.tick - ack.tick;
            if (t.alphaRef != 0.0f) {
                r.nonZero.push_back(k);
            }
            if ((t.flags & proto::telemetry_flag::kReferenceActive) != 0U) {
                r.lastRunning = k;
            }
            r.observedUntil = k;
        }
        return r;
    }
    static proto::ReferenceProgramMsg pulse(std::uint16_t token, float start, float width) {
        proto::ReferenceProgramMsg p;
        p.token = token;
        p.pulseCount = 1;
        p.pulses[0] = {start, width, 0.05f};
        return p;
    }
};

TEST_F(AppReference, PulseEdgesFallOnExactTicksArmedOrNot) {
    run(5000, true);
    const ReferenceTrace disarmed = runProgram(pulse(80, 0.2f, 0.3f), 700000);
    ASSERT_FALSE(disarmed.nonZero.empty());
    EXPECT_EQ(disarmed.nonZero.front(), 200U);
    EXPECT_EQ(disarmed.nonZero.back(), 499U);
    EXPECT_EQ(disarmed.nonZero.size(), 300U);
    // The running flag clears when the train is over (at tick 500), not never.
    EXPECT_EQ(disarmed.lastRunning, 499U);
    EXPECT_GT(disarmed.observedUntil, 600U);

    armHealthy();
    const ReferenceTrace armed = runProgram(pulse(81, 0.2f, 0.3f), 700000);
    EXPECT_EQ(armed.nonZero, disarmed.nonZero);
    const ReferenceTrace shortArmed = runProgram(pulse(82, 0.0f, 0.05f), 100000);
    EXPECT_EQ(shortArmed.nonZero.size(), 50U);
    ASSERT_EQ(sendArm(0, true).result, proto::CommandResult::Ok); // no-op, still armed
    EXPECT_TRUE(m_hal.injectMessage(proto::DisarmMsg{83}));
    run(3000, true);
    const ReferenceTrace shortDisarmed = runProgram(pulse(84, 0.0f, 0.05f), 100000);
    EXPECT_EQ(shortDisarmed.nonZero.size(), 50U);
}

TEST_F(AppReference, PeriodicProgramWithACountEndsAndClearsTheFlag) {
    run(5000, true);
    proto::ReferenceProgramMsg p;
    p.token = 90;
    p.flags = proto::reference_flag::kPeriodic | proto::reference_flag::kAlternate;
    p.periodicCount = 3;
    p.periodicStart = 0.01f;
    p.periodicPeriod = 0.03f;
    p.periodicWidth = 0.01f;
    p.periodicAmplitude = 0.1f;
    const ReferenceTrace r = runProgram(p, 200000);
    // pulses on [10,20), [40,50), [70,80) ms
    ASSERT_EQ(r.nonZero.size(), 30U);
    EXPECT_EQ(r.nonZero.front(), 10U);
    EXPECT_EQ(r.nonZero.back(), 79U);
    EXPECT_EQ(r.lastRunning, 79U);
}

TEST_F(App, PlantResetIsRefusedWhileArmedAndUnsupportedWithoutAVirtualPlant) {
    run(5000, true);
    ASSERT_TRUE(m_hal.injectMessage(proto::PlantResetMsg{50}));
    run(3000, true);
    EXPECT_EQ(ackFor(50).result, proto::CommandResult::Unsupported);
    m_hal.plantResettable = true;
    ASSERT_TRUE(m_hal.injectMessage(proto::PlantResetMsg{51}));
    run(3000, true);
    EXPECT_EQ(ackFor(51).result, proto::CommandResult::Ok);
    EXPECT_EQ(m_hal.plantResets, 1U);
    EXPECT_EQ(m_hal.criticalDepthAtPlantReset, 1) << "the plant is reset with the tick masked";
    armHealthy();
    ASSERT_TRUE(m_hal.injectMessage(proto::PlantResetMsg{52}));
    run(3000, true);
    EXPECT_EQ(ackFor(52).result, proto::CommandResult::NotAllowedInState);
    EXPECT_EQ(m_hal.plantResets, 1U);
    EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::Armed);
}

TEST_F(App, PlantResetAfterAFallLetsClearFaultAndArmSucceed) {
    m_hal.plantResettable = true;
    armHealthy();
    m_hal.encoders.pendulum = 300; // fallen
    run(3000, true);
    ASSERT_EQ(m_app->supervisorState(), proto::SupervisorState::FaultLatched);
    proto::ClearFaultMsg clear;
    clear.token = 60;
    ASSERT_TRUE(m_hal.injectMessage(clear));
    run(3000, true);
    EXPECT_EQ(ackFor(60).result, proto::CommandResult::FaultActive);
    ASSERT_TRUE(m_hal.injectMessage(proto::PlantResetMsg{61}));
    m_hal.encoders.pendulum = 20; // what the reset plant reads
    run(3000, true);
    EXPECT_EQ(ackFor(61).result, proto::CommandResult::Ok);
    clear.token = 62;
    ASSERT_TRUE(m_hal.injectMessage(clear));
    run(3000, true);
    EXPECT_EQ(ackFor(62).result, proto::CommandResult::Ok);
    EXPECT_EQ(sendArm(63, true).result, proto::CommandResult::Ok);
}

} // namespace

// TELEMETRY carries the encoder angle and its backward-Euler difference next to the state the
// controller used: with the Kalman filter (the default) the two differ, with backward Euler
// they are the same numbers.
TEST_F(App, TelemetryCarriesTheMeasuredAngleNextToTheEstimate) {
    const float rad = 2.0f * 3.14159265f / 2048.0f;
    auto walk = [&](int ticks) {
        for (int i = 0; i < ticks; ++i) {
            m_hal.encoders.pendulum = ((i / 3) % 2 == 0) ? 12 : 9; // a square wave of 3 counts
            step(true);
        }
    };
    run(20000, true);
    m_out.telemetry.clear();
    walk(60);
    ASSERT_GE(m_out.telemetry.size(), 50U);
    bool estimateDiffers = false;
    for (std::size_t i = 1; i < m_out.telemetry.size(); ++i) {
        const proto::TelemetryMsg& t = m_out.telemetry[i];
        const proto::TelemetryMsg& prev = m_out.telemetry[i - 1];
        const float counts = t.alphaMeasured / rad;
        EXPECT_NEAR(counts, std::round(counts), 1e-4f) << "the measurement is whole counts";
        const float dtS = static_cast<float>(t.timeUs - prev.timeUs) * 1e-6f;
        EXPECT_NEAR(t.alphaDotMeasured, (t.alphaMeasured - prev.alphaMeasured) / dtS, 1e-3f)
            << "the backward-Euler difference of the measured angle";
        estimateDiffers = estimateDiffers || std::fabs(t.alpha - t.alphaMeasured) > 1e-5f;
        EXPECT_LT(std::fabs(t.alphaDot), std::fabs(3.0f * rad / dtS))
            << "the filter's rate is not the raw difference";
    }
    EXPECT_TRUE(estimateDiffers) << "the Kalman estimate is reported as alpha";

    ASSERT_EQ(sendParam(proto::ParamId::Estimator, 0.0f, 7).status, proto::ParamStatus::Ok);
    m_out.telemetry.clear();
    walk(30);
    ASSERT_GE(m_out.telemetry.size(), 20U);
    for (std::size_t i = 1; i < m_out.telemetry.size(); ++i) {
        const proto::TelemetryMsg& t = m_out.telemetry[i];
        EXPECT_EQ(t.alpha, t.alphaMeasured) << "backward Euler: the state is the measurement";
        EXPECT_EQ(t.alphaDot, t.alphaDotMeasured);
    }
}

// In LQR only the barrier is not enforced but still reported (eq. 32), so h(x) < 0 shows when
// the pendulum leaves the safe set; 0 is what the firmware used to send.
TEST_F(App, LqrOnlyReportsTheBarrierValueOfEq32) {
    ASSERT_EQ(m_app->params().get(proto::ParamId::Mode), 0.0f) << "boots in LQR only";
    const float rad = 2.0f * 3.14159265f / 2048.0f;
    ASSERT_EQ(sendParam(proto::ParamId::Estimator, 0.0f, 3).status, proto::ParamStatus::Ok);
    ASSERT_EQ(sendParam(proto::ParamId::CbfForm, 0.0f, 4).status, proto::ParamStatus::Ok)
        << "eq. (32) is the paper form's barrier (the exponential CBF reports alpha_max - |alpha|)";
    const float alphaMax = m_app->params().get(proto::ParamId::AlphaMax);
    float hInside = 0.0f;
    float hOutside = 0.0f;
    for (const int counts : {3, 80}) { // 9 mrad inside, 245 mrad outside alpha_max
        m_hal.encoders.pendulum = counts;
        m_out.telemetry.clear();
        run(20000, true);
        ASSERT_FALSE(m_out.telemetry.empty());
        const proto::TelemetryMsg& t = m_out.telemetry.back();
        EXPECT_EQ(t.mode, proto::ControlMode::LqrOnly);
        EXPECT_EQ(t.alphaDot, 0.0f) << "a still pendulum";
        const float c1 = m_app->params().get(proto::ParamId::C1);
        const float a = static_cast<float>(counts) * rad;
        EXPECT_NEAR(t.barrier, c1 * (alphaMax * alphaMax - a * a), 1e-5f) << counts;
        (counts == 3 ? hInside : hOutside) = t.barrier;
    }
    EXPECT_GT(hInside, 0.0f);
    EXPECT_LT(hOutside, 0.0f);
    // the exponential CBF (the default form) reports its safe set's function alpha_max - |alpha|
    ASSERT_EQ(sendParam(proto::ParamId::CbfForm, 1.0f, 5).status, proto::ParamStatus::Ok);
    for (const int counts : {3, -80}) {
        m_hal.encoders.pendulum = counts;
        m_out.telemetry.clear();
        run(20000, true);
        ASSERT_FALSE(m_out.telemetry.empty());
        const float a = static_cast<float>(counts) * rad;
        EXPECT_NEAR(m_out.telemetry.back().barrier, alphaMax - std::fabs(a), 1e-5f) << counts;
    }
}

// ---- docs/protocol.md contract points (issue 18: what a client written from the page alone
// found undefined or different)

TEST_F(App, ModeSetNamesWhyTheNewModeCannotBeBuilt) {
    run(5000, true);
    // Ts = 10 ms is in range and not used in mode 0: accepted
    ASSERT_EQ(sendParam(proto::ParamId::Ts, 0.01f, 5).status, proto::ParamStatus::Ok);
    // mode 2 would run the Kalman filter at 10 ms, for which it has no gains
    proto::ModeSetMsg ms;
    ms.token = 6;
    ms.mode = proto::ControlMode::LqrDiscreteCbf;
    ASSERT_TRUE(m_hal.injectMessage(ms));
    run(3000, true);
    EXPECT_EQ(ackFor(6).result, proto::CommandResult::NoEstimatorGains);
    EXPECT_EQ(m_app->runtimeConfig().mode, proto::ControlMode::LqrOnly);
    // the same through PARAM_SET mode: the parameter status of the same reason
    EXPECT_EQ(sendParam(proto::ParamId::Mode, 2.0f, 7).status, proto::ParamStatus::NoEstimatorGains);
    // u_max = 0 is refused outright (not a controller) whatever the mode: PARAM_SET says so
    EXPECT_EQ(sendParam(proto::ParamId::UMax, 0.0f, 8).status, proto::ParamStatus::InvalidCombination);
    // back at 20 ms the switch works
    ASSERT_EQ(sendParam(proto::ParamId::Ts, 0.02f, 9).status, proto::ParamStatus::Ok);
    ms.token = 10;
    ASSERT_TRUE(m_hal.injectMessage(ms));
    run(60000, true);
    EXPECT_EQ(ackFor(10).result, proto::CommandResult::Ok);
    EXPECT_EQ(m_app->runtimeConfig().mode, proto::ControlMode::LqrDiscreteCbf);
}

TEST_F(App, StatusPrecedenceIsTheDocumentedOrder) {
    armHealthy();
    // mode: integer in [0, 2]; 2.5 is out of range before it is fractional
    EXPECT_EQ(sendParam(proto::ParamId::Mode, 2.5f, 20).status, proto::ParamStatus::OutOfRange);
    EXPECT_EQ(sendParam(proto::ParamId::Mode, 1.5f, 21).status, proto::ParamStatus::NotIntegral);
    // a disarmed-only parameter while Armed: non_finite and out_of_range come first
    EXPECT_EQ(sendParam(proto::ParamId::ControlPeriod, std::numeric_limits<float>::quiet_NaN(), 22).status,
              proto::ParamStatus::NonFinite);
    EXPECT_EQ(sendParam(proto::ParamId::ControlPeriod, 100.0f, 23).status, proto::ParamStatus::OutOfRange);
    EXPECT_EQ(sendParam(proto::ParamId::ControlPeriod, 0.001f, 24).status,
              proto::ParamStatus::NotAllowedInState);
    EXPECT_EQ(sendParam(static_cast<proto::ParamId>(0x7777), 1.0f, 25).status, proto::ParamStatus::UnknownId);
}

TEST_F(App, BatchAckFieldsOnSuccessAndRefusalAndTheDuplicateEntry) {
    run(5000, true);
    const std::uint32_t hashBefore = m_app->params().hash();
    proto::ParamBatchMsg b;
    b.token = 30;
    b.count = 3;
    b.entries[0] = {static_cast<std::uint16_t>(proto::ParamId::Gamma), 30.0f};
    b.entries[1] = {static_cast<std::uint16_t>(proto::ParamId::C1), 0.4f};
    b.entries[2] = {static_cast<std::uint16_t>(proto::ParamId::Gamma), 31.0f};
    ASSERT_TRUE(m_hal.injectMessage(b));
    run(3000, true);
    ASSERT_EQ(m_out.batchAcks.size(), 1U);
    const proto::ParamBatchAckMsg refused = m_out.batchAcks[0];
    EXPECT_EQ(refused.status, proto::ParamStatus::BadBatch);
    EXPECT_EQ(refused.failedIndex, 2U) << "the second occurrence of the id";
    EXPECT_EQ(refused.failedId, static_cast<std::uint16_t>(proto::ParamId::Gamma));
    EXPECT_EQ(refused.paramHash, hashBefore) << "the values in force, unchanged";
    ASSERT_FALSE(m_out.telemetry.empty());
    EXPECT_EQ(refused.paramEpoch, m_out.telemetry.back().paramEpoch) << "the epoch in force";
    EXPECT_LE(refused.tick, m_out.telemetry.back().tick);
    EXPECT_GE(refused.tick + 5U, m_out.telemetry.back().tick) << "the tick of the refusal, not 0";

    b.token = 31;
    b.count = 2;
    ASSERT_TRUE(m_hal.injectMessage(b));
    run(3000, true);
    ASSERT_EQ(m_out.batchAcks.size(), 2U);
    const proto::ParamBatchAckMsg ok = m_out.batchAcks[1];
    EXPECT_EQ(ok.status, proto::ParamStatus::Ok);
    EXPECT_EQ(ok.failedIndex, 0xFFU);
    EXPECT_EQ(ok.failedId, 0U);
    EXPECT_EQ(ok.paramHash, m_app->params().hash());
    EXPECT_NE(ok.paramHash, hashBefore);
    EXPECT_EQ(static_cast<std::uint16_t>(ok.paramEpoch), static_cast<std::uint16_t>(refused.paramEpoch + 1U));
}

TEST_F(App, ParamGetCarriesTheTickAndEpochInForce) {
    run(5000, true);
    ASSERT_EQ(sendParam(proto::ParamId::Gamma, 20.0f, 40).status, proto::ParamStatus::Ok);
    run(10000, true);
    proto::ParamGetMsg g;
    g.id = static_cast<std::uint16_t>(proto::ParamId::Gamma);
    g.token = 41;
    ASSERT_TRUE(m_hal.injectMessage(g));
    const std::size_t telBefore = m_out.telemetry.size();
    step(true);
    const proto::ParamValueMsg* v = nullptr;
    for (const auto& pv : m_out.paramValues) {
        if (pv.token == 41) {
            v = &pv;
        }
    }
    ASSERT_NE(v, nullptr);
    EXPECT_FLOAT_EQ(v->value, 20.0f);
    ASSERT_GT(telBefore, 0U);
    const proto::TelemetryMsg& last = m_out.telemetry[telBefore - 1];
    EXPECT_EQ(v->paramEpoch, last.paramEpoch);
    EXPECT_EQ(v->tick, last.tick) << "the last tick computed when the request was read";
}

TEST_F(App, LinkTimeoutBoundaryIsInclusiveAndTheHealthyClockStartsAfterAGap) {
    armHealthy();
    m_hal.encoders.pendulum = 10;
    // step without heartbeats, injecting one frame at a known time, then count exactly
    proto::HeartbeatMsg hb;
    ASSERT_TRUE(m_hal.injectMessage(hb));
    step(false); // read at m_now
    const std::uint32_t last = m_now;
    while (m_now - last < kLinkTimeoutUs) {
        step(false);
        ASSERT_EQ(m_app->supervisorState(), proto::SupervisorState::Armed)
            << "gap " << (m_now - last) << " us <= link_timeout is alive";
    }
    ASSERT_EQ(m_now - last, kLinkTimeoutUs) << "a tick lands exactly on the timeout";
    step(false); // one tick more: link_timeout + 1 ms
    EXPECT_NE(m_app->faults() & proto::fault::kLinkLost, 0U);
    // the healthy clock: heartbeats every 150 ms (< timeout) keep one clock running; a HELLO
    // does not restart it
    proto::ClearFaultMsg clear;
    clear.token = 50;
    ASSERT_TRUE(m_hal.injectMessage(clear));
    step(false);
    std::uint32_t first = 0;
    for (int i = 0; i < 5; ++i) {
        ASSERT_TRUE(m_hal.injectMessage(proto::HeartbeatMsg{}));
        step(false);
        if (first == 0) {
            first = m_now;
        }
        if (i == 2) {
            proto::HelloMsg hello;
            hello.protocolVersion = proto::kProtocolVersion;
            ASSERT_TRUE(m_hal.injectMessage(hello));
        }
        run(150000 - kDtUs, false);
    }
    // 600 ms after the first frame of the run of frames, each within the timeout: healthy
    ASSERT_GE(m_now - first, 500000U);
    EXPECT_EQ(sendArm(51, false).result, proto::CommandResult::Ok);
}

TEST_F(App, ArmOnALyingPendulumIsFaultActiveAndNamesTheCondition) {
    run(600000, true);
    m_hal.encoders.pendulum = 600; // ~1.84 rad: lying on the table, nothing latched
    run(5000, true);
    ASSERT_EQ(m_app->faults(), 0U);
    const proto::CommandAckMsg arm = sendArm(60, true);
    EXPECT_EQ(arm.result, proto::CommandResult::FaultActive);
    EXPECT_EQ(arm.faultFlags, proto::fault::kPendulumFallen) << "the condition present, not the latched word (0)";
    EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::Disarmed);
    // CLEAR_FAULT with every bit: refused on the present (unlatched) condition; with the latched
    // bits only (none here) it succeeds
    proto::ClearFaultMsg all;
    all.token = 61;
    ASSERT_TRUE(m_hal.injectMessage(all));
    run(3000, true);
    EXPECT_EQ(ackFor(61).result, proto::CommandResult::FaultActive);
    EXPECT_EQ(ackFor(61).faultFlags, proto::fault::kPendulumFallen);
    proto::ClearFaultMsg latchedOnly;
    latchedOnly.token = 62;
    latchedOnly.mask = proto::fault::kLinkLost;
    ASSERT_TRUE(m_hal.injectMessage(latchedOnly));
    run(3000, true);
    EXPECT_EQ(ackFor(62).result, proto::CommandResult::Ok);
}

TEST_F(App, FramesDroppedByTheFramingStillUseUpAHostSequenceNumber) {
    run(5000, true);
    const proto::StatsMsg before = stats(70);
    // a HEARTBEAT with the next host number, one byte near its end corrupted (still non-zero):
    // the framing drops it (bad CRC or COBS error), and the host's counter has moved on
    std::uint8_t payload[16];
    std::uint8_t wire[proto::kMaxWireFrame];
    const std::size_t pn = proto::encodePayload(proto::HeartbeatMsg{}, payload, sizeof payload);
    const std::size_t fn =
        proto::encodeFrame(proto::MsgId::Heartbeat, m_hal.nextHostSeq(), payload, pn, wire, sizeof wire);
    ASSERT_GT(fn, 2U);
    wire[fn - 2] = static_cast<std::uint8_t>(wire[fn - 2] == 0x40 ? 0x41 : wire[fn - 2] ^ 0x40);
    m_hal.consumeHostSeq();
    ASSERT_TRUE(m_hal.injectBytes(wire, fn));
    step(false);
    // a frame the message decoder refuses (MODE_SET mode 3) passes the framing: it keeps its number
    const std::uint8_t bad[] = {0x22, 0x00, 0x03, 0x00};
    ASSERT_TRUE(m_hal.injectPayload(proto::MsgId::ModeSet, bad, sizeof bad));
    step(false);
    const proto::StatsMsg after = stats(71);
    const std::uint32_t dropped = (after.rxBadCrc - before.rxBadCrc) + (after.rxCobsError - before.rxCobsError) +
                                  (after.rxBadLength - before.rxBadLength) + (after.rxRunts - before.rxRunts);
    EXPECT_EQ(dropped, 1U) << "the corrupted frame is dropped by the framing";
    EXPECT_EQ(after.rxSeqLost, before.rxSeqLost + 1U) << "and counted as a lost number";
    EXPECT_EQ(after.rxBadPayload, before.rxBadPayload + 1U);
}

TEST_F(App, HostReceiverTakesBodiesOfTheLargestFrameBodyAndNoMore) {
    run(5000, true);
    const proto::StatsMsg before = stats(80);
    // 223 bytes: a REFERENCE_PROGRAM of 16 pulses (the largest host message) is accepted
    proto::ReferenceProgramMsg big;
    big.token = 81;
    big.pulseCount = proto::kMaxPulses;
    for (std::size_t i = 0; i < proto::kMaxPulses; ++i) {
        big.pulses[i] = {1.0f + 0.5f * static_cast<float>(i), 0.2f, 0.05f};
    }
    ASSERT_TRUE(m_hal.injectMessage(big));
    run(3000, true);
    EXPECT_EQ(ackFor(81).result, proto::CommandResult::Ok);
    EXPECT_EQ(proto::kMaxFrameBody, 223U);
    // 224 bytes: a hand-built body one byte longer (valid CRC) overflows the receiver
    std::uint8_t body[proto::kMaxFrameBody + 1];
    std::uint8_t payload[proto::kMaxPayload];
    const std::size_t pn = proto::encodePayload(big, payload, sizeof payload);
    ASSERT_EQ(pn + 7U, proto::kMaxFrameBody);
    const std::uint16_t seq = m_hal.nextHostSeq();
    body[0] = static_cast<std::uint8_t>(proto::MsgId::ReferenceProgram);
    body[1] = static_cast<std::uint8_t>(seq & 0xFF);
    body[2] = static_cast<std::uint8_t>(seq >> 8);
    for (std::size_t i = 0; i < pn; ++i) {
        body[3 + i] = payload[i];
    }
    body[3 + pn] = 0x5A; // the extra byte
    const std::uint32_t crc = rwp::protocol::crc32(body, 4 + pn);
    for (int i = 0; i < 4; ++i) {
        body[4 + pn + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
    }
    std::uint8_t wire[proto::kMaxWireFrame + 8];
    const std::size_t wn = proto::cobsEncode(body, sizeof body, wire, sizeof wire - 1);
    ASSERT_GT(wn, 0U);
    wire[wn] = 0x00;
    m_hal.consumeHostSeq();
    ASSERT_TRUE(m_hal.injectBytes(wire, wn + 1));
    run(3000, true);
    const proto::StatsMsg after = stats(82);
    EXPECT_EQ(after.rxOverflow, before.rxOverflow + 1U);
}
