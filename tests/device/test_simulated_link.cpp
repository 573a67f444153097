// SimulatedLink: the demo (the real firmware on the simulated board), teaching controls, faults
// in the pipe. What every link must do is in test_link_conformance.cpp.
#include "core/protocol/version.hpp"
#include "device/recording/recording_metrics.hpp"
#include "device/links/simulated_link.hpp"
#include "device_test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace rwp::links;
using namespace rwp::recording;
using rwp::test::spin;
using rwp::test::waitUntil;
namespace proto = rwp::protocol;

namespace {

struct Collector {
    explicit Collector(Link& link) {
        QObject::connect(&link, &Link::samplesReady, [this](const SampleBatch& b) {
            ++batches;
            for (const Sample& s : b) {
                samples.push_back(s);
            }
        });
        QObject::connect(&link, &Link::paramWriteFinished,
                         [this](std::uint32_t id, const ParamWriteResult& r) { writes[id] = r; });
        QObject::connect(&link, &Link::commandFinished,
                         [this](std::uint32_t id, const CommandOutcome& o) { commands[id] = o; });
        QObject::connect(&link, &Link::stateChanged, [this](LinkState s, const QString& why) {
            states.push_back(s);
            reasons.push_back(why);
        });
    }
    std::vector<Sample> samples;
    int batches = 0;
    std::map<std::uint32_t, ParamWriteResult> writes;
    std::map<std::uint32_t, CommandOutcome> commands;
    std::vector<LinkState> states;
    QStringList reasons;

    ParamWriteResult waitWrite(std::uint32_t id, int ms = 3000) {
        EXPECT_TRUE(waitUntil([&] { return writes.count(id) != 0; }, ms)) << "no result " << id;
        return writes.count(id) != 0 ? writes[id] : ParamWriteResult{};
    }
    CommandOutcome waitCommand(std::uint32_t id, int ms = 3000) {
        EXPECT_TRUE(waitUntil([&] { return commands.count(id) != 0; }, ms)) << "no ack " << id;
        return commands.count(id) != 0 ? commands[id] : CommandOutcome{};
    }
};

std::uint16_t pid(proto::ParamId id) { return static_cast<std::uint16_t>(id); }

} // namespace

TEST(SimulatedLink, DemoRunsThePaperScenarioInRealTimeAndStaysSafe) {
    SimulatedLink link; // the default demo
    Collector c(link);
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 2000));
    EXPECT_TRUE(link.identity().valid);
    EXPECT_EQ(link.identity().target, proto::FirmwareTarget::Simulated);
    spin(3000);
    link.close();
    ASSERT_GT(c.samples.size(), 2500u); // ~1 kHz for 3 s
    const double span = c.samples.back().t_s - c.samples.front().t_s;
    EXPECT_GT(span, 2.5);
    EXPECT_LT(span, 3.8) << "paced to real time";
    EXPECT_EQ(c.samples.size(), static_cast<std::size_t>(std::lround(span * 1000.0)) + 1)
        << "every tick delivered";
    EXPECT_LT(static_cast<double>(c.samples.size()) / c.batches, 100.0) << "batched, not per sample";
    EXPECT_GT(static_cast<double>(c.samples.size()) / c.batches, 2.0) << "batched, not per sample";
    EXPECT_NEAR(c.samples.front().alpha, 0.069f, 0.005f);
    // the board boots disarmed; the link arms it once the firmware's healthy-link rule allows
    // (FirmwareApp::kLinkHealthyUs), after running the first 0.55 s of simulated time at once
    std::size_t armedAt = c.samples.size();
    for (std::size_t i = 0; i < c.samples.size(); ++i) {
        if (c.samples[i].supervisor == proto::SupervisorState::Armed) {
            armedAt = i;
            break;
        }
    }
    ASSERT_LT(armedAt, c.samples.size()) << "the demo arms";
    EXPECT_GE(c.samples[armedAt].t_s, 0.5);
    EXPECT_LT(c.samples[armedAt].t_s, 0.7);
    bool active = false;
    bool pulse = false;
    float maxAlpha = 0.0f;
    for (std::size_t i = 1; i < c.samples.size(); ++i) {
        const Sample& s = c.samples[i];
        EXPECT_NEAR(s.t_s - c.samples[i - 1].t_s, 0.001, 1e-9) << "source time, 1 kHz";
        if (i < armedAt) {
            EXPECT_EQ(s.supervisor, proto::SupervisorState::Disarmed);
            EXPECT_EQ(s.u, 0.0f);
            // held at alpha0: the reading does not change; the reported angle is the Kalman
            // estimate (the default estimator), which settles on it within a fraction of a count
            EXPECT_NEAR(s.alpha, c.samples.front().alpha, 1e-3f) << "held at alpha0 until armed";
            continue;
        }
        EXPECT_EQ(s.mode, proto::ControlMode::LqrContinuousCbf);
        EXPECT_EQ(s.supervisor, proto::SupervisorState::Armed);
        active = active || s.cbfActive;
        pulse = pulse || std::fabs(s.alphaRef) > 0.1f;
        maxAlpha = std::max(maxAlpha, std::fabs(s.alpha));
    }
    EXPECT_TRUE(active) << "the CBF acts in the demo";
    EXPECT_TRUE(pulse) << "the +-0.14 rad pulse reference runs (first pulse at 2 s)";
    EXPECT_LT(maxAlpha, 0.087f + 0.005f) << "continuous CBF keeps |alpha| <= alpha_max";
    const LinkStats st = link.stats();
    EXPECT_GT(st.samples, 2500u);
}

TEST(SimulatedLink, ParametersAreValidatedLikeTheFirmwareAndReadBack) {
    SimulatedLinkOptions o;
    o.autoArm = false;
    SimulatedLink link(o);
    Collector c(link);
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 2000));
    ASSERT_TRUE(waitUntil([&] { return link.paramValues().complete(); }, 2000));

    // accepted: value in force read back, cache and signal updated
    const std::uint32_t ok = link.writeParams({{pid(proto::ParamId::Gamma), 12.5f},
                                              {pid(proto::ParamId::C1), 0.75f}});
    ParamWriteResult r = c.waitWrite(ok);
    EXPECT_TRUE(r.ok) << r.message.toStdString();
    ASSERT_EQ(r.results.size(), 2);
    EXPECT_EQ(r.results[0].inForce, 12.5f);
    EXPECT_EQ(r.results[1].inForce, 0.75f);
    EXPECT_GE(r.appliedAt_s, 0.0);
    EXPECT_EQ(link.paramValues().value(proto::ParamId::Gamma).value_or(0.0f), 12.5f);

    // refused: out of range, with the reason; the whole group stays unapplied
    const std::uint32_t bad = link.writeParams({{pid(proto::ParamId::Gamma), 20.0f},
                                               {pid(proto::ParamId::C1), -1.0f}});
    r = c.waitWrite(bad);
    EXPECT_FALSE(r.ok);
    ASSERT_EQ(r.results.size(), 2);
    EXPECT_EQ(r.results[1].status, proto::ParamStatus::OutOfRange);
    EXPECT_TRUE(r.results[1].error.contains(QStringLiteral("out of range"))) << r.results[1].error.toStdString();
    EXPECT_EQ(r.results[0].status, proto::ParamStatus::BadBatch);
    EXPECT_EQ(r.results[0].inForce, 12.5f) << "old value stays";
    EXPECT_TRUE(r.message.contains(QStringLiteral("c1")));

    // NaN, unknown id, non-integral integer
    r = c.waitWrite(link.writeParams({{pid(proto::ParamId::Gamma), std::nanf("")}}));
    EXPECT_EQ(r.results.value(0).status, proto::ParamStatus::NonFinite);
    r = c.waitWrite(link.writeParams({{999, 1.0f}}));
    EXPECT_EQ(r.results.value(0).status, proto::ParamStatus::UnknownId);
    r = c.waitWrite(link.writeParams({{pid(proto::ParamId::TelemetryDecimation), 2.5f}}));
    EXPECT_EQ(r.results.value(0).status, proto::ParamStatus::NotIntegral);

    // a kRequiresDisarmed parameter is refused while armed (control_period, and the estimator:
    // the default Kalman filter has built-in gains for 1 ms and 20 ms only, so a 2 ms period
    // goes with backward Euler or a host-designed gain set, docs/firmware.md)
    spin(600); // the simulated link is healthy after 500 ms
    EXPECT_TRUE(c.waitCommand(link.arm()).ok());
    r = c.waitWrite(link.writeParams({{pid(proto::ParamId::ControlPeriod), 0.002f}}));
    EXPECT_EQ(r.results.value(0).status, proto::ParamStatus::NotAllowedInState);
    r = c.waitWrite(link.writeParams({{pid(proto::ParamId::Estimator), 0.0f}}));
    EXPECT_EQ(r.results.value(0).status, proto::ParamStatus::NotAllowedInState);
    EXPECT_TRUE(c.waitCommand(link.disarm()).ok());
    r = c.waitWrite(link.writeParams({{pid(proto::ParamId::ControlPeriod), 0.002f}}));
    EXPECT_FALSE(r.ok) << "no Kalman gains at 2 ms";
    r = c.waitWrite(link.writeParams({{pid(proto::ParamId::Estimator), 0.0f},
                                      {pid(proto::ParamId::ControlPeriod), 0.002f}}));
    EXPECT_TRUE(r.ok) << r.message.toStdString();
    link.close();
}

TEST(SimulatedLink, SaveToBoardAndRestoreDefaultsWorkOnTheSimulatedBoard) {
    SimulatedLinkOptions o;
    o.autoArm = false;
    SimulatedLink link(o);
    Collector c(link);
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.identity().bootParams.has_value(); }, 3000));
    EXPECT_EQ(*link.identity().bootParams, proto::BootParams::NoRecord); // RAM store, empty
    ASSERT_TRUE(waitUntil([&] { return link.paramValues().complete(); }, 2000));
    const float gammaDefault = proto::findParam(proto::ParamId::Gamma)->defaultValue;
    ASSERT_NE(gammaDefault, 12.5f);
    ASSERT_TRUE(c.waitWrite(link.writeParams({{pid(proto::ParamId::Gamma), 12.5f}})).ok);
    const CommandOutcome saved = c.waitCommand(link.saveParams());
    EXPECT_TRUE(saved.ok()) << saved.message.toStdString();
    EXPECT_EQ(saved.command, Command::SaveParams);
    EXPECT_EQ(link.paramValues().value(proto::ParamId::Gamma).value_or(0.0f), 12.5f);
    const CommandOutcome restored = c.waitCommand(link.restoreDefaults());
    EXPECT_TRUE(restored.ok()) << restored.message.toStdString();
    EXPECT_EQ(restored.command, Command::RestoreDefaults);
    // completed by the readback: the cache already holds the defaults
    EXPECT_EQ(link.paramValues().value(proto::ParamId::Gamma).value_or(0.0f), gammaDefault);
    link.close();
}

TEST(SimulatedLink, SupervisorLatchesFaultsAndRefusesToArm) {
    SimulatedLinkOptions o;
    o.autoArm = true;
    SimulatedLink link(o);
    Collector c(link);
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 2000));
    spin(200);
    // the pendulum is at ~0.069 rad: a fallen limit of 0.05 rad trips at once
    ParamWriteResult r = c.waitWrite(link.writeParams({{pid(proto::ParamId::FallenAlpha), 0.05f}}));
    ASSERT_TRUE(r.ok) << r.message.toStdString();
    ASSERT_TRUE(waitUntil([&] {
        return !c.samples.empty() && c.samples.back().supervisor == proto::SupervisorState::FaultLatched;
    }, 2000)) << "max |alpha| seen " << (c.samples.empty() ? 0.0f : c.samples.back().alpha);
    EXPECT_NE(c.samples.back().faults & proto::fault::kPendulumFallen, 0u);
    EXPECT_EQ(c.samples.back().u, 0.0f) << "output exactly 0 when a fault is latched";
    CommandOutcome a = c.waitCommand(link.arm());
    EXPECT_EQ(a.result, proto::CommandResult::FaultLatched);
    // restore the limit; the pendulum has fallen to the stop, so the condition is still present
    EXPECT_TRUE(c.waitWrite(link.writeParams({{pid(proto::ParamId::FallenAlpha), 0.5f}})).ok);
    spin(800);
    CommandOutcome cl = c.waitCommand(link.clearFault());
    EXPECT_EQ(cl.result, proto::CommandResult::FaultActive) << cl.message.toStdString();
    link.resetPlant();
    spin(50);
    cl = c.waitCommand(link.clearFault());
    EXPECT_TRUE(cl.ok()) << cl.message.toStdString();
    EXPECT_EQ(cl.state, proto::SupervisorState::Disarmed);
    a = c.waitCommand(link.arm());
    EXPECT_TRUE(a.ok()) << a.message.toStdString();
    EXPECT_EQ(a.state, proto::SupervisorState::Armed);
    link.close();
}

TEST(SimulatedLink, PauseAndSingleStep) {
    SimulatedLinkOptions o;
    o.startPaused = true;
    SimulatedLink link(o);
    Collector c(link);
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 2000));
    spin(200);
    EXPECT_TRUE(c.samples.empty()) << "paused: nothing runs";
    link.step(5);
    ASSERT_TRUE(waitUntil([&] { return c.samples.size() >= 5; }, 1000));
    spin(100);
    ASSERT_EQ(c.samples.size(), 5u);
    EXPECT_EQ(c.samples[4].tick, 5u);
    link.setSpeed(4.0);
    link.resume();
    ASSERT_TRUE(waitUntil([&] { return c.samples.size() > 50; }, 3000));
    // 4x: simulated time runs four times as fast as the wall clock (measured over 1 s from the
    // first batch after the resume, so a late resume on a loaded host does not count)
    QElapsedTimer wall;
    wall.start();
    const double t0 = c.samples.back().t_s;
    spin(1000);
    const double rate = (c.samples.back().t_s - t0) / (static_cast<double>(wall.elapsed()) * 1e-3);
    link.close();
    EXPECT_NEAR(rate, 4.0, 0.6);
    for (std::size_t i = 1; i < c.samples.size(); ++i) {
        ASSERT_EQ(c.samples[i].tick, c.samples[i - 1].tick + 1) << "every tick delivered";
    }
}

TEST(SimulatedLink, SeededFaultInjectionDropsCorruptsAndStalls) {
    SimulatedLinkOptions o;
    o.faults.dropProbability = 0.1;
    o.faults.corruptProbability = 0.05;
    o.faults.seed = 7;
    SimulatedLink link(o);
    Collector c(link);
    link.open();
    spin(1500);
    const LinkStats st = link.stats();
    EXPECT_GT(st.lostBySeqGap, 60u);
    EXPECT_GT(st.badFrames, 30u);
    std::size_t gaps = 0;
    for (std::size_t i = 1; i < c.samples.size(); ++i) {
        gaps += c.samples[i].tick - c.samples[i - 1].tick - 1;
    }
    // every missing telemetry tick is a sequence gap the host saw (a corrupted frame is a bad
    // frame and a gap); the gaps the host counted beyond the telemetry are the few other frames
    // (heartbeat echoes, statistics) and at most one pacing batch after the last delivered one
    EXPECT_LE(gaps, st.lostBySeqGap);
    EXPECT_GE(gaps + 40, st.lostBySeqGap);

    // a stall longer than the liveness timeout: Lost, then back without user action
    FaultInjection f;
    f.stallProbability = 1000.0; // certain at the next batch
    f.stallMs = 400;
    link.setFaultInjection(f);
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Lost; }, 2000));
    f.stallProbability = 0.0;
    link.setFaultInjection(f);
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 2000));
    link.close();
}

TEST(SimulatedLink, FakeVersionMismatchNamesBothVersions) {
    SimulatedLinkOptions o;
    o.protocolVersion = 99;
    SimulatedLink link(o);
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::VersionMismatch; }, 2000));
    const QString why = link.stateReason();
    EXPECT_TRUE(why.contains(QStringLiteral("99"))) << why.toStdString();
    EXPECT_TRUE(why.contains(QStringLiteral("v%1").arg(proto::kProtocolVersion))) << why.toStdString();
    link.close();
    EXPECT_EQ(link.state(), LinkState::Disconnected);
}

// Issue 23: "filter on" counts only ticks where the filter can act (armed, no fault, a CBF mode).
// An LQR-only session that starts disarmed (u = 0 while u_nom is not: the rule before counted
// those) and then runs armed shows filter on = 0, and so does the run's summary strip.
TEST(SimulatedLink, LqrOnlySessionShowsNoTimeWithTheFilterOn) {
    SimulatedLinkOptions o;
    o.mode = proto::ControlMode::LqrOnly;
    o.freeRun = true;
    SimulatedLink link(o);
    Collector c(link);
    link.open();
    ASSERT_TRUE(waitUntil([&] {
        return !c.samples.empty() && c.samples.back().t_s > 3.0;
    }, 20000));
    link.close();
    std::size_t disarmedDiffering = 0;
    std::size_t armed = 0;
    Recording r;
    for (const Sample& s : c.samples) {
        ASSERT_EQ(s.mode, proto::ControlMode::LqrOnly);
        if (s.supervisor != proto::SupervisorState::Armed &&
            std::fabs(s.u - std::clamp(s.uNom, -1.0f, 1.0f)) > 1e-3f) {
            ++disarmedDiffering; // what the old rule counted as "the filter changed u"
        }
        armed += s.supervisor == proto::SupervisorState::Armed ? 1U : 0U;
        EXPECT_FALSE(filterChangedU(s));
        r.samples.push_back(s);
    }
    ASSERT_GT(disarmedDiffering, 10u) << "the session must have disarmed ticks with u != u_nom";
    ASSERT_GT(armed, 1000u) << "and armed ones";
    const rwp::metrics::Report rep = analyzeRecording(r, rwp::metrics::Options{});
    EXPECT_EQ(rep.run.timeFiltered, 0.0);
    EXPECT_EQ(rep.run.duActiveSteps, 0u);
}
