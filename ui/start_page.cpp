#include "ui/start_page.hpp"

#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QVBoxLayout>

namespace rwp::ui {

int preferredPort(const QVector<links::PortInfo>& ports) {
    for (int i = 0; i < ports.size(); ++i) {
        if (ports[i].isTeensy) {
            return i;
        }
    }
    for (int i = 0; i < ports.size(); ++i) {
        if (ports[i].path.startsWith(QStringLiteral("/dev/ttyACM"))) {
            return i;
        }
    }
    return -1;
}

StartPage::StartPage(QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("welcomePage"));
    auto* outer = new QVBoxLayout(this);
    outer->addStretch(1);
    auto* box = new QWidget(this);
    box->setMinimumWidth(520);
    box->setMaximumWidth(640);
    auto* v = new QVBoxLayout(box);
    auto* title = new QLabel(
        QStringLiteral("<h2>RWP Bench</h2><p>%1</p><p>%2</p>")
            .arg(tr("Reaction wheel pendulum: LQR kept safe by a control barrier function.").toHtmlEscaped(),
                 tr("Pick a controller to connect to (a Teensy is marked with a star), or start the "
                    "offline demo (the same controller on a simulated pendulum).")
                     .toHtmlEscaped()),
        box);
    title->setWordWrap(true);
    v->addWidget(title);
    m_problem = new QLabel(box);
    m_problem->setObjectName(QStringLiteral("startProblem"));
    m_problem->setWordWrap(true);
    m_problem->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_problem->setStyleSheet(QStringLiteral("QLabel { border: 2px solid #b03c00; padding: 6px; color: #b03c00; }"));
    m_problem->hide();
    v->addWidget(m_problem);
    m_ports = new QListWidget(box);
    m_ports->setObjectName(QStringLiteral("welcomePorts"));
    m_ports->setMinimumHeight(120);
    v->addWidget(m_ports);
    auto* pathRow = new QHBoxLayout;
    m_path = new QLineEdit(box);
    m_path->setObjectName(QStringLiteral("welcomePath"));
    m_path->setToolTip(tr("A serial port or a PTY: rwp-fw-sil and rwp-fw-qemu print theirs as 'serial: /dev/pts/N'"));
    m_path->setPlaceholderText(tr("or type a path: /dev/ttyACM0, /dev/pts/N"));
    pathRow->addWidget(m_path, 1);
    v->addLayout(pathRow);
    auto* buttons = new QHBoxLayout;
    auto* connectB = new QPushButton(tr("Connect"), box);
    connectB->setObjectName(QStringLiteral("welcomeConnect"));
    auto* demoB = new QPushButton(tr("Start offline demo"), box);
    demoB->setObjectName(QStringLiteral("welcomeDemo"));
    demoB->setDefault(true);
    auto* replayB = new QPushButton(tr("Open recording..."), box);
    replayB->setObjectName(QStringLiteral("welcomeReplay"));
    buttons->addWidget(connectB);
    buttons->addStretch(1);
    buttons->addWidget(replayB);
    buttons->addWidget(demoB);
    v->addLayout(buttons);
    outer->addWidget(box, 0, Qt::AlignHCenter);
    outer->addStretch(2);
    auto connectChosen = [this] {
        const QString p = chosenPath();
        if (!p.isEmpty()) {
            emit connectRequested(p);
        }
    };
    connect(connectB, &QPushButton::clicked, this, connectChosen);
    connect(m_path, &QLineEdit::returnPressed, this, connectChosen);
    connect(m_ports, &QListWidget::itemDoubleClicked, this, connectChosen);
    connect(demoB, &QPushButton::clicked, this, &StartPage::demoRequested);
    connect(replayB, &QPushButton::clicked, this, &StartPage::openRecordingRequested);
}

void StartPage::setPorts(const QVector<links::PortInfo>& ports) {
    m_ports->clear();
    for (const links::PortInfo& p : ports) {
        const QString label =
            p.description.isEmpty() ? p.path : QStringLiteral("%1  (%2)").arg(p.path, p.description);
        auto* item = new QListWidgetItem(p.isTeensy ? QStringLiteral("\u2605 %1").arg(label) : label, m_ports);
        item->setData(Qt::UserRole, p.path);
        item->setToolTip(p.isTeensy ? tr("Teensy (USB VID 0x16C0)") : QString());
    }
    if (ports.isEmpty()) {
        auto* item = new QListWidgetItem(tr("no serial ports found (type a PTY path below)"), m_ports);
        item->setFlags(Qt::NoItemFlags);
    }
    m_ports->setCurrentRow(preferredPort(ports)); // -1: nothing chosen
}

QString StartPage::chosenPath() const {
    const QString typed = m_path->text().trimmed();
    if (!typed.isEmpty()) {
        return typed;
    }
    const QListWidgetItem* item = m_ports->currentItem();
    return item != nullptr ? item->data(Qt::UserRole).toString() : QString();
}

void StartPage::showProblem(const QString& text) {
    m_problem->setText(text.isEmpty() ? QString() : tr("\u26A0 %1").arg(text));
    m_problem->setVisible(!text.isEmpty());
}

} // namespace rwp::ui
