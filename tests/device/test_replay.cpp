// ReplayLink: a recording of the SimulatedLink plays back through the Link interface.
#include "device/recording/recorder.hpp"
#include "device/links/link_recording.hpp"
#include "device/links/replay_link.hpp"
#include "device/links/simulated_link.hpp"
#include "device_test_util.hpp"

#include <QFile>
#include <QTemporaryDir>

#include <gtest/gtest.h>

using namespace rwp::links;
using namespace rwp::recording;
using rwp::test::spin;
using rwp::test::waitUntil;

namespace {

/// Records ~1.2 s of the demo with one parameter change; returns the samples the link emitted.
std::vector<Sample> recordDemo(const QString& path) {
    SimulatedLink link;
    Recorder rec;
    std::vector<Sample> seen;
    QObject::connect(&link, &Link::samplesReady, [&](const SampleBatch& b) {
        seen.insert(seen.end(), b.begin(), b.end());
    });
    link.open();
    // the demo's scenario (mode, reference) and its arm are done before the recording starts
    EXPECT_TRUE(waitUntil([&] {
        return link.paramValues().complete() && !seen.empty() &&
               seen.back().supervisor == rwp::protocol::SupervisorState::Armed;
    }, 5000));
    EXPECT_TRUE(rec.start(path, rwp::links::recordingMetadata(link)));
    rwp::links::followLink(rec, link);
    spin(600);
    (void)link.writeParams({{static_cast<std::uint16_t>(rwp::protocol::ParamId::Gamma), 20.0f}});
    spin(600);
    rec.detach();
    link.close();
    EXPECT_TRUE(rec.stop());
    return seen;
}

} // namespace

TEST(ReplayLink, PlaysARecordingBackFasterWithTheSameSamplesAndParameters) {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("demo.csv"));
    const std::vector<Sample> live = recordDemo(path);
    ASSERT_GT(live.size(), 1000u);

    ReplayLink replay(path);
    std::vector<Sample> played;
    std::vector<std::pair<std::uint16_t, double>> changes;
    QObject::connect(&replay, &Link::samplesReady, [&](const SampleBatch& b) {
        played.insert(played.end(), b.begin(), b.end());
    });
    QObject::connect(&replay, &Link::paramValueChanged,
                     [&](std::uint16_t id, float, double t) { changes.emplace_back(id, t); });
    bool finished = false;
    QObject::connect(&replay, &ReplayLink::finished, [&] { finished = true; });
    replay.setSpeed(10.0);
    replay.open();
    ASSERT_EQ(replay.state(), LinkState::Connected) << replay.stateReason().toStdString();
    EXPECT_EQ(replay.paramValues().value(rwp::protocol::ParamId::Gamma).value_or(0.0f), 55.0f);
    ASSERT_TRUE(waitUntil([&] { return finished; }, 3000)) << "10x: 1.2 s plays in ~0.12 s";
    const Recording& rec = replay.recording();
    ASSERT_EQ(played.size(), rec.samples.size());
    // every recorded sample is one the link emitted, bit for bit, in order
    std::size_t j = 0;
    while (j < live.size() && live[j].t_s != played.front().t_s) {
        ++j;
    }
    ASSERT_LT(j, live.size());
    for (std::size_t i = 0; i < played.size() && j + i < live.size(); ++i) {
        EXPECT_EQ(played[i].t_s, live[j + i].t_s);
        EXPECT_EQ(played[i].alpha, live[j + i].alpha);
        EXPECT_EQ(played[i].u, live[j + i].u);
        EXPECT_EQ(played[i].barrier, live[j + i].barrier);
    }
    // the parameter change is replayed at the time it took effect
    ASSERT_EQ(rec.params.size(), 1u);
    EXPECT_EQ(rec.params[0].name, "gamma");
    bool sawGamma = false;
    for (const auto& c : changes) {
        if (c.first == static_cast<std::uint16_t>(rwp::protocol::ParamId::Gamma) && c.second > 0.0) {
            sawGamma = true;
            EXPECT_DOUBLE_EQ(c.second, rec.params[0].t_s);
        }
    }
    EXPECT_TRUE(sawGamma);
    EXPECT_EQ(replay.paramValues().value(rwp::protocol::ParamId::Gamma).value_or(0.0f), 20.0f);
    // the '# param' line sits right before the first sample computed with the new value (the
    // CSV has no epoch column: look the sample up in what the link emitted)
    const std::size_t at = rec.params[0].beforeSample;
    ASSERT_LT(at, rec.samples.size());
    ASSERT_GT(at, 0u);
    std::size_t k = 0;
    while (k < live.size() && live[k].t_s != rec.samples[at].t_s) {
        ++k;
    }
    ASSERT_LT(k, live.size());
    ASSERT_GT(k, 0u);
    EXPECT_EQ(live[k].paramEpoch, live[k - 1].paramEpoch + 1);
}

TEST(ReplayLink, SeekAndCommandsAreRefused) {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("demo.csv"));
    (void)recordDemo(path);
    ReplayLink replay(path);
    std::vector<Sample> played;
    QObject::connect(&replay, &Link::samplesReady, [&](const SampleBatch& b) {
        played.insert(played.end(), b.begin(), b.end());
    });
    replay.open();
    replay.pause();
    const double mid = 0.5 * (replay.startTime() + replay.endTime());
    replay.seek(mid);
    replay.playToEnd();
    ASSERT_FALSE(played.empty());
    EXPECT_GE(played.front().t_s, mid);
    EXPECT_LT(played.front().t_s, mid + 0.0011);
    bool refused = false;
    QObject::connect(&replay, &Link::commandFinished, [&](std::uint32_t, const CommandOutcome& o) {
        refused = o.result == rwp::protocol::CommandResult::Unsupported;
    });
    (void)replay.arm();
    ASSERT_TRUE(waitUntil([&] { return refused; }, 1000));
    // a recording has no board to keep parameters on: refused at once, in words
    for (const bool save : {true, false}) {
        refused = false;
        const std::uint32_t id = save ? replay.saveParams() : replay.restoreDefaults();
        EXPECT_NE(id, 0u);
        ASSERT_TRUE(waitUntil([&] { return refused; }, 1000));
    }
}

TEST(ReplayLink, MalformedCsvIsRefusedWithLineAndReason) {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("bad.csv"));
    QFile f(path);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(kCsvMagic);
    f.write("\n");
    f.write(kCsvHeader);
    f.write("\n0.001,0.1,0,0,0,0,0.5,0.5,6,0.01,1,0,2,0,0\n0.002,0.1,0,0,0,0,zz,0.5,6,0.01,1,0,2,0,0\n");
    f.close();
    ReplayLink replay(path);
    QString err;
    EXPECT_FALSE(replay.load(&err));
    EXPECT_TRUE(err.contains(QStringLiteral(":4: "))) << err.toStdString();
    EXPECT_TRUE(err.contains(QStringLiteral("u_duty"))) << err.toStdString();
    replay.open();
    EXPECT_EQ(replay.state(), LinkState::Disconnected);
    EXPECT_TRUE(replay.stateReason().contains(QStringLiteral(":4: "))) << replay.stateReason().toStdString();
}
