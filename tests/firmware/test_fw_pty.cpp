/// Integration tests over a REAL PTY against a firmware process (rwp-fw-sil, or rwp-fw-qemu
/// when built with RWP_FW_UNDER_TEST="rwp-fw-qemu"): handshake, parameter readback, refused
/// writes keep the old value, arm refused without a healthy link, link-loss failsafe within
/// link_timeout + one tick that stays latched.

#include "fw_client.hpp"

#include "core/protocol/params.hpp"
#include "core/protocol/version.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string_view>
#include <thread>

#ifndef RWP_FW_UNDER_TEST
#define RWP_FW_UNDER_TEST "rwp-fw-sil"
#endif

namespace {

using namespace std::chrono_literals;
using rwp::fwtest::FirmwareProcess;
using rwp::fwtest::FwClient;
namespace proto = rwp::protocol;

constexpr std::uint32_t kLinkTimeoutUs = 200000; // parameter default, 200 ms
constexpr std::uint32_t kTickUs = 1000;          // control_period default, 1 kHz

std::string binary() { return std::string(RWP_BINARY_DIR) + "/bin/" + RWP_FW_UNDER_TEST; }

class FirmwarePty : public ::testing::Test {
public:
    void SetUp() override { startFirmware({}); }

    void startFirmware(const std::vector<std::string>& extra) {
        std::vector<std::string> argv = {binary()};
        argv.insert(argv.end(), extra.begin(), extra.end());
        ASSERT_TRUE(m_fw.start(argv, 20s)) << m_fw.error();
        ASSERT_TRUE(m_client.open(m_fw.serialPath())) << m_fw.serialPath();
    }

    proto::ParamValueMsg setParam(proto::ParamId id, float value, std::uint16_t token) {
        proto::ParamSetMsg m;
        m.id = static_cast<std::uint16_t>(id);
        m.token = token;
        m.value = value;
        EXPECT_TRUE(m_client.send(m));
        auto r = m_client.waitFor<proto::ParamValueMsg>(
            2s, [&](const proto::ParamValueMsg& v) { return v.token == token; });
        EXPECT_TRUE(r.has_value()) << "no PARAM_VALUE for token " << token;
        return r.value_or(proto::ParamValueMsg{});
    }

    proto::ParamValueMsg getParam(std::uint16_t id, std::uint16_t token) {
        proto::ParamGetMsg m;
        m.id = id;
        m.token = token;
        EXPECT_TRUE(m_client.send(m));
        auto r = m_client.waitFor<proto::ParamValueMsg>(
            2s, [&](const proto::ParamValueMsg& v) { return v.token == token; });
        EXPECT_TRUE(r.has_value());
        return r.value_or(proto::ParamValueMsg{});
    }

    proto::CommandAckMsg command(proto::MsgId id, std::uint16_t token) {
        bool ok = false;
        if (id == proto::MsgId::Arm) {
            ok = m_client.send(proto::ArmMsg{token});
        } else if (id == proto::MsgId::Disarm) {
            ok = m_client.send(proto::DisarmMsg{token});
        } else {
            proto::ClearFaultMsg c;
            c.token = token;
            ok = m_client.send(c);
        }
        EXPECT_TRUE(ok);
        auto r = m_client.waitFor<proto::CommandAckMsg>(
            2s, [&](const proto::CommandAckMsg& a) { return a.token == token; });
        EXPECT_TRUE(r.has_value()) << "no COMMAND_ACK for token " << token;
        return r.value_or(proto::CommandAckMsg{});
    }

    FirmwareProcess m_fw;
    FwClient m_client;
};

/// ARM once the firmware considers the link healthy: 600 ms of heartbeats, then retry while
/// the answer is LinkNotHealthy (an emulator on a loaded host may run slower than real time,
/// and the firmware judges the 500 ms by its own clock).
std::optional<proto::CommandAckMsg> armWhenHealthy(FwClient& client, std::uint16_t token) {
    if (!client.heartbeatFor(600ms)) {
        return std::nullopt;
    }
    for (int attempt = 0; attempt < 20; ++attempt) {
        const auto t = static_cast<std::uint16_t>(token + attempt);
        client.send(proto::ArmMsg{t});
        auto ack = client.waitFor<proto::CommandAckMsg>(
            2s, [&](const proto::CommandAckMsg& a) { return a.token == t; });
        if (!ack || ack->result != proto::CommandResult::LinkNotHealthy) {
            return ack;
        }
        client.heartbeatFor(200ms);
    }
    return std::nullopt;
}

/// Fraction of real time the firmware under test must reach (QEMU on a loaded 2-core host
/// falls behind; the SIL is paced to real time).
constexpr double kMinRealTimeFactor =
    std::string_view(RWP_FW_UNDER_TEST) == std::string_view("rwp-fw-qemu") ? 0.5 : 0.9;

TEST_F(FirmwarePty, HandshakeReportsIdentityAndVersions) {
    auto id = m_client.handshake(10s);
    ASSERT_TRUE(id.has_value());
    EXPECT_EQ(id->protocolVersion, proto::kProtocolVersion);
    EXPECT_EQ(id->schemaHash, proto::kSchemaHash);
    EXPECT_EQ(id->paramCount, proto::kParamCount);
    EXPECT_EQ(proto::checkCompatible(*id).result, proto::Compatibility::Compatible);
    const std::string name(id->name.data(), strnlen(id->name.data(), id->name.size()));
    EXPECT_EQ(name.rfind("rwp-fw", 0), 0U) << name;
    EXPECT_EQ(id->paramHash, proto::ParamSet{}.hash()); // defaults in force at boot
    // Telemetry streams at 1 kHz by default.
    m_client.pump(300ms);
    EXPECT_GT(m_client.telemetry().size(), 100U);
}

TEST_F(FirmwarePty, StreamsTelemetryAtOneKilohertzWithoutGapsOrDrops) {
    ASSERT_TRUE(m_client.handshake(10s));
    m_client.clearTelemetry();
    const auto start = rwp::fwtest::Clock::now();
    ASSERT_TRUE(m_client.heartbeatFor(2000ms).has_value());
    const double seconds =
        std::chrono::duration<double>(rwp::fwtest::Clock::now() - start).count();
    const auto& tel = m_client.telemetry();
    ASSERT_GT(tel.size(), 10U);
    const double rate = static_cast<double>(tel.back().tick - tel.front().tick) /
                        (static_cast<double>(tel.back().timeUs - tel.front().timeUs) * 1e-6);
    std::printf("telemetry: %zu frames in %.2f s host time, %.1f ticks/s firmware time, "
                "%u gaps\n",
                tel.size(), seconds, rate, m_client.telemetrySeqGaps());
    EXPECT_GT(static_cast<double>(tel.size()), kMinRealTimeFactor * seconds * 1000.0);
    EXPECT_EQ(m_client.telemetrySeqGaps(), 0U);
    proto::StatsRequestMsg sr;
    sr.token = 77;
    ASSERT_TRUE(m_client.send(sr));
    auto st = m_client.waitFor<proto::StatsMsg>(2s, [](const proto::StatsMsg& m) { return m.token == 77; });
    ASSERT_TRUE(st.has_value());
    std::printf("stats: sent %u, tx dropped %u, rx ok %u, bad crc %u, overruns %u\n",
                st->framesSent, st->txDropped, st->rxOk, st->rxBadCrc, st->loopOverruns);
    EXPECT_EQ(st->rxBadCrc, 0U);
    EXPECT_EQ(m_client.decoderStats().rejected(), 0U);
}

TEST_F(FirmwarePty, ProtocolVersionOverrideIsReportedAsMismatch) {
    m_fw.stop();
    m_client.close();
    startFirmware({"--protocol-version", "7"});
    auto id = m_client.handshake(10s);
    ASSERT_TRUE(id.has_value());
    EXPECT_EQ(id->protocolVersion, 7);
    const auto report = proto::checkCompatible(*id);
    EXPECT_EQ(report.result, proto::Compatibility::ProtocolMismatch);
    EXPECT_EQ(report.firmwareProtocol, 7);
}

TEST_F(FirmwarePty, ParameterWriteIsAnsweredWithTheValueInForce) {
    ASSERT_TRUE(m_client.handshake(10s));
    const auto v = setParam(proto::ParamId::Gamma, 12.5f, 101);
    EXPECT_EQ(v.status, proto::ParamStatus::Ok);
    EXPECT_EQ(v.id, static_cast<std::uint16_t>(proto::ParamId::Gamma));
    EXPECT_FLOAT_EQ(v.value, 12.5f);
    const auto g = getParam(static_cast<std::uint16_t>(proto::ParamId::Gamma), 102);
    EXPECT_EQ(g.status, proto::ParamStatus::Ok);
    EXPECT_FLOAT_EQ(g.value, 12.5f);
    // Telemetry computed from the tick the SET reported carries the new epoch.
    m_client.clearTelemetry();
    m_client.pump(100ms);
    ASSERT_FALSE(m_client.telemetry().empty());
    for (const auto& t : m_client.telemetry()) {
        if (t.tick >= v.tick) {
            EXPECT_EQ(t.paramEpoch, v.paramEpoch);
        }
    }
}

TEST_F(FirmwarePty, OutOfRangeNanAndUnknownParametersAreRefusedAndOldValueKept) {
    ASSERT_TRUE(m_client.handshake(10s));
    const float before = getParam(static_cast<std::uint16_t>(proto::ParamId::AlphaMax), 1).value;
    EXPECT_FLOAT_EQ(before, 0.087f);

    const auto range = setParam(proto::ParamId::AlphaMax, 5.0f, 2); // max 0.5 rad
    EXPECT_EQ(range.status, proto::ParamStatus::OutOfRange);
    EXPECT_FLOAT_EQ(range.value, before);

    const auto nan = setParam(proto::ParamId::AlphaMax, std::numeric_limits<float>::quiet_NaN(), 3);
    EXPECT_EQ(nan.status, proto::ParamStatus::NonFinite);
    EXPECT_FLOAT_EQ(nan.value, before);

    const auto inf = setParam(proto::ParamId::AlphaMax, std::numeric_limits<float>::infinity(), 4);
    EXPECT_EQ(inf.status, proto::ParamStatus::NonFinite);

    proto::ParamSetMsg unknown;
    unknown.id = 999;
    unknown.token = 5;
    unknown.value = 1.0f;
    ASSERT_TRUE(m_client.send(unknown));
    auto u = m_client.waitFor<proto::ParamValueMsg>(
        2s, [](const proto::ParamValueMsg& v) { return v.token == 5; });
    ASSERT_TRUE(u.has_value());
    EXPECT_EQ(u->status, proto::ParamStatus::UnknownId);

    EXPECT_FLOAT_EQ(getParam(static_cast<std::uint16_t>(proto::ParamId::AlphaMax), 6).value, before);
    proto::ParamHashRequestMsg hr;
    hr.token = 7;
    ASSERT_TRUE(m_client.send(hr));
    auto h = m_client.waitFor<proto::ParamHashMsg>(2s);
    ASSERT_TRUE(h.has_value());
    EXPECT_EQ(h->paramHash, proto::ParamSet{}.hash()); // nothing changed
}

TEST_F(FirmwarePty, ArmWithoutHealthyLinkIsRefused) {
    // The very first host frames: the link is alive but not yet 500 ms old.
    auto id = m_client.handshake(10s);
    ASSERT_TRUE(id.has_value());
    const auto ack = command(proto::MsgId::Arm, 11);
    EXPECT_EQ(ack.result, proto::CommandResult::LinkNotHealthy);
    EXPECT_EQ(ack.state, proto::SupervisorState::Disarmed);
    // After >= 500 ms of heartbeats it is accepted.
    const auto ack2 = armWhenHealthy(m_client, 100);
    ASSERT_TRUE(ack2.has_value());
    EXPECT_EQ(ack2->result, proto::CommandResult::Ok);
    EXPECT_EQ(ack2->state, proto::SupervisorState::Armed);
    EXPECT_EQ(command(proto::MsgId::Disarm, 13).state, proto::SupervisorState::Disarmed);
}

TEST_F(FirmwarePty, FailsafeFiresWithinTimeoutPlusOneTickAndStaysLatched) {
    // Ideal plant held exactly upright: the pendulum does not fall once the output is cut, so
    // the test can also show that a new ARM works after CLEAR_FAULT.
    m_fw.stop();
    m_client.close();
    startFirmware({"--ideal", "--alpha0", "0"});
    ASSERT_TRUE(m_client.handshake(10s));
    const auto armed = armWhenHealthy(m_client, 200);
    ASSERT_TRUE(armed.has_value());
    ASSERT_EQ(armed->result, proto::CommandResult::Ok);
    // The last host frame: a heartbeat; its reply carries the firmware clock at receipt.
    auto last = m_client.heartbeatFor(30ms, 30ms);
    ASSERT_TRUE(last.has_value());
    const std::uint32_t lastRxUs = last->timeUs;
    m_client.clearTelemetry();
    m_client.pump(600ms); // host silent, still reading

    const auto& tel = m_client.telemetry();
    ASSERT_GT(tel.size(), 100U);
    std::size_t trip = tel.size();
    for (std::size_t i = 0; i < tel.size(); ++i) {
        if ((tel[i].faultFlags & proto::fault::kLinkLost) != 0U) {
            trip = i;
            break;
        }
    }
    ASSERT_LT(trip, tel.size()) << "link_lost never latched";
    ASSERT_GT(trip, 0U);
    const auto gapAt = [&](std::size_t i) {
        return static_cast<std::uint32_t>(tel[i].timeUs) - lastRxUs;
    };
    // The tick before the trip was still within the timeout and armed, the trip tick is the
    // first beyond it, and it is at most one tick (plus the tick's own scheduling) later.
    // lastRxUs is the clock of the heartbeat's reply, read a little after the receipt time the
    // firmware keeps (the same poll; on QEMU, whose clock follows the host's, up to tens of us
    // later when the host preempts it): the measured gap may fall short of the true one by that.
    constexpr std::uint32_t kReplyAfterReceiptUs = 100;
    EXPECT_LE(gapAt(trip - 1), kLinkTimeoutUs);
    EXPECT_EQ(tel[trip - 1].supervisorState, proto::SupervisorState::Armed);
    EXPECT_GT(gapAt(trip) + kReplyAfterReceiptUs, kLinkTimeoutUs);
    EXPECT_LE(gapAt(trip), kLinkTimeoutUs + kTickUs + (tel[trip].timeUs - tel[trip - 1].timeUs > kTickUs
                                                        ? static_cast<std::uint32_t>(tel[trip].timeUs - tel[trip - 1].timeUs) - kTickUs
                                                        : 0U))
        << "failsafe late";
    RecordProperty("failsafe_latency_us", static_cast<int>(gapAt(trip)));
    std::printf("failsafe: last host frame at %u us, tripped at %u us (gap %u us, tick %u us)\n",
                lastRxUs, static_cast<std::uint32_t>(tel[trip].timeUs), gapAt(trip),
                static_cast<std::uint32_t>(tel[trip].timeUs - tel[trip - 1].timeUs));
    for (std::size_t i = trip; i < tel.size(); ++i) {
        EXPECT_EQ(tel[i].u, 0.0f);
        EXPECT_EQ(tel[i].supervisorState, proto::SupervisorState::FaultLatched);
        EXPECT_NE(tel[i].faultFlags & proto::fault::kLinkLost, 0U);
    }

    // The host comes back: still latched, ARM refused until CLEAR_FAULT, then a new ARM works.
    ASSERT_TRUE(m_client.heartbeatFor(600ms).has_value());
    m_client.clearTelemetry();
    m_client.pump(50ms);
    ASSERT_FALSE(m_client.telemetry().empty());
    EXPECT_EQ(m_client.telemetry().back().supervisorState, proto::SupervisorState::FaultLatched);
    EXPECT_EQ(command(proto::MsgId::Arm, 22).result, proto::CommandResult::FaultLatched);
    const auto cleared = command(proto::MsgId::ClearFault, 23);
    ASSERT_EQ(cleared.result, proto::CommandResult::Ok);
    EXPECT_EQ(cleared.state, proto::SupervisorState::Disarmed);
    EXPECT_EQ(cleared.faultFlags & proto::fault::kLinkLost, 0U);
    const auto rearmed = armWhenHealthy(m_client, 300);
    ASSERT_TRUE(rearmed.has_value());
    EXPECT_EQ(rearmed->result, proto::CommandResult::Ok);
}

/// Arm, then run each mode for 1.5 s of firmware time; the pendulum must stay up, without
/// faults, within alphaBound over the last 0.75 s of each mode.
void balanceInEveryMode(FirmwarePty& t, FwClient& client, float alphaBound) {
    ASSERT_TRUE(client.handshake(10s));
    // Tolerate an emulator that is descheduled for a while on a loaded host: the longest link
    // timeout the table allows (the failsafe itself is tested at the default 200 ms).
    proto::ParamSetMsg lt;
    lt.id = static_cast<std::uint16_t>(proto::ParamId::LinkTimeout);
    lt.token = 399;
    lt.value = 2.0f;
    ASSERT_TRUE(client.send(lt));
    auto ltv = client.waitFor<proto::ParamValueMsg>(
        2s, [](const proto::ParamValueMsg& v) { return v.token == 399; });
    ASSERT_TRUE(ltv.has_value());
    ASSERT_EQ(ltv->status, proto::ParamStatus::Ok);
    const auto armed = armWhenHealthy(client, 400);
    ASSERT_TRUE(armed.has_value());
    ASSERT_EQ(armed->result, proto::CommandResult::Ok);
    static_cast<void>(t);
    for (int mode = 0; mode < 3; ++mode) {
        if (mode > 0) {
            proto::ModeSetMsg ms;
            ms.token = static_cast<std::uint16_t>(40 + mode);
            ms.mode = static_cast<proto::ControlMode>(mode);
            ASSERT_TRUE(client.send(ms));
            auto ack = client.waitFor<proto::CommandAckMsg>(
                2s, [&](const proto::CommandAckMsg& a) { return a.token == ms.token; });
            ASSERT_TRUE(ack.has_value());
            EXPECT_EQ(ack->result, proto::CommandResult::Ok);
            EXPECT_EQ(ack->mode, ms.mode);
        }
        // 1.5 s of firmware time (an emulator on a loaded host may run slower than real time).
        client.clearTelemetry();
        const auto giveUp = rwp::fwtest::Clock::now() + 10s;
        const auto& tel = client.telemetry();
        while (rwp::fwtest::Clock::now() < giveUp &&
               (tel.size() < 2 || tel.back().timeUs - tel.front().timeUs < 1500000U)) {
            client.heartbeatFor(100ms);
        }
        ASSERT_GT(tel.size(), 20U);
        ASSERT_GE(tel.back().timeUs - tel.front().timeUs, 1500000U) << "firmware stalled";
        const std::uint64_t half = tel.front().timeUs + (tel.back().timeUs - tel.front().timeUs) / 2;
        std::size_t firstHalf = 0;
        while (tel[firstHalf].timeUs < half) {
            ++firstHalf;
        }
        float amax = 0.0f;
        float wmax = 0.0f;
        for (std::size_t i = firstHalf; i < tel.size(); ++i) {
            amax = std::fmax(amax, std::fabs(tel[i].alpha));
            wmax = std::fmax(wmax, std::fabs(tel[i].thetaDot));
            EXPECT_EQ(tel[i].supervisorState, proto::SupervisorState::Armed) << "mode " << mode;
            EXPECT_EQ(tel[i].faultFlags & ~proto::fault::kLoopOverrun, 0U) << "mode " << mode;
            EXPECT_EQ(static_cast<int>(tel[i].mode), mode);
        }
        std::printf("mode %d: last %zu samples: |alpha| max %.4f rad, |theta_dot| max %.1f rad/s\n",
                    mode, tel.size() - firstHalf, static_cast<double>(amax), static_cast<double>(wmax));
        EXPECT_LT(amax, alphaBound) << "mode " << mode;
    }
}

TEST_F(FirmwarePty, ArmedLqrBalancesTheRealisticPendulumInEveryMode) {
    // Realistic plant: dead zone 0.13 and 2048 / 237.6 counts/rev. With backward-Euler
    // velocities at 1 kHz the continuous modes settle into a limit cycle of a few 0.01 rad
    // (quantized alpha_dot through K2, and the dead zone); it must stay well inside the limit.
    balanceInEveryMode(*this, m_client, 0.15f);
}

TEST_F(FirmwarePty, ArmedLqrBalancesTheIdealPendulumInEveryMode) {
    m_fw.stop();
    m_client.close();
    startFirmware({"--ideal"});
    balanceInEveryMode(*this, m_client, 0.01f);
}

constexpr bool kUnderQemu = std::string_view(RWP_FW_UNDER_TEST) == std::string_view("rwp-fw-qemu");

/// Send a message with a token and wait for its COMMAND_ACK.
template <typename Msg>
std::optional<proto::CommandAckMsg> commandAck(FwClient& client, const Msg& m) {
    if (!client.send(m)) {
        return std::nullopt;
    }
    return client.waitFor<proto::CommandAckMsg>(
        3s, [&](const proto::CommandAckMsg& a) { return a.token == m.token && a.command == Msg::kId; });
}

/// Heartbeat until the firmware's telemetry covers `us` more of its own time (an emulator on a
/// loaded host may run slower than real time).
void runFirmwareTime(FwClient& client, std::uint64_t us) {
    const auto giveUp = rwp::fwtest::Clock::now() + 15s;
    const auto& tel = client.telemetry();
    const std::uint64_t from = tel.empty() ? 0 : tel.back().timeUs;
    while (rwp::fwtest::Clock::now() < giveUp &&
           (tel.empty() || from == 0 || tel.back().timeUs < from + us)) {
        client.heartbeatFor(50ms);
    }
}

TEST_F(FirmwarePty, ArmedSwitchBetweenContinuousAndDiscreteCbfIsSmooth) {
    m_fw.stop();
    m_client.close();
    startFirmware({"--ideal", "--alpha0", "0.03"});
    ASSERT_TRUE(m_client.handshake(10s));
    ASSERT_EQ(setParam(proto::ParamId::LinkTimeout, 2.0f, 500).status, proto::ParamStatus::Ok);
    proto::ModeSetMsg ms;
    ms.token = 501;
    ms.mode = proto::ControlMode::LqrContinuousCbf;
    auto ack = commandAck(m_client, ms);
    ASSERT_TRUE(ack.has_value());
    ASSERT_EQ(ack->result, proto::CommandResult::Ok);
    const auto armed = armWhenHealthy(m_client, 510);
    ASSERT_TRUE(armed.has_value());
    ASSERT_EQ(armed->result, proto::CommandResult::Ok);
    // Keep it moving: alternating 0.04 rad pulses (alpha_max 0.087).
    proto::ReferenceProgramMsg ref;
    ref.token = 540;
    ref.flags = proto::reference_flag::kPeriodic | proto::reference_flag::kAlternate;
    ref.periodicStart = 0.1f;
    ref.periodicPeriod = 0.5f;
    ref.periodicWidth = 0.25f;
    ref.periodicAmplitude = 0.04f;
    ack = commandAck(m_client, ref);
    ASSERT_TRUE(ack.has_value());
    ASSERT_EQ(ack->result, proto::CommandResult::Ok);
    runFirmwareTime(m_client, 700000);

    const float alphaMax = getParam(static_cast<std::uint16_t>(proto::ParamId::AlphaMax), 541).value;
    std::uint16_t token = 550;
    for (const auto mode : {proto::ControlMode::LqrDiscreteCbf, proto::ControlMode::LqrContinuousCbf,
                            proto::ControlMode::LqrDiscreteCbf, proto::ControlMode::LqrContinuousCbf}) {
        m_client.clearTelemetry();
        m_client.pump(20ms);
        ms.token = token++;
        ms.mode = mode;
        ack = commandAck(m_client, ms);
        ASSERT_TRUE(ack.has_value());
        ASSERT_EQ(ack->result, proto::CommandResult::Ok);
        EXPECT_EQ(ack->state, proto::SupervisorState::Armed);
        const std::uint32_t switchTick = ack->tick;
        runFirmwareTime(m_client, 1200000);
        const auto& tel = m_client.telemetry();
        ASSERT_GT(tel.size(), 30U);
        float amax = 0.0f, dotMax = 0.0f, bmin = 1.0f, jump = 0.0f;
        std::uint64_t spacingAfter = 0;
        for (std::size_t i = 0; i < tel.size(); ++i) {
            const auto& t = tel[i];
            // loop_overrun is tested on its own (a loaded host can deschedule an emulator)
            EXPECT_EQ(t.faultFlags & ~proto::fault::kLoopOverrun, 0U) << "tick " << t.tick;
            EXPECT_EQ(t.supervisorState, proto::SupervisorState::Armed) << "tick " << t.tick;
            amax = std::fmax(amax, std::fabs(t.alpha));
            dotMax = std::fmax(dotMax, std::fabs(t.alphaDot));
            bmin = std::fmin(bmin, t.barrier);
            if (i > 0 && t.tick >= switchTick && t.tick <= switchTick + 3U) {
                jump = std::fmax(jump, std::fabs(t.u - tel[i - 1].u));
            }
            if (t.tick > switchTick) {
                EXPECT_EQ(t.mode, mode);
            }
        }
        // mean tick spacing after the switch (one interval can jitter under an emulator)
        std::size_t first = 0;
        while (first < tel.size() && tel[first].tick <= switchTick + 1U) {
            ++first;
        }
        ASSERT_LT(first + 10U, tel.size());
        spacingAfter = (tel.back().timeUs - tel[first].timeUs) / (tel.back().tick - tel[first].tick);
        std::printf("switch to mode %d at tick %u: |alpha| max %.4f, |alpha_dot| max %.3f, "
                    "min barrier %.5f, |u| step %.4f, tick spacing after %llu us\n",
                    static_cast<int>(mode), switchTick, static_cast<double>(amax),
                    static_cast<double>(dotMax), static_cast<double>(bmin),
                    static_cast<double>(jump), static_cast<unsigned long long>(spacingAfter));
        EXPECT_LT(amax, alphaMax);
        EXPECT_LT(dotMax, 2.0f) << "velocity estimate spike";
        EXPECT_GE(bmin, -1e-4f) << "barrier violated";
        EXPECT_LT(jump, 0.3f);
        const std::uint64_t expected = mode == proto::ControlMode::LqrDiscreteCbf ? 20000U : 1000U;
        EXPECT_NEAR(static_cast<double>(spacingAfter), static_cast<double>(expected),
                    0.25 * static_cast<double>(expected) + 200.0);
    }
}

TEST_F(FirmwarePty, PlantResetStandsThePendulumUpSoTheFailsafeCanBeCleared) {
    ASSERT_TRUE(m_client.handshake(10s));
    const auto armed = armWhenHealthy(m_client, 600);
    ASSERT_TRUE(armed.has_value());
    ASSERT_EQ(armed->result, proto::CommandResult::Ok);
    m_client.heartbeatFor(200ms);
    m_client.pump(500ms); // silent host: link_lost, the output is cut and the pendulum falls
    // Wait (with the host back) until the pendulum lies beyond fallen_alpha.
    const auto giveUp = rwp::fwtest::Clock::now() + 15s;
    bool down = false;
    while (!down && rwp::fwtest::Clock::now() < giveUp) {
        m_client.clearTelemetry();
        m_client.heartbeatFor(100ms);
        const auto& tel = m_client.telemetry();
        down = !tel.empty() && std::fabs(tel.back().alpha) > 1.0f;
    }
    ASSERT_TRUE(down) << "the pendulum did not fall";
    ASSERT_NE(m_client.telemetry().back().faultFlags & proto::fault::kLinkLost, 0U);
    proto::ClearFaultMsg clear;
    clear.token = 610;
    auto ack = commandAck(m_client, clear);
    ASSERT_TRUE(ack.has_value());
    EXPECT_EQ(ack->result, proto::CommandResult::FaultActive) << "fallen: condition present";

    ack = commandAck(m_client, proto::PlantResetMsg{611});
    ASSERT_TRUE(ack.has_value());
    ASSERT_EQ(ack->result, proto::CommandResult::Ok);
    m_client.clearTelemetry();
    m_client.heartbeatFor(100ms);
    ASSERT_FALSE(m_client.telemetry().empty());
    EXPECT_NEAR(m_client.telemetry().back().alpha, 0.069f, 0.01f) << "back at the scenario's alpha0";
    // Held by the hand, the default Kalman filter's free-pendulum model sees a steady
    // innovation and reports a small velocity bias (~0.08 rad/s); a difference across the jump
    // back from the fallen angle would be ~1000 rad/s.
    EXPECT_LT(std::fabs(m_client.telemetry().back().alphaDot), 0.15f) << "held, no difference spike";

    clear.token = 612;
    ack = commandAck(m_client, clear);
    ASSERT_TRUE(ack.has_value());
    EXPECT_EQ(ack->result, proto::CommandResult::Ok);
    const auto rearmed = armWhenHealthy(m_client, 620);
    ASSERT_TRUE(rearmed.has_value());
    EXPECT_EQ(rearmed->result, proto::CommandResult::Ok);
    // Armed again it refuses a reset.
    ack = commandAck(m_client, proto::PlantResetMsg{650});
    ASSERT_TRUE(ack.has_value());
    EXPECT_EQ(ack->result, proto::CommandResult::NotAllowedInState);
    m_client.clearTelemetry();
    m_client.heartbeatFor(500ms);
    ASSERT_FALSE(m_client.telemetry().empty());
    EXPECT_EQ(m_client.telemetry().back().supervisorState, proto::SupervisorState::Armed);
    EXPECT_LT(std::fabs(m_client.telemetry().back().alpha), 0.2f);
}

TEST_F(FirmwarePty, BootsWithoutALoopOverrun) {
    // Telemetry streams from boot, before any host frame: the first frames show the start-up.
    m_client.pump(400ms);
    const auto& tel = m_client.telemetry();
    ASSERT_FALSE(tel.empty());
    const std::size_t n = std::min<std::size_t>(tel.size(), 200);
    for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(tel[i].faultFlags & proto::fault::kLoopOverrun, 0U)
            << "tick " << tel[i].tick << " loop_time_max " << tel[i].loopTimeMaxUs;
    }
    std::printf("boot: first telemetry tick %u, loop_time_max %u us after %zu frames\n",
                tel.front().tick, tel[n - 1].loopTimeMaxUs, n);
    EXPECT_LT(tel[n - 1].loopTimeMaxUs, kTickUs);
}

TEST_F(FirmwarePty, AGenuinelySlowControlStepStillLatchesLoopOverrun) {
    if (!kUnderQemu) {
        GTEST_SKIP() << "the stall hook is in the QEMU image";
    }
    m_fw.stop();
    m_client.close();
    startFirmware({"--stall-at", "0.3", "--stall-us", "1500"});
    m_client.pump(1000ms);
    const auto& tel = m_client.telemetry();
    ASSERT_FALSE(tel.empty());
    EXPECT_NE(tel.back().faultFlags & proto::fault::kLoopOverrun, 0U);
    EXPECT_GT(tel.back().loopTimeMaxUs, kTickUs);
    EXPECT_EQ(tel.front().faultFlags & proto::fault::kLoopOverrun, 0U) << "only the slow step";
}

std::optional<proto::ParamHashMsg> paramHash(FwClient& client, std::uint16_t token) {
    if (!client.send(proto::ParamHashRequestMsg{token})) {
        return std::nullopt;
    }
    return client.waitFor<proto::ParamHashMsg>(
        3s, [&](const proto::ParamHashMsg& h) { return h.token == token; });
}

TEST_F(FirmwarePty, SavedParametersSurviveARestartAndACorruptStoreBootsOnDefaults) {
    if (kUnderQemu) {
        GTEST_SKIP() << "the QEMU image keeps its store in RAM (lost with the process)";
    }
    const std::string store = ::testing::TempDir() + "rwp_fw_store_" + std::to_string(::getpid()) + ".bin";
    std::remove(store.c_str());
    m_fw.stop();
    m_client.close();
    startFirmware({"--storage", store});
    ASSERT_TRUE(m_client.handshake(10s));
    auto h = paramHash(m_client, 700);
    ASSERT_TRUE(h.has_value());
    EXPECT_EQ(h->bootParams, proto::BootParams::NoRecord);
    ASSERT_EQ(setParam(proto::ParamId::Gamma, 12.5f, 701).status, proto::ParamStatus::Ok);
    ASSERT_EQ(setParam(proto::ParamId::AlphaMax, 0.07f, 702).status, proto::ParamStatus::Ok);
    auto ack = commandAck(m_client, proto::SaveParamsMsg{703});
    ASSERT_TRUE(ack.has_value());
    ASSERT_EQ(ack->result, proto::CommandResult::Ok);
    h = paramHash(m_client, 704);
    ASSERT_TRUE(h.has_value());
    const std::uint32_t saved = h->paramHash;

    // kill, restart on the same file: the handshake shows the saved values
    m_fw.stop();
    m_client.close();
    startFirmware({"--storage", store});
    auto id = m_client.handshake(10s);
    ASSERT_TRUE(id.has_value());
    EXPECT_EQ(id->paramHash, saved);
    h = paramHash(m_client, 710);
    ASSERT_TRUE(h.has_value());
    EXPECT_EQ(h->bootParams, proto::BootParams::Loaded);
    EXPECT_FLOAT_EQ(getParam(static_cast<std::uint16_t>(proto::ParamId::Gamma), 711).value, 12.5f);
    EXPECT_FLOAT_EQ(getParam(static_cast<std::uint16_t>(proto::ParamId::AlphaMax), 712).value, 0.07f);

    // a save while armed is refused with a reason
    const auto armed = armWhenHealthy(m_client, 720);
    ASSERT_TRUE(armed.has_value());
    ASSERT_EQ(armed->result, proto::CommandResult::Ok);
    ack = commandAck(m_client, proto::SaveParamsMsg{740});
    ASSERT_TRUE(ack.has_value());
    EXPECT_EQ(ack->result, proto::CommandResult::NotAllowedInState);

    // one flipped byte in the file: defaults, and the reason
    m_fw.stop();
    m_client.close();
    {
        std::FILE* f = std::fopen(store.c_str(), "r+b");
        ASSERT_NE(f, nullptr);
        ASSERT_EQ(std::fseek(f, 20, SEEK_SET), 0);
        const int c = std::fgetc(f);
        ASSERT_NE(c, EOF);
        ASSERT_EQ(std::fseek(f, 20, SEEK_SET), 0);
        std::fputc(c ^ 0x10, f);
        std::fclose(f);
    }
    startFirmware({"--storage", store});
    id = m_client.handshake(10s);
    ASSERT_TRUE(id.has_value());
    EXPECT_EQ(id->paramHash, proto::ParamSet{}.hash());
    h = paramHash(m_client, 750);
    ASSERT_TRUE(h.has_value());
    EXPECT_EQ(h->bootParams, proto::BootParams::BadCrc);
    EXPECT_FLOAT_EQ(getParam(static_cast<std::uint16_t>(proto::ParamId::Gamma), 751).value, 55.0f);
    m_fw.stop();
    std::remove(store.c_str());
}

TEST_F(FirmwarePty, WithoutAStoreSaveIsAnsweredAndTheBootFlagSaysWhy) {
    ASSERT_TRUE(m_client.handshake(10s));
    const auto h = paramHash(m_client, 800);
    ASSERT_TRUE(h.has_value());
    // SIL without --storage: no store; QEMU: a RAM store, empty at boot
    EXPECT_EQ(h->bootParams, kUnderQemu ? proto::BootParams::NoRecord : proto::BootParams::NoStorage);
    const auto ack = commandAck(m_client, proto::SaveParamsMsg{801});
    ASSERT_TRUE(ack.has_value());
    EXPECT_EQ(ack->result, kUnderQemu ? proto::CommandResult::Ok : proto::CommandResult::Unsupported);
}

} // namespace
