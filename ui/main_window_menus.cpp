// MainWindow: the menus and the keyboard shortcuts.
#include "ui/main_window.hpp"

#include "core/protocol/version.hpp"
#include "device/links/link.hpp"
#include "device/links/playback.hpp"
#include "ui/connection_bar.hpp"
#include "ui/control_panel.hpp"
#include "ui/firmware_dialog.hpp"
#include "ui/language.hpp"
#include "ui/plain_words.hpp"
#include "ui/presets.hpp"
#include "ui/signal_plots.hpp"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QDockWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QShortcut>

#include <utility>

namespace rwp::ui {

QString MainWindow::shortcutTable() {
    const std::pair<const char*, QString> rows[] = {
        {"Esc", tr("STOP: disarm now")},
        {"Ctrl+Shift+A / D / C", tr("arm / disarm / clear fault")},
        {"Alt+1 / 2 / 3", tr("LQR only / + continuous CBF / + discrete CBF")},
        {"Ctrl+Return", tr("apply all edits")},
        {"Ctrl+R", tr("record / stop")},
        {"Space", tr("live / frozen view (data keeps coming)")},
        {"Ctrl+1 / Ctrl+2", tr("signals / phase portrait")},
        {"Ctrl+U", tr("rad / deg")},
        {"Ctrl+0", tr("show the whole history")},
        {"Ctrl+L", tr("show / hide the legends")},
        {"", tr("wheel, drag: zoom, pan time; Ctrl+wheel zooms a value axis; double-click: live")},
        {"Ctrl+E / Ctrl+Shift+E", tr("export visible window / whole session as CSV")},
        {"Ctrl+S", tr("save the plot")},
        {"Ctrl+D", tr("offline demo")},
        {"F5", tr("look for ports again")},
        {"F1", tr("the guide")},
    };
    QString t = QStringLiteral("<table>");
    for (const auto& [key, what] : rows) {
        t += QStringLiteral("<tr><td><b>%1</b></td><td>%2</td></tr>").arg(QString::fromLatin1(key), what.toHtmlEscaped());
    }
    return t + QStringLiteral("</table>");
}

void MainWindow::buildLanguageMenu(QMenu* help) {
    QMenu* menu = help->addMenu(tr("&Language"));
    menu->setObjectName(QStringLiteral("languageMenu"));
    auto* group = new QActionGroup(menu);
    for (const QString& lang : availableLanguages()) {
        QAction* a = menu->addAction(languageName(lang));
        a->setObjectName(QStringLiteral("language_%1").arg(lang));
        a->setCheckable(true);
        a->setChecked(lang == currentLanguage());
        group->addAction(a);
        connect(a, &QAction::triggered, this, [this, lang] {
            if (!m_options.noSettings) {
                QSettings().setValue(QStringLiteral("language"), lang);
            }
            // Every label is built once in its language: the choice takes effect at the next start.
            const QString text = lang == currentLanguage()
                                     ? tr("%1 is the language in use.").arg(languageName(lang))
                                     : tr("RWP Bench will speak %1 from its next start.").arg(languageName(lang));
            log(text);
            if (dialogsAllowed()) {
                QMessageBox::information(this, tr("Language"), text);
            }
        });
    }
}

void MainWindow::updateFirmware() {
    links::Link* l = link();
    const bool serial = l != nullptr && l->kind() == links::LinkKind::Serial;
    const QString port = serial ? m_connBar->portPath() : QString();
    if (serial) {
        if (m_session->supervisor() == protocol::SupervisorState::Armed) {
            emergencyStop(); // the board restarts: never while it drives the motor
        }
        disconnectLink(); // the loader needs the port
    }
    FirmwareDialog dialog(port, this);
    dialog.exec();
    log(dialog.succeeded() ? tr("firmware updated on %1").arg(port.isEmpty() ? tr("the Teensy") : port)
                           : tr("firmware not updated"));
    if (!port.isEmpty()) {
        connectPort(port); // back to the board (the new firmware, or the old one if nothing was written)
    }
}

void MainWindow::buildMenus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* demo = file->addAction(tr("Start offline &demo"), this, &MainWindow::startDemo);
    demo->setShortcut(QKeySequence(QStringLiteral("Ctrl+D")));
    file->addAction(tr("Open &recording..."), QKeySequence::Open, this, &MainWindow::openRecordingDialog);
    file->addAction(tr("Disconnect"), this, &MainWindow::disconnectLink);
    file->addSeparator();
    QAction* rec = file->addAction(tr("Record / stop recording"), this, [this] {
        if (isRecording()) {
            (void)stopRecording();
        } else {
            (void)startRecording();
        }
    });
    rec->setShortcut(QKeySequence(QStringLiteral("Ctrl+R")));
    file->addAction(tr("Recording &folder..."), this, &MainWindow::chooseRecordingFolder);
    file->addSeparator();
    file->addAction(tr("&Export visible window as CSV..."), QKeySequence(QStringLiteral("Ctrl+E")), this,
                    [this] { exportDialog(true); });
    file->addAction(tr("Export whole &session as CSV..."), QKeySequence(QStringLiteral("Ctrl+Shift+E")),
                    this, [this] { exportDialog(false); });
    file->addAction(tr("&Save plot as PNG/PDF%1...")
                        .arg(
#ifdef RWP_HAVE_QT_SVG
                            QStringLiteral("/SVG")
#else
                            QString()
#endif
                                ),
                    QKeySequence::Save, this, &MainWindow::savePlotsDialog);
    file->addSeparator();
    file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

    QMenu* control = menuBar()->addMenu(tr("&Control"));
    control->addAction(tr("STOP (disarm now)"), QKeySequence(Qt::Key_Escape), this, &MainWindow::emergencyStop);
    control->addAction(tr("&Arm"), QKeySequence(QStringLiteral("Ctrl+Shift+A")), this, &MainWindow::arm);
    control->addAction(tr("&Disarm"), QKeySequence(QStringLiteral("Ctrl+Shift+D")), this, &MainWindow::disarm);
    control->addAction(tr("&Clear fault"), QKeySequence(QStringLiteral("Ctrl+Shift+C")), this, &MainWindow::clearFault);
    control->addSeparator();
    const protocol::ControlMode modes[] = {protocol::ControlMode::LqrOnly, protocol::ControlMode::LqrContinuousCbf,
                                           protocol::ControlMode::LqrDiscreteCbf};
    for (int i = 0; i < 3; ++i) {
        const protocol::ControlMode m = modes[i];
        control->addAction(tr("Mode: %1").arg(modeText(m)), QKeySequence(QStringLiteral("Alt+%1").arg(i + 1)),
                           this, [this, m] { (void)m_control->requestMode(m); });
    }
    control->addAction(tr("Apply all edits"), QKeySequence(QStringLiteral("Ctrl+Return")), m_control,
                       &ControlPanel::applyAll);
    control->addAction(tr("Restore last session's parameters (as edits)"), this, [this] {
        QSettings s;
        if (!m_control->restoreLastParameterSet(s)) {
            log(tr("no saved parameter set"), true);
        }
    });
    QMenu* presets = control->addMenu(tr("Load preset"));
    for (const Preset& p : scenarioPresets(currentLanguage())) {
        const QString name = p.name;
        QAction* a = presets->addAction(QStringLiteral("%1: %2").arg(p.name, p.description), this,
                                        [this, name] { (void)m_control->loadPreset(name); });
        Q_UNUSED(a)
    }

    QMenu* board = menuBar()->addMenu(tr("&Board"));
    QAction* update = board->addAction(tr("&Update firmware..."), this, &MainWindow::updateFirmware);
    update->setObjectName(QStringLiteral("updateFirmwareAction"));

    QMenu* view = menuBar()->addMenu(tr("&View"));
    view->addAction(tr("Live / frozen view"), QKeySequence(Qt::Key_Space), this,
                    [this] { m_plots->setLive(!m_plots->isLive()); });
    view->addAction(tr("&Signals"), QKeySequence(QStringLiteral("Ctrl+1")), this, [this] { showPhasePortrait(false); });
    view->addAction(tr("&Phase portrait"), QKeySequence(QStringLiteral("Ctrl+2")), this, [this] { showPhasePortrait(true); });
    view->addAction(tr("Toggle rad / deg"), QKeySequence(QStringLiteral("Ctrl+U")), this, [this] {
        setAngleUnit(m_unit == AngleUnit::Radian ? AngleUnit::Degree : AngleUnit::Radian);
    });
    QMenu* win = view->addMenu(tr("Window length"));
    for (double s : {5.0, 10.0, 30.0, 60.0, 120.0, 600.0}) {
        win->addAction(QStringLiteral("%1 s").arg(s), this, [this, s] { setWindowLength(s); });
    }
    view->addAction(tr("Whole history"), QKeySequence(QStringLiteral("Ctrl+0")), this, [this] {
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

    QMenu* sim = menuBar()->addMenu(tr("&Demo"));
    // Teaching controls: whatever the link offers (Link::playback(); a real board offers none).
    auto playback = [this]() -> links::PlaybackControl* {
        links::Link* l = m_session->link();
        return l != nullptr ? l->playback() : nullptr;
    };
    sim->addAction(tr("Restart the pendulum at alpha0"), QKeySequence(QStringLiteral("Ctrl+Shift+R")), this,
                   [this, playback] {
                       links::PlaybackControl* p = playback();
                       if (p != nullptr && p->canResetPlant()) {
                           p->resetPlant();
                           log(tr("demo: pendulum restarted at alpha0"));
                       }
                   });
    sim->addAction(tr("Pause / resume"), QKeySequence(QStringLiteral("Ctrl+P")), this, [playback] {
        if (links::PlaybackControl* p = playback()) {
            p->isPaused() ? p->resume() : p->pause();
        }
    });
    sim->addAction(tr("Single step (while paused)"), QKeySequence(QStringLiteral("Ctrl+.")), this, [playback] {
        links::PlaybackControl* p = playback();
        if (p != nullptr && p->canStep() && p->isPaused()) {
            p->step(1);
        }
    });
    for (double f : {0.25, 0.5, 1.0, 2.0, 4.0}) {
        sim->addAction(tr("Speed %1x").arg(f), this, [playback, f] {
            if (links::PlaybackControl* p = playback()) {
                p->setSpeed(f);
            }
        });
    }

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    QAction* guide = help->addAction(tr("&Guide"), QKeySequence::HelpContents, this, [this] { showHelp(); });
    guide->setObjectName(QStringLiteral("guideAction"));
    help->addAction(tr("Keyboard shortcuts"), this, [this] {
        QMessageBox::information(
            this, tr("Keyboard shortcuts"),
            shortcutTable());
    });
    buildLanguageMenu(help);
    help->addAction(tr("About RWP Bench"), this, [this] {
        QMessageBox::about(this, tr("About RWP Bench"),
                           tr("<b>RWP Bench %1</b><br>protocol v%2<br>"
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
            a->setText(tr("STOP (disarm now)\tEsc"));
        }
    }
}

} // namespace rwp::ui
