#include "ui/safety_bar.hpp"

#include "ui/pill.hpp"
#include "ui/plain_words.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QToolButton>

namespace rwp::ui {

SafetyBar::SafetyBar(QWidget* parent) : QToolBar(tr("Safety"), parent) {
    setObjectName(QStringLiteral("safetyBar"));
    setMovable(false);
    m_stop = new QPushButton(tr("STOP"), this);
    m_stop->setObjectName(QStringLiteral("stopButton"));
    m_stop->setToolTip(tr("Disarm now: motor output 0 (Esc)"));
    m_stop->setFocusPolicy(Qt::NoFocus);
    addWidget(m_stop);
    connect(m_stop, &QPushButton::clicked, this, &SafetyBar::stopClicked);
    m_arm = new QPushButton(tr("Arm"), this);
    m_arm->setObjectName(QStringLiteral("armButton"));
    m_arm->setToolTip(tr("Let the controller drive the motor (Ctrl+Shift+A)"));
    m_disarm = new QPushButton(tr("Disarm"), this);
    m_disarm->setObjectName(QStringLiteral("disarmButton"));
    m_disarm->setToolTip(tr("Motor output 0 (Esc also disarms)"));
    m_clear = new QPushButton(tr("Clear fault"), this);
    m_clear->setObjectName(QStringLiteral("clearFaultButton"));
    m_clear->setToolTip(tr("Clear latched faults once their cause is gone (Ctrl+Shift+C)"));
    for (QPushButton* b : {m_arm, m_disarm, m_clear}) {
        addWidget(b);
    }
    connect(m_arm, &QPushButton::clicked, this, &SafetyBar::armClicked);
    connect(m_disarm, &QPushButton::clicked, this, &SafetyBar::disarmClicked);
    connect(m_clear, &QPushButton::clicked, this, &SafetyBar::clearFaultClicked);
    addSeparator();
    m_supervisorPill = new QLabel(this);
    m_supervisorPill->setObjectName(QStringLiteral("supervisorState"));
    addWidget(m_supervisorPill);
    m_faultText = new QLabel(QStringLiteral("  "), this);
    m_faultText->setObjectName(QStringLiteral("faultText"));
    m_faultText->setMinimumWidth(120);
    m_faultText->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
    addWidget(m_faultText);
    // view controls on the right
    m_live = new QToolButton(this);
    m_live->setObjectName(QStringLiteral("liveButton"));
    m_live->setText(tr("Live"));
    m_live->setCheckable(true);
    m_live->setChecked(true);
    m_live->setToolTip(tr("Scroll with the newest sample; off = frozen view (Space). Data keeps coming in."));
    addWidget(m_live);
    connect(m_live, &QToolButton::toggled, this, &SafetyBar::liveToggled);
    addWidget(new QLabel(tr(" window "), this));
    m_windowSpin = new QDoubleSpinBox(this);
    m_windowSpin->setObjectName(QStringLiteral("windowSpin"));
    m_windowSpin->setRange(1.0, 720.0);
    m_windowSpin->setDecimals(0);
    m_windowSpin->setSuffix(QStringLiteral(" s"));
    m_windowSpin->setValue(10.0);
    m_windowSpin->setToolTip(tr("Length of the scrolling window (the history keeps 12 min)"));
    addWidget(m_windowSpin);
    connect(m_windowSpin, &QDoubleSpinBox::valueChanged, this, &SafetyBar::windowLengthChanged);
    addWidget(new QLabel(tr(" units "), this));
    m_unitCombo = new QComboBox(this);
    m_unitCombo->setObjectName(QStringLiteral("unitCombo"));
    m_unitCombo->addItem(QStringLiteral("rad"));
    m_unitCombo->addItem(QStringLiteral("deg"));
    m_unitCombo->setToolTip(tr("Angle unit everywhere (Ctrl+U)"));
    addWidget(m_unitCombo);
    connect(m_unitCombo, &QComboBox::currentIndexChanged, this,
            [this](int i) { emit angleUnitChosen(i == 1 ? AngleUnit::Degree : AngleUnit::Radian); });
    showNoTelemetry(false, false);
}

void SafetyBar::showNoTelemetry(bool haveLink, bool commands) {
    setPill(m_supervisorPill, haveLink ? tr("WAITING") : tr("NO LINK"), PillKind::Idle);
    m_supervisorPill->setToolTip(haveLink ? tr("Connected; no telemetry has arrived yet")
                                          : tr("Not connected to a controller or the demo"));
    m_faultText->setText(QString());
    m_arm->setEnabled(commands);
    m_disarm->setEnabled(commands);
    m_clear->setEnabled(commands);
    m_stop->setEnabled(true); // always: it also works while connecting (sent when possible)
}

void SafetyBar::showSupervisor(protocol::SupervisorState state, std::uint32_t faults, bool commands,
                               const FaultLimits& limits) {
    PillKind kind = PillKind::Idle;
    if (state == protocol::SupervisorState::Armed) {
        kind = PillKind::Good;
    } else if (state == protocol::SupervisorState::FaultLatched) {
        kind = PillKind::Bad;
    }
    setPill(m_supervisorPill, supervisorShort(state), kind);
    m_supervisorPill->setToolTip(supervisorText(state));
    const QStringList f = faultSentences(faults, limits);
    if (f.isEmpty() && !m_notice.isEmpty() && state == protocol::SupervisorState::Armed) {
        m_faultText->setText(QStringLiteral("  %1: \u26A0 %2").arg(supervisorText(state), m_notice));
        m_faultText->setStyleSheet(QStringLiteral("color:#6a1b9a; font-weight:bold;")); // the filter's purple
    } else if (f.isEmpty()) {
        m_faultText->setText(QStringLiteral("  %1").arg(supervisorText(state)));
        m_faultText->setStyleSheet(QString());
    } else {
        m_faultText->setText(tr("  \u26A0 fault: %1").arg(f.join(QStringLiteral("; "))));
        m_faultText->setStyleSheet(QStringLiteral("color:#b03c00; font-weight:bold;"));
    }
    m_faultText->setToolTip(f.isEmpty() ? tr("no fault") : f.join(QLatin1Char('\n')));
    m_arm->setEnabled(commands && state != protocol::SupervisorState::Armed);
    m_disarm->setEnabled(commands && state == protocol::SupervisorState::Armed);
    m_clear->setEnabled(commands && faults != 0);
    m_stop->setEnabled(true);
}

void SafetyBar::showLinkLost(double linkTimeout) {
    setPill(m_supervisorPill, tr("LINK LOST"), PillKind::Bad);
    // short enough for 1280x720; the tooltip has the number
    const QString t = tr("link lost: the board stops the motor by itself after link_timeout; state unknown");
    const QString tip = tr("%1\nlink_timeout in force: %2 s").arg(t).arg(linkTimeout, 0, 'g', 3);
    m_supervisorPill->setToolTip(tip);
    m_faultText->setText(QStringLiteral("  %1").arg(t));
    m_faultText->setToolTip(tip);
    m_faultText->setStyleSheet(QStringLiteral("color:#b03c00; font-weight:bold;"));
    m_arm->setEnabled(false);
    m_disarm->setEnabled(false);
    m_clear->setEnabled(false);
    m_stop->setEnabled(true);
}

void SafetyBar::showReplay() {
    setPill(m_supervisorPill, tr("REPLAY"), PillKind::Idle);
    const QString t = tr("a recording is shown: no board is connected");
    m_supervisorPill->setToolTip(t);
    m_faultText->setText(QStringLiteral("  %1").arg(t));
    m_faultText->setToolTip(t);
    m_faultText->setStyleSheet(QString());
    m_arm->setEnabled(false);
    m_disarm->setEnabled(false);
    m_clear->setEnabled(false);
    m_stop->setEnabled(false);
}

void SafetyBar::showStopping() { setPill(m_supervisorPill, tr("STOPPING"), PillKind::Bad); }

void SafetyBar::setLive(bool live) {
    const QSignalBlocker b(m_live);
    m_live->setChecked(live);
}

void SafetyBar::setWindowLength(double seconds) { m_windowSpin->setValue(seconds); }

double SafetyBar::windowLength() const { return m_windowSpin->value(); }

void SafetyBar::setAngleUnit(AngleUnit u) {
    const QSignalBlocker b(m_unitCombo);
    m_unitCombo->setCurrentIndex(u == AngleUnit::Degree ? 1 : 0);
}

} // namespace rwp::ui
