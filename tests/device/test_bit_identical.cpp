// The simulated link and rwp-fw-sil are the same board: driven with the same requests at the
// same ticks they produce bit-identical telemetry (every field, faults and QP status
// included), for the ideal and the realistic rig, across a mode switch (continuous 1 kHz ->
// discrete Ts -> continuous, armed) and a parameter change. The SIL runs first on its own
// (wall-clock paced) and reports the tick at which each request took effect; the simulated
// link is then single-stepped so that the same requests reach its board before the same ticks.
#include "device/links/simulated_link.hpp"
#include "serial_test_common.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <map>

using namespace rwp::links;
using namespace rwp::recording;
using namespace rwp::test;
namespace proto = rwp::protocol;

namespace {

/// A request of the scenario and the board tick at which it took effect on the SIL.
struct Event {
    std::uint32_t tick = 0;
    std::function<std::uint32_t(Link&)> send;
    bool isWrite = false;
};

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// The first field that differs, or empty.
std::string difference(const Sample& a, const Sample& b) {
#define RWP_FIELD(f)                                                                               \
    if (!(a.f == b.f)) {                                                                           \
        return #f;                                                                                 \
    }
#define RWP_FLOAT(f)                                                                               \
    if (!sameBits(a.f, b.f)) {                                                                     \
        return #f " " + std::to_string(a.f) + " vs " + std::to_string(b.f);                       \
    }
    if (std::memcmp(&a.t_s, &b.t_s, sizeof a.t_s) != 0) {
        return "t_s";
    }
    RWP_FIELD(tick)
    RWP_FLOAT(alpha)
    RWP_FLOAT(alphaDot)
    RWP_FLOAT(theta)
    RWP_FLOAT(thetaDot)
    RWP_FLOAT(alphaRef)
    RWP_FLOAT(u)
    RWP_FLOAT(uNom)
    RWP_FLOAT(barrier)
    RWP_FIELD(faults)
    RWP_FIELD(loopTimeUs)
    RWP_FIELD(loopTimeMaxUs)
    RWP_FIELD(paramEpoch)
    RWP_FIELD(mode)
    RWP_FIELD(qpStatus)
    RWP_FIELD(supervisor)
    RWP_FIELD(qpIterations)
    RWP_FIELD(cbfActive)
    RWP_FIELD(cbfEnabled)
    RWP_FIELD(referenceActive)
#undef RWP_FIELD
#undef RWP_FLOAT
    return {};
}

void runScenario(bool ideal) {
    FirmwareProcess fw(binaryPath("rwp-fw-sil"));
    RWP_REQUIRE_BINARY(fw);
    QStringList args{QStringLiteral("--quiet"), QStringLiteral("--seed"), QStringLiteral("5")};
    if (ideal) {
        args << QStringLiteral("--ideal");
    }
    ASSERT_TRUE(fw.start(args)) << fw.error().toStdString();

    // --- 1. the SIL over its PTY, paced by the wall clock ------------------------------------
    std::vector<Event> events;
    std::map<std::uint32_t, Sample> sil;
    {
        // no retry on a loaded host: a resent request would reach the board twice
        SerialLinkOptions so;
        so.requestTimeoutMs = 3000;
        so.livenessTimeoutMs = 3000;
        SerialLink link(fw.path(), so);
        LinkProbe probe(link);
        link.open();
        ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 5000));
        auto command = [&](std::function<std::uint32_t(Link&)> f) {
            const CommandOutcome o = probe.waitCommand(f(link), 10000);
            ASSERT_TRUE(o.ok()) << o.message.toStdString();
            ASSERT_EQ(o.attempts, 1);
            events.push_back({o.tick, f, false});
        };
        auto write = [&](std::function<std::uint32_t(Link&)> f) {
            const ParamWriteResult r = probe.waitWrite(f(link), 10000);
            ASSERT_TRUE(r.ok) << r.message.toStdString();
            ASSERT_LE(r.attempts, 2); // the batch once, then its readback
            events.push_back({r.appliedTick, f, true});
        };
        spin(100);
        // the board's link failsafe at its most lenient: a host starved for a moment (loaded
        // machine, sanitizer) must not trip it on one side only
        write([](Link& l) { return l.writeParams({{pid(proto::ParamId::LinkTimeout), 2.0f}}); });
        spin(100);
        command([](Link& l) { return l.setMode(proto::ControlMode::LqrContinuousCbf); });
        spin(100);
        command([](Link& l) {
            return l.setReference(ReferenceProgram::paperPeriodic(0.14f, 0.8f, 0.2f, 0.3f));
        });
        spin(600);
        const CommandOutcome armed = probe.armWhenHealthy(link);
        ASSERT_TRUE(armed.ok()) << armed.message.toStdString();
        events.push_back({armed.tick, [](Link& l) { return l.arm(); }, false});
        spin(900);
        command([](Link& l) { return l.setMode(proto::ControlMode::LqrDiscreteCbf); });
        spin(700);
        write([](Link& l) {
            return l.writeParams({{pid(proto::ParamId::GammaD), 0.3f}, {pid(proto::ParamId::Gamma), 40.0f}});
        });
        spin(500);
        command([](Link& l) { return l.setMode(proto::ControlMode::LqrContinuousCbf); });
        spin(800);
        link.close();
        for (const Sample& s : probe.samples) {
            sil[s.tick] = s;
        }
    }
    fw.stop();
    ASSERT_GT(sil.size(), 1500u);
    for (std::size_t i = 1; i < events.size(); ++i) {
        // each request is complete (ack, readback) before the next one is sent
        ASSERT_GT(events[i].tick, events[i - 1].tick + 5) << "requests far apart";
    }

    // --- 2. the simulated link, single-stepped to the same ticks ------------------------------
    SimulatedLinkOptions o;
    o.ideal = ideal;
    o.seed = 5;
    o.applyScenario = false;
    o.autoArm = false;
    o.startPaused = true;
    SimulatedLink sim(o);
    LinkProbe simProbe(sim);
    sim.open();
    ASSERT_TRUE(waitUntil([&] { return sim.state() == LinkState::Connected; }, 5000));
    std::uint32_t done = 0;
    auto stepTo = [&](std::uint32_t tick) {
        if (tick > done) {
            sim.step(static_cast<int>(tick - done));
            done = tick;
        }
        ASSERT_TRUE(waitUntil([&] {
            return !simProbe.samples.empty() && simProbe.samples.back().tick >= done;
        }, 20000)) << "simulated board at tick " << done;
    };
    for (const Event& e : events) {
        // the request reaches the board after tick E-2 and is posted by the poll after tick
        // E-1, like a request the SIL read between ticks E-1 and E
        stepTo(e.tick - 2);
        const std::uint32_t id = e.send(sim);
        if (e.isWrite) {
            (void)id;
        }
    }
    stepTo(sil.rbegin()->first);
    sim.close();
    for (const auto& kv : simProbe.writes) {
        EXPECT_TRUE(kv.second.ok) << kv.second.message.toStdString();
    }
    for (const auto& kv : simProbe.commands) {
        EXPECT_TRUE(kv.second.ok()) << kv.second.message.toStdString();
    }

    // --- 3. tick by tick ----------------------------------------------------------------------
    std::map<std::uint32_t, Sample> simulated;
    for (const Sample& s : simProbe.samples) {
        simulated[s.tick] = s;
    }
    std::size_t compared = 0;
    std::size_t armedDiscrete = 0;
    for (const auto& [tick, s] : sil) {
        const auto it = simulated.find(tick);
        ASSERT_NE(it, simulated.end()) << "the simulated board has no tick " << tick;
        const std::string d = difference(s, it->second);
        ASSERT_TRUE(d.empty()) << "tick " << tick << ": " << d;
        ++compared;
        if (s.mode == proto::ControlMode::LqrDiscreteCbf && s.supervisor == proto::SupervisorState::Armed) {
            ++armedDiscrete;
        }
    }
    EXPECT_GT(armedDiscrete, 20u) << "the comparison covers the armed discrete mode";
    EXPECT_EQ(simulated.at(events.back().tick).mode, proto::ControlMode::LqrContinuousCbf);
    std::printf("[ BITS ] %s rig: %zu ticks identical, %zu events at ticks", ideal ? "ideal" : "realistic",
                compared, events.size());
    for (const Event& e : events) {
        std::printf(" %u", e.tick);
    }
    std::printf("\n");
}

} // namespace

TEST(SimulatedLinkBitIdentical, IdealRigMatchesTheSilTickByTick) { runScenario(true); }

TEST(SimulatedLinkBitIdentical, RealisticRigMatchesTheSilTickByTick) { runScenario(false); }
