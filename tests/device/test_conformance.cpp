// The Link conformance suite (link_conformance.hpp) over the simulated board and rwp-fw-sil.
#include "link_conformance.hpp"

namespace rwp::test {
using ConformanceTargets = ::testing::Types<SimulatedTarget, SilTarget>;
INSTANTIATE_TYPED_TEST_SUITE_P(Conformance, LinkConformance, ConformanceTargets, TargetName);
} // namespace rwp::test

// --- the parts of the contract that apply to a replay ----------------------------------------
#include "device/recording/recorder.hpp"
#include "device/links/link_recording.hpp"
#include "device/links/replay_link.hpp"

#include <QTemporaryDir>

namespace rwp::test {

TEST(ReplayLinkConformance, IdentityPlaybackAndEveryRequestRefusedWithAReason) {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("run.csv"));
    {
        links::SimulatedLinkOptions o;
        o.freeRun = true;
        links::SimulatedLink live(o);
        recording::Recorder rec;
        live.open();
        ASSERT_TRUE(waitUntil([&] { return live.paramValues().complete(); }, 5000));
        ASSERT_TRUE(rec.start(path, rwp::links::recordingMetadata(live)));
        rwp::links::followLink(rec, live);
        ASSERT_TRUE(waitUntil([&] { return live.lastSampleTime() > 2.0; }, 10000));
        rec.detach();
        live.close();
        ASSERT_TRUE(rec.stop());
    }
    links::ReplayLink replay(path);
    LinkProbe probe(replay);
    replay.open();
    ASSERT_EQ(replay.state(), links::LinkState::Connected) << replay.stateReason().toStdString();
    EXPECT_TRUE(replay.paramValues().complete()) << "every parameter known from the file";
    links::PlaybackControl* p = replay.playback();
    ASSERT_NE(p, nullptr);
    EXPECT_TRUE(p->canSeek());
    EXPECT_FALSE(p->canStep());
    EXPECT_FALSE(p->canResetPlant());
    // a recording is read-only: every request finishes, refused, with a reason
    const links::ParamWriteResult w = probe.waitWrite(replay.writeParams({{pid(proto::ParamId::Gamma), 20.0f}}));
    EXPECT_FALSE(w.ok);
    EXPECT_FALSE(w.message.isEmpty());
    for (std::uint32_t id : {replay.arm(), replay.disarm(), replay.clearFault(),
                             replay.setMode(proto::ControlMode::LqrOnly),
                             replay.setReference(links::ReferenceProgram::paperPulses())}) {
        const links::CommandOutcome o = probe.waitCommand(id);
        EXPECT_FALSE(o.ok());
        EXPECT_FALSE(o.message.isEmpty());
    }
    p->setSpeed(20.0);
    ASSERT_TRUE(waitUntil([&] { return probe.samples.size() > 1500; }, 5000));
    for (std::size_t i = 1; i < probe.samples.size(); ++i) {
        ASSERT_GT(probe.samples[i].t_s, probe.samples[i - 1].t_s) << "source time, in order";
    }
    replay.close();
}

} // namespace rwp::test
