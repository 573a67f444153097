#include "ui/main_window.hpp"

#include "core/protocol/version.hpp"
#include "device/csv_format.hpp"
#include "device/replay_link.hpp"
#include "device/serial_link.hpp"
#include "device/simulated_link.hpp"
#include "ui/control_panel.hpp"
#include "ui/phase_portrait.hpp"
#include "ui/plain_words.hpp"
#include "ui/signal_plots.hpp"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QKeyEvent>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QScreen>
#include <QSettings>
#include <QShortcut>
#include <QStackedWidget>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTabWidget>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

static void rwpInitResources() { Q_INIT_RESOURCE(rwpbench); }

namespace rwp::ui {

void initResources() {
    static bool done = false;
    if (!done) {
        rwpInitResources();
        done = true;
    }
}

namespace {

constexpr int kPlotIntervalMs = 25;   // 40 Hz replot timer
constexpr int kStatsIntervalMs = 1000; // link statistics poll

void setPill(QLabel* l, const QString& text, const QColor& bg) {
    l->setText(text);
    l->setStyleSheet(QStringLiteral("QLabel { background:%1; color:white; border-radius:9px; padding:2px 10px; font-weight:bold; }")
                         .arg(bg.name()));
}

QString humanBytes(std::uint64_t b) {
    if (b < 1024) return QStringLiteral("%1 B").arg(b);
    if (b < 1024 * 1024) return QStringLiteral("%1 KiB").arg(static_cast<double>(b) / 1024.0, 0, 'f', 1);
    return QStringLiteral("%1 MiB").arg(static_cast<double>(b) / (1024.0 * 1024.0), 0, 'f', 2);
}

} // namespace

MainWindow::MainWindow(const AppOptions& options, QWidget* parent)
    : QMainWindow(parent), m_options(options) {
    initResources();
    setObjectName(QStringLiteral("mainWindow"));
    setWindowTitle(QStringLiteral("RWP Bench"));
    setWindowIcon(QIcon(QStringLiteral(":/rwpbench/icons/rwpbench.png")));
    QFile qss(QStringLiteral(":/rwpbench/styles/rwpbench.qss"));
    if (qss.open(QIODevice::ReadOnly)) {
        setStyleSheet(QString::fromUtf8(qss.readAll()));
    }
    m_recordFolder = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation) +
                     QStringLiteral("/rwp-recordings");
    m_exportFolder = m_recordFolder;
    buildUi();
    buildMenus();
    buildStatusBar();
    resize(1280, 720);
    if (!m_options.noSettings) {
        loadSettings();
    }
    m_plotTimer.setTimerType(Qt::PreciseTimer);
    m_plotTimer.setInterval(kPlotIntervalMs);
    connect(&m_plotTimer, &QTimer::timeout, this, &MainWindow::onPlotTick);
    m_plotTimer.start();
    m_tickClock.start();
    m_statsTimer.setInterval(kStatsIntervalMs);
    connect(&m_statsTimer, &QTimer::timeout, this, &MainWindow::onStatsTick);
    m_statsTimer.start();
    connect(&m_recorder, &device::Recorder::writeError, this,
            [this](const QString& m) { log(QStringLiteral("recording: %1").arg(m), true); });
    applyStartupOptions();
}

MainWindow::~MainWindow() {
    if (m_recorder.isRecording()) {
        (void)stopRecording();
    }
    m_recorder.detach();
    if (!(m_link == nullptr)) {
        m_link->close();
    }
}

// ------------------------------------------------------------------------------------------
// UI
// ------------------------------------------------------------------------------------------

void MainWindow::buildUi() {
    // Connection bar.
    auto* conn = addToolBar(QStringLiteral("Connection"));
    conn->setObjectName(QStringLiteral("connectionBar"));
    conn->setMovable(false);
    conn->addWidget(new QLabel(QStringLiteral(" Port "), conn));
    m_portCombo = new QComboBox(conn);
    m_portCombo->setObjectName(QStringLiteral("portCombo"));
    m_portCombo->setEditable(true);
    m_portCombo->setMinimumWidth(170);
    m_portCombo->setInsertPolicy(QComboBox::NoInsert);
    m_portCombo->setToolTip(QStringLiteral("Serial ports (Teensy first); type any path, e.g. a PTY of rwp-fw-sil"));
    conn->addWidget(m_portCombo);
    auto* refresh = new QToolButton(conn);
    refresh->setObjectName(QStringLiteral("refreshPorts"));
    refresh->setText(QStringLiteral("⟳"));
    refresh->setToolTip(QStringLiteral("Look for serial ports again (F5)"));
    conn->addWidget(refresh);
    connect(refresh, &QToolButton::clicked, this, &MainWindow::refreshPorts);
    m_connect = new QPushButton(QStringLiteral("Connect"), conn);
    m_connect->setObjectName(QStringLiteral("connectButton"));
    conn->addWidget(m_connect);
    connect(m_connect, &QPushButton::clicked, this, [this] {
        if (!(m_link == nullptr) && m_link->kind() == device::LinkKind::Serial &&
            m_link->state() != device::LinkState::Disconnected) {
            disconnectLink();
        } else {
            connectPort(m_portCombo->currentData().toString().isEmpty() ? m_portCombo->currentText()
                                                                        : m_portCombo->currentData().toString());
        }
    });
    m_demo = new QPushButton(QStringLiteral("Demo"), conn);
    m_demo->setObjectName(QStringLiteral("demoButton"));
    m_demo->setToolTip(QStringLiteral("Offline demo: the simulated plant runs the same controller (Ctrl+D)"));
    conn->addWidget(m_demo);
    connect(m_demo, &QPushButton::clicked, this, [this] {
        if (!(m_link == nullptr) && m_link->kind() == device::LinkKind::Simulated) {
            disconnectLink();
        } else {
            startDemo();
        }
    });
    conn->addSeparator();
    m_statePill = new QLabel(conn);
    m_statePill->setObjectName(QStringLiteral("linkState"));
    setPill(m_statePill, QStringLiteral("Disconnected"), QColor(0x78, 0x90, 0x9c));
    conn->addWidget(m_statePill);
    m_identity = new QLabel(QStringLiteral("  no firmware"), conn);
    m_identity->setObjectName(QStringLiteral("identity"));
    m_identity->setTextInteractionFlags(Qt::TextSelectableByMouse);
    conn->addWidget(m_identity);
    auto* spacer = new QWidget(conn);
    spacer->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
    conn->addWidget(spacer);
    m_record = new QPushButton(QStringLiteral("● Record"), conn);
    m_record->setObjectName(QStringLiteral("recordButton"));
    m_record->setCheckable(true);
    m_record->setToolTip(QStringLiteral("Record to an automatic file name in the recording folder (Ctrl+R)"));
    conn->addWidget(m_record);
    connect(m_record, &QPushButton::clicked, this, [this](bool on) {
        if (on) {
            if (!startRecording()) {
                m_record->setChecked(false);
            }
        } else {
            (void)stopRecording();
        }
    });
    m_recordInfo = new QLabel(QStringLiteral(" not recording "), conn);
    m_recordInfo->setObjectName(QStringLiteral("recordInfo"));
    m_recordInfo->setMinimumWidth(150);
    conn->addWidget(m_recordInfo);

    addToolBarBreak();

    // Safety bar: STOP always visible.
    auto* safety = addToolBar(QStringLiteral("Safety"));
    safety->setObjectName(QStringLiteral("safetyBar"));
    safety->setMovable(false);
    m_stop = new QPushButton(QStringLiteral("STOP"), safety);
    m_stop->setObjectName(QStringLiteral("stopButton"));
    m_stop->setToolTip(QStringLiteral("Disarm now: motor output 0 (Esc)"));
    m_stop->setFocusPolicy(Qt::NoFocus);
    safety->addWidget(m_stop);
    connect(m_stop, &QPushButton::clicked, this, &MainWindow::emergencyStop);
    m_arm = new QPushButton(QStringLiteral("Arm"), safety);
    m_arm->setObjectName(QStringLiteral("armButton"));
    m_arm->setToolTip(QStringLiteral("Let the controller drive the motor (Ctrl+Shift+A)"));
    m_disarm = new QPushButton(QStringLiteral("Disarm"), safety);
    m_disarm->setObjectName(QStringLiteral("disarmButton"));
    m_disarm->setToolTip(QStringLiteral("Motor output 0 (Esc also disarms)"));
    m_clear = new QPushButton(QStringLiteral("Clear fault"), safety);
    m_clear->setObjectName(QStringLiteral("clearFaultButton"));
    m_clear->setToolTip(QStringLiteral("Clear latched faults once their cause is gone (Ctrl+Shift+C)"));
    for (QPushButton* b : {m_arm, m_disarm, m_clear}) {
        safety->addWidget(b);
    }
    connect(m_arm, &QPushButton::clicked, this, &MainWindow::arm);
    connect(m_disarm, &QPushButton::clicked, this, &MainWindow::disarm);
    connect(m_clear, &QPushButton::clicked, this, &MainWindow::clearFault);
    safety->addSeparator();
    m_supervisorPill = new QLabel(safety);
    m_supervisorPill->setObjectName(QStringLiteral("supervisorState"));
    setPill(m_supervisorPill, QStringLiteral("NO LINK"), QColor(0x78, 0x90, 0x9c));
    safety->addWidget(m_supervisorPill);
    m_faultText = new QLabel(QStringLiteral("  "), safety);
    m_faultText->setObjectName(QStringLiteral("faultText"));
    m_faultText->setMinimumWidth(120);
    m_faultText->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
    safety->addWidget(m_faultText);
    // view controls on the right of the safety bar
    m_live = new QToolButton(safety);
    m_live->setObjectName(QStringLiteral("liveButton"));
    m_live->setText(QStringLiteral("Live"));
    m_live->setCheckable(true);
    m_live->setChecked(true);
    m_live->setToolTip(QStringLiteral("Scroll with the newest sample; off = frozen view (Space). Data keeps coming in."));
    safety->addWidget(m_live);
    safety->addWidget(new QLabel(QStringLiteral(" window "), safety));
    m_windowSpin = new QDoubleSpinBox(safety);
    m_windowSpin->setObjectName(QStringLiteral("windowSpin"));
    m_windowSpin->setRange(1.0, 720.0);
    m_windowSpin->setDecimals(0);
    m_windowSpin->setSuffix(QStringLiteral(" s"));
    m_windowSpin->setValue(10.0);
    m_windowSpin->setToolTip(QStringLiteral("Length of the scrolling window (the history keeps 12 min)"));
    safety->addWidget(m_windowSpin);
    safety->addWidget(new QLabel(QStringLiteral(" units "), safety));
    m_unitCombo = new QComboBox(safety);
    m_unitCombo->setObjectName(QStringLiteral("unitCombo"));
    m_unitCombo->addItem(QStringLiteral("rad"));
    m_unitCombo->addItem(QStringLiteral("deg"));
    m_unitCombo->setToolTip(QStringLiteral("Angle unit everywhere (Ctrl+U)"));
    safety->addWidget(m_unitCombo);

    // Central: welcome page or the plots.
    m_stack = new QStackedWidget(this);
    m_stack->addWidget(buildWelcome());
    m_tabs = new QTabWidget(m_stack);
    m_tabs->setObjectName(QStringLiteral("viewTabs"));
    m_tabs->setDocumentMode(true);
    m_plots = new SignalPlots(m_tabs);
    m_plots->setHistory(&m_history);
    m_phase = new PhasePortrait(m_tabs);
    m_phase->setHistory(&m_history);
    m_tabs->addTab(m_plots, QStringLiteral("Signals"));
    m_tabs->addTab(m_phase, QStringLiteral("Phase portrait"));
    m_stack->addWidget(m_tabs);
    setCentralWidget(m_stack);
    connect(m_tabs, &QTabWidget::currentChanged, this, [this] { refreshNow(); });

    connect(m_live, &QToolButton::toggled, this, [this](bool on) { m_plots->setLive(on); });
    connect(m_plots, &SignalPlots::liveChanged, this, [this](bool on) {
        const QSignalBlocker b(m_live);
        m_live->setChecked(on);
    });
    connect(m_windowSpin, &QDoubleSpinBox::valueChanged, this, [this](double v) { m_plots->setWindowLength(v); });
    connect(m_unitCombo, &QComboBox::currentIndexChanged, this,
            [this](int i) { setAngleUnit(i == 1 ? AngleUnit::Degree : AngleUnit::Radian); });

    // Control dock.
    auto* dock = new QDockWidget(QStringLiteral("Control"), this);
    dock->setObjectName(QStringLiteral("controlDock"));
    dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
    auto* scroll = new QScrollArea(dock);
    scroll->setWidgetResizable(true);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    scroll->setFrameShape(QFrame::NoFrame);
    m_control = new ControlPanel(scroll);
    scroll->setWidget(m_control);
    scroll->setMinimumWidth(360);
    dock->setWidget(scroll);
    addDockWidget(Qt::RightDockWidgetArea, dock);
    resizeDocks({dock}, {390}, Qt::Horizontal);
    connect(m_control, &ControlPanel::message, this, [this](const QString& t, bool e) { log(t, e); });
    connect(m_control, &ControlPanel::paramInForce, this, &MainWindow::onParamInForce);

    // Log dock (hidden by default; View > Log).
    auto* logDock = new QDockWidget(QStringLiteral("Log"), this);
    logDock->setObjectName(QStringLiteral("logDock"));
    m_log = new QPlainTextEdit(logDock);
    m_log->setObjectName(QStringLiteral("log"));
    m_log->setReadOnly(true);
    m_log->setMaximumBlockCount(3000);
    logDock->setWidget(m_log);
    addDockWidget(Qt::BottomDockWidgetArea, logDock);
    logDock->hide();

    // Limits from the table defaults until readbacks arrive.
    m_plots->setLimits(static_cast<double>(protocol::findParam(protocol::ParamId::AlphaMax)->defaultValue),
                       static_cast<double>(protocol::findParam(protocol::ParamId::UMax)->defaultValue),
                       device::kDefaultSupplyVoltage);
    m_phase->setBarrier(static_cast<double>(protocol::findParam(protocol::ParamId::AlphaMax)->defaultValue),
                        static_cast<double>(protocol::findParam(protocol::ParamId::C2)->defaultValue));
    updateConnectionButtons();
    updateSupervisor();
}

QWidget* MainWindow::buildWelcome() {
    auto* page = new QWidget(this);
    page->setObjectName(QStringLiteral("welcomePage"));
    auto* outer = new QVBoxLayout(page);
    outer->addStretch(1);
    auto* box = new QWidget(page);
    box->setMinimumWidth(520);
    box->setMaximumWidth(640);
    auto* v = new QVBoxLayout(box);
    auto* title = new QLabel(QStringLiteral("<h2>RWP Bench</h2>"
                                            "<p>Reaction wheel pendulum: LQR kept safe by a control barrier function.</p>"
                                            "<p>Pick a controller to connect to, or start the offline demo "
                                            "(the same controller on a simulated pendulum).</p>"),
                             box);
    title->setWordWrap(true);
    v->addWidget(title);
    m_welcomePorts = new QListWidget(box);
    m_welcomePorts->setObjectName(QStringLiteral("welcomePorts"));
    m_welcomePorts->setMinimumHeight(120);
    v->addWidget(m_welcomePorts);
    auto* pathRow = new QHBoxLayout;
    auto* path = new QLineEdit(box);
    path->setObjectName(QStringLiteral("welcomePath"));
    path->setToolTip(QStringLiteral("A serial port or a PTY: rwp-fw-sil and rwp-fw-qemu print theirs as 'serial: /dev/pts/N'"));
    path->setPlaceholderText(QStringLiteral("or type a path: /dev/ttyACM0, /dev/pts/N"));
    pathRow->addWidget(path, 1);
    v->addLayout(pathRow);
    auto* buttons = new QHBoxLayout;
    auto* connectB = new QPushButton(QStringLiteral("Connect"), box);
    connectB->setObjectName(QStringLiteral("welcomeConnect"));
    auto* demoB = new QPushButton(QStringLiteral("Start offline demo"), box);
    demoB->setObjectName(QStringLiteral("welcomeDemo"));
    demoB->setDefault(true);
    auto* replayB = new QPushButton(QStringLiteral("Open recording..."), box);
    buttons->addWidget(connectB);
    buttons->addStretch(1);
    buttons->addWidget(replayB);
    buttons->addWidget(demoB);
    v->addLayout(buttons);
    outer->addWidget(box, 0, Qt::AlignHCenter);
    outer->addStretch(2);
    auto connectSelected = [this, path] {
        QString p = path->text().trimmed();
        if (p.isEmpty() && m_welcomePorts->currentItem() != nullptr) {
            p = m_welcomePorts->currentItem()->data(Qt::UserRole).toString();
        }
        if (!p.isEmpty()) {
            connectPort(p);
        }
    };
    connect(connectB, &QPushButton::clicked, this, connectSelected);
    connect(path, &QLineEdit::returnPressed, this, connectSelected);
    connect(m_welcomePorts, &QListWidget::itemDoubleClicked, this, connectSelected);
    connect(demoB, &QPushButton::clicked, this, &MainWindow::startDemo);
    connect(replayB, &QPushButton::clicked, this, [this] {
        const QString f = QFileDialog::getOpenFileName(this, QStringLiteral("Open recording"), m_recordFolder,
                                                       QStringLiteral("Recordings (*.csv)"));
        if (!f.isEmpty()) {
            (void)openReplay(f);
        }
    });
    return page;
}

void MainWindow::buildMenus() {
    QMenu* file = menuBar()->addMenu(QStringLiteral("&File"));
    QAction* demo = file->addAction(QStringLiteral("Start offline &demo"), this, &MainWindow::startDemo);
    demo->setShortcut(QKeySequence(QStringLiteral("Ctrl+D")));
    file->addAction(QStringLiteral("Open &recording..."), QKeySequence::Open, this, [this] {
        const QString f = QFileDialog::getOpenFileName(this, QStringLiteral("Open recording"), m_recordFolder,
                                                       QStringLiteral("Recordings (*.csv)"));
        if (!f.isEmpty()) {
            (void)openReplay(f);
        }
    });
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
        if (!m_history.empty()) {
            m_plots->showRange(m_history.firstTime(), m_history.lastTime());
        }
    });
    view->addSeparator();
    for (QDockWidget* d : findChildren<QDockWidget*>()) {
        view->addAction(d->toggleViewAction());
    }

    QMenu* sim = menuBar()->addMenu(QStringLiteral("&Demo"));
    // Teaching controls: whatever the link offers (Link::playback(); a real board offers none).
    sim->addAction(QStringLiteral("Restart the pendulum at alpha0"), QKeySequence(QStringLiteral("Ctrl+Shift+R")), this, [this] {
        device::PlaybackControl* p = m_link != nullptr ? m_link->playback() : nullptr;
        if (p != nullptr && p->canResetPlant()) {
            p->resetPlant();
            log(QStringLiteral("demo: pendulum restarted at alpha0"));
        }
    });
    sim->addAction(QStringLiteral("Pause / resume"), QKeySequence(QStringLiteral("Ctrl+P")), this, [this] {
        if (device::PlaybackControl* p = m_link != nullptr ? m_link->playback() : nullptr) {
            p->isPaused() ? p->resume() : p->pause();
        }
    });
    sim->addAction(QStringLiteral("Single step (while paused)"), QKeySequence(QStringLiteral("Ctrl+.")), this, [this] {
        device::PlaybackControl* p = m_link != nullptr ? m_link->playback() : nullptr;
        if (p != nullptr && p->canStep() && p->isPaused()) {
            p->step(1);
        }
    });
    for (double f : {0.25, 0.5, 1.0, 2.0, 4.0}) {
        sim->addAction(QStringLiteral("Speed %1x").arg(f), this, [this, f] {
            if (device::PlaybackControl* p = m_link != nullptr ? m_link->playback() : nullptr) {
                p->setSpeed(f);
            }
        });
    }

    QMenu* help = menuBar()->addMenu(QStringLiteral("&Help"));
    help->addAction(QStringLiteral("Keyboard shortcuts"), QKeySequence::HelpContents, this, [this] {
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

void MainWindow::buildStatusBar() {
    auto add = [this](const QString& key, const QString& tip) {
        auto* l = new QLabel(this);
        l->setObjectName(QStringLiteral("status_%1").arg(key));
        l->setToolTip(tip);
        l->setContentsMargins(6, 0, 6, 0);
        statusBar()->addPermanentWidget(l);
        m_statusLabels.push_back({key, l});
        return l;
    };
    add(QStringLiteral("fps"), QStringLiteral("Telemetry frames per second"));
    add(QStringLiteral("bad"), QStringLiteral("Frames with a bad CRC, length or encoding"));
    add(QStringLiteral("lost"), QStringLiteral("Frames missing by sequence gap"));
    add(QStringLiteral("fwdrop"), QStringLiteral("Frames the firmware dropped for lack of buffer"));
    add(QStringLiteral("qp"), QStringLiteral("QP iterations per tick over the last second: mean / max"));
    add(QStringLiteral("loop"), QStringLiteral("Control-step duration: last / maximum"));
    add(QStringLiteral("rtt"), QStringLiteral("Heartbeat round-trip time: last / maximum"));
    add(QStringLiteral("history"), QStringLiteral("Samples held for the plots (12 min at 1 kHz)"));
    onStatsTick();
}

QLabel* MainWindow::statusLabel(const QString& key) const {
    for (const auto& p : m_statusLabels) {
        if (p.first == key) {
            return p.second;
        }
    }
    return nullptr;
}

// ------------------------------------------------------------------------------------------
// Links
// ------------------------------------------------------------------------------------------

void MainWindow::startDemo() {
    device::SimulatedLinkOptions o;
    o.speed = m_options.speed;
    setLink(new device::SimulatedLink(o));
}

void MainWindow::connectPort(const QString& path) {
    const QString p = path.trimmed();
    if (p.isEmpty()) {
        log(QStringLiteral("no port given"), true);
        return;
    }
    // A discovered port reconnects by USB identity; any other path as is.
    for (const device::PortInfo& info : device::discoverPorts()) {
        if (info.path == p || QFileInfo(info.path).fileName() == p) {
            setLink(new device::SerialLink(info));
            m_portCombo->setEditText(info.path);
            return;
        }
    }
    setLink(new device::SerialLink(p));
    m_portCombo->setEditText(p);
}

bool MainWindow::openReplay(const QString& path) {
    auto* r = new device::ReplayLink(path);
    QString error;
    if (!r->load(&error)) {
        delete r;
        log(QStringLiteral("cannot open %1: %2").arg(path, error), true);
        if (isVisible() && qEnvironmentVariableIsEmpty("RWP_NO_DIALOGS")) {
            QMessageBox::warning(this, QStringLiteral("Cannot open recording"), error);
        }
        return false;
    }
    setLink(r);
    return true;
}

void MainWindow::setLink(device::Link* link) {
    if (m_recorder.isRecording()) {
        (void)stopRecording();
    }
    if (!(m_link == nullptr)) {
        device::Link* old = m_link;
        m_recorder.detach();
        old->disconnect(this);
        old->close();
        old->deleteLater();
    }
    m_link = link;
    m_history.clear();
    m_haveSample = false;
    m_latest = device::Sample{};
    m_faults = 0;
    m_startupDone = false;
    m_plots->setLive(true);
    if (link == nullptr) {
        m_control->setLink(nullptr);
        onLinkState(device::LinkState::Disconnected, QStringLiteral("no link"));
        updateConnectionButtons();
        return;
    }
    link->setParent(this);
    connect(link, &device::Link::stateChanged, this, &MainWindow::onLinkState);
    connect(link, &device::Link::identityChanged, this, &MainWindow::onIdentity);
    connect(link, &device::Link::samplesReady, this, &MainWindow::onSamples);
    connect(link, &device::Link::commandFinished, this, &MainWindow::onCommandFinished);
    connect(link, &device::Link::logMessage, this, [this](int level, const QString& text) {
        log(QStringLiteral("firmware: %1").arg(text), level >= 2);
    });
    m_control->setLink(link);
    m_stack->setCurrentIndex(1);
    m_plots->plot()->setFocus(); // Space, wheel and drag go to the plots by default
    log(QStringLiteral("link: %1").arg(link->description()));
    updateConnectionButtons();
    onIdentity(link->identity());
    link->open();
    onLinkState(link->state(), link->stateReason());
}

void MainWindow::disconnectLink() {
    if (!(m_link == nullptr)) {
        if (m_recorder.isRecording()) {
            (void)stopRecording();
        }
        m_link->close();
    }
    updateConnectionButtons();
}

void MainWindow::refreshPorts() {
    const QString current = m_portCombo->currentText();
    m_portCombo->clear();
    m_welcomePorts->clear();
    const QVector<device::PortInfo> ports = device::discoverPorts();
    for (const device::PortInfo& p : ports) {
        const QString label = p.description.isEmpty() ? p.path : QStringLiteral("%1  (%2)").arg(p.path, p.description);
        m_portCombo->addItem(label, p.path);
        auto* item = new QListWidgetItem(p.isTeensy ? QStringLiteral("★ %1").arg(label) : label, m_welcomePorts);
        item->setData(Qt::UserRole, p.path);
        item->setToolTip(p.isTeensy ? QStringLiteral("Teensy (USB VID 0x16C0)") : QString());
    }
    if (ports.isEmpty()) {
        auto* item = new QListWidgetItem(QStringLiteral("no serial ports found (type a PTY path below)"), m_welcomePorts);
        item->setFlags(Qt::NoItemFlags);
    } else {
        m_welcomePorts->setCurrentRow(0);
    }
    if (!current.isEmpty()) {
        m_portCombo->setEditText(current);
    }
}

void MainWindow::updateConnectionButtons() {
    const bool serialOpen = !(m_link == nullptr) && m_link->kind() == device::LinkKind::Serial &&
                            m_link->state() != device::LinkState::Disconnected;
    const bool demoOpen = !(m_link == nullptr) && m_link->kind() == device::LinkKind::Simulated &&
                          m_link->state() != device::LinkState::Disconnected;
    m_connect->setText(serialOpen ? QStringLiteral("Disconnect") : QStringLiteral("Connect"));
    m_demo->setText(demoOpen ? QStringLiteral("Stop demo") : QStringLiteral("Demo"));
    const bool commands = !(m_link == nullptr) && m_link->kind() != device::LinkKind::Replay &&
                          m_link->state() == device::LinkState::Connected;
    m_arm->setEnabled(commands);
    m_disarm->setEnabled(commands);
    m_clear->setEnabled(commands);
    m_stop->setEnabled(true); // always: it also works while connecting (sent when possible)
    m_record->setEnabled(!(m_link == nullptr) || isRecording());
}

void MainWindow::onLinkState(device::LinkState state, const QString& reason) {
    QColor c(0x78, 0x90, 0x9c);
    switch (state) {
    case device::LinkState::Connected:
        c = QColor(0x2e, 0x7d, 0x32);
        break;
    case device::LinkState::Connecting:
    case device::LinkState::Handshaking:
        c = QColor(0xf5, 0x7f, 0x17);
        break;
    case device::LinkState::VersionMismatch:
    case device::LinkState::Lost:
        c = QColor(0xc6, 0x28, 0x28);
        break;
    case device::LinkState::Disconnected:
        break;
    }
    setPill(m_statePill, linkStateText(state), c);
    m_statePill->setToolTip(reason);
    if (state == device::LinkState::VersionMismatch) {
        m_identity->setText(QStringLiteral("  %1 (this program speaks protocol v%2)").arg(reason).arg(protocol::kProtocolVersion));
        m_identity->setStyleSheet(QStringLiteral("color:#b71c1c; font-weight:bold;"));
    } else if (state == device::LinkState::Lost || state == device::LinkState::Disconnected) {
        m_identity->setStyleSheet(QString());
    }
    if (!reason.isEmpty()) {
        log(QStringLiteral("link %1: %2").arg(linkStateText(state).toLower(), reason),
            state == device::LinkState::Lost || state == device::LinkState::VersionMismatch);
    }
    if (state == device::LinkState::Connected && !m_startupDone) {
        m_startupDone = true;
        m_link->refreshParams();
        if (m_options.mode) {
            (void)m_control->requestMode(*m_options.mode);
            m_options.mode.reset();
        }
        if (!m_options.record.isEmpty()) {
            const QString path = m_options.record;
            m_options.record.clear();
            if (!startRecording(path)) {
                QApplication::exit(3);
            }
        }
        if (m_options.quitAfter >= 0.0) {
            const double s = m_options.quitAfter;
            m_options.quitAfter = -1.0;
            QTimer::singleShot(static_cast<int>(s * 1000.0), this, [this] {
                const bool ok = !isRecording() || stopRecording();
                std::fflush(stdout);
                QApplication::exit(ok ? 0 : 4);
            });
        }
        if (!m_options.screenshot.isEmpty()) {
            const QString path = m_options.screenshot;
            m_options.screenshot.clear();
            QTimer::singleShot(static_cast<int>(m_options.screenshotAfter * 1000.0), this, [this, path] {
                refreshNow();
                const bool ok = grab().save(path);
                std::printf("screenshot: %s %s\n", qPrintable(path), ok ? "saved" : "FAILED");
                std::fflush(stdout);
                QApplication::exit(ok ? 0 : 5);
            });
        }
    }
    updateConnectionButtons();
    updateSupervisor();
}

void MainWindow::onIdentity(const device::FirmwareIdentity& id) {
    if ((m_link == nullptr)) {
        return;
    }
    if (m_link->state() == device::LinkState::VersionMismatch) {
        return; // the reason (both versions) stays on show
    }
    m_identity->setStyleSheet(QString());
    m_identity->setText(id.valid ? QStringLiteral("  %1").arg(id.summary())
                                 : QStringLiteral("  %1").arg(m_link->description()));
    m_identity->setToolTip(id.valid ? QStringLiteral("%1\nschema 0x%2, %3 parameters, values hash 0x%4\nvia %5")
                                          .arg(id.summary())
                                          .arg(id.schemaHash, 8, 16, QLatin1Char('0'))
                                          .arg(id.paramCount)
                                          .arg(id.paramHash, 8, 16, QLatin1Char('0'))
                                          .arg(m_link->description())
                                    : m_link->description());
}

void MainWindow::onSamples(const device::SampleBatch& batch) {
    if (batch.isEmpty()) {
        return;
    }
    if (m_history.appendAll(batch)) {
        log(QStringLiteral("the source's clock restarted: plot history cleared"));
    }
    if (m_recorder.isRecording()) {
        m_summary.addAll(batch);
    }
    for (const device::Sample& s : batch) {
        m_secQpIter += s.qpIterations;
        m_secQpMax = std::max(m_secQpMax, static_cast<int>(s.qpIterations));
        m_secLoopMax = std::max(m_secLoopMax, static_cast<int>(s.loopTimeUs));
    }
    m_secSamples += static_cast<std::uint64_t>(batch.size());
    m_latest = batch.back();
    m_haveSample = true;
}

void MainWindow::onCommandFinished(std::uint32_t /*id*/, const device::CommandOutcome& o) {
    if (o.command == device::Command::Arm || o.command == device::Command::Disarm ||
        o.command == device::Command::ClearFault) {
        if (!o.timedOut) {
            m_supervisor = o.state;
            m_faults = o.faults;
        }
        log(QStringLiteral("%1: %2").arg(QString::fromLatin1(device::toString(o.command)),
                                         o.ok() ? QStringLiteral("ok") : o.message),
            !o.ok());
        updateSupervisor();
    }
}

void MainWindow::onParamInForce(protocol::ParamId id, float value) {
    if (id == protocol::ParamId::AlphaMax || id == protocol::ParamId::UMax) {
        m_plots->setLimits(static_cast<double>(m_control->valueInForce(protocol::ParamId::AlphaMax)),
                           static_cast<double>(m_control->valueInForce(protocol::ParamId::UMax)),
                           device::kDefaultSupplyVoltage);
    }
    if (id == protocol::ParamId::AlphaMax || id == protocol::ParamId::C2) {
        m_phase->setBarrier(static_cast<double>(m_control->valueInForce(protocol::ParamId::AlphaMax)),
                            static_cast<double>(m_control->valueInForce(protocol::ParamId::C2)));
    }
    Q_UNUSED(value)
}

// ------------------------------------------------------------------------------------------
// Safety commands
// ------------------------------------------------------------------------------------------

void MainWindow::emergencyStop() {
    if ((m_link == nullptr)) {
        return;
    }
    (void)m_link->disarm();
    log(QStringLiteral("STOP: disarm sent"), true);
    setPill(m_supervisorPill, QStringLiteral("STOPPING"), QColor(0xc6, 0x28, 0x28));
}

void MainWindow::arm() {
    if (!(m_link == nullptr)) {
        (void)m_link->arm();
    }
}

void MainWindow::disarm() {
    if (!(m_link == nullptr)) {
        (void)m_link->disarm();
    }
}

void MainWindow::clearFault() {
    if (!(m_link == nullptr)) {
        (void)m_link->clearFault();
    }
}

void MainWindow::updateSupervisor() {
    if ((m_link == nullptr) || !m_haveSample) {
        setPill(m_supervisorPill, (m_link == nullptr) ? QStringLiteral("NO LINK") : QStringLiteral("WAITING"),
                QColor(0x78, 0x90, 0x9c));
        m_faultText->setText(QString());
        return;
    }
    QColor c(0x54, 0x6e, 0x7a);
    if (m_supervisor == protocol::SupervisorState::Armed) {
        c = QColor(0x2e, 0x7d, 0x32);
    } else if (m_supervisor == protocol::SupervisorState::FaultLatched) {
        c = QColor(0xc6, 0x28, 0x28);
    }
    setPill(m_supervisorPill, supervisorShort(m_supervisor), c);
    m_supervisorPill->setToolTip(supervisorText(m_supervisor));
    const QStringList f = faultSentences(m_faults);
    if (f.isEmpty()) {
        m_faultText->setText(QStringLiteral("  %1").arg(supervisorText(m_supervisor)));
        m_faultText->setStyleSheet(QString());
    } else {
        m_faultText->setText(QStringLiteral("  fault: %1").arg(f.join(QStringLiteral("; "))));
        m_faultText->setStyleSheet(QStringLiteral("color:#b71c1c; font-weight:bold;"));
    }
    m_faultText->setToolTip(f.isEmpty() ? QStringLiteral("no fault") : f.join(QLatin1Char('\n')));
    const bool commands = m_link != nullptr && m_link->kind() != device::LinkKind::Replay &&
                          m_link->state() == device::LinkState::Connected;
    m_arm->setEnabled(commands && m_supervisor != protocol::SupervisorState::Armed);
    m_disarm->setEnabled(commands && m_supervisor == protocol::SupervisorState::Armed);
    m_clear->setEnabled(commands && m_faults != 0);
}

// ------------------------------------------------------------------------------------------
// Timers
// ------------------------------------------------------------------------------------------

void MainWindow::refreshNow() {
    if (m_tabs->currentWidget() == m_phase) {
        (void)m_phase->refresh(m_plots->isLive() ? m_history.lastTime() : m_plots->viewEnd(), true);
    } else {
        (void)m_plots->refresh(true);
    }
}

void MainWindow::onPlotTick() {
    const double gap = static_cast<double>(m_tickClock.nsecsElapsed()) * 1e-6;
    m_tickClock.restart();
    m_frames.maxTickGapMs = std::max(m_frames.maxTickGapMs, gap);
    if (m_haveSample) {
        const bool changed = m_latest.supervisor != m_supervisor || m_latest.faults != m_faults;
        m_supervisor = m_latest.supervisor;
        m_faults = m_latest.faults;
        if (changed) {
            updateSupervisor();
        }
        m_control->noteMode(m_latest.mode);
        m_plots->setBarrierMode(m_latest.mode);
    }
    if (m_stack->currentIndex() != 1) {
        return;
    }
    bool drawn = false;
    double ms = 0.0;
    if (m_tabs->currentWidget() == m_phase) {
        drawn = m_phase->refresh(m_plots->isLive() ? m_history.lastTime() : m_plots->viewEnd());
        ms = m_phase->lastReplotMs();
    } else {
        drawn = m_plots->refresh();
        ms = m_plots->lastReplotMs();
    }
    if (drawn) {
        ++m_frames.frames;
        if (m_frames.replotMs.size() < 100000) {
            m_frames.replotMs.push_back(ms);
        }
    }
}

void MainWindow::onStatsTick() {
    auto set = [this](const QString& key, const QString& text) {
        if (QLabel* l = statusLabel(key)) {
            l->setText(text);
        }
    };
    updateRecordInfo();
    if ((m_link == nullptr)) {
        set(QStringLiteral("fps"), QStringLiteral("— frames/s"));
        for (const char* k : {"bad", "lost", "fwdrop", "qp", "loop", "rtt"}) {
            set(QString::fromLatin1(k), QString());
        }
        set(QStringLiteral("history"), QString());
        return;
    }
    const device::LinkStats s = m_link->stats();
    set(QStringLiteral("fps"), QStringLiteral("%1 frames/s").arg(s.framesPerSecond, 0, 'f', 0));
    set(QStringLiteral("bad"), QStringLiteral("bad %1").arg(s.badFrames));
    set(QStringLiteral("lost"), QStringLiteral("lost %1").arg(s.lostBySeqGap));
    set(QStringLiteral("fwdrop"), QStringLiteral("fw drops %1").arg(s.firmwareTxDropped));
    const double qpMean = m_secSamples > 0 ? static_cast<double>(m_secQpIter) / static_cast<double>(m_secSamples) : 0.0;
    set(QStringLiteral("qp"), QStringLiteral("QP it %1 / %2").arg(qpMean, 0, 'f', 1).arg(m_secQpMax));
    const double loop = s.loopTimeUs > 0.0 ? s.loopTimeUs : static_cast<double>(m_latest.loopTimeUs);
    const double loopMax = std::max(s.loopTimeMaxUs, static_cast<double>(m_latest.loopTimeMaxUs));
    set(QStringLiteral("loop"), QStringLiteral("loop %1 / %2 µs").arg(loop, 0, 'f', 0).arg(loopMax, 0, 'f', 0));
    set(QStringLiteral("rtt"), s.rttMs >= 0.0 ? QStringLiteral("RTT %1 / %2 ms").arg(s.rttMs, 0, 'f', 1).arg(s.rttMaxMs, 0, 'f', 1)
                                              : QStringLiteral("RTT —"));
    set(QStringLiteral("history"), QStringLiteral("history %1 s").arg(m_history.lastTime() - m_history.firstTime(), 0, 'f', 0));
    m_secSamples = 0;
    m_secQpIter = 0;
    m_secQpMax = 0;
    m_secLoopMax = 0;
}

// ------------------------------------------------------------------------------------------
// Recording and export
// ------------------------------------------------------------------------------------------

bool MainWindow::isRecording() const { return m_recorder.isRecording(); }

void MainWindow::setRecordingFolder(const QString& dir) { m_recordFolder = dir; }

QString MainWindow::automaticRecordingPath() const {
    const protocol::ControlMode mode = m_haveSample ? m_latest.mode : m_control->modeInForce();
    QString base = QStringLiteral("rwp-%1-%2")
                       .arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss")), modeSlug(mode));
    QString path = QDir(m_recordFolder).filePath(base + QStringLiteral(".csv"));
    for (int i = 2; QFileInfo::exists(path) || QFileInfo::exists(path + QStringLiteral(".part")); ++i) {
        path = QDir(m_recordFolder).filePath(QStringLiteral("%1-%2.csv").arg(base).arg(i));
    }
    return path;
}

bool MainWindow::startRecording(const QString& requested) {
    if ((m_link == nullptr)) {
        log(QStringLiteral("nothing to record: not connected"), true);
        return false;
    }
    if (isRecording()) {
        return true;
    }
    QString path = requested;
    if (path.isEmpty()) {
        if (!QDir().mkpath(m_recordFolder)) {
            log(QStringLiteral("cannot create the recording folder %1").arg(m_recordFolder), true);
            return false;
        }
        path = automaticRecordingPath();
    } else {
        const QString dir = QFileInfo(path).absolutePath();
        (void)QDir().mkpath(dir);
    }
    device::RecordingMetadata md = device::RecordingMetadata::fromLink(*m_link);
    md.appVersion = QStringLiteral("rwpbench %1").arg(QStringLiteral(RWP_APP_VERSION));
    m_recorder.attach(m_link);
    QString error;
    if (!m_recorder.start(path, md, &error)) {
        m_recorder.detach();
        log(QStringLiteral("recording not started: %1").arg(error), true);
        return false;
    }
    m_summary.reset();
    {
        const QSignalBlocker b(m_record);
        m_record->setChecked(true);
    }
    m_record->setText(QStringLiteral("■ Stop"));
    log(QStringLiteral("recording to %1").arg(path));
    std::printf("recording: %s\n", qPrintable(path));
    std::fflush(stdout);
    updateRecordInfo();
    return true;
}

bool MainWindow::stopRecording() {
    if (!isRecording()) {
        return true;
    }
    const QString path = m_recorder.path();
    QString error;
    const bool ok = m_recorder.stop(&error);
    m_recorder.detach();
    {
        const QSignalBlocker b(m_record);
        m_record->setChecked(false);
    }
    m_record->setText(QStringLiteral("● Record"));
    m_lastSummary = m_summary;
    m_lastRecordingPath = path;
    const QString summary = m_lastSummary.text(angleFactor(m_unit), angleName(m_unit));
    if (!ok) {
        log(QStringLiteral("recording %1 failed: %2").arg(path, error), true);
    } else {
        log(QStringLiteral("recorded %1 (%2 samples, %3)\n%4")
                .arg(path)
                .arg(m_recorder.samplesWritten())
                .arg(humanBytes(QFileInfo(path).size() > 0 ? static_cast<std::uint64_t>(QFileInfo(path).size()) : 0))
                .arg(summary));
    }
    std::printf("recorded: %s (%llu samples)\nrun summary:\n%s\n", qPrintable(path),
                static_cast<unsigned long long>(m_recorder.samplesWritten()), qPrintable(summary));
    std::fflush(stdout);
    m_recordInfo->setText(QStringLiteral(" last: %1 ").arg(QFileInfo(path).fileName()));
    emit recordingFinished(path);
    if (ok && isVisible() && m_options.quitAfter < 0.0 && m_options.record.isEmpty() && qEnvironmentVariableIsEmpty("RWP_NO_DIALOGS")) {
        showRunSummary();
    }
    return ok;
}

void MainWindow::showRunSummary() {
    auto* box = new QMessageBox(QMessageBox::Information, QStringLiteral("Run summary"),
                                QStringLiteral("%1").arg(QFileInfo(m_lastRecordingPath).fileName()),
                                QMessageBox::Ok, this);
    box->setObjectName(QStringLiteral("runSummary"));
    box->setInformativeText(m_lastSummary.text(angleFactor(m_unit), angleName(m_unit)));
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->setModal(false);
    box->show();
}

void MainWindow::updateRecordInfo() {
    if (!isRecording()) {
        return;
    }
    const QString name = QFileInfo(m_recorder.path()).fileName();
    m_recordInfo->setText(QStringLiteral(" ● %1  %2  %3 s ")
                              .arg(name, humanBytes(m_recorder.bytesWritten()))
                              .arg(m_summary.duration(), 0, 'f', 0));
    m_recordInfo->setToolTip(QStringLiteral("%1\n%2 samples written, %3 dropped")
                                 .arg(m_recorder.currentFilePath())
                                 .arg(m_recorder.samplesWritten())
                                 .arg(m_recorder.samplesDropped()));
    m_recordInfo->setStyleSheet(QStringLiteral("color:#c62828;"));
}

bool MainWindow::exportCsv(const QString& path, bool visibleOnly, QString* error) {
    auto fail = [&](const QString& e) {
        if (error != nullptr) {
            *error = e;
        }
        return false;
    };
    if (m_history.empty()) {
        return fail(QStringLiteral("nothing to export yet"));
    }
    const double t0 = visibleOnly ? m_plots->viewStart() : m_history.firstTime();
    const double t1 = visibleOnly ? m_plots->viewEnd() : m_history.lastTime();
    std::uint64_t first = 0;
    std::uint64_t end = 0;
    m_history.indexRange(t0, t1, &first, &end);
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
        return fail(QStringLiteral("cannot write %1: %2").arg(path, f.errorString()));
    }
    std::string out;
    out.reserve(1 << 20);
    out += device::kCsvMagic;
    out += '\n';
    auto meta = [&out](const QString& k, const QString& v) {
        out += "# " + k.toStdString() + "=" + v.toStdString() + "\n";
    };
    meta(QStringLiteral("app_version"), QStringLiteral("rwpbench %1").arg(QStringLiteral(RWP_APP_VERSION)));
    meta(QStringLiteral("export"), visibleOnly ? QStringLiteral("visible window") : QStringLiteral("whole session"));
    meta(QStringLiteral("export_t0_s"), QString::number(t0, 'f', 6));
    meta(QStringLiteral("export_t1_s"), QString::number(t1, 'f', 6));
    if (!(m_link == nullptr)) {
        meta(QStringLiteral("firmware"), m_link->identity().summary());
        meta(QStringLiteral("link_kind"), QString::fromLatin1(device::toString(m_link->kind())));
        meta(QStringLiteral("link"), m_link->description());
    }
    meta(QStringLiteral("supply_voltage_V"), QString::number(device::kDefaultSupplyVoltage));
    if (!(m_link == nullptr)) {
        const device::ParamTable t = m_link->paramValues();
        for (std::size_t i = 0; i < protocol::kParamCount; ++i) {
            if (t.known[i]) {
                out += "# param_initial ";
                out += protocol::kParamTable[i].name;
                out += "=" + QString::number(static_cast<double>(t.values[i]), 'g', 9).toStdString() + "\n";
            }
        }
    }
    out += device::kCsvHeader;
    out += '\n';
    for (std::uint64_t i = first; i < end; ++i) {
        device::appendCsvRow(out, m_history.store().at(i), device::kDefaultSupplyVoltage);
        if (out.size() > (1u << 20)) {
            if (f.write(out.data(), static_cast<qint64>(out.size())) != static_cast<qint64>(out.size())) {
                return fail(QStringLiteral("write failed: %1").arg(f.errorString()));
            }
            out.clear();
        }
    }
    if (f.write(out.data(), static_cast<qint64>(out.size())) != static_cast<qint64>(out.size())) {
        return fail(QStringLiteral("write failed: %1").arg(f.errorString()));
    }
    f.close();
    log(QStringLiteral("exported %1 samples (%2 ... %3 s) to %4").arg(end - first).arg(t0, 0, 'f', 3).arg(t1, 0, 'f', 3).arg(path));
    return true;
}

void MainWindow::exportDialog(bool visibleOnly) {
    const QString suggested = QDir(m_exportFolder).filePath(
        QStringLiteral("rwp-export-%1.csv").arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss"))));
    const QString path = QFileDialog::getSaveFileName(
        this, visibleOnly ? QStringLiteral("Export visible window") : QStringLiteral("Export whole session"), suggested,
        QStringLiteral("CSV (*.csv)"));
    if (path.isEmpty()) {
        return;
    }
    m_exportFolder = QFileInfo(path).absolutePath();
    QString error;
    QApplication::setOverrideCursor(Qt::WaitCursor);
    const bool ok = exportCsv(path, visibleOnly, &error);
    QApplication::restoreOverrideCursor();
    if (!ok) {
        QMessageBox::warning(this, QStringLiteral("Export failed"), error);
    }
}

bool MainWindow::savePlots(const QString& path, QString* error) {
    if (m_tabs->currentWidget() == m_phase) {
        const QString ext = QFileInfo(path).suffix().toLower();
        QCustomPlot* p = m_phase->plot();
        const bool ok = ext == QLatin1String("pdf") ? p->savePdf(path) : ext == QLatin1String("png") ? p->savePng(path, 0, 0, 2.0) : false;
        if (!ok && error != nullptr) {
            *error = QStringLiteral("could not write %1 (phase portrait: .png or .pdf)").arg(path);
        }
        return ok;
    }
    return m_plots->save(path, error);
}

void MainWindow::savePlotsDialog() {
    QString filters = QStringLiteral("PNG image (*.png);;PDF document (*.pdf)");
#ifdef RWP_HAVE_QT_SVG
    filters += QStringLiteral(";;SVG drawing (*.svg)");
#endif
    const QString path = QFileDialog::getSaveFileName(
        this, QStringLiteral("Save plot"),
        QDir(m_exportFolder).filePath(QStringLiteral("rwp-plot-%1.png").arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss")))),
        filters);
    if (path.isEmpty()) {
        return;
    }
    m_exportFolder = QFileInfo(path).absolutePath();
    QString error;
    if (!savePlots(path, &error)) {
        QMessageBox::warning(this, QStringLiteral("Save failed"), error);
    } else {
        log(QStringLiteral("saved plot %1").arg(path));
    }
}

void MainWindow::chooseRecordingFolder() {
    const QString dir = QFileDialog::getExistingDirectory(this, QStringLiteral("Recording folder"), m_recordFolder);
    if (!dir.isEmpty()) {
        m_recordFolder = dir;
        log(QStringLiteral("recordings go to %1").arg(dir));
    }
}

// ------------------------------------------------------------------------------------------
// View
// ------------------------------------------------------------------------------------------

void MainWindow::setAngleUnit(AngleUnit u) {
    m_unit = u;
    {
        const QSignalBlocker b(m_unitCombo);
        m_unitCombo->setCurrentIndex(u == AngleUnit::Degree ? 1 : 0);
    }
    m_plots->setAngleUnit(u);
    m_phase->setAngleUnit(u);
    m_control->setAngleUnit(u);
    refreshNow();
}

void MainWindow::setWindowLength(double seconds) {
    m_windowSpin->setValue(seconds);
    m_plots->setWindowLength(seconds);
    m_plots->setLive(true);
}

void MainWindow::showPhasePortrait(bool phase) {
    m_tabs->setCurrentWidget(phase ? static_cast<QWidget*>(m_phase) : static_cast<QWidget*>(m_plots));
}

void MainWindow::log(const QString& text, bool error) {
    const QString line = QStringLiteral("%1  %2").arg(QTime::currentTime().toString(QStringLiteral("HH:mm:ss.zzz")), text);
    m_log->appendPlainText(line);
    statusBar()->showMessage(text.section(QLatin1Char('\n'), 0, 0), error ? 10000 : 4000);
}

// ------------------------------------------------------------------------------------------
// Settings and startup
// ------------------------------------------------------------------------------------------

void MainWindow::loadSettings() {
    QSettings s;
    if (s.contains(QStringLiteral("window/geometry"))) {
        restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray());
    }
    if (s.contains(QStringLiteral("window/state"))) {
        restoreState(s.value(QStringLiteral("window/state")).toByteArray());
    }
    m_recordFolder = s.value(QStringLiteral("folders/recordings"), m_recordFolder).toString();
    m_exportFolder = s.value(QStringLiteral("folders/export"), m_exportFolder).toString();
    setAngleUnit(s.value(QStringLiteral("view/degrees"), false).toBool() ? AngleUnit::Degree : AngleUnit::Radian);
    m_windowSpin->setValue(s.value(QStringLiteral("view/window_s"), 10.0).toDouble());
    m_tabs->setCurrentIndex(s.value(QStringLiteral("view/tab"), 0).toInt());
    m_control->restoreDesignWeights(s);
    refreshPorts();
    const QString last = s.value(QStringLiteral("link/last_port")).toString();
    if (!last.isEmpty()) {
        m_portCombo->setEditText(last);
    }
}

void MainWindow::saveSettings() {
    QSettings s;
    s.setValue(QStringLiteral("window/geometry"), saveGeometry());
    s.setValue(QStringLiteral("window/state"), saveState());
    s.setValue(QStringLiteral("folders/recordings"), m_recordFolder);
    s.setValue(QStringLiteral("folders/export"), m_exportFolder);
    s.setValue(QStringLiteral("view/degrees"), m_unit == AngleUnit::Degree);
    s.setValue(QStringLiteral("view/window_s"), m_windowSpin->value());
    s.setValue(QStringLiteral("view/tab"), m_tabs->currentIndex());
    if (!(m_link == nullptr) && m_link->kind() == device::LinkKind::Serial) {
        s.setValue(QStringLiteral("link/last_port"), m_link->description());
    } else if (!m_portCombo->currentText().isEmpty()) {
        s.setValue(QStringLiteral("link/last_port"), m_portCombo->currentText());
    }
    if (!(m_link == nullptr) && m_link->kind() != device::LinkKind::Replay) {
        m_control->saveSettings(s);
    }
}

void MainWindow::applyStartupOptions() {
    if (m_options.noSettings) {
        refreshPorts();
    }
    if (m_options.size.isValid()) {
        resize(m_options.size);
    }
    if (m_options.degrees) {
        setAngleUnit(*m_options.degrees ? AngleUnit::Degree : AngleUnit::Radian);
    }
    if (m_options.windowSeconds > 0.0) {
        m_windowSpin->setValue(m_options.windowSeconds);
    }
    m_plots->setWindowLength(m_windowSpin->value());
    if (!m_options.tab.isEmpty()) {
        showPhasePortrait(m_options.tab == QLatin1String("phase"));
    }
    if (m_options.demo) {
        startDemo();
    } else if (!m_options.port.isEmpty()) {
        connectPort(m_options.port);
    } else if (!m_options.replay.isEmpty()) {
        if (!openReplay(m_options.replay)) {
            QTimer::singleShot(0, this, [] { QApplication::exit(2); });
        }
    } else {
        m_stack->setCurrentIndex(0);
    }
    if (m_options.quitAfter >= 0.0 || !m_options.screenshot.isEmpty()) {
        // a scripted run that never connects must not hang
        const double limit = std::max(m_options.quitAfter, m_options.screenshotAfter) + 20.0;
        QTimer::singleShot(static_cast<int>(limit * 1000.0), this, [this] {
            if (!m_startupDone) {
                std::fprintf(stderr, "rwpbench: never connected: %s\n",
                             (m_link == nullptr) ? "no link" : qPrintable(m_link->stateReason()));
                QApplication::exit(6);
            }
        });
    }
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
    if (event->type() == QEvent::KeyPress || event->type() == QEvent::ShortcutOverride) {
        auto* k = static_cast<QKeyEvent*>(event);
        auto* w = qobject_cast<QWidget*>(watched);
        // only for this window and its docks (a dialog keeps Esc = cancel)
        if (k->key() == Qt::Key_Escape && k->modifiers() == Qt::NoModifier && w != nullptr &&
            (w == this || isAncestorOf(w)) && QApplication::activeModalWidget() == nullptr) {
            if (event->type() == QEvent::KeyPress && !k->isAutoRepeat()) {
                emergencyStop();
            }
            event->accept();
            return event->type() == QEvent::KeyPress;
        }
    }
    return QMainWindow::eventFilter(watched, event);
}

void MainWindow::closeEvent(QCloseEvent* e) {
    if (isRecording()) {
        (void)stopRecording();
    }
    if (!m_options.noSettings) {
        saveSettings();
    }
    e->accept();
}

} // namespace rwp::ui
