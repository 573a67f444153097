// GUI tests of the rwpbench main window in a real X window (run under xvfb-run by ctest):
// demo data in every plot, live mode switches, apply + readback, refused values, STOP,
// recording, export, units, version mismatch, and the firmware SIL over its PTY.
#include "core/protocol/params.hpp"
#include "core/protocol/version.hpp"
#include "device/recording/csv_reader.hpp"
#include "device/links/simulated_link.hpp"
#include "ui/control_panel.hpp"
#include "ui/elided_label.hpp"
#include "ui/main_window.hpp"
#include "ui/param_choice.hpp"
#include "ui/param_field.hpp"
#include "ui/param_group_box.hpp"
#include "ui/phase_portrait.hpp"
#include "ui/reference_editor.hpp"
#include "ui/signal_plots.hpp"
#include "ui/start_page.hpp"
#include "ui/connection_bar.hpp"
#include "ui/status_stats.hpp"

#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QPlainTextEdit>
#include <QScrollArea>
#include <QProcess>
#include <QPushButton>
#include <QRadioButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QWheelEvent>
#include <QThread>
#include <QComboBox>
#include <QTextBrowser>
#include <QScrollBar>
#include "ui/help_browser.hpp"
#include "ui/lab_tools.hpp"
#include <QAbstractItemView>
#include <QHeaderView>
#include <QDockWidget>
#include "ui/language.hpp"
#include "device/links/texts.hpp"
#include <QAbstractButton>
#include <QAction>
#include <QGroupBox>
#include <QMenuBar>
#include <QRegularExpression>
#include <qcustomplot.h>

#include <cmath>
#include <memory>

using rwp::protocol::ControlMode;
using rwp::protocol::ParamId;
using rwp::protocol::SupervisorState;
using rwp::ui::ParamField;

namespace {

rwp::ui::AppOptions demoOptions() {
    rwp::ui::AppOptions o;
    o.demo = true;
    o.noSettings = true;
    o.size = QSize(1280, 720);
    return o;
}

/// Replaces a field's text the way a user does (select all, type).
void typeInto(QLineEdit* e, const QString& text) {
    e->setFocus();
    e->selectAll();
    QTest::keyClick(e, Qt::Key_Backspace);
    QTest::keyClicks(e, text);
}

/// Shows the window and makes it the active one (shortcuts need an active window; Xvfb has
/// no window manager to do it).
bool showActive(QWidget& w) {
    w.show();
    if (!QTest::qWaitForWindowExposed(&w)) {
        return false;
    }
    w.activateWindow();
    QApplication::setActiveWindow(&w);
    return QTest::qWaitForWindowActive(&w);
}

QString sil() {
#ifdef RWP_FW_SIL
    return QStringLiteral(RWP_FW_SIL);
#else
    return QString::fromLocal8Bit(qgetenv("RWP_FW_SIL"));
#endif
}

/// rwp-fw-sil on a PTY; the path comes from its first stdout line.
struct SilProcess {
    QProcess proc;
    QString pty;
    bool start(const QStringList& args = {}) {
        if (sil().isEmpty() || !QFileInfo::exists(sil())) {
            return false;
        }
        proc.setProgram(sil());
        proc.setArguments(args);
        proc.start();
        if (!proc.waitForStarted(5000)) {
            return false;
        }
        for (int i = 0; i < 50 && pty.isEmpty(); ++i) {
            if (proc.canReadLine() || proc.waitForReadyRead(100)) {
                const QString line = QString::fromLocal8Bit(proc.readLine()).trimmed();
                if (line.startsWith(QStringLiteral("serial: "))) {
                    pty = line.mid(8);
                }
            }
        }
        return !pty.isEmpty();
    }
    ~SilProcess() {
        if (proc.state() != QProcess::NotRunning) {
            proc.terminate();
            if (!proc.waitForFinished(2000)) {
                proc.kill();
                proc.waitForFinished(2000);
            }
        }
    }
};

/// Saves a picture when RWP_LAB_SCREENSHOTS names a folder (tools/screenshots-lab.sh).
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

/// Empty if label is drawn whole inside window, or elided with its whole text in its tooltip
/// (issue 23, 1280x720); else what is wrong.
QString fitProblem(const QWidget& window, const QLabel* label) {
    if (!label->isVisible()) {
        return QStringLiteral("%1 is not shown").arg(label->objectName());
    }
    const QRect r(label->mapTo(&window, QPoint(0, 0)), label->size());
    if (r.left() < 0 || r.right() >= window.width()) {
        return QStringLiteral("%1 is outside the window: x %2 ... %3 of %4")
            .arg(label->objectName())
            .arg(r.left())
            .arg(r.right())
            .arg(window.width());
    }
    const QString whole = label->text().trimmed();
    if (label->fontMetrics().horizontalAdvance(whole) <= label->contentsRect().width()) {
        return {};
    }
    const auto* e = qobject_cast<const rwp::ui::ElidedLabel*>(label);
    if (e == nullptr || !e->isElided()) {
        return QStringLiteral("%1 is cut: \"%2\" in %3 px").arg(label->objectName(), whole).arg(r.width());
    }
    if (!e->shownText().contains(QChar(0x2026)) || !e->fullToolTip().contains(whole)) {
        return QStringLiteral("%1 elided without its whole text in the tooltip: \"%2\"")
            .arg(label->objectName(), e->fullToolTip());
    }
    return {};
}

/// The status message ends before the figures on its right, and the log holds its whole text.
QString statusProblem(const rwp::ui::MainWindow& w) {
    const rwp::ui::ElidedLabel* m = w.statusMessageLabel();
    if (m->text().isEmpty()) {
        return QStringLiteral("no status message");
    }
    if (QString p = fitProblem(w, m); !p.isEmpty()) {
        return p;
    }
    const QLabel* first = w.statusLabel(QStringLiteral("fps"));
    const int mRight = m->mapTo(&w, QPoint(m->width(), 0)).x();
    const int fLeft = first->mapTo(&w, QPoint(0, 0)).x();
    if (first->isVisible() && mRight > fLeft) {
        return QStringLiteral("the status message runs under the figures (%1 > %2)").arg(mRight).arg(fLeft);
    }
    const auto* log = w.findChild<QPlainTextEdit*>(QStringLiteral("log"));
    if (log == nullptr || !log->toPlainText().contains(m->text())) {
        return QStringLiteral("the log lacks \"%1\"").arg(m->text());
    }
    return {};
}

} // namespace

class TestMainWindow : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QVERIFY2(QGuiApplication::platformName() == QLatin1String("xcb"),
                 "run in a real X server (xvfb-run), not offscreen");
    }

    void demoDataArrivesInEveryPlot() {
        rwp::ui::MainWindow w(demoOptions());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QTRY_VERIFY_WITH_TIMEOUT(w.link() != nullptr && w.link()->state() == rwp::links::LinkState::Connected, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 3000, 10000);
        // the frame timer (60 Hz) drew the signals by itself
        QTRY_VERIFY_WITH_TIMEOUT(w.frameStats().frames > 20, 5000);
        rwp::ui::SignalPlots* p = w.signalPlots();
        for (int g = 0; g < 6; ++g) {
            QVERIFY2(p->graphPointCount(g) > 100, qPrintable(QStringLiteral("graph %1 empty").arg(g)));
        }
        QVERIFY(p->isLive());
        QVERIFY(p->viewEnd() >= w.history().lastTime() - 0.2);
        // phase portrait: boundary for the parameters in force and the live trajectory
        w.showPhasePortrait(true);
        QTRY_VERIFY_WITH_TIMEOUT(w.phasePortrait()->trajectoryPointCount() > 100, 3000);
        QVERIFY(w.phasePortrait()->boundaryPointCount() > 100);
        // the measurement (encoder angle, backward-Euler rate) next to the Kalman estimate: the
        // demo board sends both; the check box hides and shows the dots
        QTRY_VERIFY_WITH_TIMEOUT(w.phasePortrait()->measuredPointCount() > 100, 3000);
        auto* showMeasured = w.phasePortrait()->findChild<QCheckBox*>(QStringLiteral("phaseShowMeasured"));
        QVERIFY(showMeasured != nullptr && showMeasured->isChecked() && showMeasured->isVisible());
        showMeasured->click();
        QTRY_COMPARE_WITH_TIMEOUT(w.phasePortrait()->measuredPointCount(), 0, 3000);
        QVERIFY(w.phasePortrait()->trajectoryPointCount() > 100);
        showMeasured->click();
        QTRY_VERIFY_WITH_TIMEOUT(w.phasePortrait()->measuredPointCount() > 100, 3000);
        {
            const rwp::recording::Sample& last = w.history().store().at(w.history().store().size() - 1);
            QVERIFY(std::isfinite(last.alphaMeasured) && std::isfinite(last.alphaDotMeasured));
        }
        // status bar: frames per second polled from the link
        QTRY_VERIFY_WITH_TIMEOUT(w.statusLabel(QStringLiteral("fps"))->text().startsWith(QStringLiteral("9")) ||
                                     w.statusLabel(QStringLiteral("fps"))->text().startsWith(QStringLiteral("10")),
                                 4000);
        QVERIFY(w.identityLabel()->text().contains(QStringLiteral("simulated")));
        QCOMPARE(w.supervisorLabel()->property("pillText").toString(), QStringLiteral("ARMED"));
    }

    void pauseKeepsCollecting() {
        rwp::ui::MainWindow w(demoOptions());
        QVERIFY(showActive(w));
        w.setWindowLength(1.0); // scrolls once 1 s of data is in
        QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 2000, 10000);
        QTRY_VERIFY_WITH_TIMEOUT(std::fabs(w.signalPlots()->viewEnd() - w.history().lastTime()) < 0.1, 2000);
        QTest::keyClick(&w, Qt::Key_Space);
        QVERIFY(!w.signalPlots()->isLive());
        const double end = w.signalPlots()->viewEnd();
        const std::size_t n = w.history().store().size();
        QTest::qWait(600);
        QVERIFY(w.history().store().size() > n + 300); // still collecting
        QCOMPARE(w.signalPlots()->viewEnd(), end);      // view frozen
        QTest::keyClick(&w, Qt::Key_Space);
        QVERIFY(w.signalPlots()->isLive());
        QTRY_VERIFY_WITH_TIMEOUT(w.signalPlots()->viewEnd() > end + 0.3, 2000);
    }

    void switchModesLive() {
        rwp::ui::MainWindow w(demoOptions());
        QVERIFY(showActive(w));
        rwp::ui::ControlPanel* c = w.controlPanel();
        QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 500, 10000);
        QCOMPARE(w.latest().mode, ControlMode::LqrContinuousCbf);
        // LQR only: same period, switches while armed
        QTest::mouseClick(c->modeButton(ControlMode::LqrOnly), Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().mode, ControlMode::LqrOnly, 3000);
        QTRY_VERIFY_WITH_TIMEOUT(c->modeLabel()->text().contains(QStringLiteral("LQR only")), 2000);
        QCOMPARE(w.latest().supervisor, SupervisorState::Armed);
        // discrete CBF: another period, switched while armed (the board applies it at a tick)
        QTest::mouseClick(c->modeButton(ControlMode::LqrDiscreteCbf), Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().mode, ControlMode::LqrDiscreteCbf, 5000);
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().supervisor, SupervisorState::Armed, 3000);
        QTRY_VERIFY_WITH_TIMEOUT(c->modeLabel()->text().contains(QStringLiteral("discrete")), 2000);
        // the barrier plot now shows B_d
        QTest::qWait(200);
        QVERIFY(c->modeButton(ControlMode::LqrDiscreteCbf)->isChecked());
        // keyboard: Alt+2 back to continuous
        QTest::keyClick(&w, Qt::Key_2, Qt::AltModifier);
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().mode, ControlMode::LqrContinuousCbf, 5000);
    }

    void editApplyReadback() {
        rwp::ui::MainWindow w(demoOptions());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        rwp::ui::ControlPanel* c = w.controlPanel();
        ParamField* gamma = c->field(ParamId::Gamma);
        QVERIFY(gamma != nullptr);
        QTRY_COMPARE_WITH_TIMEOUT(gamma->state(), ParamField::State::Applied, 5000);
        QCOMPARE(gamma->text(), QStringLiteral("55"));
        QVERIFY(gamma->toolTip().contains(QStringLiteral("0.001 ... 1000 1/s"))); // range from the table
        // the demo board boots in LQR only and takes the scenario's mode after its warm-up; the
        // CBF fields are greyed out until then
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().mode, ControlMode::LqrContinuousCbf, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(gamma->isEnabled(), 2000);
        typeInto(gamma, QStringLiteral("30"));
        QCOMPARE(gamma->state(), ParamField::State::Edited);
        QCOMPARE(gamma->property("fieldState").toString(), QStringLiteral("edited"));
        QPushButton* apply = c->cbfGroup()->applyButton();
        QVERIFY(apply->isEnabled());
        QTest::mouseClick(apply, Qt::LeftButton);
        // applied only when the readback matches
        QVERIFY(gamma->state() == ParamField::State::Pending || gamma->state() == ParamField::State::Applied);
        QTRY_COMPARE_WITH_TIMEOUT(gamma->state(), ParamField::State::Applied, 3000);
        QVERIFY(gamma->inForce().has_value());
        QCOMPARE(*gamma->inForce(), 30.0f);
        QCOMPARE(*w.link()->paramValues().value(ParamId::Gamma), 30.0f);
        QVERIFY(c->cbfGroup()->messageLabel()->text().startsWith(QStringLiteral("applied")));
        QVERIFY(!apply->isEnabled());
        // alpha_max in degrees: the display converts, the wire stays in rad
        w.setAngleUnit(rwp::ui::AngleUnit::Degree);
        ParamField* amax = c->field(ParamId::AlphaMax);
        QCOMPARE(amax->displayUnit(), QStringLiteral("deg"));
        // 0.087 rad shown to three significant digits, and that text is not an edit
        QCOMPARE(amax->text(), QStringLiteral("4.98"));
        QCOMPARE(amax->state(), ParamField::State::Applied);
        QVERIFY(!amax->hasEdit());
        typeInto(amax, QStringLiteral("4"));
        QCOMPARE(amax->state(), ParamField::State::Edited);
        QTest::keyClick(amax, Qt::Key_Return); // Return applies the group
        QTRY_COMPARE_WITH_TIMEOUT(amax->state(), ParamField::State::Applied, 3000);
        QVERIFY(std::fabs(*w.link()->paramValues().value(ParamId::AlphaMax) - 4.0f / 57.29578f) < 1e-6f);
        QCOMPARE(amax->text(), QStringLiteral("4"));
        // the plots and the phase portrait follow the value in force
        w.setAngleUnit(rwp::ui::AngleUnit::Radian);
        QCOMPARE(amax->text(), rwp::ui::formatValue(static_cast<double>(*amax->inForce())));
    }

    void invalidValueRefused() {
        rwp::ui::MainWindow w(demoOptions());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        rwp::ui::ControlPanel* c = w.controlPanel();
        ParamField* gamma = c->field(ParamId::Gamma);
        QTRY_COMPARE_WITH_TIMEOUT(gamma->state(), ParamField::State::Applied, 5000);
        // the demo board boots in LQR only and takes the scenario's mode after its warm-up; the
        // CBF fields are greyed out until then
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().mode, ControlMode::LqrContinuousCbf, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(gamma->isEnabled(), 2000);
        // host-side: out of the table's range, refused as typed
        typeInto(gamma, QStringLiteral("5000"));
        QCOMPARE(gamma->state(), ParamField::State::Invalid);
        QVERIFY(gamma->invalidReason().contains(QStringLiteral("out of range")));
        QVERIFY(!c->cbfGroup()->applyButton()->isEnabled());
        QVERIFY(!c->cbfGroup()->apply());
        // issue 23: the reason is on screen next to the field, not only in its tooltip
        QLabel* reason = c->findChild<QLabel*>(QStringLiteral("reason_gamma"));
        QVERIFY(reason != nullptr);
        QVERIFY(reason->isVisible());
        QVERIFY2(reason->text().contains(QStringLiteral("out of range")), qPrintable(reason->text()));
        typeInto(gamma, QStringLiteral("abc"));
        QCOMPARE(gamma->state(), ParamField::State::Invalid);
        QVERIFY2(reason->text().contains(QStringLiteral("not a number")), qPrintable(reason->text()));
        ParamField* iters = c->field(ParamId::QpMaxIterations);
        typeInto(iters, QStringLiteral("12.5"));
        QCOMPARE(iters->state(), ParamField::State::Invalid); // integer parameter
        c->advancedGroup()->revert();
        c->cbfGroup()->revert();
        QCOMPARE(gamma->state(), ParamField::State::Applied);
        QCOMPARE(gamma->text(), QStringLiteral("55"));
        QVERIFY(!reason->isVisible()); // nothing to say any more
        // firmware-side: control_period can only change while disarmed; the reason is shown
        // and the old value stays
        ParamField* period = c->field(ParamId::ControlPeriod);
        QTRY_COMPARE_WITH_TIMEOUT(period->state(), ParamField::State::Applied, 3000);
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().supervisor, SupervisorState::Armed, 3000);
        typeInto(period, QStringLiteral("0.002"));
        QCOMPARE(period->state(), ParamField::State::Edited);
        QVERIFY(c->timingGroup()->apply());
        QTRY_COMPARE_WITH_TIMEOUT(period->state(), ParamField::State::Refused, 3000);
        QVERIFY2(period->refusal().contains(QStringLiteral("disarm")), qPrintable(period->refusal()));
        QCOMPARE(period->text(), QStringLiteral("0.001"));
        QCOMPARE(*period->inForce(), 0.001f);
        QCOMPARE(*w.link()->paramValues().value(ParamId::ControlPeriod), 0.001f);
        QVERIFY(c->timingGroup()->messageLabel()->text().contains(QStringLiteral("refused")));
        QCOMPARE(period->property("fieldState").toString(), QStringLiteral("refused"));
    }

    void stopDisarmsAtOnce() {
        rwp::ui::MainWindow w(demoOptions());
        QVERIFY(showActive(w));
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().supervisor, SupervisorState::Armed, 5000);
        QVERIFY(w.stopButton()->isVisible());
        // Esc from a focused text field
        rwp::ui::ParamField* gamma = w.controlPanel()->field(ParamId::Gamma);
        gamma->setFocus();
        QTest::keyClick(gamma, Qt::Key_Escape);
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().supervisor, SupervisorState::Disarmed, 1000);
        QTRY_COMPARE_WITH_TIMEOUT(w.supervisorLabel()->property("pillText").toString(), QStringLiteral("DISARMED"), 1000);
        QCOMPARE(w.latest().u, 0.0f); // output exactly 0
        // put the fallen pendulum back up, arm again, then the STOP button
        rwp::links::PlaybackControl* sim = w.link()->playback();
        QVERIFY(sim != nullptr && sim->canResetPlant());
        sim->resetPlant();
        QTest::mouseClick(w.findChild<QPushButton*>(QStringLiteral("clearFaultButton")), Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().faults, 0u, 2000);
        QTest::mouseClick(w.findChild<QPushButton*>(QStringLiteral("armButton")), Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().supervisor, SupervisorState::Armed, 2000);
        QTest::mouseClick(w.stopButton(), Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().supervisor, SupervisorState::Disarmed, 1000);
        QVERIFY(w.faultLabel()->text().contains(QStringLiteral("Disarmed")));
    }

    // The estimator and the robust option are drop-downs over their fields: a pick is an edit,
    // a refusal (armed) shows in the drop-down and snaps it back to the value in force, and an
    // applied pick changes what the board computes (backward Euler: the state telemetered is
    // the measurement itself).
    void estimatorDropDownEditsAppliesAndIsRefusedWhileArmed() {
        rwp::ui::MainWindow w(demoOptions());
        QVERIFY(showActive(w));
        rwp::ui::ParamGroupBox* g = w.controlPanel()->estimatorGroup();
        rwp::ui::ParamChoice* est = g->choice(ParamId::Estimator);
        QVERIFY(est != nullptr && est->isVisible());
        QVERIFY(g->choice(ParamId::RobustCbf) != nullptr);
        QVERIFY(g->choice(ParamId::RobustK) == nullptr); // a number stays a number field
        QVERIFY(!est->field()->isVisible());
        QTRY_COMPARE_WITH_TIMEOUT(est->field()->state(), ParamField::State::Applied, 5000);
        QCOMPARE(est->shownValue(), 1.0f); // the firmware default: Kalman filter
        QCOMPARE(est->currentText(), QStringLiteral("Kalman filter"));
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().supervisor, SupervisorState::Armed, 5000);
        const int euler = est->findData(0.0);
        QVERIFY(euler >= 0);
        auto pick = [&](int index) {
            est->setCurrentIndex(index);
            emit est->activated(index); // what a user's pick sends
        };
        pick(euler);
        QCOMPARE(est->field()->state(), ParamField::State::Edited);
        QCOMPARE(est->property("fieldState").toString(), QStringLiteral("edited"));
        QVERIFY(g->apply());
        QTRY_COMPARE_WITH_TIMEOUT(est->field()->state(), ParamField::State::Refused, 3000);
        QCOMPARE(est->shownValue(), 1.0f); // back to the value in force
        QCOMPARE(est->property("fieldState").toString(), QStringLiteral("refused"));
        QVERIFY(est->toolTip().contains(QStringLiteral("refused")));
        // disarmed, the same pick is taken
        QTest::mouseClick(w.stopButton(), Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().supervisor, SupervisorState::Disarmed, 1000);
        pick(euler);
        QVERIFY(g->apply());
        QTRY_COMPARE_WITH_TIMEOUT(est->field()->state(), ParamField::State::Applied, 3000);
        QCOMPARE(*w.link()->paramValues().value(ParamId::Estimator), 0.0f);
        QCOMPARE(est->shownValue(), 0.0f);
        const std::size_t from = w.history().store().size();
        QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > from + 200, 3000);
        const auto& store = w.history().store();
        for (std::size_t i = store.size() - 100; i < store.size(); ++i) {
            QCOMPARE(store.at(i).alpha, store.at(i).alphaMeasured);
            QCOMPARE(store.at(i).alphaDot, store.at(i).alphaDotMeasured);
        }
    }

    void recordAndExportCsv() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        rwp::ui::MainWindow w(demoOptions());
        QVERIFY(showActive(w));
        QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 200, 10000);
        w.setRecordingFolder(dir.path());
        QSignalSpy finished(&w, &rwp::ui::MainWindow::recordingFinished);
        QTest::keyClick(&w, Qt::Key_R, Qt::ControlModifier); // automatic name in the folder
        QVERIFY(w.isRecording());
        QTest::qWait(2500);
        QVERIFY(w.recordLabel()->text().contains(QStringLiteral("rwp-")));
        QVERIFY(w.recordLabel()->text().contains(QStringLiteral("KiB")) ||
                w.recordLabel()->text().contains(QStringLiteral("MiB")));
        // change a parameter mid-run: it is recorded where it took effect
        rwp::ui::ParamField* gamma = w.controlPanel()->field(ParamId::Gamma);
        typeInto(gamma, QStringLiteral("20"));
        QVERIFY(w.controlPanel()->cbfGroup()->apply());
        QTRY_COMPARE_WITH_TIMEOUT(gamma->state(), ParamField::State::Applied, 3000);
        QTest::qWait(1000);
        QTest::keyClick(&w, Qt::Key_R, Qt::ControlModifier);
        QVERIFY(!w.isRecording());
        QCOMPARE(finished.count(), 1);
        const QString path = w.lastRecordingPath();
        QVERIFY2(QFileInfo(path).fileName().startsWith(QStringLiteral("rwp-")), qPrintable(path));
        QVERIFY(path.endsWith(QStringLiteral("-lqr-ccbf.csv")));
        QCOMPARE(QFileInfo(path).absolutePath(), QDir(dir.path()).absolutePath());
        QVERIFY(QFileInfo::exists(path));
        QVERIFY(!QFileInfo::exists(path + QStringLiteral(".part")));
        rwp::recording::Recording rec;
        rwp::recording::CsvError err;
        QVERIFY2(rwp::recording::parseRecordingFile(path.toStdString(), rec, err, false),
                 err.toString(path.toStdString()).c_str());
        QVERIFY(rec.samples.size() > 3000);
        QVERIFY(rec.samples.size() < 4500);
        for (std::size_t i = 1; i < rec.samples.size(); ++i) {
            QVERIFY(rec.samples[i].t_s > rec.samples[i - 1].t_s);
        }
        bool sawGamma = false;
        for (const rwp::recording::ParamEvent& e : rec.params) {
            sawGamma = sawGamma || (e.name == "gamma" && e.value == 20.0f);
        }
        QVERIFY(sawGamma);
        // run summary
        const rwp::ui::RunSummary& s = w.lastRunSummary();
        QVERIFY(s.samples() > 3000);
        QVERIFY(s.duration() > 3.0 && s.duration() < 4.5);
        QVERIFY(s.maxAbsAlpha() > 0.0 && s.maxAbsAlpha() < 0.2);
        QVERIFY(s.maxLoopTimeUs() >= 0);

        // export the visible window and the whole session
        const QString vis = dir.filePath(QStringLiteral("visible.csv"));
        const QString all = dir.filePath(QStringLiteral("all.csv"));
        w.setWindowLength(2.0);
        w.refreshNow();
        QString error;
        QVERIFY2(w.exportCsv(vis, true, &error), qPrintable(error));
        QVERIFY2(w.exportCsv(all, false, &error), qPrintable(error));
        rwp::recording::Recording rv;
        rwp::recording::Recording ra;
        QVERIFY2(rwp::recording::parseRecordingFile(vis.toStdString(), rv, err, false), err.toString().c_str());
        QVERIFY2(rwp::recording::parseRecordingFile(all.toStdString(), ra, err, false), err.toString().c_str());
        QVERIFY(rv.samples.size() > 1800 && rv.samples.size() < 2100);
        QVERIFY2(ra.samples.size() + 5 >= w.history().store().size() && ra.samples.size() > rv.samples.size() + 1000,
                 qPrintable(QStringLiteral("all %1 visible %2 history %3").arg(ra.samples.size()).arg(rv.samples.size()).arg(w.history().store().size())));
        QVERIFY(ra.samples.size() <= w.history().store().size());
        // plots as PNG and PDF
        QVERIFY2(w.savePlots(dir.filePath(QStringLiteral("plot.png")), &error), qPrintable(error));
        QVERIFY2(w.savePlots(dir.filePath(QStringLiteral("plot.pdf")), &error), qPrintable(error));
        QVERIFY(QFileInfo(dir.filePath(QStringLiteral("plot.png"))).size() > 10000);
    }

    void presetFillsFieldsAsEdits() {
        rwp::ui::MainWindow w(demoOptions());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        rwp::ui::ControlPanel* c = w.controlPanel();
        ParamField* delay = c->field(ParamId::CbfStartDelay);
        QTRY_COMPARE_WITH_TIMEOUT(delay->state(), ParamField::State::Applied, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 100, 5000);
        // the demo board boots in LQR only and takes the scenario's mode after its warm-up; the
        // CBF fields are greyed out until then
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().mode, ControlMode::LqrContinuousCbf, 5000);
        QVERIFY(c->loadPreset(QStringLiteral("paper-fig10")));
        QCOMPARE(delay->state(), ParamField::State::Edited); // 0.5 s vs 0 in force: not sent
        QCOMPARE(*delay->inForce(), 0.0f);
        QVERIFY(c->modeButton(ControlMode::LqrDiscreteCbf)->isChecked());
        QCOMPARE(w.latest().mode, ControlMode::LqrContinuousCbf); // nothing sent yet
        c->applyAll();
        QTRY_COMPARE_WITH_TIMEOUT(delay->state(), ParamField::State::Applied, 3000);
        QTRY_COMPARE_WITH_TIMEOUT(w.latest().mode, ControlMode::LqrDiscreteCbf, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(c->referenceEditor()->messageLabel()->text().startsWith(QStringLiteral("running")), 3000);
        QVERIFY(!c->loadPreset(QStringLiteral("no-such-preset")));
    }

    void designedGainsShown() {
        rwp::ui::MainWindow w(demoOptions());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        rwp::ui::ControlPanel* c = w.controlPanel();
        QTRY_COMPARE_WITH_TIMEOUT(c->field(ParamId::K3)->state(), ParamField::State::Applied, 5000);
        c->findChild<QRadioButton*>(QStringLiteral("gainsDesigned"))->setChecked(true);
        QVERIFY(c->designGains());
        // designed from the paper's Q, R: K3 = -0.0370 (the printed -0.0569 is not reproducible)
        const std::optional<float> k3 = c->field(ParamId::K3)->typedValue();
        QVERIFY(k3.has_value());
        QVERIFY2(std::fabs(*k3 - (-0.0370f)) < 5e-4f, qPrintable(QString::number(static_cast<double>(*k3))));
        QCOMPARE(c->field(ParamId::K3)->state(), ParamField::State::Edited);
        QVERIFY(c->findChild<QLabel*>(QStringLiteral("designLabel"))->text().contains(QStringLiteral("K = [")));
        c->gainsGroup()->revert();
        QCOMPARE(c->field(ParamId::K3)->state(), ParamField::State::Applied);
    }

    void versionMismatchShowsBothVersions() {
        rwp::ui::AppOptions o = demoOptions();
        o.demo = false;
        rwp::ui::MainWindow w(o);
        w.show();
        rwp::links::SimulatedLinkOptions so;
        so.protocolVersion = 99;
        w.setLink(new rwp::links::SimulatedLink(so));
        QTRY_COMPARE_WITH_TIMEOUT(w.linkStateLabel()->property("pillText").toString(), QStringLiteral("Version mismatch"), 5000);
        const QString t = w.identityLabel()->text();
        QVERIFY2(t.contains(QStringLiteral("99")) && t.contains(QStringLiteral("v%1").arg(rwp::protocol::kProtocolVersion)), qPrintable(t));
    }

    void welcomePageWithoutArguments() {
        rwp::ui::AppOptions o;
        o.noSettings = true;
        rwp::ui::MainWindow w(o);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.link() == nullptr);
        auto* demo = w.findChild<QPushButton*>(QStringLiteral("welcomeDemo"));
        QVERIFY(demo != nullptr && demo->isVisible());
        QVERIFY(w.findChild<QWidget*>(QStringLiteral("welcomePorts"))->isVisible());
        // no link: the control dock says what to do instead of showing "unknown" fields
        QVERIFY(w.findChild<QWidget*>(QStringLiteral("controlNoLink"))->isVisible());
        QVERIFY(!w.controlPanel()->isVisible());
        QTest::mouseClick(demo, Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(w.link() != nullptr && w.link()->state() == rwp::links::LinkState::Connected, 5000);
        QVERIFY(w.signalPlots()->isVisible());
        QTRY_VERIFY_WITH_TIMEOUT(w.controlPanel()->isVisible(), 2000);
    }

    void replayRecording() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString path = dir.filePath(QStringLiteral("run.csv"));
        {
            rwp::ui::MainWindow w(demoOptions());
            w.show();
            QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 100, 10000);
            QVERIFY(w.startRecording(path));
            QTest::qWait(1500);
            QVERIFY(w.stopRecording());
        }
        rwp::ui::AppOptions o = demoOptions();
        o.demo = false;
        o.replay = path;
        rwp::ui::MainWindow w(o);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.link() != nullptr);
        QCOMPARE(w.link()->kind(), rwp::links::LinkKind::Replay);
        QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 500, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(w.signalPlots()->graphPointCount(0) > 100, 2000);
        // a recording is read-only: no arming
        QVERIFY(!w.findChild<QPushButton*>(QStringLiteral("armButton"))->isEnabled());
        // a malformed file is refused with the line
        const QString bad = dir.filePath(QStringLiteral("bad.csv"));
        QFile f(bad);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("t_s,alpha_rad\n1,2\n");
        f.close();
        QVERIFY(!w.openReplay(bad));
        QCOMPARE(w.link()->kind(), rwp::links::LinkKind::Replay); // the good one stays
    }

    void settingsPersist() {
        QTemporaryDir dir;
        {
            rwp::ui::AppOptions o;
            rwp::ui::MainWindow w(o);
            w.show();
            w.setAngleUnit(rwp::ui::AngleUnit::Degree);
            w.setRecordingFolder(dir.path());
            w.setWindowLength(30.0);
            w.close(); // saves
        }
        rwp::ui::AppOptions o;
        rwp::ui::MainWindow w(o);
        QCOMPARE(w.angleUnit(), rwp::ui::AngleUnit::Degree);
        QCOMPARE(w.recordingFolder(), dir.path());
        QCOMPARE(w.signalPlots()->windowLength(), 30.0);
        w.setAngleUnit(rwp::ui::AngleUnit::Radian);
        w.close();
    }

    void firmwareSilOverPty() {
        SilProcess fw;
        if (!fw.start()) {
#ifdef RWP_FW_SIL
            QFAIL(qPrintable(QStringLiteral("rwp-fw-sil did not start: %1").arg(sil())));
#else
            QSKIP("rwp-fw-sil not built");
#endif
        }
        rwp::ui::AppOptions o = demoOptions();
        o.demo = false;
        o.port = fw.pty;
        rwp::ui::MainWindow w(o);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QTRY_COMPARE_WITH_TIMEOUT(w.linkStateLabel()->property("pillText").toString(), QStringLiteral("Connected"), 5000);
        QTRY_VERIFY_WITH_TIMEOUT(w.identityLabel()->text().contains(QStringLiteral("host-sil")), 3000);
        QVERIFY(w.link()->identity().valid);
        QCOMPARE(w.link()->identity().protocolVersion, rwp::protocol::kProtocolVersion);
        QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 1000, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(w.signalPlots()->graphPointCount(0) > 100, 2000);
        // a parameter round trip through the firmware
        ParamField* c1 = w.controlPanel()->field(ParamId::C1);
        QTRY_COMPARE_WITH_TIMEOUT(c1->state(), ParamField::State::Applied, 3000);
        if (w.latest().mode != ControlMode::LqrContinuousCbf) { // c1 is greyed out in the other modes
            QVERIFY(w.controlPanel()->requestMode(ControlMode::LqrContinuousCbf));
        }
        QTRY_VERIFY_WITH_TIMEOUT(c1->isEnabled(), 3000);
        typeInto(c1, QStringLiteral("0.75"));
        QVERIFY(w.controlPanel()->cbfGroup()->apply());
        QTRY_COMPARE_WITH_TIMEOUT(c1->state(), ParamField::State::Applied, 3000);
        QCOMPARE(*c1->inForce(), 0.75f);
        QTRY_VERIFY_WITH_TIMEOUT(w.statusLabel(QStringLiteral("rtt"))->text().contains(QStringLiteral("ms")) &&
                                     !w.statusLabel(QStringLiteral("rtt"))->text().contains(QStringLiteral("—")),
                                 3000);
    }

    void firmwareSilSaveToBoardSurvivesARestartAndRestoreDefaults() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString store = dir.filePath(QStringLiteral("params.bin"));
        const QStringList args{QStringLiteral("--quiet"), QStringLiteral("--storage"), store};
        const float c1Default = rwp::protocol::findParam(ParamId::C1)->defaultValue;
        QVERIFY(c1Default != 0.75f);
        // any message of the control panel containing this text
        auto said = [](const QSignalSpy& spy, const QString& what) {
            for (const QList<QVariant>& m : spy) {
                if (m.at(0).toString().contains(what)) {
                    return true;
                }
            }
            return false;
        };
        rwp::ui::AppOptions o = demoOptions();
        o.demo = false;
        {
            SilProcess fw;
            if (!fw.start(args)) {
#ifdef RWP_FW_SIL
                QFAIL(qPrintable(QStringLiteral("rwp-fw-sil did not start: %1").arg(sil())));
#else
                QSKIP("rwp-fw-sil not built");
#endif
            }
            o.port = fw.pty;
            rwp::ui::MainWindow w(o);
            w.show();
            QVERIFY(QTest::qWaitForWindowExposed(&w));
            rwp::ui::ControlPanel* c = w.controlPanel();
            QPushButton* save = w.findChild<QPushButton*>(QStringLiteral("saveToBoardButton"));
            QPushButton* restore = w.findChild<QPushButton*>(QStringLiteral("restoreDefaultsButton"));
            QVERIFY(save != nullptr && restore != nullptr);
            QVERIFY(!save->toolTip().isEmpty() && !restore->toolTip().isEmpty());
            QTRY_COMPARE_WITH_TIMEOUT(w.linkStateLabel()->property("pillText").toString(), QStringLiteral("Connected"), 5000);
            QTRY_VERIFY_WITH_TIMEOUT(w.identityLabel()->text().contains(QStringLiteral("no saved parameters")), 3000);
            QTRY_VERIFY_WITH_TIMEOUT(save->isEnabled() && restore->isEnabled(), 3000); // connected, disarmed
            ParamField* c1 = c->field(ParamId::C1);
            QTRY_COMPARE_WITH_TIMEOUT(c1->state(), ParamField::State::Applied, 3000);
            if (w.latest().mode != ControlMode::LqrContinuousCbf) {
                QVERIFY(c->requestMode(ControlMode::LqrContinuousCbf));
            }
            QTRY_VERIFY_WITH_TIMEOUT(c1->isEnabled(), 3000);
            typeInto(c1, QStringLiteral("0.75"));
            QVERIFY(c->cbfGroup()->apply());
            QTRY_COMPARE_WITH_TIMEOUT(c1->state(), ParamField::State::Applied, 3000);
            QSignalSpy messages(c, &rwp::ui::ControlPanel::message);
            QTest::mouseClick(save, Qt::LeftButton);
            QTRY_VERIFY_WITH_TIMEOUT(said(messages, QStringLiteral("saved to the board")), 5000);
            QTRY_VERIFY_WITH_TIMEOUT(save->isEnabled(), 2000);
            // armed: both buttons are off (ARM is refused until the link was healthy for 500 ms)
            QSignalSpy acks(w.link(), &rwp::links::Link::commandFinished);
            rwp::links::CommandOutcome armed;
            for (int i = 0; i < 20; ++i) {
                const std::uint32_t id = w.link()->arm();
                QTRY_VERIFY_WITH_TIMEOUT(!acks.isEmpty() &&
                                             acks.back().at(0).value<std::uint32_t>() == id, 3000);
                armed = acks.back().at(1).value<rwp::links::CommandOutcome>();
                if (armed.result != rwp::protocol::CommandResult::LinkNotHealthy) {
                    break;
                }
                QTest::qWait(100);
            }
            QVERIFY2(armed.ok(), qPrintable(armed.message));
            QTRY_VERIFY_WITH_TIMEOUT(!save->isEnabled() && !restore->isEnabled(), 5000);
            QVERIFY(w.link()->disarm() != 0);
            QTRY_VERIFY_WITH_TIMEOUT(save->isEnabled(), 5000);
            w.close();
        }
        {
            SilProcess fw; // the board restarted on the same store
            QVERIFY(fw.start(args));
            o.port = fw.pty;
            rwp::ui::MainWindow w(o);
            w.show();
            QVERIFY(QTest::qWaitForWindowExposed(&w));
            rwp::ui::ControlPanel* c = w.controlPanel();
            QTRY_VERIFY_WITH_TIMEOUT(w.identityLabel()->text().contains(QStringLiteral("loaded from the board")), 5000);
            ParamField* c1 = c->field(ParamId::C1);
            QTRY_COMPARE_WITH_TIMEOUT(c1->state(), ParamField::State::Applied, 3000);
            QVERIFY(c1->inForce().has_value());
            QCOMPARE(*c1->inForce(), 0.75f);
            QCOMPARE(c1->text(), QStringLiteral("0.75"));
            QPushButton* restore = w.findChild<QPushButton*>(QStringLiteral("restoreDefaultsButton"));
            QTRY_VERIFY_WITH_TIMEOUT(restore->isEnabled(), 3000);
            QSignalSpy messages(c, &rwp::ui::ControlPanel::message);
            QTest::mouseClick(restore, Qt::LeftButton);
            QTRY_VERIFY_WITH_TIMEOUT(said(messages, QStringLiteral("defaults restored")), 5000);
            QTRY_COMPARE_WITH_TIMEOUT(*c1->inForce(), c1Default, 2000);
            QCOMPARE(c1->text(), rwp::ui::formatValue(static_cast<double>(c1Default)));
            QCOMPARE(c1->state(), ParamField::State::Applied);
            w.close();
        }
    }

    void brokenReplaySaysWhatAndWhere() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString path = dir.filePath(QStringLiteral("broken.csv"));
        {
            QFile f(path);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("# rwp-recording 1\nt_s,alpha\n1,2\n");
        }
        rwp::ui::AppOptions o;
        o.noSettings = true;
        o.replay = path;
        rwp::ui::MainWindow w(o);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.link() == nullptr);
        // the reason names the file and the line (2: the header row), on the start page too
        const QString e = w.startupError();
        QVERIFY2(e.contains(QStringLiteral("broken.csv")) && e.contains(QStringLiteral(":2")), qPrintable(e));
        QLabel* problem = w.startPage()->problemLabel();
        QVERIFY(problem->isVisible());
        QVERIFY2(problem->text().contains(QStringLiteral("header")), qPrintable(problem->text()));
        // a good start clears it
        QTest::mouseClick(w.findChild<QPushButton*>(QStringLiteral("welcomeDemo")), Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(w.link() != nullptr, 2000);
    }

    void demoModeOffersNoPort() {
        rwp::ui::MainWindow w(demoOptions());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QTRY_VERIFY_WITH_TIMEOUT(w.link()->state() == rwp::links::LinkState::Connected, 5000);
        rwp::ui::ConnectionBar* bar = w.connectionBar();
        QVERIFY(!bar->portCombo()->isEnabled());
        QVERIFY(!bar->connectButton()->isEnabled());
        QVERIFY(bar->connectButton()->toolTip().contains(QStringLiteral("demo")));
        // stopping the demo gives the port back
        QTest::mouseClick(w.findChild<QPushButton*>(QStringLiteral("demoButton")), Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(bar->portCombo()->isEnabled() && bar->connectButton()->isEnabled(), 2000);
        // while disconnected the status bar shows no figures, only that nothing is connected
        QTRY_VERIFY_WITH_TIMEOUT(!w.statusLabel(QStringLiteral("qp"))->isVisible(), 3000);
        QVERIFY(w.statusLabel(QStringLiteral("fps"))->isVisible());
    }

    void statusFiguresAreExplained() {
        rwp::ui::MainWindow w(demoOptions());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        for (const char* k : {"fps", "bad", "lost", "fwdrop", "qp", "loop", "rtt", "history"}) {
            const QString tip = w.statusLabel(QString::fromLatin1(k))->toolTip();
            QVERIFY2(tip.size() > 60, k); // a sentence, not a label
        }
        QVERIFY(w.statusLabel(QStringLiteral("fps"))->toolTip().contains(QStringLiteral("20 ms")));
    }

    void startPagePrefersTeensyOverOnboardPorts() {
        QVector<rwp::links::PortInfo> ports(3);
        ports[0].path = QStringLiteral("/dev/ttyS0");
        ports[1].path = QStringLiteral("/dev/ttyS1");
        ports[2].path = QStringLiteral("/dev/ttyACM0");
        QCOMPARE(rwp::ui::preferredPort(ports), 2);
        ports[1].isTeensy = true;
        QCOMPARE(rwp::ui::preferredPort(ports), 1);
        ports.resize(1); // only /dev/ttyS0: nothing pre-selected
        QCOMPARE(rwp::ui::preferredPort(ports), -1);
        rwp::ui::StartPage page;
        page.setPorts(ports);
        QVERIFY(page.chosenPath().isEmpty());
    }

    void seriesOfOnePlotNeverLookAlike() {
        rwp::ui::MainWindow w(demoOptions());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        for (int row = 0; row < 4; ++row) {
            const QVector<rwp::ui::SeriesStyle> st = w.signalPlots()->seriesStyles(row);
            QVERIFY(!st.isEmpty());
            for (int i = 0; i < st.size(); ++i) {
                for (int j = i + 1; j < st.size(); ++j) {
                    const bool same = st[i].color.rgb() == st[j].color.rgb() && st[i].dash == st[j].dash;
                    QVERIFY2(!same, qPrintable(QStringLiteral("plot %1: '%2' and '%3' share colour and dash")
                                                   .arg(row).arg(st[i].name, st[j].name)));
                }
            }
        }
        // legends can be switched off (and on again)
        QCPLayoutElement* legend = w.signalPlots()->plot()->plotLayout()->element(0, 1);
        QVERIFY(legend != nullptr && legend->visible());
        // beside the data, not on it: the legend does not overlap the alpha plot's rectangle
        auto* alphaRect = w.signalPlots()->plot()->plotLayout()->element(0, 0);
        QVERIFY(!legend->outerRect().intersects(alphaRect->rect()));
        w.signalPlots()->setLegendsVisible(false);
        QVERIFY(!legend->visible());
        w.signalPlots()->setLegendsVisible(true);
        QVERIFY(legend->visible());
    }

    void inactiveGroupsAreGreyedWithReason() {
        rwp::ui::MainWindow w(demoOptions());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        rwp::ui::ControlPanel* c = w.controlPanel();
        QTRY_VERIFY_WITH_TIMEOUT(w.latest().mode == ControlMode::LqrContinuousCbf, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(c->field(ParamId::Gamma)->isEnabled(), 2000);
        QVERIFY(!c->field(ParamId::GammaD)->isEnabled()); // discrete-only in a continuous mode
        QVERIFY(c->requestMode(ControlMode::LqrOnly));
        QTRY_VERIFY_WITH_TIMEOUT(w.latest().mode == ControlMode::LqrOnly, 3000);
        QTRY_VERIFY_WITH_TIMEOUT(!c->field(ParamId::Gamma)->isEnabled(), 2000);
        QVERIFY(!c->field(ParamId::AlphaMax)->isEnabled());
        QLabel* note = c->cbfGroup()->inactiveLabel();
        QVERIFY(note->isVisible());
        QVERIFY2(note->text().contains(QStringLiteral("LQR only")), qPrintable(note->text()));
        QVERIFY(c->field(ParamId::K1)->isEnabled()); // the gains in use stay live
        QVERIFY(c->requestMode(ControlMode::LqrContinuousCbf));
        QTRY_VERIFY_WITH_TIMEOUT(c->field(ParamId::Gamma)->isEnabled(), 3000);
    }

    void helpOpensAtTheSectionOfAFieldsLink() {
        rwp::ui::MainWindow w(demoOptions());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        auto* label = w.controlPanel()->findChild<QLabel*>(QStringLiteral("label_gamma"));
        QVERIFY(label != nullptr);
        QVERIFY2(label->text().contains(QStringLiteral("Barrier rate")) && label->text().contains(QStringLiteral("help:gamma")),
                 qPrintable(label->text()));
        QVERIFY(w.helpBrowser() == nullptr);
        emit label->linkActivated(QStringLiteral("help:gamma")); // what a click on the "?" does
        QVERIFY(w.helpBrowser() != nullptr);
        QTRY_VERIFY_WITH_TIMEOUT(w.helpBrowser()->isVisible(), 2000);
        QTextBrowser* b = w.helpBrowser()->browser();
        QCOMPARE(b->source().fragment(), QStringLiteral("gamma"));
        QVERIFY(b->toPlainText().contains(QStringLiteral("gamma: how fast the margin may shrink")));
        QVERIFY(b->verticalScrollBar()->value() > 0); // scrolled down to the section
        // every section a field links to exists in the guide
        const QString html = b->toHtml();
        for (const char* a : {"alpha", "lqr", "barrier", "gamma", "alphamax", "gammad", "qp", "faults"}) {
            QVERIFY2(html.contains(QStringLiteral("name=\"%1\"").arg(QString::fromLatin1(a))), a);
        }
    }

    void languageIsChosenFromLangThenSavedThenLocale() {
        using rwp::ui::chooseLanguage;
        using rwp::ui::normalizeLanguage;
        QCOMPARE(normalizeLanguage(QStringLiteral("pt-BR")), QStringLiteral("pt_BR"));
        QCOMPARE(normalizeLanguage(QStringLiteral("pt_PT")), QStringLiteral("pt_BR"));
        QCOMPARE(normalizeLanguage(QStringLiteral("en_GB")), QStringLiteral("en"));
        QCOMPARE(normalizeLanguage(QStringLiteral("de")), QString());
        const QLocale br(QLocale::Portuguese, QLocale::Brazil);
        const QLocale us(QLocale::English, QLocale::UnitedStates);
        QCOMPARE(chooseLanguage({}, {}, br), QStringLiteral("pt_BR"));
        QCOMPARE(chooseLanguage({}, {}, QLocale(QLocale::German, QLocale::Germany)), QStringLiteral("en"));
        QCOMPARE(chooseLanguage({}, QStringLiteral("pt_BR"), us), QStringLiteral("pt_BR"));
        QCOMPARE(chooseLanguage(QStringLiteral("en"), QStringLiteral("pt_BR"), br), QStringLiteral("en"));
        QString err;
        bool exitOk = true;
        QVERIFY(!rwp::ui::parseAppOptions({QStringLiteral("rwpbench"), QStringLiteral("--lang"), QStringLiteral("xx")},
                                          &err, &exitOk));
        QVERIFY2(!exitOk && err.contains(QStringLiteral("pt_BR")), qPrintable(err));
        QVERIFY(!rwp::ui::installLanguage(QStringLiteral("xx")));
        QCOMPARE(rwp::ui::currentLanguage(), QStringLiteral("en"));
    }

    void windowStartedWithLangPtBrSpeaksPortuguese() {
        // the way rwpbench's main() does it: --lang wins over the saved choice and the locale
        QString err;
        bool exitOk = false;
        std::optional<rwp::ui::AppOptions> o = rwp::ui::parseAppOptions(
            {QStringLiteral("rwpbench"), QStringLiteral("--demo"), QStringLiteral("--no-settings"),
             QStringLiteral("--size"), QStringLiteral("1280x720"), QStringLiteral("--lang"), QStringLiteral("pt_BR")},
            &err, &exitOk);
        QVERIFY2(o.has_value(), qPrintable(err));
        const QString lang = rwp::ui::chooseLanguage(o->lang, QStringLiteral("en"), QLocale(QLocale::English));
        QCOMPARE(lang, QStringLiteral("pt_BR"));
        QVERIFY(rwp::ui::installLanguage(lang)); // the compiled .qm is in the binary
        struct BackToEnglish {
            ~BackToEnglish() { rwp::ui::installLanguage(QStringLiteral("en")); }
        } back;
        rwp::ui::MainWindow w(*o);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QCOMPARE(w.stopButton()->text(), QStringLiteral("PARAR"));
        QCOMPARE(w.menuBar()->actions().first()->text(), QStringLiteral("&Arquivo"));
        rwp::ui::ControlPanel* c = w.controlPanel();
        QCOMPARE(c->cbfGroup()->title(), QStringLiteral("Filtro de segurança (CBF)"));
        auto* label = c->findChild<QLabel*>(QStringLiteral("label_gamma"));
        QVERIFY(label != nullptr);
        QVERIFY2(label->text().contains(QStringLiteral("Taxa da barreira")) && label->text().contains(QStringLiteral("help:gamma")),
                 qPrintable(label->text()));
        QVERIFY2(c->field(ParamId::Gamma)->toolTip().contains(QStringLiteral("faixa:")), qPrintable(c->field(ParamId::Gamma)->toolTip()));
        // the supervisor and the device layer's words reach the window translated
        QTRY_VERIFY_WITH_TIMEOUT(w.faultLabel()->text().contains(QStringLiteral("Armado")) ||
                                     w.faultLabel()->text().contains(QStringLiteral("Desarmado")),
                                 5000);
        QVERIFY(rwp::links::commandResultText(rwp::protocol::CommandResult::FaultLatched).startsWith(QStringLiteral("recusado")));
        // where the boot parameters came from (device/links/texts.cpp), e.g. "nenhum parâmetro salvo: valores padrão"
        QTRY_VERIFY_WITH_TIMEOUT(w.identityLabel()->text().contains(QStringLiteral("parâmetro")) ||
                                     w.identityLabel()->text().contains(QStringLiteral("placa")),
                                 5000);
        // an inactive group says why in Portuguese
        QTRY_VERIFY_WITH_TIMEOUT(w.latest().mode == ControlMode::LqrContinuousCbf, 5000);
        QVERIFY(c->requestMode(ControlMode::LqrOnly));
        QTRY_VERIFY_WITH_TIMEOUT(!c->field(ParamId::Gamma)->isEnabled(), 3000);
        QVERIFY2(c->cbfGroup()->inactiveLabel()->text().contains(QStringLiteral("Só LQR não tem filtro de segurança")),
                 qPrintable(c->cbfGroup()->inactiveLabel()->text()));
        // the "?" opens the Portuguese guide at the same section
        emit label->linkActivated(QStringLiteral("help:gamma"));
        QTRY_VERIFY_WITH_TIMEOUT(w.helpBrowser() != nullptr && w.helpBrowser()->isVisible(), 2000);
        QTextBrowser* b = w.helpBrowser()->browser();
        QVERIFY2(b->source().toString().contains(QStringLiteral("guide_pt_BR.html")), qPrintable(b->source().toString()));
        QCOMPARE(b->source().fragment(), QStringLiteral("gamma"));
        QVERIFY(b->toPlainText().contains(QStringLiteral("gamma: quão rápido a margem pode encolher")));
        QCOMPARE(w.helpBrowser()->windowTitle(), QStringLiteral("Guia do RWP Bench"));
    }

    void noEnglishLeftInThePortugueseWindow() {
        // Every text a student reads (labels, buttons, group titles, menus, tooltips) of a
        // window built in Portuguese differs from the same widget's text in English, unless it
        // is only symbols, units, names and numbers: a string shown without tr() is caught here.
        auto texts = [](rwp::ui::MainWindow& w) {
            QStringList out;
            // the lab tools (Measurements dock, replay bar) and their dialogs (Compare runs,
            // Run an experiment) are part of the window: build the dialogs so they are covered
            auto* lab = w.findChild<rwp::ui::LabTools*>();
            if (lab == nullptr) {
                out << QStringLiteral("no LabTools");
                return out;
            }
            lab->compareWindow();
            lab->experimentDialog();
            for (QAbstractItemView* v : w.findChildren<QAbstractItemView*>()) {
                const QAbstractItemModel* m = v->model();
                if (m == nullptr) continue;
                for (int c = 0; c < m->columnCount(); ++c) {
                    out << m->headerData(c, Qt::Horizontal).toString()
                        << m->headerData(c, Qt::Horizontal, Qt::ToolTipRole).toString();
                }
            }
            for (QWidget* x : w.findChildren<QWidget*>()) {
                if (auto* l = qobject_cast<QLabel*>(x)) out << l->text();
                if (auto* b = qobject_cast<QAbstractButton*>(x)) out << b->text();
                if (auto* g = qobject_cast<QGroupBox*>(x)) out << g->title();
                if (x->isWindow() || qobject_cast<QDockWidget*>(x) != nullptr) out << x->windowTitle();
                out << x->toolTip();
            }
            for (QAction* a : w.findChildren<QAction*>()) out << a->text() << a->toolTip();
            return out;
        };
        rwp::ui::AppOptions o;
        o.noSettings = true;
        o.size = QSize(1280, 720);
        QStringList en;
        QStringList pt;
        {
            rwp::ui::MainWindow w(o);
            en = texts(w);
        }
        QVERIFY(rwp::ui::installLanguage(QStringLiteral("pt_BR")));
        {
            rwp::ui::MainWindow w(o);
            pt = texts(w);
        }
        QVERIFY(rwp::ui::installLanguage(QStringLiteral("en")));
        QCOMPARE(pt.size(), en.size());
        // words that are the same in both languages: symbols, names, units
        static const QRegularExpression word(QStringLiteral("[A-Za-z]{4,}"));
        static const QStringList same = {QStringLiteral("alpha"), QStringLiteral("theta"), QStringLiteral("gamma"),
                                         QStringLiteral("Bench"), QStringLiteral("Demo"), QStringLiteral("Teensy"),
                                         QStringLiteral("paper"), QStringLiteral("span"), QStringLiteral("style"),
                                         QStringLiteral("color"), QStringLiteral("href"), QStringLiteral("help"),
                                         QStringLiteral("ttyACM"), QStringLiteral("Ctrl"), QStringLiteral("Shift"),
                                         QStringLiteral("Return"), QStringLiteral("Space"), QStringLiteral("Amplitude"),
                                         QStringLiteral("Brasil")};
        QStringList left;
        int compared = 0;
        for (int i = 0; i < en.size(); ++i) {
            if (en[i] != pt[i] || en[i].isEmpty()) {
                compared += en[i].isEmpty() ? 0 : 1;
                continue;
            }
            if (rwp::ui::availableLanguages().contains(en[i]) ||
                en[i] == rwp::ui::languageName(QStringLiteral("en")) ||
                en[i] == rwp::ui::languageName(QStringLiteral("pt_BR"))) {
                continue; // Help > Language names each language in itself
            }
            QString stripped = en[i];
            stripped.remove(QRegularExpression(QStringLiteral("<[^>]*>")));
            QRegularExpressionMatchIterator it = word.globalMatch(stripped);
            while (it.hasNext()) {
                const QString wd = it.next().captured(0);
                if (!same.contains(wd, Qt::CaseInsensitive) && !wd.startsWith(QStringLiteral("paper"))) {
                    left << en[i];
                    break;
                }
            }
        }
        QVERIFY2(compared > 100, qPrintable(QString::number(compared)));
        QVERIFY2(left.isEmpty(), qPrintable(left.join(QStringLiteral("\n"))));
    }

    void helpLanguageMenuOffersBothLanguages() {
        rwp::ui::AppOptions o;
        o.noSettings = true;
        rwp::ui::MainWindow w(o);
        auto* en = w.findChild<QAction*>(QStringLiteral("language_en"));
        auto* pt = w.findChild<QAction*>(QStringLiteral("language_pt_BR"));
        QVERIFY(en != nullptr && pt != nullptr);
        QVERIFY(en->isChecked() && !pt->isChecked());
        QCOMPARE(pt->text(), QStringLiteral("Português (Brasil)"));
        pt->trigger(); // saved for the next start (not with --no-settings); this window stays English
        QVERIFY(pt->isChecked());
        QCOMPARE(rwp::ui::currentLanguage(), QStringLiteral("en"));
        QCOMPARE(w.stopButton()->text(), QStringLiteral("STOP"));
    }

    /// Issue 23: the SIL is killed while armed and recording, another one starts behind the same
    /// path (a symlink, the way a restarted PTY or a re-plugged Teensy reuses a name). The pill
    /// leaves ARMED when the window learns of the loss (and that is within 100 ms of it), the
    /// file ends with the loss mark and a closing reason, and nothing of the second board is in it.
    void linkLossShowsNoBoardStateAndAnotherBoardEndsTheRecording() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString board = dir.filePath(QStringLiteral("board"));
        auto pointBoardAt = [&](const QString& pty) {
            (void)QFile::remove(board);
            return QFile::link(pty, board);
        };
        auto fw1 = std::make_unique<SilProcess>();
        if (!fw1->start({QStringLiteral("--quiet")})) {
#ifdef RWP_FW_SIL
            QFAIL(qPrintable(QStringLiteral("rwp-fw-sil did not start: %1").arg(sil())));
#else
            QSKIP("rwp-fw-sil not built");
#endif
        }
        QVERIFY(pointBoardAt(fw1->pty));
        rwp::ui::AppOptions o = demoOptions();
        o.demo = false;
        o.port = board;
        rwp::ui::MainWindow w(o);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QTRY_COMPARE_WITH_TIMEOUT(w.linkStateLabel()->property("pillText").toString(), QStringLiteral("Connected"), 5000);
        // arm (refused until the link was healthy for 500 ms)
        QSignalSpy acks(w.link(), &rwp::links::Link::commandFinished);
        rwp::links::CommandOutcome armed;
        for (int i = 0; i < 30; ++i) {
            const std::uint32_t id = w.link()->arm();
            QTRY_VERIFY_WITH_TIMEOUT(!acks.isEmpty() && acks.back().at(0).value<std::uint32_t>() == id, 3000);
            armed = acks.back().at(1).value<rwp::links::CommandOutcome>();
            if (armed.result != rwp::protocol::CommandResult::LinkNotHealthy) {
                break;
            }
            QTest::qWait(100);
        }
        QVERIFY2(armed.ok(), qPrintable(armed.message));
        QTRY_COMPARE_WITH_TIMEOUT(w.supervisorLabel()->property("pillText").toString(), QStringLiteral("ARMED"), 3000);
        const QString path = dir.filePath(QStringLiteral("run.csv"));
        QVERIFY(w.startRecording(path));
        QTest::qWait(1500);
        // what the window shows at the moment it learns of the loss (this slot runs after the
        // window's own: it was connected later)
        QElapsedTimer clock;
        qint64 killedAt = -1;
        qint64 lostAt = -1;
        QString pillAtLoss;
        QStringList reasons;
        QObject watcher; // destroyed before the variables above (and before the window)
        QObject::connect(w.link(), &rwp::links::Link::stateChanged, &watcher,
                         [&](rwp::links::LinkState st, const QString& why) {
                             reasons << why;
                             if (st != rwp::links::LinkState::Connected && lostAt < 0 && killedAt >= 0) {
                                 lostAt = clock.elapsed();
                                 pillAtLoss = w.supervisorLabel()->property("pillText").toString();
                             }
                         });
        clock.start();
        killedAt = clock.elapsed();
        fw1->proc.kill();
        QVERIFY(fw1->proc.waitForFinished(3000));
        QTRY_VERIFY_WITH_TIMEOUT(lostAt >= 0, 3000);
        QVERIFY2(pillAtLoss != QStringLiteral("ARMED"), qPrintable(pillAtLoss));
        QCOMPARE(w.supervisorLabel()->property("pillText").toString(), QStringLiteral("LINK LOST"));
        QVERIFY2(w.faultLabel()->text().contains(QStringLiteral("stops the motor by itself after link_timeout")),
                 qPrintable(w.faultLabel()->text()));
        // the loss itself: the port failing (or at worst the 250 ms liveness timeout)
        QVERIFY2(lostAt - killedAt <= 350, qPrintable(QStringLiteral("loss seen %1 ms after the kill").arg(lostAt - killedAt)));
        qInfo("link loss seen %lld ms after the kill; pill at that moment: %s", lostAt - killedAt, qPrintable(pillAtLoss));
        screenshot(&w, QStringLiteral("link-lost.png"));
        QVERIFY2(fitProblem(w, w.recordLabel()).isEmpty(), qPrintable(fitProblem(w, w.recordLabel())));
        QVERIFY(w.isRecording());
        // another board behind the same path
        SilProcess fw2;
        QVERIFY(fw2.start({QStringLiteral("--quiet")}));
        QVERIFY(pointBoardAt(fw2.pty));
        QTRY_VERIFY_WITH_TIMEOUT(!w.isRecording(), 8000);
        QTRY_COMPARE_WITH_TIMEOUT(w.linkStateLabel()->property("pillText").toString(), QStringLiteral("Connected"), 5000);
        QTRY_VERIFY_WITH_TIMEOUT(w.recordLabel()->text().contains(QStringLiteral("ended at the link loss")), 2000);
        QTRY_COMPARE_WITH_TIMEOUT(w.supervisorLabel()->property("pillText").toString(), QStringLiteral("DISARMED"), 3000);
        screenshot(&w, QStringLiteral("link-lost-another-board.png"));
        // at 1280x720 the recording's state at the top right and the status line fit (or give
        // way, elided, with the whole text in the tooltip and the log)
        QCOMPARE(w.size(), QSize(1280, 720));
        QVERIFY2(fitProblem(w, w.recordLabel()).isEmpty(), qPrintable(fitProblem(w, w.recordLabel())));
        QVERIFY2(fitProblem(w, w.identityLabel()).isEmpty(), qPrintable(fitProblem(w, w.identityLabel())));
        QVERIFY2(statusProblem(w).isEmpty(), qPrintable(statusProblem(w)));
        for (const QString& r : reasons) {
            QVERIFY2(!r.contains(QStringLiteral("ermission")), qPrintable(r)); // the port vanished
        }
        QTest::qWait(500); // anything of the second board would be written by now
        QFile f(path);
        QVERIFY2(f.open(QIODevice::ReadOnly), qPrintable(path));
        const QStringList lines = QString::fromUtf8(f.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
        int lostLine = -1;
        int abortedLine = -1;
        double lastT = -1.0;
        QStringList rowsAfterLoss;
        for (int i = 0; i < lines.size(); ++i) {
            const QString& l = lines[i];
            QVERIFY2(!l.startsWith(QStringLiteral("# source_restart")), qPrintable(l));
            QVERIFY2(!l.startsWith(QStringLiteral("# link_restored")), qPrintable(l));
            if (l.startsWith(QStringLiteral("# link_lost"))) {
                lostLine = i;
            } else if (l.startsWith(QStringLiteral("# aborted"))) {
                abortedLine = i;
                QVERIFY2(l.contains(QStringLiteral("link loss")) && l.contains(QStringLiteral("rebooted")), qPrintable(l));
            } else if (!l.startsWith(QLatin1Char('#')) && !l.startsWith(QStringLiteral("t_s")) && l.at(0).isDigit() &&
                       !l.section(QLatin1Char(','), 1, 1).isEmpty()) { // (an empty row marks the cut)
                const double t = l.section(QLatin1Char(','), 0, 0).toDouble();
                QVERIFY2(t >= lastT, qPrintable(l)); // one time base: nothing from t = 0 again
                lastT = t;
                if (lostLine >= 0) {
                    rowsAfterLoss << l;
                }
            }
        }
        QVERIFY2(lostLine > 0, "no '# link_lost' mark");
        QVERIFY2(abortedLine > lostLine, "no closing reason after the loss");
        QVERIFY2(rowsAfterLoss.isEmpty(), qPrintable(rowsAfterLoss.join(QLatin1Char('\n')) + QStringLiteral("\n---\n") + lines.mid(lostLine - 3).join(QLatin1Char('\n'))));
        QVERIFY(lines.back().startsWith(QStringLiteral("# frames received=")));
        QVERIFY(lastT > 1.0);
    }

    /// Issue 23: the heartbeat runs in the link's worker thread, not the GUI's: a GUI thread
    /// blocked for 1.5 s (a long replot, a slow dialog) does not let the board's link_timeout
    /// (0.2 s) trip; the board is still armed, with no fault, after it.
    void heartbeatDoesNotDependOnTheGuiThread() {
        SilProcess fw;
        if (!fw.start({QStringLiteral("--quiet")})) {
#ifdef RWP_FW_SIL
            QFAIL(qPrintable(QStringLiteral("rwp-fw-sil did not start: %1").arg(sil())));
#else
            QSKIP("rwp-fw-sil not built");
#endif
        }
        rwp::ui::AppOptions o = demoOptions();
        o.demo = false;
        o.port = fw.pty;
        rwp::ui::MainWindow w(o);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QTRY_COMPARE_WITH_TIMEOUT(w.linkStateLabel()->property("pillText").toString(), QStringLiteral("Connected"), 5000);
        QSignalSpy acks(w.link(), &rwp::links::Link::commandFinished);
        rwp::links::CommandOutcome armed;
        for (int i = 0; i < 30; ++i) {
            const std::uint32_t id = w.link()->arm();
            QTRY_VERIFY_WITH_TIMEOUT(!acks.isEmpty() && acks.back().at(0).value<std::uint32_t>() == id, 3000);
            armed = acks.back().at(1).value<rwp::links::CommandOutcome>();
            if (armed.result != rwp::protocol::CommandResult::LinkNotHealthy) {
                break;
            }
            QTest::qWait(100);
        }
        QVERIFY2(armed.ok(), qPrintable(armed.message));
        QTRY_COMPARE_WITH_TIMEOUT(w.supervisorLabel()->property("pillText").toString(), QStringLiteral("ARMED"), 3000);
        QTest::qWait(300);
        const double before = w.history().lastTime();
        QThread::msleep(1500); // the GUI thread does nothing else for 1.5 s
        QTest::qWait(500);
        const rwp::recording::SampleStore& st = w.history().store();
        std::size_t after = 0;
        for (std::uint64_t i = st.firstIndex(); i < st.endIndex(); ++i) {
            const rwp::recording::Sample& smp = st.at(i);
            if (smp.t_s <= before) {
                continue;
            }
            ++after;
            QVERIFY2(smp.supervisor == SupervisorState::Armed && smp.faults == 0,
                     qPrintable(QStringLiteral("t = %1 s: state %2, faults 0x%3")
                                    .arg(smp.t_s)
                                    .arg(static_cast<int>(smp.supervisor))
                                    .arg(smp.faults, 0, 16)));
        }
        QVERIFY2(after > 1500, qPrintable(QStringLiteral("%1 samples after the block").arg(after)));
        QCOMPARE(w.link()->state(), rwp::links::LinkState::Connected);
        qInfo("heartbeat with the GUI thread blocked 1.5 s: rtt max %.1f ms", w.link()->stats().rttMaxMs);
    }

    /// Issue 23: the link-loss state in Portuguese: the pill and its sentence are translated
    /// (the screenshot link-lost-pt_BR.png comes from here).
    void linkLossIsSaidInPortuguese() {
        SilProcess fw;
        if (!fw.start({QStringLiteral("--quiet")})) {
#ifdef RWP_FW_SIL
            QFAIL(qPrintable(QStringLiteral("rwp-fw-sil did not start: %1").arg(sil())));
#else
            QSKIP("rwp-fw-sil not built");
#endif
        }
        QVERIFY(rwp::ui::installLanguage(QStringLiteral("pt_BR")));
        struct Back {
            ~Back() { (void)rwp::ui::installLanguage(QStringLiteral("en")); }
        } back;
        const QString lost = QCoreApplication::translate("rwp::ui::SafetyBar", "LINK LOST");
        QVERIFY2(lost != QStringLiteral("LINK LOST"), qPrintable(lost));
        rwp::ui::AppOptions o = demoOptions();
        o.demo = false;
        o.port = fw.pty;
        rwp::ui::MainWindow w(o);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QTRY_VERIFY_WITH_TIMEOUT(w.link()->state() == rwp::links::LinkState::Connected, 5000);
        QSignalSpy acks(w.link(), &rwp::links::Link::commandFinished);
        rwp::links::CommandOutcome armed;
        for (int i = 0; i < 30; ++i) {
            const std::uint32_t id = w.link()->arm();
            QTRY_VERIFY_WITH_TIMEOUT(!acks.isEmpty() && acks.back().at(0).value<std::uint32_t>() == id, 3000);
            armed = acks.back().at(1).value<rwp::links::CommandOutcome>();
            if (armed.result != rwp::protocol::CommandResult::LinkNotHealthy) {
                break;
            }
            QTest::qWait(100);
        }
        QVERIFY2(armed.ok(), qPrintable(armed.message));
        QTest::qWait(1500);
        fw.proc.kill();
        QVERIFY(fw.proc.waitForFinished(3000));
        QTRY_COMPARE_WITH_TIMEOUT(w.supervisorLabel()->property("pillText").toString(), lost, 2000);
        QVERIFY2(w.faultLabel()->text().contains(QStringLiteral("link_timeout")) &&
                     !w.faultLabel()->text().contains(QStringLiteral("stops the motor")),
                 qPrintable(w.faultLabel()->text()));
        QTest::qWait(300);
        screenshot(&w, QStringLiteral("link-lost-pt_BR.png"));
        QVERIFY2(fitProblem(w, w.identityLabel()).isEmpty(), qPrintable(fitProblem(w, w.identityLabel())));
        QVERIFY2(statusProblem(w).isEmpty(), qPrintable(statusProblem(w)));
    }

    /// Issue 23, item 12: at 1280x720, in both languages, a long recording name at the top right
    /// and a long status line fit: drawn whole, or elided in the middle (the name) or at the end
    /// (the status line) with the whole text in the tooltip, and the status line's in the log.
    void recordingNameAndStatusLineFitAt1280x720() {
        struct Back {
            ~Back() { (void)rwp::ui::installLanguage(QStringLiteral("en")); }
        } back;
        for (const QString& lang : {QStringLiteral("en"), QStringLiteral("pt_BR")}) {
            QVERIFY(rwp::ui::installLanguage(lang));
            QTemporaryDir dir;
            QVERIFY(dir.isValid());
            rwp::ui::MainWindow w(demoOptions());
            QVERIFY(showActive(w));
            QCOMPARE(w.size(), QSize(1280, 720));
            QTRY_VERIFY_WITH_TIMEOUT(w.link() != nullptr && w.link()->state() == rwp::links::LinkState::Connected, 5000);
            const QString name = QStringLiteral("lab2-gamma-sweep-group-B-bench-3-session-of-25-december-2026.csv");
            QVERIFY(w.startRecording(dir.filePath(name)));
            QTRY_VERIFY_WITH_TIMEOUT(w.recordLabel()->text().contains(name), 3000);
            QTest::qWait(1200); // the size and duration are in the label too
            QVERIFY2(fitProblem(w, w.recordLabel()).isEmpty(), qPrintable(lang + QStringLiteral(": ") + fitProblem(w, w.recordLabel())));
            QVERIFY2(fitProblem(w, w.identityLabel()).isEmpty(), qPrintable(lang + QStringLiteral(": ") + fitProblem(w, w.identityLabel())));
            // the middle goes, the start of the name and the figures at the end stay
            const auto* rec = qobject_cast<const rwp::ui::ElidedLabel*>(w.recordLabel());
            QVERIFY(rec != nullptr);
            if (rec->isElided()) {
                QVERIFY2(rec->shownText().contains(QStringLiteral("lab2-")) && rec->shownText().trimmed().endsWith(QStringLiteral(" s")),
                         qPrintable(rec->shownText()));
            }
            // a long status line: a recording that cannot be opened, named by its whole path
            const QString missing = dir.filePath(QStringLiteral("a-recording-of-the-lab-that-is-not-there-at-all-%1.csv").arg(lang));
            QVERIFY(!w.openReplay(missing));
            QVERIFY2(w.statusMessageLabel()->text().contains(QStringLiteral("not-there-at-all")),
                     qPrintable(w.statusMessageLabel()->text()));
            QVERIFY2(statusProblem(w).isEmpty(), qPrintable(lang + QStringLiteral(": ") + statusProblem(w)));
            QVERIFY2(w.statusMessageLabel()->isElided(), "the test's line should be longer than the room it has");
            QVERIFY(w.stopRecording());
        }
    }

    /// Issue 23, item 5: Send reference is at the top of the control dock (no scrolling at
    /// 1280x720), and the reference's state line says when the program ended on the board
    /// (TELEMETRY flag bit 2), not "running since" forever; an edit does not wipe it.
    void referenceStateFollowsTheBoardAndSendIsAtTheTop() {
        rwp::ui::MainWindow w(demoOptions());
        QVERIFY(showActive(w));
        rwp::ui::ControlPanel* c = w.controlPanel();
        rwp::ui::ReferenceEditor* ed = c->referenceEditor();
        QTRY_VERIFY_WITH_TIMEOUT(w.link() != nullptr && w.link()->state() == rwp::links::LinkState::Connected, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 100, 5000);
        // the top Send is in the dock's visible part as the window opens
        QPushButton* top = c->sendReferenceTopButton();
        QVERIFY(top != nullptr);
        auto* scroll = w.findChild<QScrollArea*>(QStringLiteral("controlScroll"));
        QVERIFY(scroll != nullptr);
        QCOMPARE(scroll->verticalScrollBar()->value(), 0);
        const QRect inView(top->mapTo(scroll->viewport(), QPoint(0, 0)), top->size());
        QVERIFY2(top->isVisible() && scroll->viewport()->rect().contains(inView),
                 qPrintable(QStringLiteral("%1,%2 %3x%4").arg(inView.x()).arg(inView.y()).arg(inView.width()).arg(inView.height())));
        // (the editor's own Send is below the fold: that is why the top one exists)
        const QRect own(ed->sendButton()->mapTo(scroll->viewport(), QPoint(0, 0)), ed->sendButton()->size());
        qInfo("editor's Send at y = %d of a %d px view", own.y(), scroll->viewport()->height());
        QTRY_VERIFY_WITH_TIMEOUT(top->isEnabled(), 3000);

        // one short pulse: 0.1 s after Send, 0.2 s wide, so the program ends 0.3 s after it started
        rwp::links::ReferenceProgram p;
        p.pulses.push_back(rwp::protocol::Pulse{0.1f, 0.2f, 0.02f});
        ed->setProgram(p);
        QSignalSpy ended(ed, &rwp::ui::ReferenceEditor::programEnded);
        QTest::mouseClick(top, Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(ed->messageLabel()->text().startsWith(QStringLiteral("running since t = ")) ||
                                     !ended.isEmpty(), 3000);
        QTRY_VERIFY_WITH_TIMEOUT(!ended.isEmpty(), 5000);
        const QString text = ed->messageLabel()->text();
        QVERIFY2(text.startsWith(QStringLiteral("ended at t = ")), qPrintable(text));
        QCOMPARE(c->referenceStateTopLabel()->text(), text); // the top line says it too
        // when: the first sample without flag bit 2, the program's end (start + 0.3 s)
        const QRegularExpressionMatch m =
            QRegularExpression(QStringLiteral("ended at t = ([0-9.]+) s \\(started at t = ([0-9.]+) s\\)")).match(text);
        QVERIFY2(m.hasMatch(), qPrintable(text));
        const double end = m.captured(1).toDouble();
        const double since = m.captured(2).toDouble();
        QVERIFY2(end >= since + 0.3 - 1e-6 && end <= since + 0.3 + 0.05,
                 qPrintable(QStringLiteral("%1 .. %2").arg(since).arg(end)));
        QCOMPARE(ended.front().at(0).toDouble(), end);
        bool sawRunning = false;
        bool clearAtEnd = false;
        const auto& store = w.history().store();
        for (std::uint64_t i = store.firstIndex(); i < store.endIndex(); ++i) {
            const rwp::recording::Sample& s = store.at(i);
            sawRunning = sawRunning || (s.referenceActive && s.t_s >= since && s.t_s < end);
            clearAtEnd = clearAtEnd || (std::fabs(s.t_s - end) < 1e-9 && !s.referenceActive);
        }
        QVERIFY(sawRunning);
        QVERIFY(clearAtEnd);
        // the log says it too (the status line shows it until the next message)
        const auto* log = w.findChild<QPlainTextEdit*>(QStringLiteral("log"));
        QVERIFY(log != nullptr);
        QVERIFY2(log->toPlainText().contains(QStringLiteral("Reference alpha_ref: ") + text), qPrintable(log->toPlainText().right(400)));
        // an edit of the program keeps the board's state on show
        p.pulses.push_back(rwp::protocol::Pulse{0.5f, 0.2f, -0.02f});
        ed->setProgram(p);
        QCOMPARE(ed->messageLabel()->text(), text);
        // Send again: running, from the new ack
        QTest::mouseClick(top, Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(ended.size() == 2, 5000);
        QVERIFY2(ed->messageLabel()->text().startsWith(QStringLiteral("ended at t = ")), qPrintable(ed->messageLabel()->text()));
        QVERIFY(ended.back().at(0).toDouble() > end + 0.7 - 1e-6);
    }

    /// Issue 23: the wheel over the control dock scrolls the dock; a drop-down takes it only
    /// once a click gave it the focus.
    void wheelOverTheDockChangesOnlyAFocusedField() {
        rwp::ui::MainWindow w(demoOptions());
        QVERIFY(showActive(w));
        rwp::ui::ControlPanel* c = w.controlPanel();
        QTRY_VERIFY_WITH_TIMEOUT(w.link() != nullptr && w.link()->state() == rwp::links::LinkState::Connected, 5000);
        QComboBox* combo = nullptr;
        for (QComboBox* cb : c->findChildren<QComboBox*>()) {
            if (cb->isVisible() && cb->isEnabled() && cb->count() > 1 && cb != c->presetCombo()) {
                combo = cb;
                break;
            }
        }
        QVERIFY(combo != nullptr);
        auto wheel = [&](QWidget* target) {
            const QPoint at = target->rect().center();
            QWheelEvent e(QPointF(at), QPointF(target->mapToGlobal(at)), QPoint(), QPoint(0, -120), Qt::NoButton,
                          Qt::NoModifier, Qt::NoScrollPhase, false);
            QApplication::sendEvent(target, &e);
        };
        w.signalPlots()->plot()->setFocus();
        QTRY_VERIFY(!combo->hasFocus());
        const int before = combo->currentIndex();
        wheel(combo);
        QCOMPARE(combo->currentIndex(), before); // not focused: the dock scrolls instead
        combo->setFocus();
        QTRY_VERIFY(combo->hasFocus());
        wheel(combo);
        QVERIFY(combo->currentIndex() != before); // focused: the wheel changes it
    }

    void firmwareSilVersionMismatch() {
        SilProcess fw;
        if (!fw.start({QStringLiteral("--protocol-version"), QStringLiteral("7")})) {
            QSKIP("rwp-fw-sil not available");
        }
        rwp::ui::AppOptions o = demoOptions();
        o.demo = false;
        o.port = fw.pty;
        rwp::ui::MainWindow w(o);
        w.show();
        QTRY_COMPARE_WITH_TIMEOUT(w.linkStateLabel()->property("pillText").toString(), QStringLiteral("Version mismatch"), 5000);
        const QString t = w.identityLabel()->text();
        QVERIFY2(t.contains(QStringLiteral("7")) && t.contains(QStringLiteral("v%1").arg(rwp::protocol::kProtocolVersion)), qPrintable(t));
    }
};

QTEST_MAIN(TestMainWindow)
#include "test_main_window.moc"
