/// The three parts of the firmware application one at a time, over the FakeHal: the mailbox
/// and the telemetry ring (the tick/poll interface), the control loop, the parameter service
/// and the host server's dispatch table.

#include "firmware/app/control_loop.hpp"
#include "firmware/app/firmware_app.hpp"
#include "firmware/app/host_server.hpp"
#include "firmware/app/mailbox.hpp"
#include "firmware/app/param_service.hpp"
#include "firmware/app/telemetry_ring.hpp"
#include "firmware/hal/fake_hal.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace {

using namespace rwp::fw;
namespace proto = rwp::protocol;
namespace runtime = rwp::runtime;
using proto::MsgId;
using proto::ParamId;
using proto::ParamStatus;

constexpr auto kDisarmed = proto::SupervisorState::Disarmed;

std::uint16_t pid(ParamId id) { return static_cast<std::uint16_t>(id); }

// ---- mailbox ------------------------------------------------------------------------------

TEST(Mailbox, HandsARequestOverExactlyOnce) {
    Mailbox mb;
    EXPECT_TRUE(mb.empty());
    EXPECT_FALSE(mb.posted());
    mb.slot().kind = RequestKind::Disarm;
    mb.slot().token = 7;
    mb.post();
    EXPECT_FALSE(mb.empty());
    EXPECT_EQ(mb.state(), Mailbox::kPosted);
    // tick side: the first tick takes it ...
    ASSERT_TRUE(mb.posted());
    mb.slot().tick = 42;
    mb.markDone();
    // ... and no later tick sees it again
    EXPECT_FALSE(mb.posted());
    EXPECT_EQ(mb.state(), Mailbox::kDone);
    EXPECT_FALSE(mb.empty()); // poll has not answered yet: nothing new may be posted
    // poll side: the results are there, then the slot is free
    EXPECT_EQ(mb.slot().tick, 42U);
    EXPECT_EQ(mb.slot().token, 7U);
    mb.release();
    EXPECT_TRUE(mb.empty());
    EXPECT_FALSE(mb.posted());
}

// ---- telemetry ring -----------------------------------------------------------------------

TEST(TelemetryRing, DropsWhenFullAndFreesInOrder) {
    TelemetryRing ring;
    for (std::uint32_t i = 0; i < TelemetryRing::kSlots; ++i) {
        std::uint32_t head = 0;
        proto::TelemetryMsg* slot = ring.claim(head);
        ASSERT_NE(slot, nullptr);
        EXPECT_EQ(head, i);
        slot->tick = i;
        ring.publish(head);
    }
    std::uint32_t head = 0;
    EXPECT_EQ(ring.claim(head), nullptr); // full: dropped and counted
    EXPECT_EQ(ring.overruns(), 1U);
    ASSERT_EQ(ring.head(), TelemetryRing::kSlots);
    EXPECT_EQ(ring.tail(), 0U);
    EXPECT_EQ(ring.at(0).tick, 0U);
    ring.freeUpTo(1U);
    proto::TelemetryMsg* slot = ring.claim(head);
    ASSERT_NE(slot, nullptr); // one slot free again: the oldest one
    EXPECT_EQ(head, TelemetryRing::kSlots);
    EXPECT_EQ(slot, &ring.at(0));
    EXPECT_EQ(ring.overruns(), 1U);
}

// ---- control loop + parameter service, without the host server -----------------------------

class Loop : public ::testing::Test {
protected:
    void SetUp() override {
        m_hal.storageBytes = 0;
        m_params.begin();
        m_loop.begin(m_params.inForceSlot(), m_params.spareSlot());
    }
    void tick() {
        m_hal.nowUs += m_loop.tickPeriodUs();
        m_loop.tick();
    }
    FakeHal m_hal;
    ControlLoop m_loop{m_hal, 2048.0f, 237.6f, 0U};
    ParamService m_params{m_hal};
};

TEST_F(Loop, AppliesAPostedRequestAtOneTickOnly) {
    tick();
    Mailbox& mb = m_loop.mailbox();
    ASSERT_TRUE(mb.empty());
    mb.slot().kind = RequestKind::Disarm;
    mb.post();
    tick();
    ASSERT_EQ(mb.state(), Mailbox::kDone);
    const std::uint32_t appliedAt = mb.slot().tick;
    EXPECT_EQ(appliedAt, m_loop.tickCount());
    EXPECT_EQ(mb.slot().result, proto::CommandResult::Ok);
    tick();
    tick();
    EXPECT_EQ(mb.slot().tick, appliedAt); // not applied again
    EXPECT_EQ(mb.state(), Mailbox::kDone);
}

TEST_F(Loop, AConfigurationTakesEffectWholeAndSwapsTheSlots) {
    Mailbox& mb = m_loop.mailbox();
    runtime::RuntimeConfig* const spare = mb.slot().config;
    ASSERT_EQ(spare, m_params.spareSlot());
    ASSERT_EQ(m_params.proposeValue(pid(ParamId::TelemetryDecimation), 5.0f, kDisarmed, *spare),
              ParamStatus::Ok);
    EXPECT_NE(m_loop.config().telemetryDecimation, 5U); // nothing in force yet
    mb.slot().kind = RequestKind::Config;
    mb.slot().describeChange(m_loop.config());
    EXPECT_TRUE(mb.slot().decimationChanged);
    EXPECT_FALSE(mb.slot().periodChanged);
    const std::uint16_t epoch = m_loop.paramEpoch();
    mb.post();
    tick();
    ASSERT_EQ(mb.state(), Mailbox::kDone);
    EXPECT_EQ(&m_loop.config(), spare);                  // the built slot is in force now
    EXPECT_EQ(mb.slot().config, m_params.inForceSlot()); // the old one is the spare
    EXPECT_EQ(m_loop.config().telemetryDecimation, 5U);
    EXPECT_EQ(m_loop.paramEpoch(), epoch + 1U);
    EXPECT_EQ(mb.slot().epoch, epoch + 1U);
    tick();
    EXPECT_EQ(m_loop.paramEpoch(), epoch + 1U);
}

TEST_F(Loop, HandsEveryTelemetrySampleToPollAndKicksTheWatchdogOnlyWhilePollRuns) {
    TelemetryRing& ring = m_loop.telemetry();
    for (int i = 0; i < 3; ++i) {
        m_loop.hostSignals().pollCounter.fetch_add(1U);
        tick();
    }
    EXPECT_EQ(ring.head() - ring.tail(), 3U); // decimation 1 by default: one sample per tick
    EXPECT_EQ(ring.at(2).tick, m_loop.tickCount());
    EXPECT_EQ(m_hal.lastDuty, 0.0f);
    const std::uint32_t kicks = m_hal.watchdogKicks;
    EXPECT_GT(kicks, 0U);
    for (std::uint32_t t = 0; t <= ControlLoop::kPollWatchdogUs + 2000U; t += m_loop.tickPeriodUs()) {
        ring.freeUpTo(ring.head()); // keep the ring from filling; poll's counter stands still
        tick();
    }
    const std::uint32_t after = m_hal.watchdogKicks;
    tick();
    EXPECT_EQ(m_hal.watchdogKicks, after); // the main loop has not run for > 100 ms
}

// ---- parameter service --------------------------------------------------------------------

TEST(ParamService, RefusesAnInvalidSetAndLeavesTheCommittedSetUnchanged) {
    FakeHal hal;
    ParamService ps(hal);
    ps.begin();
    const std::uint32_t before = ps.committed().hash();
    const runtime::RuntimeConfig inForce = *ps.inForceSlot();
    runtime::RuntimeConfig out;
    // out of range, and a value that is in range but does not build (the Kalman filter has
    // no gains for a 2 ms period)
    EXPECT_EQ(ps.proposeValue(pid(ParamId::Gamma), -1.0f, kDisarmed, out), ParamStatus::OutOfRange);
    EXPECT_NE(ps.proposeValue(pid(ParamId::ControlPeriod), 0.002f, kDisarmed, out), ParamStatus::Ok);
    proto::ParamBatchMsg batch;
    batch.count = 2;
    batch.entries[0] = {pid(ParamId::Gamma), 20.0f};
    batch.entries[1] = {pid(ParamId::Gamma), 30.0f}; // the same id twice
    const ParamService::BatchVerdict v = ps.proposeBatch(batch, kDisarmed, out);
    EXPECT_EQ(v.status, ParamStatus::BadBatch);
    EXPECT_EQ(v.failedIndex, 1U);
    // nothing of it reached the committed set or the configuration in force
    EXPECT_EQ(ps.committed().hash(), before);
    EXPECT_EQ(ps.inForceSlot()->periodUs, inForce.periodUs);
    EXPECT_EQ(ps.inForceSlot()->telemetryDecimation, inForce.telemetryDecimation);
}

TEST(ParamService, AProposalIsInForceOnlyAfterCommit) {
    FakeHal hal;
    ParamService ps(hal);
    ps.begin();
    runtime::RuntimeConfig out;
    const float gamma = ps.committed().get(ParamId::Gamma);
    ASSERT_EQ(ps.proposeValue(pid(ParamId::Gamma), gamma + 1.0f, kDisarmed, out), ParamStatus::Ok);
    EXPECT_EQ(ps.committed().get(ParamId::Gamma), gamma);
    EXPECT_EQ(ps.reported(pid(ParamId::Gamma)), gamma);
    ps.commit();
    EXPECT_EQ(ps.committed().get(ParamId::Gamma), gamma + 1.0f);
    EXPECT_EQ(ps.reported(0xFFFF), 0.0f); // unknown id
}

TEST(ParamService, SavesRestoresAndRefusesWithoutAStore) {
    FakeHal hal;
    {
        ParamService ps(hal);
        ps.begin();
        EXPECT_EQ(ps.bootParams(), proto::BootParams::NoRecord);
        runtime::RuntimeConfig out;
        ASSERT_EQ(ps.proposeValue(pid(ParamId::Gamma), 12.5f, kDisarmed, out), ParamStatus::Ok);
        ps.commit();
        EXPECT_EQ(ps.save(), proto::CommandResult::Ok);
    }
    ParamService booted(hal);
    booted.begin();
    EXPECT_EQ(booted.bootParams(), proto::BootParams::Loaded);
    EXPECT_EQ(booted.committed().get(ParamId::Gamma), 12.5f);
    // the erase fails: the defaults are not proposed, nothing changes
    hal.storageFails = true;
    runtime::RuntimeConfig out;
    EXPECT_EQ(booted.proposeDefaults(out), proto::CommandResult::Unsupported);
    booted.commit();
    EXPECT_EQ(booted.committed().get(ParamId::Gamma), 12.5f);
    hal.storageFails = false;
    EXPECT_EQ(booted.proposeDefaults(out), proto::CommandResult::Ok);
    booted.commit();
    EXPECT_EQ(booted.committed().hash(), proto::ParamSet{}.hash());

    FakeHal none;
    none.storageBytes = 0;
    ParamService ps(none);
    ps.begin();
    EXPECT_EQ(ps.bootParams(), proto::BootParams::NoStorage);
    EXPECT_EQ(ps.save(), proto::CommandResult::Unsupported);
}

// ---- host server: the dispatch table --------------------------------------------------------

bool hostMaySend(const proto::MessageInfo* info) {
    return info != nullptr && info->direction != proto::Direction::FirmwareToHost;
}

TEST(HostServer, TheDispatchTableHasARowForExactlyTheHostMessages) {
    int rows = 0;
    for (int id = 0; id < 256; ++id) {
        const auto* info = proto::findMessage(static_cast<std::uint8_t>(id));
        const HostServer::Route* r = HostServer::route(static_cast<MsgId>(id));
        EXPECT_EQ(r != nullptr, hostMaySend(info)) << "message id " << id;
        if (r != nullptr) {
            ++rows;
            EXPECT_EQ(r->id, static_cast<MsgId>(id));
            EXPECT_NE(r->handle, nullptr);
        }
    }
    EXPECT_EQ(rows, 15);
}

/// The answer a host gets to each message (docs/protocol.md).
MsgId answerTo(MsgId id) {
    switch (id) {
    case MsgId::Hello:
        return MsgId::Identity;
    case MsgId::Heartbeat:
        return MsgId::Heartbeat;
    case MsgId::StatsRequest:
        return MsgId::Stats;
    case MsgId::ParamGet:
    case MsgId::ParamSet:
        return MsgId::ParamValue;
    case MsgId::ParamBatch:
        return MsgId::ParamBatchAck;
    case MsgId::ParamHashRequest:
        return MsgId::ParamHash;
    default:
        return MsgId::CommandAck;
    }
}

TEST(HostServer, AnswersEveryHostMessageOnceAndIgnoresFirmwareMessages) {
    for (int id = 0; id < 256; ++id) {
        const auto* info = proto::findMessage(static_cast<std::uint8_t>(id));
        if (info == nullptr) {
            continue;
        }
        FakeHal hal;
        FirmwareApp app(hal, FirmwareConfig{});
        app.begin();
        // the smallest payload the framing accepts, all zeros (token 0: no retry detection)
        std::vector<std::uint8_t> payload(info->minPayload, 0U);
        if (info->minPayload == 0U) {
            payload.push_back(0U); // a frame needs a payload byte
        }
        ASSERT_TRUE(hal.injectPayload(info->id, payload.data(), payload.size()));
        std::vector<MsgId> answers;
        for (int k = 0; k < 3; ++k) { // poll, tick (a request in the mailbox), poll
            hal.nowUs += app.tickPeriodUs();
            app.poll();
            app.tick();
            app.poll();
            hal.drainTx([&](const proto::FrameView& f) {
                if (f.id != MsgId::Telemetry) {
                    answers.push_back(f.id);
                }
            });
        }
        if (hostMaySend(info)) {
            ASSERT_EQ(answers.size(), 1U) << info->name;
            EXPECT_EQ(answers[0], answerTo(info->id)) << info->name;
        } else {
            EXPECT_TRUE(answers.empty()) << info->name; // not from a host: ignored, counted
        }
    }
}

TEST(HostServer, ARetryIsAnsweredAgainButAppliedOnce) {
    FakeHal hal;
    FirmwareApp app(hal, FirmwareConfig{});
    app.begin();
    proto::ParamSetMsg m;
    m.id = pid(ParamId::Gamma);
    m.token = 9;
    m.value = 21.0f;
    std::vector<proto::ParamValueMsg> answers;
    for (int attempt = 0; attempt < 2; ++attempt) {
        ASSERT_TRUE(hal.injectMessage(m));
        for (int k = 0; k < 2; ++k) {
            hal.nowUs += app.tickPeriodUs();
            app.poll();
            app.tick();
            app.poll();
        }
        hal.drainTx([&](const proto::FrameView& f) {
            proto::ParamValueMsg v;
            if (f.id == MsgId::ParamValue && proto::decodePayload(f.payload, f.length, v)) {
                answers.push_back(v);
            }
        });
    }
    ASSERT_EQ(answers.size(), 2U);
    EXPECT_EQ(answers[0].paramEpoch, 1U);
    EXPECT_EQ(answers[1].paramEpoch, 1U); // the cached answer: not a second change
    EXPECT_EQ(answers[1].tick, answers[0].tick);
    EXPECT_EQ(app.params().get(ParamId::Gamma), 21.0f);
}

} // namespace
