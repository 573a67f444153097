// kill -9 of a recording process at random moments: every file left behind parses with pandas,
// has its header, lacks at most the last second and has at most its final line cut.
#include "device/recording/csv_reader.hpp"
#include "device_test_util.hpp"

#include <QElapsedTimer>
#include <QFile>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

using rwp::test::binaryPath;

TEST(RecorderKill9, EveryLeftFileIsReadableAndLacksAtMostTheLastSecond) {
    const QString tool = binaryPath("rwp_device_record_tool");
    ASSERT_TRUE(QFile::exists(tool)) << tool.toStdString();
    QTemporaryDir dir;
    std::mt19937 rng(20240611u);
    std::uniform_int_distribution<int> delayMs(300, 3000);
    constexpr int kRuns = 12;
    for (int run = 0; run < kRuns; ++run) {
        const QString path = dir.filePath(QStringLiteral("kill%1.csv").arg(run));
        rwp::test::ChildProcess p;
        ASSERT_TRUE(p.start(tool, {path}));
        std::string line;
        ASSERT_TRUE(p.readLine(line, 10000)) << "record_tool did not start";
        ASSERT_EQ(line.rfind("recording", 0), 0u) << line;
        QElapsedTimer sinceFirst;
        sinceFirst.start();
        const int wait = delayMs(rng);
        QThread::msleep(static_cast<unsigned long>(wait));
        const double recordedS = static_cast<double>(sinceFirst.elapsed()) * 1e-3;
        p.signal(SIGKILL);
        (void)p.wait(5000);
        ASSERT_FALSE(p.running());
        const QString part = path + QStringLiteral(".part");
        ASSERT_TRUE(QFile::exists(part)) << "run " << run;
        // our own parser: only the final line may be cut
        rwp::recording::Recording rec;
        rwp::recording::CsvError err;
        ASSERT_TRUE(rwp::recording::parseRecordingFile(part.toStdString(), rec, err, true))
            << "run " << run << ": " << err.toString();
        ASSERT_FALSE(rec.samples.empty()) << "run " << run;
        const double have = rec.samples.back().t_s - rec.samples.front().t_s;
        // pandas (Debian python3-pandas, not the pyenv python on PATH)
        const std::string cmd = "/usr/bin/python3 " RWP_SOURCE_DIR
                                "/tests/device/check_recording.py '" + part.toStdString() + "' " +
                                std::to_string(recordedS - 1.0) + " 2>&1";
        std::FILE* py = ::popen(cmd.c_str(), "r");
        ASSERT_NE(py, nullptr);
        std::string pyOut;
        char buf[512];
        std::size_t n = 0;
        while ((n = std::fread(buf, 1, sizeof buf, py)) > 0) {
            pyOut.append(buf, n);
        }
        const int status = ::pclose(py);
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "run " << run << ": " << pyOut;
        std::printf("kill -9 run %2d: after %.3f s, file has %.3f s (%zu samples, lacks %.3f s, cut "
                    "final line: %s)\n",
                    run, recordedS, have, rec.samples.size(), recordedS - have,
                    rec.truncatedLastLine ? "yes" : "no");
        EXPECT_GE(have, recordedS - 1.0) << "run " << run << " lacks more than the last second";
    }
}
