// MainWindow: the menus and the keyboard shortcuts.
#include "ui/main_window.hpp"

#include "core/protocol/version.hpp"
#include "device/link.hpp"
#include "device/playback.hpp"
#include "ui/control_panel.hpp"
#include "ui/plain_words.hpp"
#include "ui/presets.hpp"
#include "ui/signal_plots.hpp"

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QShortcut>

namespace rwp::ui {

void MainWindow::buildMenus() {
    QMenu* file = menuBar()->addMenu(QStringLiteral("&File"));
    QAction* demo = file->addAction(QStringLiteral("Start offline &demo"), this, &MainWindow::startDemo);
    demo->setShortcut(QKeySequence(QStringLiteral("Ctrl+D")));
    file->addAction(QStringLiteral("Open &recording..."), QKeySequence::Open, this, &MainWindow::openRecordingDialog);
    file->addAction(QStringLiteral("Disconnect"), this, &MainWindow::disconnectLink);
    file->addSeparator();
    QAction* rec = file->addAction(QStringLiteral("Record / stop recording"), this, [this] {
        if (isRecording()) {
            (void)stopRecording();
        } else {
            (void)startRecording();
        }
    });
    rec->setShortcut(QKeySequence(QStringLiteral("Ctrl+R")));
    file->addAction(QStringLiteral("Recording &folder..."), this, &MainWindow::chooseRecordingFolder);
    file->addSeparator();
    file->addAction(QStringLiteral("&Export visible window as CSV..."), QKeySequence(QStringLiteral("Ctrl+E")), this,
                    [this] { exportDialog(true); });
    file->addAction(QStringLiteral("Export whole &session as CSV..."), QKeySequence(QStringLiteral("Ctrl+Shift+E")),
                    this, [this] { exportDialog(false); });
    file->addAction(QStringLiteral("&Save plot as PNG/PDF%1...")
                        .arg(
#ifdef RWP_HAVE_QT_SVG
                            QStringLiteral("/SVG")
#else
                            QString()
#endif
                                ),
                    QKeySequence::Save, this, &MainWindow::savePlotsDialog);
    file->addSeparator();
    file->addAction(QStringLiteral("&Quit"), QKeySequence::Quit, this, &QWidget::close);

    QMenu* control = menuBar()->addMenu(QStringLiteral("&Control"));
    control->addAction(QStringLiteral("STOP (disarm now)"), QKeySequence(Qt::Key_Escape), this, &MainWindow::emergencyStop);
    control->addAction(QStringLiteral("&Arm"), QKeySequence(QStringLiteral("Ctrl+Shift+A")), this, &MainWindow::arm);
    control->addAction(QStringLiteral("&Disarm"), QKeySequence(QStringLiteral("Ctrl+Shift+D")), this, &MainWindow::disarm);
    control->addAction(QStringLiteral("&Clear fault"), QKeySequence(QStringLiteral("Ctrl+Shift+C")), this, &MainWindow::clearFault);
    control->addSeparator();
    const protocol::ControlMode modes[] = {protocol::ControlMode::LqrOnly, protocol::ControlMode::LqrContinuousCbf,
                                           protocol::ControlMode::LqrDiscreteCbf};
    for (int i = 0; i < 3; ++i) {
        const protocol::ControlMode m = modes[i];
        control->addAction(QStringLiteral("Mode: %1").arg(modeText(m)), QKeySequence(QStringLiteral("Alt+%1").arg(i + 1)),
                           this, [this, m] { (void)m_control->requestMode(m); });
    }
    control->addAction(QStringLiteral("Apply all edits"), QKeySequence(QStringLiteral("Ctrl+Return")), m_control,
                       &ControlPanel::applyAll);
    control->addAction(QStringLiteral("Restore last session's parameters (as edits)"), this, [this] {
        QSettings s;
        if (!m_control->restoreLastParameterSet(s)) {
            log(QStringLiteral("no saved parameter set"), true);
        }
    });
    QMenu* presets = control->addMenu(QStringLiteral("Load preset"));
    for (const Preset& p : paperPresets()) {
        const QString name = p.name;
        QAction* a = presets->addAction(QStringLiteral("%1: %2").arg(p.name, p.description), this,
                                        [this, name] { (void)m_control->loadPreset(name); });
        Q_UNUSED(a)
    }

    QMenu* view = menuBar()->addMenu(QStringLiteral("&View"));
    view->addAction(QStringLiteral("Live / frozen view"), QKeySequence(Qt::Key_Space), this,
                    [this] { m_plots->setLive(!m_plots->isLive()); });
    view->addAction(QStringLiteral("&Signals"), QKeySequence(QStringLiteral("Ctrl+1")), this, [this] { showPhasePortrait(false); });
    view->addAction(QStringLiteral("&Phase portrait"), QKeySequence(QStringLiteral("Ctrl+2")), this, [this] { showPhasePortrait(true); });
    view->addAction(QStringLiteral("Toggle rad / deg"), QKeySequence(QStringLiteral("Ctrl+U")), this, [this] {
        setAngleUnit(m_unit == AngleUnit::Radian ? AngleUnit::Degree : AngleUnit::Radian);
    });
    QMenu* win = view->addMenu(QStringLiteral("Window length"));
    for (double s : {5.0, 10.0, 30.0, 60.0, 120.0, 600.0}) {
        win->addAction(QStringLiteral("%1 s").arg(s), this, [this, s] { setWindowLength(s); });
    }
    view->addAction(QStringLiteral("Whole history"), QKeySequence(QStringLiteral("Ctrl+0")), this, [this] {
        if (!m_session->history().empty()) {
            m_plots->showRange(m_session->history().firstTime(), m_session->history().lastTime());
        }
    });
    QAction* legends = view->addAction(tr("Legends"), QKeySequence(QStringLiteral("Ctrl+L")));
    legends->setObjectName(QStringLiteral("legendsAction"));
    legends->setCheckable(true);
    legends->setChecked(true);
    connect(legends, &QAction::toggled, m_plots, &SignalPlots::setLegendsVisible);
    view->addSeparator();
    for (QDockWidget* d : findChildren<QDockWidget*>()) {
        view->addAction(d->toggleViewAction());
    }

    QMenu* sim = menuBar()->addMenu(QStringLiteral("&Demo"));
    // Teaching controls: whatever the link offers (Link::playback(); a real board offers none).
    auto playback = [this]() -> device::PlaybackControl* {
        device::Link* l = m_session->link();
        return l != nullptr ? l->playback() : nullptr;
    };
    sim->addAction(QStringLiteral("Restart the pendulum at alpha0"), QKeySequence(QStringLiteral("Ctrl+Shift+R")), this,
                   [this, playback] {
                       device::PlaybackControl* p = playback();
                       if (p != nullptr && p->canResetPlant()) {
                           p->resetPlant();
                           log(QStringLiteral("demo: pendulum restarted at alpha0"));
                       }
                   });
    sim->addAction(QStringLiteral("Pause / resume"), QKeySequence(QStringLiteral("Ctrl+P")), this, [playback] {
        if (device::PlaybackControl* p = playback()) {
            p->isPaused() ? p->resume() : p->pause();
        }
    });
    sim->addAction(QStringLiteral("Single step (while paused)"), QKeySequence(QStringLiteral("Ctrl+.")), this, [playback] {
        device::PlaybackControl* p = playback();
        if (p != nullptr && p->canStep() && p->isPaused()) {
            p->step(1);
        }
    });
    for (double f : {0.25, 0.5, 1.0, 2.0, 4.0}) {
        sim->addAction(QStringLiteral("Speed %1x").arg(f), this, [playback, f] {
            if (device::PlaybackControl* p = playback()) {
                p->setSpeed(f);
            }
        });
    }

    QMenu* help = menuBar()->addMenu(QStringLiteral("&Help"));
    QAction* guide = help->addAction(tr("&Guide"), QKeySequence::HelpContents, this, [this] { showHelp(); });
    guide->setObjectName(QStringLiteral("guideAction"));
    help->addAction(QStringLiteral("Keyboard shortcuts"), this, [this] {
        QMessageBox::information(
            this, QStringLiteral("Keyboard shortcuts"),
            QStringLiteral("<table>"
                           "<tr><td><b>Esc</b></td><td>STOP: disarm now</td></tr>"
                           "<tr><td>Ctrl+Shift+A / D / C</td><td>arm / disarm / clear fault</td></tr>"
                           "<tr><td>Alt+1 / 2 / 3</td><td>LQR only / + continuous CBF / + discrete CBF</td></tr>"
                           "<tr><td>Ctrl+Return</td><td>apply all edits</td></tr>"
                           "<tr><td>Ctrl+R</td><td>record / stop</td></tr>"
                           "<tr><td>Space</td><td>live / frozen view (data keeps coming)</td></tr>"
                           "<tr><td>Ctrl+1 / Ctrl+2</td><td>signals / phase portrait</td></tr>"
                           "<tr><td>Ctrl+U</td><td>rad / deg</td></tr>"
                           "<tr><td>Ctrl+0</td><td>show the whole history</td></tr>"
                           "<tr><td>wheel, drag</td><td>zoom, pan time; Ctrl+wheel zooms a value axis; double-click: live</td></tr>"
                           "<tr><td>Ctrl+E / Ctrl+Shift+E</td><td>export visible window / whole session as CSV</td></tr>"
                           "<tr><td>Ctrl+S</td><td>save the plot</td></tr>"
                           "<tr><td>Ctrl+D</td><td>offline demo</td></tr>"
                           "<tr><td>F5</td><td>look for ports again</td></tr>"
                           "</table>"));
    });
    help->addAction(QStringLiteral("About RWP Bench"), this, [this] {
        QMessageBox::about(this, QStringLiteral("About RWP Bench"),
                           QStringLiteral("<b>RWP Bench %1</b><br>protocol v%2<br>"
                                          "Reaction wheel pendulum with LQR and a CBF-QP safety filter "
                                          "(Chinelato et al., 2020).")
                               .arg(QStringLiteral(RWP_APP_VERSION))
                               .arg(protocol::kProtocolVersion));
    });
    auto* refreshShortcut = new QShortcut(QKeySequence(Qt::Key_F5), this);
    connect(refreshShortcut, &QShortcut::activated, this, &MainWindow::refreshPorts);
    // Esc must work wherever the focus is (text fields, floating docks): an application event
    // filter sees the key before any widget or shortcut does (eventFilter below).
    qApp->installEventFilter(this);
    for (QAction* a : control->actions()) {
        if (a->shortcut() == QKeySequence(Qt::Key_Escape)) {
            a->setShortcut(QKeySequence());
            a->setText(QStringLiteral("STOP (disarm now)\tEsc"));
        }
    }
}

} // namespace rwp::ui
