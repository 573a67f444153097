// CSV format, parser refusals and the Recorder (file life cycle, param lines, gap rows, pandas).
#include "device/recording/csv_reader.hpp"
#include "device/recording/csv_writer.hpp"
#include "device/recording/recorder.hpp"
#include "device/recording/recording_metrics.hpp"
#include "device_test_util.hpp"

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>
#include <chrono>

#include <sys/wait.h>

using namespace rwp::recording;

namespace {

Sample makeSample(int k) {
    Sample s;
    s.t_s = 0.001 * k;
    s.tick = static_cast<std::uint32_t>(k);
    s.alpha = 0.069f - 0.0001f * static_cast<float>(k);
    s.alphaDot = -0.1f;
    s.theta = 1.5f;
    s.thetaDot = 20.25f;
    s.alphaRef = k > 500 ? 0.14f : 0.0f;
    s.u = -0.25f;
    s.uNom = -0.5f;
    s.barrier = 0.0012f;
    s.alphaMeasured = 0.0030680f * static_cast<float>(22 - k % 5); // whole encoder counts
    s.alphaDotMeasured = k % 5 == 0 ? 12.27f : -3.068f;
    s.mode = rwp::protocol::ControlMode::LqrContinuousCbf;
    s.cbfActive = (k % 2) == 0;
    s.qpIterations = 3;
    s.qpStatus = rwp::protocol::QpStatus::IterationLimit;
    s.faults = 0x4;
    return s;
}

std::string validFile(int rows) {
    std::string f = std::string(kCsvMagic) + "\n# app_version=0.1.0\n# param_initial gamma=55\n";
    f += kCsvHeader;
    f += '\n';
    for (int k = 0; k < rows; ++k) {
        appendCsvRow(f, makeSample(k), kDefaultSupplyVoltage);
    }
    return f;
}

std::string readAll(const QString& p) {
    QFile f(p);
    if (!f.open(QIODevice::ReadOnly)) {
        return {};
    }
    return f.readAll().toStdString();
}

/// Runs check_recording.py with Debian's python3 (pandas). popen (posix_spawn) rather than
/// QProcess: Qt's clone()-based fork is invisible to ThreadSanitizer and corrupts its state.
int pandasCheck(const QString& path, QString* out, double minDuration = 0.0) {
    const std::string cmd = "/usr/bin/python3 " RWP_SOURCE_DIR "/tests/device/check_recording.py '" +
                            path.toStdString() + "' " + std::to_string(minDuration) + " 2>&1";
    std::FILE* f = ::popen(cmd.c_str(), "r");
    if (f == nullptr) {
        return -1;
    }
    std::string text;
    char buf[512];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
        text.append(buf, n);
    }
    const int status = ::pclose(f);
    *out = QString::fromStdString(text);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace

TEST(CsvFormat, RowsRoundTripExactly) {
    const std::string f = validFile(100);
    Recording rec;
    CsvError err;
    ASSERT_TRUE(parseRecording(f, rec, err)) << err.toString();
    ASSERT_EQ(rec.samples.size(), 100u);
    for (int k = 0; k < 100; ++k) {
        const Sample a = makeSample(k);
        const Sample& b = rec.samples[static_cast<std::size_t>(k)];
        EXPECT_EQ(a.t_s, b.t_s);
        EXPECT_EQ(a.alpha, b.alpha);
        EXPECT_EQ(a.thetaDot, b.thetaDot);
        EXPECT_EQ(a.uNom, b.uNom);
        EXPECT_EQ(a.barrier, b.barrier);
        EXPECT_EQ(a.mode, b.mode);
        EXPECT_EQ(a.cbfActive, b.cbfActive);
        EXPECT_EQ(a.qpIterations, b.qpIterations);
        EXPECT_EQ(a.qpStatus, b.qpStatus);
        EXPECT_EQ(a.faults, b.faults);
    }
    EXPECT_EQ(rec.meta("app_version"), "0.1.0");
    ASSERT_EQ(rec.initialParams.size(), 1u);
    EXPECT_EQ(rec.initialParams[0].second, 55.0f);
}

TEST(CsvFormat, MalformedFilesAreRefusedWithLineAndReason) {
    struct Case {
        std::string text;
        std::size_t line;
        const char* what;
    };
    const std::string head = std::string(kCsvMagic) + "\n" + kCsvHeader + "\n";
    const std::string row = "0.001,0.1,0,0,0,0,0.5,0.5,6,0.01,1,0,2,0,0\n";
    const Case cases[] = {
        {"", 1, "empty"},
        {std::string(kCsvMagic) + "\nt,alpha\n" + row, 2, "header"},
        {head + row + "0.002,0.1,0,0,0,0,0.5,0.5,6,0.01,1,0,2\n", 4, "columns"},
        {head + row + "0.002,abc,0,0,0,0,0.5,0.5,6,0.01,1,0,2,0,0\n", 4, "alpha_rad"},
        {head + row + "0.002,0.1,0,0,0,0,0.5,0.5,6,0.01,7,0,2,0,0\n", 4, "mode"},
        {head + row + "0.0005,0.1,0,0,0,0,0.5,0.5,6,0.01,1,0,2,0,0\n", 4, "backwards"},
        {head + row + "# param t_s=oops gamma=1\n", 4, "param"},
        {std::string(kCsvMagic) + "\n# gap t_s=1 dropped=2\n" + kCsvHeader + "\n", 2, "gap"},
    };
    for (const Case& c : cases) {
        Recording rec;
        CsvError err;
        EXPECT_FALSE(parseRecording(c.text, rec, err, false)) << c.what;
        EXPECT_EQ(err.line, c.line) << c.what << ": " << err.message;
        EXPECT_NE(err.message.find(c.what == std::string("empty") ? "empty" : ""), std::string::npos);
        EXPECT_FALSE(err.message.empty());
    }
    // the reason names the column
    Recording rec;
    CsvError err;
    ASSERT_FALSE(parseRecording(cases[3].text, rec, err, false));
    EXPECT_NE(err.message.find("alpha_rad"), std::string::npos) << err.message;
    EXPECT_EQ(err.toString("x.csv").rfind("x.csv:4: ", 0), 0u) << err.toString("x.csv");
}

TEST(CsvFormat, OnlyACutFinalLineIsTolerated) {
    std::string f = validFile(10);
    f += "0.010,0.06";  // killed writer: cut inside the final line
    Recording rec;
    CsvError err;
    ASSERT_TRUE(parseRecording(f, rec, err, true)) << err.toString();
    EXPECT_TRUE(rec.truncatedLastLine);
    EXPECT_EQ(rec.samples.size(), 10u);
    EXPECT_FALSE(parseRecording(f, rec, err, false)); // strict mode refuses it
    EXPECT_EQ(err.line, 15u);
}

TEST(CsvFormat, SourceRestartKeepsTimeIncreasing) {
    std::string f = validFile(5);
    f += "# source_restart previous_t_s=0.004\n";
    appendCsvRow(f, makeSample(0), kDefaultSupplyVoltage);
    appendCsvRow(f, makeSample(1), kDefaultSupplyVoltage);
    Recording rec;
    CsvError err;
    ASSERT_TRUE(parseRecording(f, rec, err)) << err.toString();
    ASSERT_EQ(rec.samples.size(), 7u);
    ASSERT_EQ(rec.restarts.size(), 1u);
    EXPECT_EQ(rec.restarts[0].first, 5u);
    for (std::size_t i = 1; i < rec.samples.size(); ++i) {
        EXPECT_GT(rec.samples[i].t_s, rec.samples[i - 1].t_s);
    }
}

TEST(Recorder, PartFileHeaderParamLinesAndRename) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString path = dir.filePath(QStringLiteral("run.csv"));
    Recorder rec;
    RecordingMetadata md;
    md.firmware = QStringLiteral("rwp-fw-sil 0.1.0 (host-sil), protocol v1");
    md.firmwareVersion = QStringLiteral("0.1.0");
    md.protocolVersion = 1;
    md.mode = QStringLiteral("lqr+ccbf");
    md.linkKind = QStringLiteral("simulated");
    md.params.known.fill(true); // every value read back
    QString err;
    ASSERT_TRUE(rec.start(path, md, &err)) << err.toStdString();
    EXPECT_TRUE(QFile::exists(path + QStringLiteral(".part")));
    EXPECT_FALSE(QFile::exists(path));
    // the header is on disk before any sample
    const std::string early = readAll(path + QStringLiteral(".part"));
    EXPECT_NE(early.find(std::string("\n") + kCsvHeader + "," + kCsvMeasuredHeader + "\n"),
              std::string::npos);

    SampleBatch b;
    for (int k = 0; k < 1000; ++k) {
        b.push_back(makeSample(k));
    }
    rec.append(b);
    // the readback for a change at t = 0.5 s arrives after its samples were appended
    rec.noteParam(0.5, static_cast<std::uint16_t>(rwp::protocol::ParamId::Gamma), 10.0f);
    ASSERT_TRUE(rec.stop(&err)) << err.toStdString();
    EXPECT_FALSE(QFile::exists(path + QStringLiteral(".part")));
    ASSERT_TRUE(QFile::exists(path));
    EXPECT_EQ(rec.samplesWritten(), 1000u);

    Recording r;
    CsvError ce;
    ASSERT_TRUE(parseRecordingFile(path.toStdString(), r, ce, false)) << ce.toString();
    EXPECT_EQ(r.samples.size(), 1000u);
    for (int k : {0, 1, 4, 999}) { // the measurement next to the estimate, exactly
        EXPECT_EQ(r.samples[static_cast<std::size_t>(k)].alphaMeasured, makeSample(k).alphaMeasured);
        EXPECT_EQ(r.samples[static_cast<std::size_t>(k)].alphaDotMeasured,
                  makeSample(k).alphaDotMeasured);
        EXPECT_EQ(r.samples[static_cast<std::size_t>(k)].alpha, makeSample(k).alpha);
    }
    ASSERT_EQ(r.params.size(), 1u);
    EXPECT_EQ(r.params[0].name, "gamma");
    EXPECT_EQ(r.params[0].value, 10.0f);
    EXPECT_EQ(r.params[0].beforeSample, 500u); // right before the sample at t = 0.5 s
    EXPECT_EQ(r.meta("protocol_version"), "1");
    EXPECT_EQ(r.meta("link_kind"), "simulated");
    EXPECT_EQ(r.initialParams.size(), rwp::protocol::kParamCount);
    EXPECT_FALSE(r.meta("start_time").empty());

    QString out;
    EXPECT_EQ(pandasCheck(path, &out, 0.9), 0) << out.toStdString();
}

TEST(Recorder, QueueOverflowWritesAnExplicitGapRow) {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("gap.csv"));
    RecorderOptions o;
    o.queueCapacity = 100;
    Recorder rec(o);
    ASSERT_TRUE(rec.start(path, RecordingMetadata{}));
    SampleBatch b;
    for (int k = 0; k < 1000; ++k) {
        b.push_back(makeSample(k));
    }
    rec.append(b); // one batch of 1000 into a queue of 100: 900 dropped
    QThread::msleep(200); // let the writer drain the queue
    SampleBatch more;
    more.push_back(makeSample(2000));
    rec.append(more);
    ASSERT_TRUE(rec.stop());
    EXPECT_EQ(rec.samplesDropped(), 900u);
    EXPECT_EQ(rec.gapRows(), 1u);
    Recording r;
    CsvError ce;
    ASSERT_TRUE(parseRecordingFile(path.toStdString(), r, ce, false)) << ce.toString();
    EXPECT_EQ(r.samples.size(), 101u);
    ASSERT_EQ(r.gaps.size(), 1u);
    EXPECT_EQ(r.gaps[0].dropped, 900u);
    EXPECT_DOUBLE_EQ(r.gaps[0].t_s, 0.1);
    EXPECT_TRUE(r.samples[100].gap);
    QString out;
    EXPECT_EQ(pandasCheck(path, &out), 0) << out.toStdString();
}

TEST(Recorder, RefusesAPathWithoutCsvSuffix) {
    Recorder rec;
    QString err;
    EXPECT_FALSE(rec.start(QStringLiteral("/tmp/x.txt"), RecordingMetadata{}, &err));
    EXPECT_FALSE(err.isEmpty());
}

TEST(Recorder, LinkLossesBecomeGapLinesWithTheirSpanAndTheFooterCountsThem) {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("lost.csv"));
    Recorder rec;
    ASSERT_TRUE(rec.start(path, RecordingMetadata{}));
    SampleBatch b;
    for (int k = 0; k < 1000; ++k) {
        Sample s = makeSample(k);
        if (k == 0) {
            s.lostBefore = 7; // lost before the recording began: not a hole of this file
            s.rejectedBefore = 7;
        } else if (k == 300) {
            s.lostBefore = 5;
            s.rejectedBefore = 4;
        } else if (k == 600) {
            s.lostBefore = 20;
            s.rejectedBefore = 21;
        }
        b.push_back(s);
    }
    rec.append(b);
    ASSERT_TRUE(rec.stop());
    const RecordingSummary sum = rec.summary();
    EXPECT_EQ(sum.samples, 1000u);
    EXPECT_EQ(sum.framesLost, 25u);
    EXPECT_EQ(sum.framesRejected, 25u);
    EXPECT_EQ(sum.linkGaps, 2u);
    EXPECT_NEAR(sum.coverage(), 1000.0 / 1025.0, 1e-12);
    EXPECT_FALSE(sum.writeFailed);
    EXPECT_NE(sum.toText().find("lost 25 frames"), std::string::npos) << sum.toText();

    const std::string text = readAll(path);
    EXPECT_NE(text.find("# gap t_s=0.299 until_s=0.3 lost=5 reason=link\n0.299,,,"),
              std::string::npos);
    EXPECT_NE(text.find("# frames received=1000 lost=25 rejected=25 dropped=0 coverage=0.97"),
              std::string::npos);
    Recording r;
    CsvError ce;
    ASSERT_TRUE(parseRecordingFile(path.toStdString(), r, ce, false)) << ce.toString();
    EXPECT_EQ(r.samples.size(), 1000u);
    ASSERT_EQ(r.gaps.size(), 2u);
    EXPECT_EQ(r.gaps[0].reason, GapReason::Link);
    EXPECT_EQ(r.gaps[0].dropped, 5u);
    EXPECT_DOUBLE_EQ(r.gaps[0].t_s, 0.299);
    EXPECT_DOUBLE_EQ(r.gaps[0].untilS, 0.3);
    EXPECT_EQ(r.gaps[1].dropped, 20u);
    EXPECT_TRUE(r.samples[300].gap);
    EXPECT_TRUE(r.samples[600].gap);
    EXPECT_FALSE(r.samples[301].gap);
    ASSERT_TRUE(r.haveFooter);
    const RecordingSummary fs = r.summary();
    EXPECT_EQ(fs.framesLost, 25u);
    EXPECT_EQ(fs.framesRejected, 25u);
    EXPECT_EQ(fs.linkGaps, 2u);
    EXPECT_NEAR(fs.coverage(), sum.coverage(), 1e-12);
    QString out;
    EXPECT_EQ(pandasCheck(path, &out), 0) << out.toStdString();
}

TEST(CsvFormat, AnAbortedLineIsReadWithItsReasonOnOneLine) {
    std::string f = validFile(3);
    appendCsvAborted(f, "the link was lost\n(port closed)");
    RecordingSummary sum;
    sum.samples = 3;
    appendCsvFooter(f, sum);
    Recording r;
    CsvError ce;
    ASSERT_TRUE(parseRecording(f, r, ce, false)) << ce.toString();
    EXPECT_EQ(r.samples.size(), 3u);
    EXPECT_TRUE(r.aborted);
    EXPECT_EQ(r.abortReason, "the link was lost (port closed)");
    ASSERT_TRUE(parseRecording(validFile(3), r, ce, false));
    EXPECT_FALSE(r.aborted);
}

TEST(CsvFormat, AFileWithoutTheMeasuredColumnsReadsWithNaNThere) {
    Recording r;
    CsvError ce;
    ASSERT_TRUE(parseRecording(validFile(5), r, ce, false)) << ce.toString();
    ASSERT_EQ(r.samples.size(), 5u);
    EXPECT_TRUE(std::isnan(r.samples[2].alphaMeasured));
    EXPECT_TRUE(std::isnan(r.samples[2].alphaDotMeasured));
    EXPECT_FLOAT_EQ(r.samples[2].alpha, makeSample(2).alpha);
    // an empty measured cell (a source that did not say) is NaN too, not 0
    std::string f = std::string(kCsvMagic) + "\n" + kCsvHeader + "," + kCsvMeasuredHeader + "\n";
    Sample unknown = makeSample(1);
    unknown.alphaMeasured = std::numeric_limits<float>::quiet_NaN();
    appendCsvRowMeasured(f, makeSample(0), kDefaultSupplyVoltage);
    appendCsvRowMeasured(f, unknown, kDefaultSupplyVoltage);
    appendCsvLinkGap(f, 0.001, 0.005, 3, kCsvMeasuredColumns);
    appendCsvRowMeasured(f, makeSample(5), kDefaultSupplyVoltage);
    ASSERT_TRUE(parseRecording(f, r, ce, false)) << ce.toString();
    ASSERT_EQ(r.samples.size(), 3u) << "the marker row under the gap line is a hole, not a sample";
    EXPECT_EQ(r.samples[0].alphaMeasured, makeSample(0).alphaMeasured);
    EXPECT_TRUE(std::isnan(r.samples[1].alphaMeasured));
    EXPECT_EQ(r.samples[1].alphaDotMeasured, makeSample(1).alphaDotMeasured);
    EXPECT_TRUE(r.samples[2].gap);
}

TEST(CsvFormat, ExtraColumnsAfterTheStandardOnesAreKeptByName) {
    std::string f = std::string(kCsvMagic) + "\n";
    f += kCsvHeader;
    f += ",alpha_true_rad,u_applied_duty\n";
    const double extra[2] = {0.0691, std::numeric_limits<double>::quiet_NaN()};
    appendCsvRow(f, makeSample(1), kDefaultSupplyVoltage, extra, 2);
    appendCsvRow(f, makeSample(2), kDefaultSupplyVoltage, extra, 2);
    Recording r;
    CsvError err;
    ASSERT_TRUE(parseRecording(f, r, err, false)) << err.toString();
    ASSERT_EQ(r.extraColumns.size(), 2u);
    EXPECT_EQ(r.extraColumn("u_applied_duty"), 1);
    EXPECT_EQ(r.extraColumn("nope"), -1);
    ASSERT_EQ(r.extraValues.size(), 2u);
    EXPECT_DOUBLE_EQ(r.extraValues[1][0], 0.0691);
    EXPECT_TRUE(std::isnan(r.extraValues[1][1]));
    EXPECT_FLOAT_EQ(r.samples[1].alpha, makeSample(2).alpha);
    // a row without its extra columns is an error naming the line
    std::string g = f;
    appendCsvRow(g, makeSample(3), kDefaultSupplyVoltage);
    EXPECT_FALSE(parseRecording(g, r, err, false));
    EXPECT_EQ(err.line, 5u);
}

TEST(CsvFormat, OlderGapLinesWithoutAReasonStillRead) {
    std::string f = validFile(3);
    f += "# gap t_s=0.01 dropped=4\n0.01,,,,,,,,,,,,,,\n";
    appendCsvRow(f, makeSample(20), kDefaultSupplyVoltage);
    Recording r;
    CsvError err;
    ASSERT_TRUE(parseRecording(f, r, err, false)) << err.toString();
    ASSERT_EQ(r.gaps.size(), 1u);
    EXPECT_EQ(r.gaps[0].reason, GapReason::Queue);
    EXPECT_EQ(r.summary().queueDropped, 4u);
    EXPECT_FALSE(r.haveFooter);
}

TEST(RecordingMetrics, OptionsComeFromTheFileAndHolesCountAsGaps) {
    std::string f = std::string(kCsvMagic) + "\n# param_initial alpha_max=0.05\n"
                    "# param_initial u_max=0.8\n";
    f += kCsvHeader;
    f += '\n';
    for (int k = 0; k < 1000; ++k) {
        Sample s = makeSample(k);
        s.alphaRef = (k >= 200 && k < 400) ? 0.03f : 0.0f;
        s.alpha = s.alphaRef;
        s.u = k < 100 ? 0.8f : 0.1f; // saturated at u_max = 0.8 for 0.1 s
        s.uNom = s.u;
        s.cbfActive = false;
        if (k == 700) {
            s.lostBefore = 3;
            appendCsvLinkGap(f, makeSample(699).t_s, s.t_s, 3);
        }
        appendCsvRow(f, s, kDefaultSupplyVoltage);
    }
    Recording r;
    CsvError err;
    ASSERT_TRUE(parseRecording(f, r, err, false)) << err.toString();
    const rwp::metrics::Options o = metricsOptionsFor(r);
    EXPECT_NEAR(o.alphaMax, 0.05, 1e-7);
    EXPECT_NEAR(o.saturation, 0.8, 1e-7);
    const rwp::metrics::Report m = analyzeRecording(r, o);
    ASSERT_EQ(m.pulses.size(), 1u);
    EXPECT_NEAR(m.pulses[0].tOn, 0.2, 1e-9);
    EXPECT_NEAR(m.run.timeSaturated, 0.1, 1e-6);
    EXPECT_EQ(m.run.gaps, 1u);
    EXPECT_TRUE(toMetricsSample(r.samples[700]).gap);
    EXPECT_FALSE(toMetricsSample(r.samples[701]).gap);
}

// Issue 24: the file never claims a value it did not read back: params_read_back=N/47 and
// exactly N '# param_initial' lines.
TEST(Recorder, ParamInitialLinesAreOnlyTheValuesReadBack) {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("partial.csv"));
    Recorder rec;
    RecordingMetadata md;
    md.params.known[0] = true;
    md.params.known[3] = true;
    ASSERT_TRUE(rec.start(path, md));
    ASSERT_TRUE(rec.stop());
    Recording r;
    CsvError ce;
    ASSERT_TRUE(parseRecordingFile(path.toStdString(), r, ce, false)) << ce.toString();
    EXPECT_EQ(r.meta("params_read_back"), "2/" + std::to_string(rwp::protocol::kParamCount));
    ASSERT_EQ(r.initialParams.size(), 2u);
    EXPECT_EQ(r.initialParams[0].first, rwp::protocol::kParamTable[0].name);
    EXPECT_EQ(r.initialParams[1].first, rwp::protocol::kParamTable[3].name);
}

// Issue 24: a link that is lost during a recording (a killed board) is marked where it was cut,
// and the footer's coverage counts the time without it, so it matches the rows.
TEST(Recorder, ALostLinkIsMarkedInTheFileAndCountedInTheFooter) {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("cut.csv"));
    RecorderOptions ro;
    ro.holdbackMs = 0;
    Recorder rec(ro);
    ASSERT_TRUE(rec.start(path, RecordingMetadata{}));
    // 1 kHz for 0.3 s of wall time, then no link for 0.3 s, then 0.1 s more
    QElapsedTimer wall;
    wall.start();
    int k = 0;
    while (wall.elapsed() < 300) {
        rec.append(makeSample(k++));
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    const int before = k;
    const double cutAt = makeSample(k - 1).t_s;
    rec.noteLinkState(false, QStringLiteral("port failed (/dev/pts/9: Input/output error)"));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    rec.noteLinkState(true, QStringLiteral("connected"));
    for (int i = 0; i < 100; ++i) {
        rec.append(makeSample(k++));
    }
    ASSERT_TRUE(rec.stop());
    const RecordingSummary sum = rec.summary();
    EXPECT_EQ(sum.samples, static_cast<std::uint64_t>(k));
    EXPECT_EQ(sum.linkDowns, 1u);
    EXPECT_GE(sum.linkDownSeconds, 0.29);
    // the rate before the loss was about 1 per ms: roughly 300 frames missing, so the coverage
    // is about k / (k + 300), never 1
    EXPECT_GT(sum.missingFrames, 100u) << sum.toText();
    EXPECT_LT(sum.coverage(), 0.9) << sum.toText();
    EXPECT_NE(sum.toText().find("The link was lost 1 time(s)"), std::string::npos) << sum.toText();

    const std::string text = readAll(path);
    const std::string mark = "# link_lost t_s=" + formatCsvNumber(cutAt) +
                             " reason=port failed (/dev/pts/9: Input/output error)\n" +
                             formatCsvNumber(cutAt) + ",,,";
    EXPECT_NE(text.find(mark), std::string::npos) << text.substr(text.size() > 2000 ? text.size() - 2000 : 0);
    EXPECT_NE(text.find("# link_restored t_s=" + formatCsvNumber(makeSample(before).t_s)), std::string::npos);
    Recording r;
    CsvError ce;
    ASSERT_TRUE(parseRecordingFile(path.toStdString(), r, ce, false)) << ce.toString();
    EXPECT_EQ(r.samples.size(), static_cast<std::size_t>(k));
    ASSERT_EQ(r.gaps.size(), 1u);
    EXPECT_EQ(r.gaps[0].reason, GapReason::LinkDown);
    EXPECT_DOUBLE_EQ(r.gaps[0].t_s, cutAt);
    EXPECT_DOUBLE_EQ(r.gaps[0].untilS, makeSample(before).t_s);
    EXPECT_TRUE(r.samples[static_cast<std::size_t>(before)].gap);
    ASSERT_TRUE(r.haveFooter);
    const RecordingSummary fs = r.summary();
    EXPECT_EQ(fs.missingFrames, sum.missingFrames);
    EXPECT_EQ(fs.linkDowns, 1u);
    EXPECT_NEAR(fs.coverage(), sum.coverage(), 1e-12);
    QString out;
    EXPECT_EQ(pandasCheck(path, &out, 0.0), 0) << out.toStdString();
}

// Issue 24: the replay of a disarmed recording must not show ARMED: the recorder writes the
// supervisor state where it changes, the reader gives it to every sample.
TEST(Recorder, TheSupervisorStateIsRecordedWhereItChanges) {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("sup.csv"));
    RecorderOptions ro;
    ro.holdbackMs = 0;
    Recorder rec(ro);
    ASSERT_TRUE(rec.start(path, RecordingMetadata{}));
    SampleBatch b;
    for (int k = 0; k < 300; ++k) {
        Sample s = makeSample(k);
        s.faults = 0;
        s.supervisor = k < 100 ? rwp::protocol::SupervisorState::Disarmed
                       : k < 200 ? rwp::protocol::SupervisorState::Armed
                                 : rwp::protocol::SupervisorState::Disarmed;
        b.push_back(s);
    }
    rec.append(b);
    ASSERT_TRUE(rec.stop());
    const std::string text = readAll(path);
    EXPECT_NE(text.find("# supervisor t_s=" + formatCsvNumber(makeSample(100).t_s) + " state=armed\n"),
              std::string::npos);
    Recording r;
    CsvError ce;
    ASSERT_TRUE(parseRecordingFile(path.toStdString(), r, ce, false)) << ce.toString();
    ASSERT_EQ(r.samples.size(), 300u);
    for (std::size_t k : {0u, 99u, 100u, 199u, 200u, 299u}) {
        EXPECT_EQ(r.samples[k].supervisor, b[static_cast<qsizetype>(k)].supervisor) << k;
    }
    // a file without such lines (older recordings, rwpsim) reads as before
    Recording old;
    ASSERT_TRUE(parseRecording(validFile(3), old, ce)) << ce.toString();
    EXPECT_EQ(old.samples[0].supervisor, old.samples[0].faults != 0 ? rwp::protocol::SupervisorState::FaultLatched
                                                                    : rwp::protocol::SupervisorState::Armed);
}
