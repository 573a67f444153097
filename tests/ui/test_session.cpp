// Session (rwp_ui_core, no Qt Widgets): exports are recordings written by recording::Recorder
// (they read back with the recording parser, header once, the chosen samples exactly), and a
// recording that does not parse is refused with the file, the line and the reason.
#include "device/recording/csv_reader.hpp"
#include "ui/session.hpp"

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QTemporaryDir>

#include <cmath>
#include <string>

using rwp::recording::Sample;

namespace {

rwp::recording::SampleBatch ramp(int n, double dt) {
    rwp::recording::SampleBatch b;
    for (int i = 0; i < n; ++i) {
        Sample s;
        s.t_s = static_cast<double>(i) * dt;
        s.tick = static_cast<std::uint32_t>(i);
        s.alpha = static_cast<float>(0.05 * std::sin(0.01 * i));
        s.u = static_cast<float>((i % 11) * 0.05);
        b.push_back(s);
    }
    return b;
}

} // namespace

TEST(Session, ExportIsARecordingOfTheChosenSamples) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    rwp::ui::Session session;
    (void)session.history().appendAll(ramp(3000, 0.001)); // 0 ... 2.999 s
    const QString path = dir.filePath(QStringLiteral("part.csv"));
    QString error;
    std::uint64_t written = 0;
    ASSERT_TRUE(session.exportCsv(path, 1.0, 2.0, QStringLiteral("visible window"), &error, &written))
        << error.toStdString();
    EXPECT_FALSE(QFile::exists(path + QStringLiteral(".part")));
    rwp::recording::Recording rec;
    rwp::recording::CsvError err;
    ASSERT_TRUE(rwp::recording::parseRecordingFile(path.toStdString(), rec, err, false)) << err.toString();
    ASSERT_FALSE(rec.samples.empty());
    EXPECT_EQ(rec.samples.size(), written);
    EXPECT_GE(rec.samples.front().t_s, 1.0 - 1e-9);
    EXPECT_LE(rec.samples.back().t_s, 2.0 + 1e-9);
    EXPECT_NEAR(static_cast<double>(rec.samples.size()), 1000.0, 2.0);
    EXPECT_EQ(rec.meta("export"), "visible window");
    EXPECT_FALSE(rec.meta("app_version").empty());
    // the header row exactly once (one writer, one header)
    QFile f(path);
    ASSERT_TRUE(f.open(QIODevice::ReadOnly));
    const std::string text = f.readAll().toStdString();
    std::size_t count = 0;
    for (std::size_t p = text.find(rwp::recording::kCsvHeader); p != std::string::npos;
         p = text.find(rwp::recording::kCsvHeader, p + 1)) {
        ++count;
    }
    EXPECT_EQ(count, 1u);
}

TEST(Session, NothingToExportSaysSo) {
    QTemporaryDir dir;
    rwp::ui::Session session;
    QString error;
    EXPECT_FALSE(session.exportCsv(dir.filePath(QStringLiteral("x.csv")), 0.0, 1.0, QStringLiteral("all"), &error));
    EXPECT_FALSE(error.isEmpty());
}

TEST(Session, BrokenRecordingNamesFileLineAndReason) {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("broken.csv"));
    {
        QFile f(path);
        ASSERT_TRUE(f.open(QIODevice::WriteOnly));
        f.write("# rwp-recording 1\nt_s,alpha\n1,2\n");
    }
    rwp::ui::Session session;
    QString error;
    EXPECT_FALSE(session.openReplay(path, &error));
    EXPECT_EQ(session.link(), nullptr);
    EXPECT_TRUE(error.contains(QStringLiteral("broken.csv:2"))) << error.toStdString();
    EXPECT_TRUE(error.contains(QStringLiteral("header"))) << error.toStdString();
    EXPECT_FALSE(session.openReplay(dir.filePath(QStringLiteral("missing.csv")), &error));
    EXPECT_TRUE(error.contains(QStringLiteral("missing.csv"))) << error.toStdString();
}
