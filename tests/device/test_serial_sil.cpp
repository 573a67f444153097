// SerialLink with the real QSerialPort over a real PTY against rwp-fw-sil.
#include "core/protocol/version.hpp"
#include "device/recording/csv_reader.hpp"
#include "device/links/link_recording.hpp"
#include "device/recording/recorder.hpp"
#include "serial_test_common.hpp"

#include <QFile>
#include <QTemporaryDir>

#include <cmath>

using namespace rwp::links;
using namespace rwp::recording;
using namespace rwp::test;
namespace proto = rwp::protocol;


TEST(SerialLinkSil, HandshakeIdentityTelemetryAndRoundTrip) {
    FirmwareProcess fw(binaryPath("rwp-fw-sil"));
    RWP_REQUIRE_BINARY(fw);
    ASSERT_TRUE(fw.start({QStringLiteral("--quiet")})) << fw.error().toStdString();
    SerialLink link(fw.path());
    LinkProbe probe(link);
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 3000))
        << link.stateReason().toStdString();
    bool sawHandshaking = false;
    for (const auto& s : probe.states) {
        sawHandshaking = sawHandshaking || s.first == LinkState::Handshaking;
    }
    EXPECT_TRUE(sawHandshaking);
    const FirmwareIdentity id = link.identity();
    EXPECT_TRUE(id.valid);
    EXPECT_EQ(id.name, QStringLiteral("rwp-fw-sil"));
    EXPECT_EQ(id.target, proto::FirmwareTarget::HostSil);
    EXPECT_EQ(id.protocolVersion, proto::kProtocolVersion);
    EXPECT_EQ(id.schemaHash, proto::kSchemaHash);
    ASSERT_TRUE(waitUntil([&] { return link.paramValues().complete(); }, 2000));
    spin(1200);
    ASSERT_GT(probe.samples.size(), 800u);
    for (std::size_t i = 1; i < probe.samples.size(); ++i) {
        ASSERT_GT(probe.samples[i].t_s, probe.samples[i - 1].t_s) << "source time increases";
        ASSERT_EQ(probe.samples[i].tick, probe.samples[i - 1].tick + 1) << "no gap at " << i;
    }
    EXPECT_LT(static_cast<double>(probe.samples.size()) / probe.batches, 200.0);
    const LinkStats st = link.stats();
    EXPECT_GE(st.rttMs, 0.0) << "heartbeat echo gives a round-trip time";
    EXPECT_LT(st.rttMs, 50.0);
    EXPECT_GT(st.framesPerSecond, 800.0);
    EXPECT_EQ(st.lostBySeqGap, 0u);
    EXPECT_EQ(st.badFrames, 0u);
    link.close();
    EXPECT_EQ(link.state(), LinkState::Disconnected);
}

TEST(SerialLinkSil, ProtocolMismatchIsRefusedWithBothVersions) {
    FirmwareProcess fw(binaryPath("rwp-fw-sil"));
    RWP_REQUIRE_BINARY(fw);
    ASSERT_TRUE(fw.start({QStringLiteral("--quiet"), QStringLiteral("--protocol-version"),
                          QStringLiteral("7")}))
        << fw.error().toStdString();
    SerialLink link(fw.path());
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::VersionMismatch; }, 3000))
        << toString(link.state()) << ": " << link.stateReason().toStdString();
    const QString why = link.stateReason();
    EXPECT_TRUE(why.contains(QStringLiteral("v7"))) << why.toStdString();
    EXPECT_TRUE(why.contains(QStringLiteral("v%1").arg(proto::kProtocolVersion))) << why.toStdString();
    spin(700);
    EXPECT_EQ(link.state(), LinkState::VersionMismatch) << "no reconnect loop to a refused firmware";
    link.close();
}

TEST(SerialLinkSil, EveryParameterIsReadBackAndRefusalsSurface) {
    FirmwareProcess fw(binaryPath("rwp-fw-sil"));
    RWP_REQUIRE_BINARY(fw);
    ASSERT_TRUE(fw.start({QStringLiteral("--quiet")})) << fw.error().toStdString();
    SerialLink link(fw.path());
    LinkProbe probe(link);
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 3000));
    for (const proto::ParamInfo& p : proto::kParamTable) {
        const float v = otherValue(p);
        ASSERT_EQ(proto::validateValue(p, v), proto::ParamStatus::Ok) << p.name << " " << v;
        // The firmware has Kalman gains only for its default periods (docs/firmware.md): another
        // period goes with backward Euler in the same batch, the write under test last.
        const bool period = p.id == proto::ParamId::ControlPeriod;
        ParamGroupWrite writes;
        if (period) {
            writes.append({pid(proto::ParamId::Estimator), 0.0f});
        }
        writes.append({pid(p.id), v});
        const ParamWriteResult r = probe.waitWrite(link.writeParams(writes));
        EXPECT_TRUE(r.ok) << p.name << "=" << v << ": " << r.message.toStdString();
        ASSERT_EQ(r.results.size(), writes.size());
        EXPECT_TRUE(r.results.back().haveInForce) << p.name;
        EXPECT_EQ(r.results.back().inForce, v) << p.name;
        EXPECT_EQ(link.paramValues().value(p.id).value_or(-12345.0f), v) << p.name;
        // restore (the period first, then the default estimator that needs it)
        ParamGroupWrite restore{{pid(p.id), p.defaultValue}};
        if (period) {
            const proto::ParamInfo* est = proto::findParam(proto::ParamId::Estimator);
            ASSERT_NE(est, nullptr);
            restore.append({pid(proto::ParamId::Estimator), est->defaultValue});
        }
        const ParamWriteResult back = probe.waitWrite(link.writeParams(restore));
        EXPECT_TRUE(back.ok) << p.name << ": " << back.message.toStdString();
    }
    // refused by the firmware: the reason comes back, the old value stays
    ParamWriteResult r = probe.waitWrite(link.writeParams({{pid(proto::ParamId::Gamma), -5.0f}}));
    EXPECT_FALSE(r.ok);
    EXPECT_FALSE(r.timedOut);
    EXPECT_EQ(r.results.value(0).status, proto::ParamStatus::OutOfRange);
    EXPECT_TRUE(r.results.value(0).error.contains(QStringLiteral("out of range")));
    EXPECT_EQ(r.results.value(0).inForce, 55.0f);
    r = probe.waitWrite(link.writeParams({{pid(proto::ParamId::C2), std::nanf("")}}));
    EXPECT_EQ(r.results.value(0).status, proto::ParamStatus::NonFinite);
    r = probe.waitWrite(link.writeParams({{4242, 1.0f}}));
    EXPECT_EQ(r.results.value(0).status, proto::ParamStatus::UnknownId);
    // a group is all-or-nothing
    r = probe.waitWrite(link.writeParams({{pid(proto::ParamId::Gamma), 30.0f},
                                          {pid(proto::ParamId::AlphaMax), 9.0f}}));
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.results.value(1).status, proto::ParamStatus::OutOfRange);
    EXPECT_EQ(r.results.value(0).inForce, 55.0f) << "gamma not applied with a refused alpha_max";
    EXPECT_TRUE(r.message.contains(QStringLiteral("alpha_max"))) << r.message.toStdString();
    link.close();
}

TEST(SerialLinkSil, CommandsArmDisarmModeReference) {
    FirmwareProcess fw(binaryPath("rwp-fw-sil"));
    RWP_REQUIRE_BINARY(fw);
    ASSERT_TRUE(fw.start({QStringLiteral("--quiet")})) << fw.error().toStdString();
    SerialLink link(fw.path());
    LinkProbe probe(link);
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 3000));
    CommandOutcome o = probe.waitCommand(link.setMode(proto::ControlMode::LqrContinuousCbf));
    EXPECT_TRUE(o.ok()) << o.message.toStdString();
    EXPECT_EQ(o.mode, proto::ControlMode::LqrContinuousCbf);
    o = probe.waitCommand(link.setReference(ReferenceProgram::paperPeriodic()));
    EXPECT_TRUE(o.ok()) << o.message.toStdString();
    spin(700); // the firmware arms only after a healthy link for 500 ms
    o = probe.armWhenHealthy(link);
    EXPECT_TRUE(o.ok()) << o.message.toStdString();
    EXPECT_EQ(o.state, proto::SupervisorState::Armed);
    spin(300);
    ASSERT_FALSE(probe.samples.empty());
    EXPECT_EQ(probe.samples.back().supervisor, proto::SupervisorState::Armed);
    o = probe.waitCommand(link.disarm());
    EXPECT_TRUE(o.ok()) << o.message.toStdString();
    EXPECT_EQ(o.state, proto::SupervisorState::Disarmed);
    link.close();
}

// Issue 23: a restarted firmware behind the same path is another boot: the link reconnects, says
// so (boardReplaced, before the new board's first sample), and the recording ends at the loss
// instead of splicing the new board's run onto the old one.
TEST(SerialLinkSil, KilledFirmwareIsLostQuicklyAndARestartedBoardEndsTheRecordingAtTheLoss) {
    FirmwareProcess fw1(binaryPath("rwp-fw-sil"));
    RWP_REQUIRE_BINARY(fw1);
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    // a stable path the test re-points at the restarted firmware's new PTY (like a udev symlink)
    const QString stable = dir.filePath(QStringLiteral("rwp-fw"));
    ASSERT_TRUE(fw1.start({QStringLiteral("--quiet")})) << fw1.error().toStdString();
    ASSERT_TRUE(QFile::link(fw1.path(), stable));
    SerialLink link(stable);
    LinkProbe probe(link);
    QStringList replaced;
    std::size_t samplesAtReplaced = 0;
    QObject::connect(&link, &Link::boardReplaced, [&](const QString& why) {
        replaced << why;
        samplesAtReplaced = probe.samples.size();
    });
    Recorder rec;
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 3000));
    const QString csv = dir.filePath(QStringLiteral("across.csv"));
    ASSERT_TRUE(rec.start(csv, rwp::links::recordingMetadata(link)));
    rwp::links::followLink(rec, link);
    spin(500);
    // a change of ours before the board dies: the restarted board boots on its defaults, and
    // the recording must say so (issue 24: whoever changes a parameter, a reboot included)
    const ParamWriteResult w =
        probe.waitWrite(link.writeParams({{pid(proto::ParamId::Gamma), 20.0f}}));
    ASSERT_TRUE(w.ok) << w.message.toStdString();
    spin(500);
    const std::size_t before = probe.samples.size();
    ASSERT_GT(before, 500u);

    QElapsedTimer sinceKill;
    fw1.kill9();
    sinceKill.start();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Lost ||
                                       link.state() == LinkState::Connecting; }, 2000));
    const qint64 lostAfter = sinceKill.elapsed();
    std::printf("link lost %lld ms after kill -9 (%s)\n", static_cast<long long>(lostAfter),
                qPrintable(link.stateReason()));
    EXPECT_LE(lostAfter, 500) << "Lost within 500 ms";
    bool sawLost = false;
    for (const auto& s : probe.states) {
        sawLost = sawLost || s.first == LinkState::Lost;
    }
    EXPECT_TRUE(sawLost);

    FirmwareProcess fw2(binaryPath("rwp-fw-sil"));
    ASSERT_TRUE(fw2.start({QStringLiteral("--quiet")})) << fw2.error().toStdString();
    ASSERT_TRUE(QFile::remove(stable));
    ASSERT_TRUE(QFile::link(fw2.path(), stable));
    QElapsedTimer sinceRestart;
    sinceRestart.start();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 5000))
        << link.stateReason().toStdString();
    std::printf("reconnected %lld ms after the restart (new PTY %s)\n",
                static_cast<long long>(sinceRestart.elapsed()), qPrintable(fw2.path()));
    spin(1000);
    EXPECT_GT(probe.samples.size(), before + 500) << "telemetry flows again";
    EXPECT_EQ(link.stats().reconnects, 1u);
    ASSERT_EQ(replaced.size(), 1) << "the restarted board is another boot";
    EXPECT_TRUE(replaced[0].contains(QStringLiteral("again"))) << replaced[0].toStdString();
    ASSERT_LT(samplesAtReplaced, probe.samples.size());
    EXPECT_LT(probe.samples[samplesAtReplaced].t_s, probe.samples[samplesAtReplaced - 1].t_s)
        << "said before the new board's first sample";
    EXPECT_TRUE(rec.sourceReplaced());
    rec.detach();
    ASSERT_TRUE(rec.stop());
    Recording r;
    CsvError err;
    ASSERT_TRUE(parseRecordingFile(csv.toStdString(), r, err, false)) << err.toString();
    EXPECT_TRUE(r.restarts.empty()) << "nothing of the new board is appended";
    EXPECT_GT(r.samples.size(), 500u) << "the rows before the loss are there";
    EXPECT_LE(r.samples.size(), samplesAtReplaced);
    for (std::size_t i = 1; i < r.samples.size(); ++i) {
        ASSERT_GT(r.samples[i].t_s, r.samples[i - 1].t_s) << "one time base: row " << i;
    }
    EXPECT_TRUE(r.aborted);
    EXPECT_NE(r.abortReason.find("ends at the link loss"), std::string::npos) << r.abortReason;
    std::size_t gammaEvents = 0;
    for (const ParamEvent& e : r.params) {
        if (e.name == "gamma") {
            ++gammaEvents;
            EXPECT_EQ(e.value, 20.0f) << "only our change: the new board's values are not this run's";
        }
    }
    EXPECT_EQ(gammaEvents, 1u);
    bool marked = false;
    for (const GapEvent& g : r.gaps) {
        marked = marked || g.reason == GapReason::LinkDown;
    }
    EXPECT_TRUE(marked) << "the cut is marked (# link_lost)";
    link.close();
}
