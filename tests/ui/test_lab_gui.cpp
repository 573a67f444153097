// GUI tests of the lab workflow (issue 12) in a real X window (xvfb-run, ctest label gui):
// the replay transport and its seek bar, the A/B cursors and their readout, and Compare.
// The recordings are written here from known functions, so what the GUI reads back can be
// checked against the function, not against the GUI's own numbers.
// With RWP_LAB_SCREENSHOTS=DIR the tests also save what they show (tools/screenshots-lab.sh).
#include "device/csv_format.hpp"
#include "ui/ab_cursors.hpp"
#include "ui/compare_window.hpp"
#include "ui/lab_tools.hpp"
#include "ui/main_window.hpp"
#include "ui/replay_bar.hpp"
#include "ui/signal_plots.hpp"

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QLabel>
#include <QListWidget>
#include <QMouseEvent>
#include <QSlider>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <qcustomplot.h>

#include <cmath>
#include <set>
#include <string>
#include <utility>

using rwp::ui::CompareAlign;

namespace {

constexpr double kDt = 0.001; // 1 kHz rows

/// The pendulum angle of the synthetic recordings [rad].
double alphaOf(double t) { return 0.05 * std::sin(t); }
/// The wheel speed [rad/s].
double wheelOf(double t) { return 3.0 * std::cos(0.5 * t); }

struct FileSpec {
    double t0 = 0.0;       ///< first row [s]
    double duration = 10.0; ///< [s]
    double pulseAt = 2.0;  ///< the reference pulse starts here [s]
    float gamma = 55.0f;
    float uMax = 1.0f;
};

/// Writes a recording in the device format: metadata, initial parameters, rows.
QString writeRecording(const QString& path, const FileSpec& f) {
    std::string out = std::string(rwp::device::kCsvMagic) + "\n";
    out += "# app=test_lab_gui\n# mode=lqr-ccbf\n# link_kind=simulated\n# supply_voltage_V=12\n";
    out += "# param_initial mode=1\n";
    out += "# param_initial gamma=" + rwp::device::formatCsvNumber(f.gamma) + "\n";
    out += "# param_initial alpha_max=0.087\n";
    out += "# param_initial u_max=" + rwp::device::formatCsvNumber(f.uMax) + "\n";
    out += std::string(rwp::device::kCsvHeader) + "\n";
    const int n = static_cast<int>(std::lround(f.duration / kDt)) + 1;
    for (int i = 0; i < n; ++i) {
        rwp::device::Sample s;
        s.t_s = f.t0 + i * kDt;
        s.tick = static_cast<std::uint32_t>(i);
        s.alpha = static_cast<float>(alphaOf(s.t_s));
        s.thetaDot = static_cast<float>(wheelOf(s.t_s));
        const bool inPulse = s.t_s >= f.pulseAt && s.t_s < f.pulseAt + 0.2;
        s.alphaRef = inPulse ? 0.04f : 0.0f;
        s.u = static_cast<float>(0.5 * std::sin(2.0 * s.t_s));
        s.uNom = s.u;
        s.barrier = static_cast<float>(0.087 * 0.087 - alphaOf(s.t_s) * alphaOf(s.t_s));
        s.mode = rwp::protocol::ControlMode::LqrContinuousCbf;
        s.supervisor = rwp::protocol::SupervisorState::Armed;
        rwp::device::appendCsvRow(out, s, 12.0);
    }
    QFile file(path);
    if (!file.open(QIODevice::WriteOnly)) {
        return {};
    }
    file.write(out.data(), static_cast<qint64>(out.size()));
    return path;
}

rwp::ui::AppOptions replayOptions(const QString& file) {
    rwp::ui::AppOptions o;
    o.noSettings = true;
    o.size = QSize(1280, 800);
    o.replay = file;
    return o;
}

rwp::ui::LabTools* labOf(rwp::ui::MainWindow& w) { return w.findChild<rwp::ui::LabTools*>(); }

/// Saves a picture when RWP_LAB_SCREENSHOTS names a folder.
void screenshot(QWidget* w, const QString& name) {
    const QString dir = qEnvironmentVariable("RWP_LAB_SCREENSHOTS");
    if (dir.isEmpty()) {
        return;
    }
    QDir().mkpath(dir);
    QApplication::processEvents();
    const QString path = QDir(dir).filePath(name);
    if (w->grab().save(path)) {
        qInfo("screenshot: %s saved", qPrintable(path));
    }
}

/// A mouse event delivered to the plot's widget as a user's would be.
void sendMouse(QWidget* target, QEvent::Type type, QPointF pos, Qt::MouseButton button,
               Qt::MouseButtons buttons, Qt::KeyboardModifiers mods = Qt::NoModifier) {
    QMouseEvent e(type, pos, target->mapToGlobal(pos), button, buttons, mods);
    QApplication::sendEvent(target, &e);
}

/// Pixel of time t on the alpha plot, vertically in its middle.
QPointF pixelAt(QCustomPlot* plot, double t) {
    QCPAxisRect* r = plot->axisRect(0);
    return {r->axis(QCPAxis::atBottom)->coordToPixel(t), static_cast<double>(r->center().y())};
}

} // namespace

class TestLabGui : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QVERIFY2(QGuiApplication::platformName() == QLatin1String("xcb"),
                 "run in a real X server (xvfb-run), not offscreen");
        QVERIFY(m_dir.isValid());
    }

    void replayBarSeeksOverTheFile() {
        FileSpec spec;
        spec.t0 = 0.5;
        spec.duration = 12.0;
        const QString file = writeRecording(m_dir.filePath(QStringLiteral("seek.csv")), spec);
        rwp::ui::MainWindow w(replayOptions(file));
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        rwp::ui::LabTools* lab = labOf(w);
        QVERIFY(lab != nullptr);
        rwp::ui::ReplayBar* bar = lab->replayBar();
        QTRY_VERIFY_WITH_TIMEOUT(bar->isVisible(), 3000);
        QVERIFY(bar->isPlaying());
        // the seek bar covers the file's duration, in milliseconds, from its first row
        QCOMPARE(bar->seekSlider()->minimum(), 0);
        QCOMPARE(bar->seekSlider()->maximum(), 12000);
        QVERIFY2(bar->timeLabel()->text().endsWith(QStringLiteral("0:12.0")), qPrintable(bar->timeLabel()->text()));

        // a user's keyboard page step on the seek bar jumps 5 s ahead of where the replay is
        QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 200, 5000);
        bar->seekSlider()->setFocus();
        QTest::keyClick(bar->seekSlider(), Qt::Key_PageUp);
        // the plots restart at the target (about 0.5 + 0.2 + 5 s in the file)
        QTRY_VERIFY_WITH_TIMEOUT(!w.history().empty() && w.history().firstTime() > spec.t0 + 5.0, 3000);
        const double target = w.history().firstTime();
        QVERIFY2(target < spec.t0 + 7.0, qPrintable(QString::number(target)));
        // what is replayed there is the file's own data at those times
        const rwp::device::Sample& s = w.history().store().at(w.history().store().firstIndex());
        QVERIFY(std::fabs(static_cast<double>(s.alpha) - alphaOf(s.t_s)) < 1e-6);
        QTRY_VERIFY_WITH_TIMEOUT(bar->seekSlider()->value() >= static_cast<int>((target - spec.t0) * 1000.0), 2000);

        // speed 8x from the box, as a user picks it
        QComboBox* speed = bar->speedBox();
        const int i8 = speed->findData(8.0);
        QVERIFY(i8 >= 0);
        speed->setCurrentIndex(i8);
        emit speed->activated(i8);
        QCOMPARE(w.link()->playback()->speed(), 8.0);

        // pause: nothing more arrives
        bar->playAction()->trigger();
        QVERIFY(!bar->isPlaying());
        QCOMPARE(bar->playAction()->text(), QStringLiteral("Play"));
        QTest::qWait(150);
        const std::uint64_t n = w.history().store().endIndex();
        QTest::qWait(300);
        QCOMPARE(w.history().store().endIndex(), n);

        // seeking back while paused: the slider and the time show the target at once
        bar->seekTo(spec.t0 + 1.0);
        QCOMPARE(bar->seekSlider()->value(), 1000);
        bar->poll();
        QVERIFY2(bar->timeLabel()->text().startsWith(QStringLiteral("0:01.0")), qPrintable(bar->timeLabel()->text()));
        // play: from 1 s on, a backward seek is not a "clock restart"
        bar->playAction()->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 100, 3000);
        QVERIFY(std::fabs(w.history().firstTime() - (spec.t0 + 1.0)) < 0.01);
        screenshot(&w, QStringLiteral("lab-replay-bar.png"));

        // to the end at 8x, then play again from the start
        QTRY_VERIFY_WITH_TIMEOUT(w.link()->state() == rwp::device::LinkState::Disconnected, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(!bar->isPlaying(), 1000);
        bar->playAction()->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(w.link()->state() == rwp::device::LinkState::Connected, 2000);
        QTRY_VERIFY_WITH_TIMEOUT(!w.history().empty() && w.history().firstTime() < spec.t0 + 0.1, 2000);
    }

    void replayBarHiddenForALiveDemo() {
        rwp::ui::AppOptions o;
        o.noSettings = true;
        o.demo = true;
        rwp::ui::MainWindow w(o);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QTRY_VERIFY_WITH_TIMEOUT(w.link() != nullptr, 3000);
        QTest::qWait(100);
        // the simulated board pauses but cannot seek: no seek bar
        QVERIFY(!labOf(w)->replayBar()->isVisible());
    }

    void abCursorsReadTheRecordedValues() {
        FileSpec spec;
        spec.duration = 6.0;
        const QString file = writeRecording(m_dir.filePath(QStringLiteral("cursors.csv")), spec);
        rwp::ui::MainWindow w(replayOptions(file));
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        rwp::ui::LabTools* lab = labOf(w);
        QTRY_VERIFY_WITH_TIMEOUT(lab->replayBar()->isVisible(), 3000);
        lab->replayBar()->setSpeed(8.0);
        QTRY_VERIFY_WITH_TIMEOUT(w.link()->state() == rwp::device::LinkState::Disconnected, 5000);
        w.setWindowLength(10.0);
        w.refreshNow();
        QCustomPlot* plot = w.signalPlots()->plot();
        rwp::ui::AbCursors* cur = lab->cursors();

        // off: a click does nothing
        QTest::mouseClick(plot, Qt::LeftButton, Qt::NoModifier, pixelAt(plot, 2.0).toPoint());
        QVERIFY(!cur->cursorTime(0));
        // on from the View menu; click sets A, Shift+click sets B
        QVERIFY(lab->cursorsAction() != nullptr);
        lab->cursorsAction()->trigger();
        QVERIFY(cur->isEnabled());
        QTRY_VERIFY_WITH_TIMEOUT(lab->measurementsDock()->isVisible(), 1000);
        w.refreshNow();
        const double xRange0 = plot->axisRect(0)->axis(QCPAxis::atBottom)->range().lower;
        const double secPerPx = 10.0 / plot->axisRect(0)->width();
        QTest::mouseClick(plot, Qt::LeftButton, Qt::NoModifier, pixelAt(plot, 1.5).toPoint());
        QTest::mouseClick(plot, Qt::LeftButton, Qt::ShiftModifier, pixelAt(plot, 4.0).toPoint());
        QVERIFY(cur->cursorTime(0) && cur->cursorTime(1));
        QVERIFY2(std::fabs(*cur->cursorTime(0) - 1.5) < 2.0 * secPerPx, qPrintable(QString::number(*cur->cursorTime(0))));
        QVERIFY(std::fabs(*cur->cursorTime(1) - 4.0) < 2.0 * secPerPx);
        QVERIFY(std::fabs(*cur->deltaT() - (*cur->cursorTime(1) - *cur->cursorTime(0))) < 1e-12);

        // the readout is the recording's value at each cursor (the function written, to a sample)
        lab->updateReadout();
        QTableWidget* table = lab->cursorTable();
        auto cellValue = [table](int row, int col) { return table->item(row, col)->text().toDouble(); };
        const double ta = *cur->cursorTime(0);
        const double tb = *cur->cursorTime(1);
        QVERIFY2(std::fabs(cellValue(0, 0) - alphaOf(ta)) < 1e-4, qPrintable(table->item(0, 0)->text()));
        QVERIFY(std::fabs(cellValue(0, 1) - alphaOf(tb)) < 1e-4);
        QVERIFY(std::fabs(cellValue(0, 2) - (alphaOf(tb) - alphaOf(ta))) < 2e-4);
        QVERIFY(std::fabs(cellValue(5, 0) - wheelOf(ta)) < 1e-2);
        QVERIFY2(lab->cursorSummary()->text().contains(QStringLiteral("Δt")), qPrintable(lab->cursorSummary()->text()));

        // degrees: the angle rows follow the unit
        w.setAngleUnit(rwp::ui::AngleUnit::Degree);
        lab->updateReadout();
        QVERIFY(std::fabs(cellValue(0, 0) - alphaOf(ta) * rwp::ui::kDegPerRad) < 1e-2);
        QVERIFY(table->verticalHeaderItem(0)->text().contains(QStringLiteral("deg")));
        w.setAngleUnit(rwp::ui::AngleUnit::Radian);
        lab->updateReadout();

        // dragging cursor A moves it and does not pan the time axis
        w.refreshNow();
        const QPointF from = pixelAt(plot, ta);
        const QPointF to = pixelAt(plot, 3.0);
        sendMouse(plot, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
        sendMouse(plot, QEvent::MouseMove, (from + to) / 2.0, Qt::NoButton, Qt::LeftButton);
        sendMouse(plot, QEvent::MouseMove, to, Qt::NoButton, Qt::LeftButton);
        sendMouse(plot, QEvent::MouseButtonRelease, to, Qt::LeftButton, Qt::NoButton);
        QVERIFY2(std::fabs(*cur->cursorTime(0) - 3.0) < 2.0 * secPerPx, qPrintable(QString::number(*cur->cursorTime(0))));
        QCOMPARE(plot->axisRect(0)->axis(QCPAxis::atBottom)->range().lower, xRange0);
        if (plot->interactions().testFlag(QCP::iRangeDrag)) {
            // a drag away from the cursors still pans
            const QPointF p0 = pixelAt(plot, 5.0);
            sendMouse(plot, QEvent::MouseButtonPress, p0, Qt::LeftButton, Qt::LeftButton);
            sendMouse(plot, QEvent::MouseMove, p0 + QPointF(60, 0), Qt::NoButton, Qt::LeftButton);
            sendMouse(plot, QEvent::MouseButtonRelease, p0 + QPointF(60, 0), Qt::LeftButton, Qt::NoButton);
            QVERIFY(plot->axisRect(0)->axis(QCPAxis::atBottom)->range().lower < xRange0 - 0.1);
        }
        // a press-and-drag that is not a click sets no cursor
        const QPointF p0 = pixelAt(plot, 5.0);
        sendMouse(plot, QEvent::MouseButtonPress, p0, Qt::LeftButton, Qt::LeftButton);
        sendMouse(plot, QEvent::MouseMove, p0 + QPointF(60, 0), Qt::NoButton, Qt::LeftButton);
        sendMouse(plot, QEvent::MouseButtonRelease, p0 + QPointF(60, 0), Qt::LeftButton, Qt::NoButton);
        QVERIFY(std::fabs(*cur->cursorTime(0) - 3.0) < 2.0 * secPerPx);
        QVERIFY(std::fabs(*cur->cursorTime(1) - tb) < 1e-12);
        w.signalPlots()->showRange(0.0, 6.0);
        w.refreshNow();
        lab->updateReadout();
        screenshot(&w, QStringLiteral("lab-ab-cursors.png"));

        // off again: lines hidden, clicks ignored
        lab->cursorsAction()->trigger();
        QVERIFY(!cur->isEnabled());
        const double before = *cur->cursorTime(0);
        QTest::mouseClick(plot, Qt::LeftButton, Qt::NoModifier, pixelAt(plot, 5.0).toPoint());
        QCOMPARE(*cur->cursorTime(0), before);
    }

    void compareOverlaysRunsWithTheirDifferences() {
        FileSpec a;
        a.pulseAt = 1.5;
        a.gamma = 1.0f;
        FileSpec b;
        b.t0 = 0.25;
        b.pulseAt = 3.0;
        b.gamma = 14.0f;
        FileSpec c = b;
        c.gamma = 55.0f;
        c.uMax = 0.8f;
        const QString fa = writeRecording(m_dir.filePath(QStringLiteral("gamma-1.csv")), a);
        const QString fb = writeRecording(m_dir.filePath(QStringLiteral("gamma-14.csv")), b);
        const QString fc = writeRecording(m_dir.filePath(QStringLiteral("gamma-55-umax.csv")), c);

        rwp::ui::AppOptions o;
        o.noSettings = true;
        o.demo = true;
        rwp::ui::MainWindow w(o);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        rwp::ui::LabTools* lab = labOf(w);
        // File > Compare runs... is in the File menu, after Open recording
        QAction* act = w.findChild<QAction*>(QStringLiteral("compareAction"));
        QVERIFY(act != nullptr);
        act->trigger();
        rwp::ui::CompareWindow* cw = lab->compareWindow();
        QVERIFY(cw->isVisible());
        QVERIFY(cw->addFile(fa));
        QVERIFY(cw->addFile(fb));
        QCOMPARE(cw->differing(), QStringList{QStringLiteral("gamma")});
        QVERIFY(cw->addFile(fc));
        QCOMPARE(cw->runs().size(), std::size_t{3});
        // the legend names each file and only the parameters that differ
        QCOMPARE(cw->differing(), (QStringList{QStringLiteral("gamma"), QStringLiteral("u_max")}));
        QCOMPARE(cw->legendText(0), QStringLiteral("gamma-1.csv: gamma=1, u_max=1"));
        QCOMPARE(cw->legendText(2), QStringLiteral("gamma-55-umax.csv: gamma=55, u_max=0.8"));
        QVERIFY(!cw->legendText(1).contains(QStringLiteral("alpha_max")));

        // every run: one colour and one dash in all three plots; no two runs alike
        QCustomPlot* p = cw->plot();
        std::set<std::pair<QRgb, int>> looks;
        for (int run = 0; run < 3; ++run) {
            const QPen pen = p->graph(run * 3)->pen();
            for (int row = 1; row < 3; ++row) {
                QCOMPARE(p->graph(run * 3 + row)->pen().color(), pen.color());
                QCOMPARE(p->graph(run * 3 + row)->pen().style(), pen.style());
            }
            looks.insert({pen.color().rgb(), static_cast<int>(pen.style())});
        }
        QCOMPARE(looks.size(), std::size_t{3});
        for (int run = 0; run < 40; ++run) { // and the style list keeps that up for many runs
            for (int other = 0; other < run && run < 35; ++other) {
                const rwp::ui::RunStyle s1 = rwp::ui::compareRunStyle(run);
                const rwp::ui::RunStyle s2 = rwp::ui::compareRunStyle(other);
                QVERIFY(s1.color != s2.color || s1.dash != s2.dash);
            }
        }

        // t = 0 at each start: the first key of each alpha graph is 0
        auto keyOfSample = [p](int run, double tFile, double t0) {
            const auto* d = p->graph(run * 3)->data().data();
            const int i = static_cast<int>(std::lround((tFile - t0) / kDt));
            return (d->constBegin() + i)->key;
        };
        QVERIFY(std::fabs(p->graph(3)->data()->constBegin()->key) < 1e-9);
        QVERIFY(std::fabs(keyOfSample(1, b.pulseAt, b.t0) - (b.pulseAt - b.t0)) < 1e-6);
        // at the first pulse: each run's pulse at t = 0, whatever its start
        QComboBox* align = cw->findChild<QComboBox*>(QStringLiteral("compareAlign"));
        const int ip = align->findData(static_cast<int>(CompareAlign::FirstPulse));
        align->setCurrentIndex(ip);
        emit align->activated(ip);
        QCOMPARE(cw->alignment(), CompareAlign::FirstPulse);
        QVERIFY(std::fabs(keyOfSample(0, a.pulseAt, a.t0)) < 1e-6);
        QVERIFY(std::fabs(keyOfSample(1, b.pulseAt, b.t0)) < 1e-6);
        QVERIFY(std::fabs(keyOfSample(2, c.pulseAt, c.t0)) < 1e-6);
        QVERIFY(std::fabs(p->graph(0)->data()->constBegin()->key - (a.t0 - a.pulseAt)) < 1e-6);

        // a file that is not a recording is refused with its name and line; nothing is added
        const QString bad = m_dir.filePath(QStringLiteral("bad.csv"));
        {
            QFile f(bad);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("t,alpha\n0,1\n");
        }
        QString why;
        QVERIFY(!cw->addFile(bad, &why));
        QVERIFY2(why.contains(QStringLiteral("bad.csv:1")), qPrintable(why));
        QCOMPARE(cw->runs().size(), std::size_t{3});

        // the live session joins as one more run, with the board's values in force
        QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 500, 10000);
        cw->setIncludeLive(true);
        QCOMPARE(cw->runs().size(), std::size_t{4});
        QVERIFY(cw->runs().back().isLive());
        QVERIFY(cw->runs().back().samples.size() >= 500);
        QVERIFY(cw->legendText(3).startsWith(QStringLiteral("live session")));
        cw->setIncludeLive(false);
        // removing a run
        cw->removeRun(2);
        QCOMPARE(cw->runs().size(), std::size_t{2});
        QCOMPARE(cw->differing(), QStringList{QStringLiteral("gamma")});
        QVERIFY(cw->addFile(fc));
        align->setCurrentIndex(ip);
        emit align->activated(ip);
        screenshot(cw, QStringLiteral("lab-compare.png"));
    }

private:
    QTemporaryDir m_dir;
};

QTEST_MAIN(TestLabGui)
#include "test_lab_gui.moc"
