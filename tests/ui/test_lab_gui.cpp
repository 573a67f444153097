// GUI tests of the lab workflow (issue 12) in a real X window (xvfb-run, ctest label gui):
// the replay transport and its seek bar, the A/B cursors and their readout, and Compare.
// The recordings are written here from known functions, so what the GUI reads back can be
// checked against the function, not against the GUI's own numbers.
// With RWP_LAB_SCREENSHOTS=DIR the tests also save what they show (tools/screenshots-lab.sh).
#include "device/recording/csv_reader.hpp"
#include "device/recording/csv_writer.hpp"
#include "ui/ab_cursors.hpp"
#include "ui/compare_window.hpp"
#include "core/metrics/metrics.hpp"
#include "ui/experiment_dialog.hpp"
#include "ui/lab_tools.hpp"
#include "ui/language.hpp"
#include "ui/metrics_table.hpp"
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
#include <QListWidget>
#include <QMouseEvent>
#include <QWheelEvent>
#include <QFileInfo>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QStandardPaths>
#include <QTabWidget>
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
    int pulses = 1;        ///< pulses every pulseEvery seconds from pulseAt
    double pulseEvery = 2.0; ///< [s]
    float gamma = 55.0f;
    float uMax = 1.0f;
};

/// Writes a recording in the device format: metadata, initial parameters, rows.
QString writeRecording(const QString& path, const FileSpec& f) {
    std::string out = std::string(rwp::recording::kCsvMagic) + "\n";
    out += "# app=test_lab_gui\n# firmware=rwp-fw-sim 0.1.0 (simulated), protocol v2\n# firmware_version=0.1.0\n";
    out += "# protocol_version=2\n# mode=lqr-ccbf\n# link_kind=simulated\n# supply_voltage_V=12\n";
    out += "# param_initial mode=1\n";
    out += "# param_initial gamma=" + rwp::recording::formatCsvNumber(f.gamma) + "\n";
    out += "# param_initial alpha_max=0.087\n";
    out += "# param_initial u_max=" + rwp::recording::formatCsvNumber(f.uMax) + "\n";
    out += std::string(rwp::recording::kCsvHeader) + "\n";
    const int n = static_cast<int>(std::lround(f.duration / kDt)) + 1;
    for (int i = 0; i < n; ++i) {
        rwp::recording::Sample s;
        s.t_s = f.t0 + i * kDt;
        s.tick = static_cast<std::uint32_t>(i);
        s.alpha = static_cast<float>(alphaOf(s.t_s));
        s.thetaDot = static_cast<float>(wheelOf(s.t_s));
        bool inPulse = false;
        for (int k = 0; k < f.pulses; ++k) {
            const double on = f.pulseAt + k * f.pulseEvery;
            inPulse = inPulse || (s.t_s >= on - 1e-9 && s.t_s < on + 0.2 - 1e-9);
        }
        s.alphaRef = inPulse ? 0.04f : 0.0f;
        s.u = static_cast<float>(0.5 * std::sin(2.0 * s.t_s));
        s.uNom = s.u;
        s.barrier = static_cast<float>(0.087 * 0.087 - alphaOf(s.t_s) * alphaOf(s.t_s));
        s.mode = rwp::protocol::ControlMode::LqrContinuousCbf;
        s.supervisor = rwp::protocol::SupervisorState::Armed;
        rwp::recording::appendCsvRow(out, s, 12.0);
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
        const rwp::recording::Sample& s = w.history().store().at(w.history().store().firstIndex());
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

        // to the end at 8x, then play again from the start
        QTRY_VERIFY_WITH_TIMEOUT(w.link()->state() == rwp::links::LinkState::Disconnected, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(!bar->isPlaying(), 1000);
        bar->playAction()->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(w.link()->state() == rwp::links::LinkState::Connected, 2000);
        QTRY_VERIFY_WITH_TIMEOUT(!w.history().empty() && w.history().firstTime() < spec.t0 + 0.1, 2000);
    }

    /// Issue 23, item 6: a recording shorter than the window fills the time axis as it opens
    /// (no Ctrl+0 needed); a longer one keeps the window and scrolls.
    void aShortReplayFillsTheTimeAxisALongOneKeepsTheWindow() {
        FileSpec shortSpec;
        shortSpec.t0 = 0.5;
        shortSpec.duration = 2.2;
        shortSpec.pulseAt = 1.0;
        const QString shortFile = writeRecording(m_dir.filePath(QStringLiteral("short.csv")), shortSpec);
        {
            rwp::ui::MainWindow w(replayOptions(shortFile));
            w.show();
            QVERIFY(QTest::qWaitForWindowExposed(&w));
            QCOMPARE(w.signalPlots()->windowLength(), 10.0);
            rwp::ui::LabTools* lab = labOf(w);
            QTRY_VERIFY_WITH_TIMEOUT(lab->replayBar()->isVisible(), 3000);
            // while it plays, the axis is already the file's span
            QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 100, 3000);
            w.refreshNow();
            QVERIFY(w.signalPlots()->isLive());
            QVERIFY2(std::fabs(w.signalPlots()->viewStart() - shortSpec.t0) < 1e-6 &&
                         std::fabs(w.signalPlots()->viewEnd() - (shortSpec.t0 + shortSpec.duration)) < 1e-6,
                     qPrintable(QStringLiteral("%1 .. %2").arg(w.signalPlots()->viewStart()).arg(w.signalPlots()->viewEnd())));
            lab->replayBar()->setSpeed(8.0);
            QTRY_VERIFY_WITH_TIMEOUT(w.link()->state() == rwp::links::LinkState::Disconnected, 5000);
            w.refreshNow();
            // played through: the file's first and last rows are the axis' ends
            QCOMPARE(w.history().firstTime(), shortSpec.t0);
            QVERIFY(std::fabs(w.signalPlots()->viewStart() - w.history().firstTime()) < 1e-6);
            QVERIFY(std::fabs(w.signalPlots()->viewEnd() - w.history().lastTime()) < 1e-6);
            // the alpha curve spans the plot's width (not a quarter of it)
            QCPGraph* alpha = nullptr;
            for (QCPGraph* g : w.signalPlots()->plot()->axisRect(0)->graphs()) {
                if (g->name().startsWith(QStringLiteral("alpha ("))) {
                    alpha = g;
                }
            }
            QVERIFY(alpha != nullptr && alpha->dataCount() > 10);
            const double drawn = alpha->data()->at(alpha->dataCount() - 1)->key - alpha->data()->at(0)->key;
            QVERIFY2(drawn > 0.95 * (w.signalPlots()->viewEnd() - w.signalPlots()->viewStart()), qPrintable(QString::number(drawn)));
            screenshot(&w, QStringLiteral("lab-replay-short.png"));
            // a window the user picks shorter than the file scrolls as usual
            w.setWindowLength(1.0);
            w.refreshNow();
            QVERIFY(std::fabs((w.signalPlots()->viewEnd() - w.signalPlots()->viewStart()) - 1.0) < 1e-6);
        }
        FileSpec longSpec;
        longSpec.t0 = 0.5;
        longSpec.duration = 14.0;
        const QString longFile = writeRecording(m_dir.filePath(QStringLiteral("long.csv")), longSpec);
        rwp::ui::MainWindow w(replayOptions(longFile));
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        rwp::ui::LabTools* lab = labOf(w);
        QTRY_VERIFY_WITH_TIMEOUT(lab->replayBar()->isVisible(), 3000);
        lab->replayBar()->setSpeed(16.0);
        QTRY_VERIFY_WITH_TIMEOUT(w.link()->state() == rwp::links::LinkState::Disconnected, 5000);
        w.refreshNow();
        // the 10 s window, at the file's end
        QVERIFY(std::fabs((w.signalPlots()->viewEnd() - w.signalPlots()->viewStart()) - 10.0) < 1e-6);
        QVERIFY(std::fabs(w.signalPlots()->viewEnd() - w.history().lastTime()) < 1e-6);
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
        QTRY_VERIFY_WITH_TIMEOUT(w.link()->state() == rwp::links::LinkState::Disconnected, 5000);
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
        // (a 6 s file fills the 10 s window: the time axis is the file's span, issue 23)
        const double secPerPx = plot->axisRect(0)->axis(QCPAxis::atBottom)->range().size() / plot->axisRect(0)->width();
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
        {
            // a drag away from the cursors still pans time, on every plot, and freezes the view
            QVERIFY(plot->interactions().testFlag(QCP::iRangeDrag));
            const QPointF p0 = pixelAt(plot, 5.0);
            sendMouse(plot, QEvent::MouseButtonPress, p0, Qt::LeftButton, Qt::LeftButton);
            sendMouse(plot, QEvent::MouseMove, p0 + QPointF(60, 0), Qt::NoButton, Qt::LeftButton);
            sendMouse(plot, QEvent::MouseButtonRelease, p0 + QPointF(60, 0), Qt::LeftButton, Qt::NoButton);
            const QCPRange panned = plot->axisRect(0)->axis(QCPAxis::atBottom)->range();
            QVERIFY(panned.lower < xRange0 - 0.1);
            QCOMPARE(plot->axisRect(3)->axis(QCPAxis::atBottom)->range().lower, panned.lower);
            QVERIFY(!w.signalPlots()->isLive());
            // the wheel zooms time; Ctrl + wheel zooms the value axis under the mouse only
            auto wheel = [plot](QPointF at, Qt::KeyboardModifiers mods) {
                QWheelEvent e(at, plot->mapToGlobal(at), QPoint(), QPoint(0, 120), Qt::NoButton,
                              mods, Qt::NoScrollPhase, false);
                QApplication::sendEvent(plot, &e);
            };
            const QCPRange y0 = plot->axisRect(0)->axis(QCPAxis::atLeft)->range();
            wheel(pixelAt(plot, 5.0), Qt::NoModifier);
            const QCPRange zoomed = plot->axisRect(0)->axis(QCPAxis::atBottom)->range();
            QVERIFY2(zoomed.size() < 0.95 * panned.size(), qPrintable(QString::number(zoomed.size())));
            QCOMPARE(plot->axisRect(0)->axis(QCPAxis::atLeft)->range().size(), y0.size());
            const QCPRange y3 = plot->axisRect(3)->axis(QCPAxis::atLeft)->range();
            wheel(pixelAt(plot, 5.0), Qt::ControlModifier);
            QVERIFY(plot->axisRect(0)->axis(QCPAxis::atLeft)->range().size() < 0.95 * y0.size());
            QCOMPARE(plot->axisRect(0)->axis(QCPAxis::atBottom)->range().size(), zoomed.size());
            QCOMPARE(plot->axisRect(3)->axis(QCPAxis::atLeft)->range().size(), y3.size());
            w.signalPlots()->showRange(0.0, 10.0);
            w.refreshNow();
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
        // the metrics side by side: one column per run, each finding its one pulse
        QTableWidget* mt = cw->metricsTable();
        QCOMPARE(mt->columnCount(), 3);
        QCOMPARE(mt->horizontalHeaderItem(2)->text(), QStringLiteral("gamma-55-umax.csv"));
        for (int col = 0; col < 3; ++col) {
            QCOMPARE(mt->item(0, col)->text(), QStringLiteral("1"));
        }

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
    }

    void compareSimulatedRuns() {
        // rwpsim run --csv writes the recording format: Compare lays simulated runs over each other
#ifdef RWP_RWPSIM
        const QString rwpsim = QStringLiteral(RWP_RWPSIM);
#else
        const QString rwpsim;
#endif
        if (rwpsim.isEmpty() || !QFileInfo::exists(rwpsim)) {
            QSKIP("rwpsim not built");
        }
        QStringList files;
        for (const char* g : {"1", "5", "55"}) {
            const QString out = m_dir.filePath(QStringLiteral("fig6-gamma-%1.csv").arg(QLatin1String(g)));
            QProcess p;
            p.start(rwpsim, {QStringLiteral("run"), QStringLiteral("--scenario"), QStringLiteral("paper-fig6"),
                             QStringLiteral("--ideal"), QStringLiteral("--set"),
                             QStringLiteral("cbf.gamma=%1").arg(QLatin1String(g)),
                             QStringLiteral("--csv"), out});
            QVERIFY(p.waitForFinished(60000));
            QVERIFY2(p.exitCode() == 0, p.readAllStandardError().constData());
            files << out;
        }
        rwp::ui::CompareWindow cw;
        cw.resize(1280, 760);
        for (const QString& f : files) {
            QString why;
            QVERIFY2(cw.addFile(f, &why), qPrintable(why));
        }
        QVERIFY2(cw.differing().contains(QStringLiteral("gamma")), qPrintable(cw.differing().join(QLatin1Char(','))));
        QVERIFY(cw.legendText(2).contains(QStringLiteral("gamma=55")));
        // the paper's pulse train: four pulses in each run
        for (const rwp::ui::CompareRun& r : cw.runs()) {
            QCOMPARE(r.metrics.pulses.size(), std::size_t{4});
        }
        cw.setAlignment(CompareAlign::FirstPulse);
        cw.show();
        QVERIFY(QTest::qWaitForWindowExposed(&cw));
        screenshot(&cw, QStringLiteral("lab-compare-sim.png"));
        {
            // the same comparison in Portuguese: every text of the window is translated
            QVERIFY(rwp::ui::installLanguage(QStringLiteral("pt_BR")));
            rwp::ui::CompareWindow pt;
            pt.resize(1280, 760);
            for (const QString& f : files) {
                QVERIFY(pt.addFile(f));
            }
            pt.setAlignment(CompareAlign::FirstPulse);
            pt.show();
            QVERIFY(QTest::qWaitForWindowExposed(&pt));
            QVERIFY(pt.windowTitle() != cw.windowTitle());
            screenshot(&pt, QStringLiteral("lab-compare-sim-pt_BR.png"));
            QVERIFY(rwp::ui::installLanguage(QStringLiteral("en")));
        }

        // the same simulated run replayed in the main window: the live table finds the same pulses
        rwp::ui::AppOptions o = replayOptions(files[2]);
        o.size = QSize(1280, 900);
        rwp::ui::MainWindow w(o);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        rwp::ui::LabTools* lab = labOf(w);
        QTRY_VERIFY_WITH_TIMEOUT(lab->replayBar()->isVisible(), 3000);
        lab->replayBar()->setSpeed(4.0);
        QTRY_VERIFY_WITH_TIMEOUT(w.link()->lastSampleTime() > 5.3, 10000);
        lab->replayBar()->setPlaying(false);
        lab->replayBar()->poll();
        w.refreshNow();
        screenshot(&w, QStringLiteral("lab-replay-bar.png"));
        lab->cursors()->setCursor(0, 4.0);
        lab->cursors()->setCursor(1, 4.25);
        lab->updateReadout();
        w.refreshNow();
        screenshot(&w, QStringLiteral("lab-ab-cursors.png"));
        QVERIFY(lab->cursorTable()->item(0, 0)->text() != QStringLiteral("–"));
        lab->cursors()->setEnabled(false);
        lab->replayBar()->setPlaying(true);
        QTRY_VERIFY_WITH_TIMEOUT(w.link()->state() == rwp::links::LinkState::Disconnected, 10000);
        lab->measurementsDock()->findChild<QTabWidget*>()->setCurrentIndex(0);
        lab->updateMetrics();
        const rwp::metrics::Report& batch = cw.runs()[2].metrics;
        QCOMPARE(lab->metricsTable()->pulseRows(), static_cast<int>(batch.pulses.size()));
        for (int k = 0; k < lab->metricsTable()->pulseRows(); ++k) {
            const int col = lab->metricsTable()->column(QStringLiteral("peak"));
            QCOMPARE(lab->metricsTable()->item(k, col)->text(),
                     QString::number(batch.pulses[static_cast<std::size_t>(k)].peakAbsAlpha, 'f', 4));
        }
        w.refreshNow();
        screenshot(&w, QStringLiteral("lab-metrics-table.png"));
    }

    /// Issue 23: a replay at 1280x720 shows no board state (REPLAY pill, Apply all off, no
    /// "still recording" overlay), and the pulse table follows its new rows: after 11 pulses the
    /// newest ones are on screen, not rows 1-3. In both languages (the screenshots come from here).
    void replayAtTheLabSizeShowsNoBoardAndThePulseTableFollows() {
        FileSpec spec;
        spec.duration = 24.0;
        spec.pulseAt = 1.0;
        spec.pulses = 11; // at 1, 3, ..., 21 s
        const QString file = writeRecording(m_dir.filePath(QStringLiteral("eleven.csv")), spec);
        for (const QString& lang : {QStringLiteral("en"), QStringLiteral("pt_BR")}) {
            QVERIFY(rwp::ui::installLanguage(lang));
            const QString sfx = lang == QLatin1String("en") ? QString() : QStringLiteral("-pt_BR");
            rwp::ui::AppOptions o = replayOptions(file);
            o.size = QSize(1280, 720);
            rwp::ui::MainWindow w(o);
            w.show();
            QVERIFY(QTest::qWaitForWindowExposed(&w));
            rwp::ui::LabTools* lab = labOf(w);
            QTRY_VERIFY_WITH_TIMEOUT(lab->replayBar()->isVisible(), 3000);
            QCOMPARE(w.supervisorLabel()->property("pillText").toString(),
                     QCoreApplication::translate("rwp::ui::SafetyBar", "REPLAY"));
            QPushButton* applyAll = w.findChild<QPushButton*>(QStringLiteral("applyAll"));
            QVERIFY(applyAll != nullptr && !applyAll->isEnabled());
            QVERIFY(!w.stopButton()->isEnabled()); // nothing to stop in a file
            lab->replayBar()->setSpeed(4.0);
            QTRY_VERIFY_WITH_TIMEOUT(w.link()->lastSampleTime() > 5.3, 10000);
            lab->replayBar()->setPlaying(false);
            lab->replayBar()->poll();
            lab->cursors()->setCursor(0, 3.0);
            lab->cursors()->setCursor(1, 3.3);
            lab->updateReadout();
            w.refreshNow();
            QVERIFY(lab->cursorTable()->item(0, 0)->text() != QStringLiteral("–"));
            screenshot(&w, QStringLiteral("lab-replay-cursors%1.png").arg(sfx));
            lab->cursors()->setEnabled(false);
            lab->replayBar()->setSpeed(16.0);
            lab->replayBar()->setPlaying(true);
            lab->measurementsDock()->findChild<QTabWidget*>()->setCurrentIndex(0);
            rwp::ui::MetricsTable* table = lab->metricsTable();
            QTRY_VERIFY_WITH_TIMEOUT((lab->updateMetrics(), table->pulseRows() >= 11 ||
                                      w.link()->state() == rwp::links::LinkState::Disconnected), 20000);
            QTRY_VERIFY_WITH_TIMEOUT(w.link()->state() == rwp::links::LinkState::Disconnected, 20000);
            lab->updateMetrics();
            QCOMPARE(table->pulseRows(), 11);
            // the table followed its new rows: the newest pulse is (at least partly) in view, the
            // first one scrolled out (the dock is short at 1280x720: about two rows)
            const int last = table->pulseRows() - 1;
            const int y = table->rowViewportPosition(last);
            QVERIFY2(y < table->viewport()->height() && y + table->rowHeight(last) > 0,
                     qPrintable(QStringLiteral("row %1 at y = %2, viewport %3").arg(last + 1).arg(y).arg(table->viewport()->height())));
            QVERIFY(table->rowViewportPosition(0) < 0);
            w.refreshNow();
            screenshot(&w, QStringLiteral("lab-pulse-table-11%1.png").arg(sfx));
        }
        QVERIFY(rwp::ui::installLanguage(QStringLiteral("en")));
    }

    void metricsTableFillsAsPulsesFinish() {
        FileSpec spec;
        spec.duration = 7.0;
        spec.pulseAt = 1.0;
        spec.pulses = 3; // at 1, 3 and 5 s
        const QString file = writeRecording(m_dir.filePath(QStringLiteral("metrics.csv")), spec);
        rwp::ui::MainWindow w(replayOptions(file));
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        rwp::ui::LabTools* lab = labOf(w);
        // the table sits under the plots as soon as there is a link
        QTRY_VERIFY_WITH_TIMEOUT(lab->measurementsDock()->isVisible(), 3000);
        rwp::ui::MetricsTable* table = lab->metricsTable();
        QVERIFY(table->isVisible());
        lab->replayBar()->setSpeed(2.0);
        // once the second pulse has started, the first one is finished and listed
        QTRY_VERIFY_WITH_TIMEOUT(w.link()->lastSampleTime() > 3.2, 5000);
        lab->replayBar()->setPlaying(false);
        lab->updateMetrics();
        QCOMPARE(table->pulseRows(), 1);
        QCOMPARE(table->rowCount(), 3); // pulse 1, pulse 2 running, whole run
        QVERIFY(table->item(1, 0)->text().contains(QStringLiteral("running")));
        QCOMPARE(table->item(0, table->column(QStringLiteral("t_on")))->text(), QStringLiteral("1.000"));
        lab->replayBar()->setSpeed(8.0);
        lab->replayBar()->setPlaying(true);
        QTRY_VERIFY_WITH_TIMEOUT(w.link()->state() == rwp::links::LinkState::Disconnected, 5000);
        lab->updateMetrics();
        // the end of the replay closes the last pulse: three pulses at 1, 3, 5 s of +0.04 rad
        QCOMPARE(table->pulseRows(), 3);
        QCOMPARE(table->rowCount(), 4);
        for (int k = 0; k < 3; ++k) {
            QCOMPARE(table->item(k, table->column(QStringLiteral("t_on")))->text(), QString::number(1.0 + 2.0 * k, 'f', 3));
            QCOMPARE(table->item(k, table->column(QStringLiteral("amplitude")))->text(), QStringLiteral("0.0400"));
        }
        // the whole run's peak |alpha| is the written function's maximum over the file
        double peak = 0.0;
        for (int i = 0; i <= 7000; ++i) {
            peak = std::max(peak, std::fabs(static_cast<double>(static_cast<float>(alphaOf(i * kDt)))));
        }
        const int peakCol = table->column(QStringLiteral("peak"));
        QCOMPARE(table->item(3, peakCol)->text(), QString::number(peak, 'f', 4));
        QCOMPARE(table->item(3, table->column(QStringLiteral("margin")))->text(), QString::number(0.087 - peak, 'f', 4));
        QVERIFY(table->item(3, 0)->text().contains(QStringLiteral("3 pulses")));
        // in degrees the angle columns follow
        w.setAngleUnit(rwp::ui::AngleUnit::Degree);
        lab->updateMetrics();
        QCOMPARE(table->item(3, peakCol)->text(), QString::number(peak * rwp::ui::kDegPerRad, 'f', 2));
        QVERIFY(table->horizontalHeaderItem(peakCol)->text().contains(QStringLiteral("deg")));

        // export: the pulse table and the run table, in SI units
        const QString out = m_dir.filePath(QStringLiteral("metrics-export.csv"));
        QString why;
        QVERIFY2(lab->exportMetrics(out, &why), qPrintable(why));
        QFile f(out);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QStringList lines = QString::fromUtf8(f.readAll()).split(QLatin1Char('\n'));
        QCOMPARE(lines.value(0), QString::fromLatin1(rwp::metrics::pulseCsvHeader()));
        QVERIFY(lines.value(1).startsWith(QStringLiteral("1,")));
        QVERIFY(lines.value(3).startsWith(QStringLiteral("3,")));
        QVERIFY(lines.value(4).isEmpty());
        QCOMPARE(lines.value(5), QString::fromLatin1(rwp::metrics::runCsvHeader()));
        // a folder that does not exist: refused in words
        QVERIFY(!lab->exportMetrics(m_dir.filePath(QStringLiteral("no/such/dir/m.csv")), &why));
        QVERIFY(why.contains(QStringLiteral("could not be written")));
    }

    void experimentRunsHighlightsAndReports() {
        const QString json = m_dir.filePath(QStringLiteral("sweep.json"));
        {
            QFile f(json);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(R"({"name": "gui-sweep", "title": "gamma sweep from the GUI test",
 "steps": [
  {"mode": "ccbf"},
  {"reference": "none"},
  {"repeat": {"gamma": [5, 55]}, "steps": [
    {"record": "gamma-{gamma}.csv"},
    {"arm": true},
    {"wait": 0.6},
    {"disarm": true},
    {"stop_record": true}]}]}
)");
        }
        rwp::ui::AppOptions o;
        o.noSettings = true;
        o.demo = true;
        o.speed = 2.0;
        o.size = QSize(1280, 800);
        rwp::ui::MainWindow w(o);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QTRY_VERIFY_WITH_TIMEOUT(w.link() != nullptr && w.link()->state() == rwp::links::LinkState::Connected, 5000);
        rwp::ui::LabTools* lab = labOf(w);
        QAction* act = w.findChild<QAction*>(QStringLiteral("experimentRunAction"));
        QVERIFY(act != nullptr);
        act->trigger();
        rwp::ui::ExperimentDialog* d = lab->experimentDialog();
        QVERIFY(d->isVisible());
        QVERIFY(!d->runButton()->isEnabled()); // nothing chosen yet
        QString why;
        // the shipped labs open in the dialog with every step listed
        for (const char* labName : {"lab1-lqr", "lab2-cbf-gamma", "lab3-discrete-cbf"}) {
            const QString path = QStringLiteral(RWP_SOURCE_DIR "/resources/labs/%1.json").arg(QLatin1String(labName));
            QVERIFY2(d->loadFile(path, &why), qPrintable(why));
            QCOMPARE(d->stepList()->count(), static_cast<int>(d->experiment().steps.size()));
            QVERIFY(d->stepList()->count() > 3);
        }
        QVERIFY(d->loadFile(QStringLiteral(RWP_SOURCE_DIR "/resources/labs/lab2-cbf-gamma.json")));
        screenshot(d, QStringLiteral("lab-experiment-lab2.png"));
        {
            // the same experiment in a dialog built in Portuguese
            QVERIFY(rwp::ui::installLanguage(QStringLiteral("pt_BR")));
            rwp::ui::ExperimentDialog pd(w.session(), &w);
            pd.resize(d->size());
            QVERIFY(pd.loadFile(QStringLiteral(RWP_SOURCE_DIR "/resources/labs/lab2-cbf-gamma.json")));
            pd.show();
            QVERIFY(QTest::qWaitForWindowExposed(&pd));
            QVERIFY(pd.windowTitle() != d->windowTitle());
            QVERIFY(pd.runButton()->text() != d->runButton()->text());
            QCOMPARE(pd.stepList()->count(), d->stepList()->count());
            // issue 23: the lab file's own text in the window's language (title_pt_BR, label_pt_BR)
            QCOMPARE(rwp::lab::textLanguage(), QStringLiteral("pt_BR"));
            QVERIFY2(pd.findChild<QLabel*>(QStringLiteral("experimentTitle"))->text().contains(QStringLiteral("Laboratório 2")),
                     qPrintable(pd.findChild<QLabel*>(QStringLiteral("experimentTitle"))->text()));
            bool ptLabel = false;
            for (int i = 0; i < pd.stepList()->count(); ++i) {
                ptLabel = ptLabel || pd.stepList()->item(i)->text().contains(QStringLiteral("configuração do artigo"));
                QVERIFY2(!pd.stepList()->item(i)->text().contains(QStringLiteral("paper settings")),
                         qPrintable(pd.stepList()->item(i)->text()));
            }
            QVERIFY(ptLabel);
            screenshot(&pd, QStringLiteral("lab-experiment-lab2-pt_BR.png"));
            pd.close();
            QVERIFY(rwp::ui::installLanguage(QStringLiteral("en")));
        }
        // a broken file is refused with its line, and the list stays as it was
        const QString broken = m_dir.filePath(QStringLiteral("broken.json"));
        {
            QFile f(broken);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("{\"name\": \"x\",\n \"steps\": [{\"arm\": true}, {\"wait\": \"soon\"}]}\n");
        }
        const int before = d->stepList()->count();
        QVERIFY(!d->loadFile(broken, &why));
        QVERIFY2(why.contains(QStringLiteral("broken.json:2")), qPrintable(why));
        QCOMPARE(d->stepList()->count(), before);
        QVERIFY2(d->loadFile(json, &why), qPrintable(why));
        QCOMPARE(d->stepList()->count(), static_cast<int>(d->experiment().steps.size()));
        QVERIFY(d->stepList()->count() >= 11);
        const QString outDir = m_dir.filePath(QStringLiteral("sweep-out"));
        d->setOutputDir(outDir);
        d->setStudentName(QStringLiteral("Group 7"));
        QTRY_VERIFY_WITH_TIMEOUT(d->runButton()->isEnabled(), 3000);
        QVERIFY(!d->stopButton()->isEnabled());

        QSignalSpy done(d, &rwp::ui::ExperimentDialog::runFinished);
        QTest::mouseClick(d->runButton(), Qt::LeftButton);
        QVERIFY(d->isRunning());
        QVERIFY(d->stopButton()->isEnabled());
        // the step in force is highlighted (bold, marked) while it runs; the wait is the long one
        QTRY_VERIFY_WITH_TIMEOUT(d->highlightedStep() >= 0 &&
                                     d->experiment().steps[d->highlightedStep()].kind == rwp::lab::ExperimentStepKind::Wait,
                                 5000);
        QListWidgetItem* current = d->stepList()->item(d->highlightedStep());
        QVERIFY(current->font().bold());
        QVERIFY(current->text().startsWith(QStringLiteral("▶")));
        QVERIFY(d->progressBar()->value() > 0 && d->progressBar()->value() < d->progressBar()->maximum());
        screenshot(d, QStringLiteral("lab-experiment-running.png"));
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 20000);
        const rwp::lab::ExperimentResult r = d->lastResult();
        if (!r.ok) {
            for (int i = 0; i < d->stepList()->count(); ++i) {
                qInfo("%s | %s", qPrintable(d->stepList()->item(i)->text()), qPrintable(d->stepList()->item(i)->toolTip()));
            }
        }
        QVERIFY2(r.ok, qPrintable(QStringLiteral("%1 (step %2: %3)")
                                      .arg(r.message)
                                      .arg(r.failedStep + 1)
                                      .arg(r.failedStep >= 0 ? d->experiment().steps[r.failedStep].text() : QString())));
        QVERIFY(r.disarmConfirmed);
        QCOMPARE(d->progressBar()->value(), d->progressBar()->maximum());
        for (int i = 0; i < d->stepList()->count(); ++i) {
            QVERIFY2(d->stepList()->item(i)->text().startsWith(QStringLiteral("✓")), qPrintable(d->stepList()->item(i)->text()));
        }
        // one recording per gamma value, each saying which gamma was in force
        QCOMPARE(r.recordings.size(), qsizetype{2});
        for (const char* g : {"5", "55"}) {
            QFile f(QDir(outDir).filePath(QStringLiteral("gamma-%1.csv").arg(QLatin1String(g))));
            QVERIFY2(f.open(QIODevice::ReadOnly), qPrintable(f.fileName()));
            const QString text = QString::fromUtf8(f.readAll());
            QVERIFY2(text.contains(QStringLiteral("gamma=%1\n").arg(QLatin1String(g))), qPrintable(f.fileName()));
        }
        // the lab report of the run
        QVERIFY(d->reportButton()->isEnabled());
        QTest::mouseClick(d->reportButton(), Qt::LeftButton);
        QVERIFY2(d->statusLabel()->text().startsWith(QStringLiteral("Report written")), qPrintable(d->statusLabel()->text()));
        QFile html(QDir(outDir).filePath(QStringLiteral("report.html")));
        QVERIFY(html.open(QIODevice::ReadOnly));
        const QString page = QString::fromUtf8(html.readAll());
        QVERIFY(page.contains(QStringLiteral("Group 7")));
        QVERIFY(page.contains(QStringLiteral("gamma-55.csv")));
        QVERIFY(QFileInfo(QDir(outDir).filePath(QStringLiteral("report.pdf"))).size() > 1000);
        screenshot(d, QStringLiteral("lab-experiment-done.png"));

        // STOP aborts a run: disarmed, the current recording closed with its rows
        const QString longJson = m_dir.filePath(QStringLiteral("long.json"));
        {
            QFile f(longJson);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(R"({"name": "long", "steps": [{"clear_fault": true}, {"record": "long.csv"}, {"arm": true},
 {"wait": 60}, {"disarm": true}, {"stop_record": true}]})");
        }
        QVERIFY(d->loadFile(longJson));
        // the disarmed demo pendulum has fallen over since: stand it up again, as a student would
        QVERIFY(w.link()->playback() != nullptr && w.link()->playback()->canResetPlant());
        w.link()->playback()->resetPlant();
        QVERIFY2(d->run(&why), qPrintable(why));
        QTRY_VERIFY2_WITH_TIMEOUT(d->highlightedStep() == 3, qPrintable(d->statusLabel()->text()), 5000);
        QTest::qWait(300);
        QTest::mouseClick(d->stopButton(), Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 2, 5000);
        const rwp::lab::ExperimentResult a = d->lastResult();
        QVERIFY(a.aborted);
        QVERIFY(a.disarmConfirmed);
        QCOMPARE(a.failedStep, 3);
        QVERIFY2(d->stepList()->item(3)->text().startsWith(QStringLiteral("✗")), qPrintable(d->stepList()->item(3)->text()));
        QVERIFY(d->stepList()->item(2)->text().startsWith(QStringLiteral("✓")));
        QVERIFY(d->stepList()->item(4)->text().trimmed().startsWith(QStringLiteral("5.")));
        QVERIFY(d->statusLabel()->text().startsWith(QStringLiteral("Aborted")));
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().supervisor, rwp::protocol::SupervisorState::Disarmed, 2000);
        QCOMPARE(a.recordings.size(), qsizetype{1});
        QVERIFY(a.recordings[0].samples > 100);
        rwp::recording::Recording rec;
        rwp::recording::CsvError err;
        QVERIFY(rwp::recording::parseRecordingFile(a.recordings[0].path.toStdString(), rec, err));
        QCOMPARE(static_cast<std::uint64_t>(rec.samples.size()), a.recordings[0].samples);
        QVERIFY(!d->stopButton()->isEnabled());
        QVERIFY(d->runButton()->isEnabled());
    }

    void reportFromRecordings() {
        FileSpec a;
        a.gamma = 1.0f;
        FileSpec b;
        b.gamma = 14.0f;
        const QString fa = writeRecording(m_dir.filePath(QStringLiteral("rep-1.csv")), a);
        const QString fb = writeRecording(m_dir.filePath(QStringLiteral("rep-14.csv")), b);
        rwp::ui::MainWindow w(replayOptions(fa));
        rwp::ui::LabTools* lab = labOf(w);
        QVERIFY(w.findChild<QAction*>(QStringLiteral("reportAction")) != nullptr);
        QString msg;
        const QString html = m_dir.filePath(QStringLiteral("rep/lab.html"));
        QDir().mkpath(m_dir.filePath(QStringLiteral("rep")));
        QVERIFY2(lab->writeReportFromFiles({fa, fb}, html, QStringLiteral("Ana and Bo"), &msg), qPrintable(msg));
        QVERIFY(msg.contains(QStringLiteral("lab.pdf")));
        QFile f(html);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QString page = QString::fromUtf8(f.readAll());
        QVERIFY(page.contains(QStringLiteral("Ana and Bo")));
        QVERIFY(page.contains(QStringLiteral("rep-14.csv")));
        QVERIFY(QFileInfo::exists(m_dir.filePath(QStringLiteral("rep/lab.pdf"))));
        // a broken file: nothing written, the reason in words
        QVERIFY(!lab->writeReportFromFiles({m_dir.filePath(QStringLiteral("missing.csv"))},
                                           m_dir.filePath(QStringLiteral("rep/none.html")), QString(), &msg));
        QVERIFY(msg.startsWith(QStringLiteral("Report not written")));
        QVERIFY(!QFileInfo::exists(m_dir.filePath(QStringLiteral("rep/none.html"))));
    }

private:
    QTemporaryDir m_dir;
};

QTEST_MAIN(TestLabGui)
#include "test_lab_gui.moc"
