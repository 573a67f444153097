#include "ui/connection_bar.hpp"

#include "ui/elided_label.hpp"
#include "ui/pill.hpp"
#include "ui/plain_words.hpp"
#include "ui/start_page.hpp"

#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QToolButton>

namespace rwp::ui {

ConnectionBar::ConnectionBar(QWidget* parent) : QToolBar(tr("Connection"), parent) {
    setObjectName(QStringLiteral("connectionBar"));
    setMovable(false);
    addWidget(new QLabel(tr(" Port "), this));
    m_portCombo = new QComboBox(this);
    m_portCombo->setObjectName(QStringLiteral("portCombo"));
    m_portCombo->setEditable(true);
    m_portCombo->setMinimumWidth(170);
    m_portCombo->setInsertPolicy(QComboBox::NoInsert);
    m_portCombo->lineEdit()->setPlaceholderText(tr("port, e.g. /dev/ttyACM0"));
    m_portCombo->setToolTip(tr("Serial ports (Teensy first); type any path, e.g. a PTY of rwp-fw-sil"));
    addWidget(m_portCombo);
    m_refresh = new QToolButton(this);
    m_refresh->setObjectName(QStringLiteral("refreshPorts"));
    m_refresh->setText(QStringLiteral("\u27F3"));
    m_refresh->setToolTip(tr("Look for serial ports again (F5)"));
    addWidget(m_refresh);
    connect(m_refresh, &QToolButton::clicked, this, &ConnectionBar::refreshClicked);
    m_connect = new QPushButton(tr("Connect"), this);
    m_connect->setObjectName(QStringLiteral("connectButton"));
    m_connect->setToolTip(tr("Connect to the controller on this port"));
    addWidget(m_connect);
    connect(m_connect, &QPushButton::clicked, this, [this] {
        if (m_serialOpen) {
            emit disconnectClicked();
        } else {
            emit connectClicked(portPath());
        }
    });
    m_demo = new QPushButton(tr("Demo"), this);
    m_demo->setObjectName(QStringLiteral("demoButton"));
    m_demo->setToolTip(tr("Offline demo: the simulated plant runs the same controller (Ctrl+D)"));
    addWidget(m_demo);
    connect(m_demo, &QPushButton::clicked, this, [this] {
        if (m_demoOpen) {
            emit stopDemoClicked();
        } else {
            emit demoClicked();
        }
    });
    addSeparator();
    m_statePill = new QLabel(this);
    m_statePill->setObjectName(QStringLiteral("linkState"));
    setPill(m_statePill, linkStateText(links::LinkState::Disconnected), PillKind::Idle);
    addWidget(m_statePill);
    // both labels give way (elided, whole text in the tooltip) rather than push the recording's
    // name off a 1280 px window (issue 23)
    auto* identity = new ElidedLabel(tr("  no firmware"), this);
    identity->setElideMode(Qt::ElideRight);
    m_identity = identity;
    m_identity->setObjectName(QStringLiteral("identity"));
    addWidget(m_identity);
    auto* spacer = new QWidget(this);
    spacer->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
    addWidget(spacer);
    m_record = new QPushButton(this);
    m_record->setObjectName(QStringLiteral("recordButton"));
    m_record->setCheckable(true);
    m_record->setToolTip(tr("Record to an automatic file name in the recording folder (Ctrl+R)"));
    addWidget(m_record);
    connect(m_record, &QPushButton::clicked, this, &ConnectionBar::recordClicked);
    auto* recordInfo = new ElidedLabel(tr(" not recording "), this);
    recordInfo->setObjectName(QStringLiteral("recordInfo"));
    // what is recorded matters more than the firmware's identity: a short line stays whole
    recordInfo->setMinimumKeep(recordInfo->fontMetrics().horizontalAdvance(QLatin1Char('M')) * 26);
    m_recordInfo = recordInfo;
    addWidget(m_recordInfo);
    showRecording(false);
    showConnection(nullptr);
}

void ConnectionBar::setPorts(const QVector<links::PortInfo>& ports) {
    const QString current = m_portCombo->currentText();
    m_portCombo->clear();
    for (const links::PortInfo& p : ports) {
        const QString label =
            p.description.isEmpty() ? p.path : QStringLiteral("%1  (%2)").arg(p.path, p.description);
        m_portCombo->addItem(label, p.path);
    }
    // never offer a plain on-board port (/dev/ttyS0) as if it were the controller
    const int preferred = preferredPort(ports);
    m_portCombo->setCurrentIndex(preferred);
    if (preferred < 0) {
        m_portCombo->setEditText(QString());
    }
    if (!current.isEmpty()) {
        m_portCombo->setEditText(current);
    }
}

QString ConnectionBar::portPath() const {
    const QString chosen = m_portCombo->currentData().toString();
    return chosen.isEmpty() ? m_portCombo->currentText() : chosen;
}

void ConnectionBar::setPortText(const QString& path) { m_portCombo->setEditText(path); }

QString ConnectionBar::portText() const { return m_portCombo->currentText(); }

void ConnectionBar::showLinkState(links::LinkState state, const QString& reason) {
    PillKind kind = PillKind::Idle;
    switch (state) {
    case links::LinkState::Connected:
        kind = PillKind::Good;
        break;
    case links::LinkState::Connecting:
    case links::LinkState::Handshaking:
        kind = PillKind::Busy;
        break;
    case links::LinkState::VersionMismatch:
    case links::LinkState::Lost:
        kind = PillKind::Bad;
        break;
    case links::LinkState::Disconnected:
        break;
    }
    setPill(m_statePill, linkStateText(state), kind);
    m_statePill->setToolTip(reason);
    if (state == links::LinkState::Lost || state == links::LinkState::Disconnected) {
        m_identity->setStyleSheet(QString());
    }
}

void ConnectionBar::showIdentity(const QString& text, const QString& tooltip) {
    m_identity->setStyleSheet(QString());
    m_identity->setText(QStringLiteral("  %1").arg(text));
    m_identity->setToolTip(tooltip);
}

void ConnectionBar::showMismatch(const QString& text) {
    m_identity->setText(QStringLiteral("  %1").arg(text));
    m_identity->setStyleSheet(QStringLiteral("color:#b03c00; font-weight:bold;"));
}

void ConnectionBar::showConnection(const links::Link* link) {
    const bool open = link != nullptr && link->state() != links::LinkState::Disconnected;
    m_serialOpen = open && link->kind() == links::LinkKind::Serial;
    m_demoOpen = open && link->kind() == links::LinkKind::Simulated;
    const bool replayOpen = open && link->kind() == links::LinkKind::Replay;
    m_connect->setText(m_serialOpen ? tr("Disconnect") : tr("Connect"));
    m_demo->setText(m_demoOpen ? tr("Stop demo") : tr("Demo"));
    // While the demo or a recording runs there is no port to pick: say so instead of offering one.
    const bool portUsable = !m_demoOpen && !replayOpen;
    m_portCombo->setEnabled(portUsable);
    m_refresh->setEnabled(portUsable);
    m_connect->setEnabled(portUsable);
    const QString why = m_demoOpen ? tr("Stop the demo to connect to a controller")
                                   : tr("Close the recording to connect to a controller");
    m_connect->setToolTip(portUsable ? tr("Connect to the controller on this port") : why);
    m_portCombo->setToolTip(portUsable ? tr("Serial ports (Teensy first); type any path, e.g. a PTY of rwp-fw-sil")
                                       : why);
    m_record->setEnabled(link != nullptr || m_record->isChecked());
}

void ConnectionBar::showRecording(bool recording) {
    m_record->setChecked(recording);
    m_record->setText(recording ? tr("\u25A0 Stop") : tr("\u25CF Record"));
}

void ConnectionBar::showRecordInfo(const QString& text, const QString& tooltip, bool recording) {
    m_recordInfo->setText(text);
    m_recordInfo->setToolTip(tooltip);
    m_recordInfo->setStyleSheet(recording ? QStringLiteral("color:#b03c00; font-weight:bold;") : QString());
}

} // namespace rwp::ui
