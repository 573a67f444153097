#include "ui/lab_tools.hpp"

#include "ui/ab_cursors.hpp"
#include "ui/compare_window.hpp"
#include "ui/main_window.hpp"
#include "ui/replay_bar.hpp"
#include "ui/signal_plots.hpp"

#include <QAction>
#include <QDockWidget>
#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

namespace rwp::ui {

namespace {
constexpr int kReadoutMs = 200;

/// The menu of the menu bar holding an action with this object name or this shortcut.
QMenu* menuWith(QMenuBar* bar, const QString& objectName, const QKeySequence& shortcut) {
    for (QAction* top : bar->actions()) {
        QMenu* m = top->menu();
        if (m == nullptr) {
            continue;
        }
        for (QAction* a : m->actions()) {
            if ((!objectName.isEmpty() && a->objectName() == objectName) ||
                (!shortcut.isEmpty() && a->shortcut() == shortcut)) {
                return m;
            }
        }
    }
    return nullptr;
}

QAction* actionWith(QMenu* m, const QKeySequence& shortcut) {
    for (QAction* a : m->actions()) {
        if (a->shortcut() == shortcut) {
            return a;
        }
    }
    return nullptr;
}
} // namespace

LabTools::LabTools(MainWindow* window) : QObject(window), m_window(window) {
    setObjectName(QStringLiteral("labTools"));
    // replay transport: its own row under the safety bar, shown only for a seekable link
    m_replay = new ReplayBar(window);
    window->addToolBarBreak();
    window->addToolBar(m_replay);
    m_replay->setVisible(false);
    connect(m_replay, &ReplayBar::aboutToSeek, this, [this](double) {
        // the plots start again at the new position (else a jump back reads as a clock restart)
        m_window->history().clear();
        m_window->signalPlots()->setLive(true);
        m_window->refreshNow();
    });

    // A/B cursors and their readout in the Measurements dock
    m_cursors = new AbCursors(window->signalPlots(), &window->history(), this);
    m_dock = new QDockWidget(tr("Measurements"), window);
    m_dock->setObjectName(QStringLiteral("measurementsDock"));
    m_tabs = new QTabWidget(m_dock);
    m_tabs->setObjectName(QStringLiteral("measurementTabs"));
    auto* cursorPage = new QWidget(m_tabs);
    auto* cl = new QVBoxLayout(cursorPage);
    cl->setContentsMargins(4, 4, 4, 4);
    m_cursorSummary = new QLabel(cursorPage);
    m_cursorSummary->setObjectName(QStringLiteral("cursorSummary"));
    m_cursorSummary->setWordWrap(true);
    cl->addWidget(m_cursorSummary);
    m_cursorTable = new QTableWidget(static_cast<int>(kCursorChannels.size()), 3, cursorPage);
    m_cursorTable->setObjectName(QStringLiteral("cursorTable"));
    m_cursorTable->setHorizontalHeaderLabels({tr("at A"), tr("at B"), tr("B − A")});
    m_cursorTable->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_cursorTable->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    m_cursorTable->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    cl->addWidget(m_cursorTable, 1);
    m_tabs->addTab(cursorPage, tr("A/B cursors"));
    m_dock->setWidget(m_tabs);
    window->addDockWidget(Qt::BottomDockWidgetArea, m_dock);
    m_dock->hide();
    connect(m_cursors, &AbCursors::changed, this, [this] {
        if (m_cursors->isEnabled()) {
            m_dock->show();
            m_tabs->setCurrentIndex(0);
            m_readoutTimer.start();
        } else {
            m_readoutTimer.stop();
        }
        if (m_cursorsAction != nullptr && m_cursorsAction->isChecked() != m_cursors->isEnabled()) {
            m_cursorsAction->setChecked(m_cursors->isEnabled());
        }
        updateReadout();
    });
    m_readoutTimer.setInterval(kReadoutMs);
    connect(&m_readoutTimer, &QTimer::timeout, this, &LabTools::updateReadout);

    connect(window->session(), &Session::linkChanged, this, &LabTools::onLinkChanged);
    hookMenus();
    updateReadout();
}

LabTools::~LabTools() = default;

AngleUnit LabTools::unit() const { return m_window->angleUnit(); }

void LabTools::hookMenus() {
    QMenuBar* bar = m_window->menuBar();
    // File: after "Open recording..." (found by its shortcut, whatever the language)
    if (QMenu* file = menuWith(bar, QString(), QKeySequence(QKeySequence::Open))) {
        QAction* open = actionWith(file, QKeySequence(QKeySequence::Open));
        const QList<QAction*> all = file->actions();
        const int at = static_cast<int>(all.indexOf(open));
        QAction* before = at >= 0 && at + 1 < all.size() ? all[at + 1] : nullptr;
        auto* compare = new QAction(tr("&Compare runs..."), file);
        compare->setObjectName(QStringLiteral("compareAction"));
        compare->setShortcut(QKeySequence(QStringLiteral("Ctrl+Shift+O")));
        compare->setToolTip(tr("Lay recordings, simulated runs and the live session over each other"));
        connect(compare, &QAction::triggered, this, &LabTools::showCompare);
        file->insertAction(before, compare);
    }
    // View: the cursors and the Measurements dock (next to "Legends")
    if (QMenu* view = menuWith(bar, QStringLiteral("legendsAction"), QKeySequence())) {
        m_cursorsAction = view->addAction(tr("A/B &cursors (click: A, Shift+click: B)"));
        m_cursorsAction->setObjectName(QStringLiteral("cursorsAction"));
        m_cursorsAction->setShortcut(QKeySequence(QStringLiteral("Ctrl+K")));
        m_cursorsAction->setCheckable(true);
        connect(m_cursorsAction, &QAction::toggled, m_cursors, &AbCursors::setEnabled);
        view->addAction(m_dock->toggleViewAction());
    }
}

void LabTools::onLinkChanged(device::Link* link) {
    m_replay->setLink(link);
    m_cursors->clear();
}

CompareWindow* LabTools::compareWindow() {
    if (m_compare.isNull()) {
        m_compare = new CompareWindow(m_window->session(), m_window);
        connect(m_compare, &CompareWindow::message, m_window, [this](const QString& text, bool error) {
            if (error) {
                m_window->reportProblem(tr("Compare runs"), text);
            }
        });
    }
    m_compare->setAngleUnit(unit());
    return m_compare;
}

void LabTools::showCompare() {
    CompareWindow* w = compareWindow();
    w->show();
    w->raise();
    w->activateWindow();
}

void LabTools::updateReadout() {
    const AngleUnit u = unit();
    const double fa = angleFactor(u);
    const QString an = angleName(u);
    const bool discrete = m_window->session()->latest().mode == protocol::ControlMode::LqrDiscreteCbf;
    struct Row {
        QString name;
        double scale;
        QString unit;
    };
    const Row rows[kCursorChannels.size()] = {
        {tr("alpha (pendulum)"), fa, an},
        {tr("alpha_ref (reference)"), fa, an},
        {discrete ? tr("B_d (margin)") : tr("h(x) (margin)"), discrete ? fa : 1.0, discrete ? an : QStringLiteral("-")},
        {tr("u (to the motor)"), 1.0, tr("duty")},
        {tr("u_nom (LQR alone)"), 1.0, tr("duty")},
        {tr("theta_dot (wheel)"), fa, an + QStringLiteral("/s")},
        {tr("filter changed u"), 1.0, tr("1 = yes")},
    };
    const CursorReading a = m_cursors->reading(0);
    const CursorReading b = m_cursors->reading(1);
    auto cell = [this](int r, int c, const QString& text) {
        QTableWidgetItem* it = m_cursorTable->item(r, c);
        if (it == nullptr) {
            it = new QTableWidgetItem;
            it->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
            m_cursorTable->setItem(r, c, it);
        }
        it->setText(text);
    };
    for (int r = 0; r < static_cast<int>(kCursorChannels.size()); ++r) {
        const Row& row = rows[r];
        auto* head = m_cursorTable->verticalHeaderItem(r);
        const QString headText = tr("%1 [%2]").arg(row.name, row.unit);
        if (head == nullptr || head->text() != headText) {
            m_cursorTable->setVerticalHeaderItem(r, new QTableWidgetItem(headText));
        }
        const auto k = static_cast<std::size_t>(r);
        cell(r, 0, a.valid ? formatValue(a.values[k] * row.scale) : QStringLiteral("–"));
        cell(r, 1, b.valid ? formatValue(b.values[k] * row.scale) : QStringLiteral("–"));
        cell(r, 2, a.valid && b.valid ? formatValue((b.values[k] - a.values[k]) * row.scale) : QStringLiteral("–"));
    }
    const std::optional<double> ta = m_cursors->cursorTime(0);
    const std::optional<double> tb = m_cursors->cursorTime(1);
    QString text;
    if (!m_cursors->isEnabled()) {
        text = tr("A/B cursors are off: View > A/B cursors (Ctrl+K) turns them on.");
    } else if (!ta && !tb) {
        text = tr("Click a plot to place cursor A, Shift+click to place cursor B; drag a cursor line to move it.");
    } else {
        const QString sa = ta ? tr("A at %1 s").arg(*ta, 0, 'f', 3) : tr("A not set (click)");
        const QString sb = tb ? tr("B at %1 s").arg(*tb, 0, 'f', 3) : tr("B not set (Shift+click)");
        text = tr("%1,  %2").arg(sa, sb);
        if (const std::optional<double> dt = m_cursors->deltaT()) {
            text += tr(",  Δt = B − A = %1 s").arg(*dt, 0, 'f', 3);
        }
        if ((ta && !a.valid) || (tb && !b.valid)) {
            text += tr("  (a cursor outside the data shown reads nothing)");
        }
    }
    m_cursorSummary->setText(text);
}

} // namespace rwp::ui
