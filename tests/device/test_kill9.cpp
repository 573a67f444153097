// kill -9 of a recording process at random moments: every file left behind parses with pandas,
// has its header, lacks at most the last second and has at most its final line cut.
#include "device/csv_format.hpp"
#include "device_test_util.hpp"

#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <random>

using rwp::device::test::binaryPath;

TEST(RecorderKill9, EveryLeftFileIsReadableAndLacksAtMostTheLastSecond) {
    const QString tool = binaryPath("rwp_device_record_tool");
    ASSERT_TRUE(QFile::exists(tool)) << tool.toStdString();
    QTemporaryDir dir;
    std::mt19937 rng(20240611u);
    std::uniform_int_distribution<int> delayMs(300, 3000);
    constexpr int kRuns = 12;
    for (int run = 0; run < kRuns; ++run) {
        const QString path = dir.filePath(QStringLiteral("kill%1.csv").arg(run));
        QProcess p;
        p.start(tool, {path});
        ASSERT_TRUE(p.waitForStarted(5000));
        QElapsedTimer sinceFirst;
        QByteArray out;
        while (!out.contains("recording")) {
            ASSERT_TRUE(p.waitForReadyRead(5000)) << "record_tool did not start";
            out += p.readAllStandardOutput();
        }
        sinceFirst.start();
        const int wait = delayMs(rng);
        QThread::msleep(static_cast<unsigned long>(wait));
        const double recordedS = static_cast<double>(sinceFirst.elapsed()) * 1e-3;
        p.kill(); // SIGKILL
        ASSERT_TRUE(p.waitForFinished(5000));
        const QString part = path + QStringLiteral(".part");
        ASSERT_TRUE(QFile::exists(part)) << "run " << run;
        // our own parser: only the final line may be cut
        rwp::device::Recording rec;
        rwp::device::CsvError err;
        ASSERT_TRUE(rwp::device::parseRecordingFile(part.toStdString(), rec, err, true))
            << "run " << run << ": " << err.toString();
        ASSERT_FALSE(rec.samples.empty()) << "run " << run;
        const double have = rec.samples.back().t_s - rec.samples.front().t_s;
        // pandas (Debian python3-pandas, not the pyenv python on PATH)
        QProcess py;
        py.start(QStringLiteral("/usr/bin/python3"),
                 {QStringLiteral(RWP_SOURCE_DIR "/tests/device/check_recording.py"), part,
                  QString::number(recordedS - 1.0)});
        ASSERT_TRUE(py.waitForFinished(60000));
        const QString pyOut = QString::fromLocal8Bit(py.readAllStandardOutput() + py.readAllStandardError());
        EXPECT_EQ(py.exitCode(), 0) << "run " << run << ": " << pyOut.toStdString();
        std::printf("kill -9 run %2d: after %.3f s, file has %.3f s (%zu samples, lacks %.3f s, cut "
                    "final line: %s)\n",
                    run, recordedS, have, rec.samples.size(), recordedS - have,
                    rec.truncatedLastLine ? "yes" : "no");
        EXPECT_GE(have, recordedS - 1.0) << "run " << run << " lacks more than the last second";
    }
}
