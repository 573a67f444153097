#include "ui/lab_tools.hpp"

#include "ui/ab_cursors.hpp"
#include "ui/compare_window.hpp"
#include "ui/experiment_dialog.hpp"
#include "ui/metrics_table.hpp"
#include "device/recording/recording_metrics.hpp"
#include "device/report/report.hpp"
#include "ui/main_window.hpp"
#include "ui/replay_bar.hpp"
#include "ui/safety_bar.hpp"
#include "ui/signal_plots.hpp"

#include <QAction>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QMessageBox>
#include <QPushButton>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace rwp::ui {

namespace {
constexpr int kReadoutMs = 200;
constexpr int kMetricsMs = 500;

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
        resetMetrics();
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
    m_cursorTable->verticalHeader()->setDefaultSectionSize(m_cursorTable->fontMetrics().height() + 6);
    cl->addWidget(m_cursorTable, 1);
    m_tabs->addTab(cursorPage, tr("A/B cursors"));

    // live pulse metrics
    auto* metricsPage = new QWidget(m_tabs);
    auto* ml = new QVBoxLayout(metricsPage);
    ml->setContentsMargins(4, 4, 4, 4);
    auto* mrow = new QHBoxLayout;
    m_metricsNote = new QLabel(metricsPage);
    m_metricsNote->setObjectName(QStringLiteral("metricsNote"));
    m_metricsNote->setWordWrap(true);
    mrow->addWidget(m_metricsNote, 1);
    auto* exportButton = new QPushButton(tr("Export as CSV..."), metricsPage);
    exportButton->setObjectName(QStringLiteral("metricsExport"));
    connect(exportButton, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(m_window, tr("Export the pulse metrics"),
                                                          m_window->recordingFolder() + QStringLiteral("/metrics.csv"),
                                                          tr("CSV (*.csv)"));
        if (path.isEmpty()) {
            return;
        }
        QString why;
        if (!exportMetrics(path, &why)) {
            m_window->reportProblem(tr("Export the pulse metrics"), why);
        }
    });
    mrow->addWidget(exportButton);
    ml->addLayout(mrow);
    m_metricsTable = new MetricsTable(metricsPage);
    ml->addWidget(m_metricsTable, 1);
    m_tabs->insertTab(0, metricsPage, tr("Pulse metrics"));
    m_tabs->setCurrentIndex(0);
    m_metricsTimer.setInterval(kMetricsMs);
    connect(&m_metricsTimer, &QTimer::timeout, this, [this] {
        if (m_metricsDirty) {
            updateMetrics();
        }
    });
    m_metricsTimer.start();

    m_dock->setWidget(m_tabs);
    window->addDockWidget(Qt::BottomDockWidgetArea, m_dock);
    m_dock->hide();
    connect(m_cursors, &AbCursors::changed, this, [this] {
        if (m_cursors->isEnabled()) {
            m_dock->show();
            m_tabs->setCurrentIndex(m_tabs->indexOf(m_cursorTable->parentWidget()));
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
        auto* report = new QAction(tr("Lab &report from recordings..."), file);
        report->setObjectName(QStringLiteral("reportAction"));
        report->setToolTip(tr("One HTML and one PDF file with the figures, metrics and parameters of the recordings"));
        connect(report, &QAction::triggered, this, &LabTools::reportDialog);
        file->insertAction(before, report);
    }
    // Experiment: a menu of its own, before Help
    QMenu* help = menuWith(bar, QStringLiteral("guideAction"), QKeySequence());
    auto* experiment = new QMenu(tr("E&xperiment"), bar);
    experiment->setObjectName(QStringLiteral("experimentMenu"));
    QAction* run = experiment->addAction(tr("&Run..."));
    run->setObjectName(QStringLiteral("experimentRunAction"));
    run->setShortcut(QKeySequence(QStringLiteral("Ctrl+Shift+X")));
    connect(run, &QAction::triggered, this, [this] {
        ExperimentDialog* d = experimentDialog();
        d->show();
        d->raise();
        d->activateWindow();
    });
    bar->insertMenu(help != nullptr ? help->menuAction() : nullptr, experiment);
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

void LabTools::onLinkChanged(links::Link* link) {
    if (m_link != nullptr) {
        m_link->disconnect(this);
    }
    m_link = link;
    m_replay->setLink(link);
    m_cursors->clear();
    resetMetrics();
    if (link != nullptr) {
        connect(link, &links::Link::samplesReady, this, &LabTools::onSamples);
        connect(link, &links::Link::stateChanged, this, [this](links::LinkState st) {
            if (st == links::LinkState::Disconnected && m_analyzer) {
                m_analyzer->finish(); // the end of a replay (or a closed link) ends the last pulse
                m_metricsDirty = true;
            }
        });
        if (!m_dock->isVisible()) {
            m_dock->show();
            // about a quarter of a tall window (the note, the header and five rows of the
            // table); on a short one (1280x720) only the note, the header and two rows, so the
            // four plots keep their height (the table scrolls, the dock can be dragged taller)
            const int h = m_window->height();
            m_window->resizeDocks({m_dock}, {h < 900 ? std::max(110, h / 7) : std::max(170, h / 4)}, Qt::Vertical);
        }
    }
}

void LabTools::resetMetrics() {
    m_analyzer.reset();
    m_lastMetricsT = -1e300;
    m_metricsDirty = true;
    updateMetrics();
}

void LabTools::onSamples(const recording::SampleBatch& batch) {
    for (const recording::Sample& s : batch) {
        if (s.t_s < m_lastMetricsT) {
            m_analyzer.reset(); // the source's clock restarted: a new run
        }
        if (!m_analyzer) {
            metrics::Options o;
            if (m_link != nullptr) {
                const recording::ParamTable p = m_link->paramValues();
                o.alphaMax = static_cast<double>(p.value(protocol::ParamId::AlphaMax).value_or(static_cast<float>(o.alphaMax)));
                o.saturation = static_cast<double>(p.value(protocol::ParamId::UMax).value_or(static_cast<float>(o.saturation)));
            }
            m_analyzer = std::make_unique<metrics::Analyzer>(o);
        }
        m_analyzer->add(recording::toMetricsSample(s));
        m_lastMetricsT = s.t_s;
    }
    m_metricsDirty = true;
}

void LabTools::updateMetrics() {
    m_metricsDirty = false;
    m_metricsTable->setAngleUnit(unit());
    if (!m_analyzer) {
        m_metricsTable->setReport(metrics::Report{});
        m_metricsNote->setText(tr("Per-pulse metrics appear here as each reference pulse finishes."));
        return;
    }
    metrics::PulseMetrics open;
    if (m_link != nullptr && m_link->state() == links::LinkState::Disconnected && m_analyzer->current(open)) {
        m_analyzer->finish(); // the end of a replay (or a closed link) ends the last pulse
    }
    const bool haveOpen = m_analyzer->current(open);
    const metrics::Report r = m_analyzer->report();
    m_metricsTable->setReport(r, haveOpen ? std::optional<metrics::PulseMetrics>(open) : std::nullopt);
    const double fa = angleFactor(unit());
    m_metricsNote->setText(tr("%1 pulses finished. Settling band ±%2 %3 around the reference; margin against "
                              "alpha_max = %4 %3. A pulse's window lasts until the next pulse starts.")
                               .arg(r.pulses.size())
                               .arg(QString::number(r.options.band * fa, 'g', 3), angleName(unit()),
                                    QString::number(r.options.alphaMax * fa, 'g', 4)));
}

bool LabTools::exportMetrics(const QString& path, QString* error) {
    updateMetrics();
    return m_metricsTable->exportCsv(path, error);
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

ExperimentDialog* LabTools::experimentDialog() {
    if (m_experiment.isNull()) {
        m_experiment = new ExperimentDialog(m_window->session(), m_window);
        connect(m_experiment, &ExperimentDialog::message, m_window, [this](const QString& text, bool error) {
            if (error) {
                m_window->reportProblem(tr("Experiment"), text);
            }
        });
        // STOP and Esc in the main window end the run as well
        connect(m_window->safetyBar(), &SafetyBar::stopClicked, m_experiment, &ExperimentDialog::stop);
    }
    return m_experiment;
}

bool LabTools::writeReportFromFiles(const QStringList& csvFiles, const QString& htmlPath, const QString& student,
                                    QString* message) {
    report::ReportInput in;
    in.studentName = student;
    in.versions.push_back({tr("application"), Session::appVersion()});
    for (const QString& f : csvFiles) {
        report::ReportRun run;
        QString why;
        if (!report::loadReportRun(f, {}, run, &why)) {
            if (message != nullptr) {
                *message = tr("Report not written: %1").arg(why);
            }
            return false;
        }
        in.runs.push_back(std::move(run));
    }
    QString pdf = htmlPath;
    if (pdf.endsWith(QLatin1String(".html"), Qt::CaseInsensitive)) {
        pdf.chop(5);
    }
    pdf += QStringLiteral(".pdf");
    const report::ReportResult r = report::writeReport(in, htmlPath, pdf);
    if (message != nullptr) {
        *message = r.ok() ? tr("Report written: %1 and %2").arg(r.htmlPath, r.pdfPath)
                          : tr("Report not written: %1").arg(r.message);
    }
    return r.ok();
}

void LabTools::reportDialog() {
    const QStringList files = QFileDialog::getOpenFileNames(m_window, tr("Recordings for the lab report"),
                                                            m_window->recordingFolder(), tr("Recordings (*.csv)"));
    if (files.isEmpty()) {
        return;
    }
    bool ok = false;
    const QString student = QInputDialog::getText(m_window, tr("Lab report"), tr("Student or group name:"),
                                                  QLineEdit::Normal, QString(), &ok);
    if (!ok) {
        return;
    }
    const QString html = QFileDialog::getSaveFileName(
        m_window, tr("Save the lab report"), QFileInfo(files.front()).absolutePath() + QStringLiteral("/report.html"),
        tr("HTML (*.html)"));
    if (html.isEmpty()) {
        return;
    }
    QString msg;
    if (writeReportFromFiles(files, html, student, &msg)) {
        QMessageBox::information(m_window, tr("Lab report"), msg);
    } else {
        m_window->reportProblem(tr("Lab report"), msg);
    }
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
