#include "ui/main_window.hpp"

#include "core/protocol/version.hpp"
#include "device/links/replay_link.hpp"
#include "device/links/simulated_link.hpp"
#include "ui/connection_bar.hpp"
#include "ui/control_panel.hpp"
#include "ui/elided_label.hpp"
#include "ui/help_browser.hpp"
#include "ui/lab_tools.hpp"
#include "ui/phase_portrait.hpp"
#include "ui/plain_words.hpp"
#include "ui/safety_bar.hpp"
#include "ui/signal_plots.hpp"
#include "ui/start_page.hpp"
#include "ui/status_stats.hpp"

#include <QAbstractSpinBox>
#include <QApplication>
#include <QComboBox>
#include <QScrollBar>
#include <QCloseEvent>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QKeyEvent>
#include <QLabel>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QStackedWidget>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTabWidget>
#include <QTime>
#include <qcustomplot.h>

#include <algorithm>
#include <cmath>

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
constexpr double kMaxFrameRateHz = 60.0; // plot frames: the display's rate, at most 60 Hz
constexpr int kStatsIntervalMs = 1000; // link statistics poll

/// Issue 23: the wheel over the control dock scrolls the dock; only a drop-down or spin box the
/// user clicked into (it has the focus) takes the wheel.
class WheelOnlyWhenFocused final : public QObject {
public:
    WheelOnlyWhenFocused(QScrollArea* scroll, QObject* parent) : QObject(parent), m_scroll(scroll) {}
    bool eventFilter(QObject* o, QEvent* e) override {
        if (e->type() != QEvent::Wheel) {
            return false;
        }
        auto* w = qobject_cast<QWidget*>(o);
        if (w == nullptr || w->hasFocus() ||
            (qobject_cast<QComboBox*>(w) == nullptr && qobject_cast<QAbstractSpinBox*>(w) == nullptr)) {
            return false;
        }
        QCoreApplication::sendEvent(m_scroll->verticalScrollBar(), e);
        return true;
    }

private:
    QScrollArea* m_scroll;
};
} // namespace

MainWindow::MainWindow(const AppOptions& options, QWidget* parent)
    : QMainWindow(parent), m_options(options), m_session(new Session(this)) {
    initResources();
    setObjectName(QStringLiteral("mainWindow"));
    setWindowTitle(QStringLiteral("RWP Bench"));
    setWindowIcon(QIcon(QStringLiteral(":/rwpbench/icons/rwpbench.png")));
    QFile qss(QStringLiteral(":/rwpbench/styles/rwpbench.qss"));
    if (qss.open(QIODevice::ReadOnly)) {
        setStyleSheet(QString::fromUtf8(qss.readAll()));
    }
    m_session->setRecordingFolder(QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation) +
                                  QStringLiteral("/rwp-recordings"));
    m_session->setDemoSpeed(m_options.speed);
    if (m_options.demoAlpha0) {
        m_session->setDemoAlpha0(*m_options.demoAlpha0);
    }
    m_exportFolder = m_session->recordingFolder();
    buildUi();
    buildMenus();
    // the status message is a label that gives way to the figures on the right (elided, whole
    // text in its tooltip and the log) instead of QStatusBar's own, which is cut (issue 23)
    m_statusMessage = new ElidedLabel(QString(), statusBar());
    m_statusMessage->setObjectName(QStringLiteral("statusMessage"));
    m_statusMessage->setElideMode(Qt::ElideRight);
    m_statusMessage->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    statusBar()->addWidget(m_statusMessage, 1);
    m_statusClear.setSingleShot(true);
    connect(&m_statusClear, &QTimer::timeout, this, [this] {
        m_statusMessage->clear();
        m_statusMessage->setToolTip(QString());
    });
    m_stats = new StatusStats(statusBar());
    connectSession();
    new LabTools(this); // the lab workflow hooks itself into the menus and the session
    resize(1280, 720);
    if (!m_options.noSettings) {
        loadSettings();
    }
    // One frame per refresh of the display (at most 60 Hz), on deadlines 1/rate apart (a
    // single-shot timer set to the next deadline each frame: 16 and 17 ms intervals average to
    // 60 Hz); a frame draws only if the samples or the view changed (SignalPlots::refresh).
    if (const QScreen* screen = QGuiApplication::primaryScreen(); screen != nullptr && screen->refreshRate() >= 30.0) {
        m_frameRateHz = std::min(kMaxFrameRateHz, screen->refreshRate());
    }
    m_plotTimer.setTimerType(Qt::PreciseTimer);
    m_plotTimer.setSingleShot(true);
    connect(&m_plotTimer, &QTimer::timeout, this, &MainWindow::onPlotTick);
    m_tickClock.start();
    m_frameClock.start();
    m_nextFrameMs = 1000.0 / m_frameRateHz;
    m_plotTimer.start(static_cast<int>(std::ceil(m_nextFrameMs)));
    m_statsTimer.setInterval(kStatsIntervalMs);
    connect(&m_statsTimer, &QTimer::timeout, this, &MainWindow::onStatsTick);
    m_statsTimer.start();
    applyStartupOptions();
}

MainWindow::~MainWindow() {
    // Close the link while every widget still exists: closing drains the link's last answers,
    // which the control panel still reports.
    m_session->disconnect(this);
    m_control->setLink(nullptr);
    if (m_session->isRecording()) {
        (void)m_session->stopRecording();
    }
    delete m_session;
    m_session = nullptr;
}

// ------------------------------------------------------------------------------------------
// Assembly
// ------------------------------------------------------------------------------------------

void MainWindow::buildUi() {
    m_connBar = new ConnectionBar(this);
    addToolBar(m_connBar);
    connect(m_connBar, &ConnectionBar::connectClicked, this, &MainWindow::connectPort);
    connect(m_connBar, &ConnectionBar::disconnectClicked, this, &MainWindow::disconnectLink);
    connect(m_connBar, &ConnectionBar::demoClicked, this, &MainWindow::startDemo);
    connect(m_connBar, &ConnectionBar::stopDemoClicked, this, &MainWindow::disconnectLink);
    connect(m_connBar, &ConnectionBar::refreshClicked, this, &MainWindow::refreshPorts);
    connect(m_connBar, &ConnectionBar::recordClicked, this, [this](bool on) {
        if (on) {
            if (!startRecording()) {
                m_connBar->showRecording(false);
            }
        } else {
            (void)stopRecording();
        }
    });
    addToolBarBreak();
    m_safetyBar = new SafetyBar(this);
    addToolBar(m_safetyBar);
    connect(m_safetyBar, &SafetyBar::stopClicked, this, &MainWindow::emergencyStop);
    connect(m_safetyBar, &SafetyBar::armClicked, this, &MainWindow::arm);
    connect(m_safetyBar, &SafetyBar::disarmClicked, this, &MainWindow::disarm);
    connect(m_safetyBar, &SafetyBar::clearFaultClicked, this, &MainWindow::clearFault);

    // Central: start page or the plots.
    m_stack = new QStackedWidget(this);
    m_start = new StartPage(m_stack);
    m_stack->addWidget(m_start);
    connect(m_start, &StartPage::connectRequested, this, &MainWindow::connectPort);
    connect(m_start, &StartPage::demoRequested, this, &MainWindow::startDemo);
    connect(m_start, &StartPage::openRecordingRequested, this, &MainWindow::openRecordingDialog);
    m_tabs = new QTabWidget(m_stack);
    m_tabs->setObjectName(QStringLiteral("viewTabs"));
    m_tabs->setDocumentMode(true);
    m_plots = new SignalPlots(m_tabs);
    m_plots->setHistory(&m_session->history());
    m_phase = new PhasePortrait(m_tabs);
    m_phase->setHistory(&m_session->history());
    m_tabs->addTab(m_plots, tr("Signals"));
    m_tabs->addTab(m_phase, tr("Phase portrait"));
    m_stack->addWidget(m_tabs);
    setCentralWidget(m_stack);
    connect(m_tabs, &QTabWidget::currentChanged, this, [this] { refreshNow(); });

    connect(m_safetyBar, &SafetyBar::liveToggled, this, [this](bool on) { m_plots->setLive(on); });
    connect(m_plots, &SignalPlots::liveChanged, m_safetyBar, &SafetyBar::setLive);
    connect(m_safetyBar, &SafetyBar::windowLengthChanged, this, [this](double v) { m_plots->setWindowLength(v); });
    connect(m_safetyBar, &SafetyBar::angleUnitChosen, this, &MainWindow::setAngleUnit);

    // Control dock (scrolls: every group, the reference editor included, stays reachable).
    auto* dock = new QDockWidget(tr("Control"), this);
    dock->setObjectName(QStringLiteral("controlDock"));
    dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
    auto* scroll = new QScrollArea(dock);
    scroll->setObjectName(QStringLiteral("controlScroll"));
    scroll->setWidgetResizable(true);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    scroll->setFrameShape(QFrame::NoFrame);
    m_control = new ControlPanel(scroll);
    scroll->setWidget(m_control);
    scroll->setMinimumWidth(360);
    auto* wheelGuard = new WheelOnlyWhenFocused(scroll, this);
    for (QWidget* field : m_control->findChildren<QWidget*>()) {
        if (qobject_cast<QComboBox*>(field) != nullptr || qobject_cast<QAbstractSpinBox*>(field) != nullptr) {
            field->setFocusPolicy(Qt::StrongFocus); // a click focuses; the wheel alone does not
            field->installEventFilter(wheelGuard);
        }
    }
    // without a link there are no values to show: say so instead of a wall of "unknown"
    m_dockStack = new QStackedWidget(dock);
    auto* noLink = new QLabel(tr("Connect to a controller or start the offline demo to see and change its "
                                 "mode, parameters and reference here."),
                              m_dockStack);
    noLink->setObjectName(QStringLiteral("controlNoLink"));
    noLink->setWordWrap(true);
    noLink->setAlignment(Qt::AlignCenter);
    noLink->setMargin(24);
    m_dockStack->addWidget(noLink);
    m_dockStack->addWidget(scroll);
    dock->setWidget(m_dockStack);
    addDockWidget(Qt::RightDockWidgetArea, dock);
    resizeDocks({dock}, {420}, Qt::Horizontal);
    connect(m_control, &ControlPanel::message, this, [this](const QString& t, bool e) { log(t, e); });
    connect(m_control, &ControlPanel::paramInForce, this, &MainWindow::onParamInForce);
    connect(m_control, &ControlPanel::helpRequested, this, &MainWindow::showHelp);

    // Log dock (hidden by default; View > Log).
    auto* logDock = new QDockWidget(tr("Log"), this);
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
                       recording::kDefaultSupplyVoltage);
    m_phase->setBarrier(static_cast<double>(protocol::findParam(protocol::ParamId::AlphaMax)->defaultValue),
                        static_cast<double>(protocol::findParam(protocol::ParamId::C2)->defaultValue));
}

void MainWindow::connectSession() {
    connect(m_session, &Session::linkChanged, this, &MainWindow::onLinkChanged);
    connect(m_session, &Session::linkStateChanged, this, &MainWindow::onLinkState);
    connect(m_session, &Session::identityChanged, this, &MainWindow::onIdentity);
    connect(m_session, &Session::commandFinished, this, &MainWindow::onCommandFinished);
    connect(m_session, &Session::message, this, &MainWindow::log);
    connect(m_session, &Session::boardReplaced, this, [this](const QString& why, const QString& ended) {
        // a lasting mark, not only the status bar's 10 s: the recording ended at the loss, and why
        if (!ended.isEmpty()) {
            m_connBar->showRecordInfo(tr(" \u26A0 %1 ended at the link loss ").arg(QFileInfo(ended).fileName()),
                                      tr("%1\nended at the link loss: another board or boot answered after it (%2); "
                                         "nothing of it was appended")
                                          .arg(ended, why),
                                      true);
        }
        updateSupervisor();
    });
    connect(m_session, &Session::recordingStarted, this, [this] {
        m_connBar->showRecording(true);
        updateRecordInfo();
    });
    connect(m_session, &Session::recordingStopped, this,
            [this](const QString& path, bool ok, const QString&) { onRecordingStopped(path, ok); });
    updateConnection();
    updateSupervisor();
}

QPushButton* MainWindow::stopButton() const { return m_safetyBar->stopButton(); }
QLabel* MainWindow::identityLabel() const { return m_connBar->identityLabel(); }
QLabel* MainWindow::linkStateLabel() const { return m_connBar->stateLabel(); }
QLabel* MainWindow::supervisorLabel() const { return m_safetyBar->supervisorLabel(); }
QLabel* MainWindow::faultLabel() const { return m_safetyBar->faultLabel(); }
QLabel* MainWindow::recordLabel() const { return m_connBar->recordLabel(); }
QLabel* MainWindow::statusLabel(const QString& key) const { return m_stats->label(key); }

bool MainWindow::dialogsAllowed() const { return qEnvironmentVariableIsEmpty("RWP_NO_DIALOGS"); }

// ------------------------------------------------------------------------------------------
// Links
// ------------------------------------------------------------------------------------------

void MainWindow::startDemo() { m_session->startDemo(); }

void MainWindow::connectPort(const QString& path) {
    const QString used = m_session->connectPort(path);
    if (!used.isEmpty()) {
        m_connBar->setPortText(used);
    }
}

bool MainWindow::openReplay(const QString& path, QString* error) {
    QString why;
    if (!m_session->openReplay(path, &why)) {
        reportProblem(tr("Cannot open recording"), tr("The recording cannot be opened: %1").arg(why));
        if (error != nullptr) {
            *error = why;
        }
        return false;
    }
    m_start->showProblem(QString());
    return true;
}

void MainWindow::reportProblem(const QString& title, const QString& text) {
    log(text, true);
    m_start->showProblem(text);
    if (isVisible() && dialogsAllowed()) {
        QMessageBox::warning(this, title, text);
    }
}

void MainWindow::setLink(links::Link* link) { m_session->setLink(link); }

void MainWindow::disconnectLink() {
    m_session->disconnectLink();
    updateConnection();
}

void MainWindow::onLinkChanged(links::Link* link) {
    m_startupDone = false;
    m_boardSeen = false;
    m_plots->setReplay(link != nullptr && link->kind() == links::LinkKind::Replay);
    // a recording shorter than the window fills the plots on opening (issue 23, item 6)
    if (const auto* replay = qobject_cast<const links::ReplayLink*>(link)) {
        m_plots->setFitRange(replay->startTime(), replay->endTime());
    } else {
        m_plots->setFitRange(0.0, 0.0);
    }
    m_plots->setLive(true);
    m_control->setLink(link);
    m_dockStack->setCurrentIndex(link != nullptr ? 1 : 0);
    if (link != nullptr) {
        m_stack->setCurrentIndex(1);
        m_plots->plot()->setFocus(); // Space, wheel and drag go to the plots by default
    }
    updateConnection();
}

void MainWindow::refreshPorts() {
    const QVector<links::PortInfo> ports = links::discoverPorts();
    m_connBar->setPorts(ports);
    m_start->setPorts(ports);
}

void MainWindow::updateConnection() {
    m_connBar->showConnection(m_session->link());
    updateSupervisor();
}

void MainWindow::onLinkState(links::LinkState state, const QString& reason) {
    if (state == links::LinkState::Connected) {
        m_boardSeen = true;
    }
    m_connBar->showLinkState(state, reason);
    if (state == links::LinkState::VersionMismatch) {
        m_connBar->showMismatch(
            tr("%1 (this program speaks protocol v%2)").arg(reason).arg(protocol::kProtocolVersion));
    }
    if (!reason.isEmpty()) {
        log(tr("link %1: %2").arg(linkStateText(state).toLower(), reason),
            state == links::LinkState::Lost || state == links::LinkState::VersionMismatch);
    }
    links::Link* link = m_session->link();
    if (state == links::LinkState::Connected && !m_startupDone && link != nullptr) {
        m_startupDone = true;
        link->refreshParams();
        if (m_options.mode) {
            (void)m_control->requestMode(*m_options.mode);
            m_options.mode.reset();
        }
    }
    updateConnection();
}

void MainWindow::onIdentity(const links::FirmwareIdentity& id) {
    const links::Link* link = m_session->link();
    if (link == nullptr || link->state() == links::LinkState::VersionMismatch) {
        return; // the reason (both versions) stays on show
    }
    if (!id.valid) {
        m_connBar->showIdentity(link->description(), link->description());
        return;
    }
    // id.summary() is the recordings' stable English; the window says it in its language.
    const QString who = tr("%1 %2 (%3), protocol v%4")
                            .arg(id.name, id.versionString(), id.targetName())
                            .arg(id.protocolVersion);
    const QString text = id.bootParams ? tr("%1; %2").arg(who, id.bootParamsText()) : who;
    m_connBar->showIdentity(text, tr("%1\nschema 0x%2, %3 parameters, values hash 0x%4\nvia %5")
                                      .arg(text)
                                              .arg(id.schemaHash, 8, 16, QLatin1Char('0'))
                                              .arg(id.paramCount)
                                              .arg(id.paramHash, 8, 16, QLatin1Char('0'))
                                              .arg(link->description()));
}

void MainWindow::onCommandFinished(std::uint32_t /*id*/, const links::CommandOutcome& o) {
    if (o.command == links::Command::Arm || o.command == links::Command::Disarm ||
        o.command == links::Command::ClearFault) {
        log(QStringLiteral("%1: %2").arg(QString::fromLatin1(links::toString(o.command)),
                                         o.ok() ? tr("ok") : o.message),
            !o.ok());
        updateSupervisor();
    }
}

void MainWindow::onParamInForce(protocol::ParamId id, float /*value*/) {
    if (id == protocol::ParamId::AlphaMax || id == protocol::ParamId::UMax) {
        m_plots->setLimits(static_cast<double>(m_control->valueInForce(protocol::ParamId::AlphaMax)),
                           static_cast<double>(m_control->valueInForce(protocol::ParamId::UMax)),
                           recording::kDefaultSupplyVoltage);
    }
    if (id == protocol::ParamId::AlphaMax || id == protocol::ParamId::C2) {
        m_phase->setBarrier(static_cast<double>(m_control->valueInForce(protocol::ParamId::AlphaMax)),
                            static_cast<double>(m_control->valueInForce(protocol::ParamId::C2)));
    }
}

// ------------------------------------------------------------------------------------------
// Safety commands
// ------------------------------------------------------------------------------------------

void MainWindow::emergencyStop() {
    links::Link* link = m_session->link();
    if (link == nullptr) {
        return;
    }
    (void)link->disarm();
    log(tr("STOP: disarm sent"), true);
    m_safetyBar->showStopping();
}

void MainWindow::arm() {
    if (links::Link* link = m_session->link()) {
        (void)link->arm();
    }
}

void MainWindow::disarm() {
    if (links::Link* link = m_session->link()) {
        (void)link->disarm();
    }
}

void MainWindow::clearFault() {
    if (links::Link* link = m_session->link()) {
        (void)link->clearFault();
    }
}

void MainWindow::updateSupervisor() {
    const links::Link* link = m_session->link();
    if (link != nullptr && link->kind() == links::LinkKind::Replay) {
        m_safetyBar->showReplay(); // a file holds no board state (issue 23)
        m_control->setBoardIdle(false);
        return;
    }
    if (link != nullptr && link->state() == links::LinkState::Disconnected) {
        m_safetyBar->showNoTelemetry(false, false); // closed: no board state to show
        m_control->setBoardIdle(false);
        return;
    }
    if (link != nullptr && link->state() != links::LinkState::Connected &&
        link->state() != links::LinkState::VersionMismatch && m_boardSeen) {
        // one source of truth: the board's state is what its telemetry says, and there is none
        m_safetyBar->showLinkLost(static_cast<double>(m_control->valueInForce(protocol::ParamId::LinkTimeout)));
        m_control->setBoardIdle(false);
        return;
    }
    if (m_session->link() == nullptr || !m_session->haveSample()) {
        m_safetyBar->showNoTelemetry(m_session->link() != nullptr, m_session->canCommand());
        m_control->setBoardIdle(false);
        return;
    }
    m_control->setBoardIdle(m_session->canCommand() &&
                            m_session->supervisor() != protocol::SupervisorState::Armed);
    FaultLimits limits;
    limits.fallenAlpha = static_cast<double>(m_control->valueInForce(protocol::ParamId::FallenAlpha));
    limits.wheelOverspeed = static_cast<double>(m_control->valueInForce(protocol::ParamId::WheelOverspeed));
    m_safetyBar->showSupervisor(m_session->supervisor(), m_session->faults(), m_session->canCommand(), limits);
}

// ------------------------------------------------------------------------------------------
// Timers
// ------------------------------------------------------------------------------------------

void MainWindow::refreshNow() {
    const PlotHistory& h = m_session->history();
    if (m_tabs->currentWidget() == m_phase) {
        (void)m_phase->refresh(m_plots->isLive() ? h.lastTime() : m_plots->viewEnd(), true);
    } else {
        (void)m_plots->refresh(true);
    }
}

void MainWindow::scheduleFrame() {
    const double now = static_cast<double>(m_frameClock.nsecsElapsed()) * 1e-6;
    const double period = 1000.0 / m_frameRateHz;
    m_nextFrameMs += period;
    if (m_nextFrameMs < now) {
        m_nextFrameMs = now + period; // a frame was missed (busy machine): no burst to catch up
    }
    m_plotTimer.start(static_cast<int>(std::ceil(m_nextFrameMs - now)));
}

void MainWindow::onPlotTick() {
    scheduleFrame();
    const double gap = static_cast<double>(m_tickClock.nsecsElapsed()) * 1e-6;
    m_tickClock.restart();
    m_frames.maxTickGapMs = std::max(m_frames.maxTickGapMs, gap);
    if (m_session->haveSample()) {
        if (m_session->syncSupervisorFromLatest()) {
            updateSupervisor();
        }
        m_control->noteMode(m_session->latest().mode);
        m_control->setBoardIdle(m_session->canCommand() &&
                                m_session->supervisor() != protocol::SupervisorState::Armed);
        m_plots->setBarrierMode(m_session->latest().mode);
        m_phase->setMode(m_session->latest().mode);
    }
    if (m_stack->currentIndex() != 1) {
        return;
    }
    bool drawn = false;
    double ms = 0.0;
    if (m_tabs->currentWidget() == m_phase) {
        drawn = m_phase->refresh(m_plots->isLive() ? m_session->history().lastTime() : m_plots->viewEnd());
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
    updateRecordInfo();
    updateFilterNotice();
    const links::Link* link = m_session->link();
    const SecondAggregates second = m_session->takeSecond();
    if (link == nullptr || link->state() == links::LinkState::Disconnected) {
        m_stats->showNoLink();
        return;
    }
    const PlotHistory& h = m_session->history();
    // the discrete CBF mode runs at Ts, the others at control_period
    const bool discrete = m_session->latest().mode == protocol::ControlMode::LqrDiscreteCbf;
    const std::optional<float> period =
        link->paramValues().value(discrete ? protocol::ParamId::Ts : protocol::ParamId::ControlPeriod);
    m_stats->show(link->stats(), second, m_session->latest(), h.lastTime() - h.firstTime(),
                  static_cast<double>(period.value_or(0.0f)));
}

/// Issue 23, item 13: a filter that changes u nearly all the time while alpha stays off the
/// reference is holding the pendulum away from it; the safety bar says so (1 Hz, last 2 s).
void MainWindow::updateFilterNotice() {
    QString notice;
    const links::Link* link = m_session->link();
    const recording::SampleStore& st = m_session->history().store();
    if (link != nullptr && link->kind() != links::LinkKind::Replay && st.size() > 0) {
        const double until = st.newest().t_s;
        std::uint64_t n = 0;
        std::uint64_t changed = 0;
        double err = 0.0;
        for (std::uint64_t i = st.endIndex(); i > st.firstIndex(); --i) {
            const recording::Sample& s = st.at(i - 1);
            if (s.t_s < until - 2.0) {
                break;
            }
            if (!recording::filterCanAct(s)) {
                n = 0;
                break; // not armed in a CBF mode throughout: nothing to say
            }
            ++n;
            changed += recording::filterChangedU(s) ? 1U : 0U;
            err += static_cast<double>(s.alpha - s.alphaRef);
        }
        if (n > 100 && static_cast<double>(changed) > 0.9 * static_cast<double>(n) &&
            std::fabs(err / static_cast<double>(n)) > 0.01) {
            notice = tr("the safety filter is holding the pendulum away from the reference (it changed u in %1 % of "
                        "the last 2 s; alpha - alpha_ref = %2 %3)")
                         .arg(100.0 * static_cast<double>(changed) / static_cast<double>(n), 0, 'f', 0)
                         .arg(err / static_cast<double>(n) * angleFactor(m_unit), 0, 'f', 3)
                         .arg(angleName(m_unit));
        }
    }
    if (notice != m_filterNotice) {
        m_filterNotice = notice;
        m_safetyBar->setNotice(notice);
        updateSupervisor();
    }
}

// ------------------------------------------------------------------------------------------
// View
// ------------------------------------------------------------------------------------------

void MainWindow::showHelp(const QString& anchor) {
    if (m_help == nullptr) {
        m_help = new HelpBrowser(this);
    }
    m_help->showSection(anchor);
}

void MainWindow::setAngleUnit(AngleUnit u) {
    m_unit = u;
    m_safetyBar->setAngleUnit(u);
    m_plots->setAngleUnit(u);
    m_phase->setAngleUnit(u);
    m_control->setAngleUnit(u);
    refreshNow();
}

void MainWindow::setWindowLength(double seconds) {
    m_safetyBar->setWindowLength(seconds);
    m_plots->setWindowLength(seconds);
    m_plots->setLive(true);
}

void MainWindow::showPhasePortrait(bool phase) {
    m_tabs->setCurrentWidget(phase ? static_cast<QWidget*>(m_phase) : static_cast<QWidget*>(m_plots));
}

void MainWindow::log(const QString& text, bool error) {
    const QString line = QStringLiteral("%1  %2").arg(QTime::currentTime().toString(QStringLiteral("HH:mm:ss.zzz")), text);
    m_log->appendPlainText(line);
    m_statusMessage->setText(text.section(QLatin1Char('\n'), 0, 0));
    m_statusMessage->setToolTip(text.contains(QLatin1Char('\n')) ? text : QString());
    m_statusClear.start(error ? 10000 : 4000);
}

// ------------------------------------------------------------------------------------------
// Settings and start-up
// ------------------------------------------------------------------------------------------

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
        m_safetyBar->setWindowLength(m_options.windowSeconds);
    }
    m_plots->setWindowLength(m_safetyBar->windowLength());
    if (!m_options.tab.isEmpty()) {
        showPhasePortrait(m_options.tab == QLatin1String("phase"));
    }
    if (m_options.demo) {
        startDemo();
    } else if (!m_options.port.isEmpty()) {
        connectPort(m_options.port);
    } else if (!m_options.replay.isEmpty()) {
        QString why;
        if (!openReplay(m_options.replay, &why)) {
            m_startupError = tr("--replay %1: %2").arg(m_options.replay, why);
        }
    } else {
        m_stack->setCurrentIndex(0);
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
