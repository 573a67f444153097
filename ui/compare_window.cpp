#include "ui/compare_window.hpp"

#include "core/protocol/params.hpp"
#include "ui/palette.hpp"
#include "ui/session.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QTableWidget>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSplitter>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <algorithm>
#include <functional>
#include <cmath>
#include <limits>

namespace rwp::ui {

namespace {
constexpr int kRows = 3; // alpha, barrier, u
constexpr int kLiveRefreshMs = 1000;

/// A short line in run i's colour and dash, for lists and table headings.
QIcon runSwatch(int i) {
    const RunStyle st = compareRunStyle(i);
    QPixmap swatch(28, 12);
    swatch.fill(Qt::white);
    QPainter p(&swatch);
    p.setPen(QPen(st.color, 2.0, st.dash));
    p.drawLine(0, 6, 28, 6);
    p.end();
    return QIcon(swatch);
}

double alphaMaxOf(const std::vector<CompareRun>& runs) {
    for (const CompareRun& r : runs) {
        const auto it = r.params.find("alpha_max");
        if (it != r.params.end()) {
            return static_cast<double>(it->second);
        }
    }
    return static_cast<double>(protocol::findParam(protocol::ParamId::AlphaMax)->defaultValue);
}
} // namespace

CompareWindow::CompareWindow(Session* live, QWidget* parent) : QWidget(parent, Qt::Window), m_live(live) {
    setObjectName(QStringLiteral("compareWindow"));
    setWindowTitle(tr("Compare runs"));
    resize(1280, 760);

    auto* side = new QWidget(this);
    side->setMaximumWidth(380);
    auto* sideLayout = new QVBoxLayout(side);
    sideLayout->setContentsMargins(6, 6, 6, 6);
    auto* help = new QLabel(tr("Lay recordings and simulated runs (rwpsim run --csv) over each other. "
                               "Every run keeps one colour and one line pattern in all three plots."),
                            side);
    help->setWordWrap(true);
    sideLayout->addWidget(help);
    m_list = new QListWidget(side);
    m_list->setObjectName(QStringLiteral("compareList"));
    m_list->setSelectionMode(QAbstractItemView::ExtendedSelection);
    m_list->setWordWrap(true);
    sideLayout->addWidget(m_list, 1);
    auto* add = new QPushButton(tr("Add recordings..."), side);
    add->setObjectName(QStringLiteral("compareAdd"));
    connect(add, &QPushButton::clicked, this, &CompareWindow::addFilesDialog);
    m_remove = new QPushButton(tr("Remove selected"), side);
    m_remove->setObjectName(QStringLiteral("compareRemove"));
    connect(m_remove, &QPushButton::clicked, this, [this] {
        QList<int> rows;
        for (QListWidgetItem* it : m_list->selectedItems()) {
            rows << m_list->row(it);
        }
        std::sort(rows.begin(), rows.end(), std::greater<>());
        for (int r : rows) {
            removeRun(r);
        }
    });
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(add);
    buttons->addWidget(m_remove);
    sideLayout->addLayout(buttons);
    m_liveBox = new QCheckBox(tr("Include the live session"), side);
    m_liveBox->setObjectName(QStringLiteral("compareLive"));
    m_liveBox->setEnabled(m_live != nullptr);
    m_liveBox->setToolTip(tr("What the plots of the main window hold now, refreshed every second"));
    connect(m_liveBox, &QCheckBox::toggled, this, &CompareWindow::setIncludeLive);
    sideLayout->addWidget(m_liveBox);
    auto* alignRow = new QHBoxLayout;
    alignRow->addWidget(new QLabel(tr("Align:"), side));
    m_alignBox = new QComboBox(side);
    m_alignBox->setObjectName(QStringLiteral("compareAlign"));
    m_alignBox->addItem(tr("t = 0 at the start of each run"), static_cast<int>(CompareAlign::Start));
    m_alignBox->addItem(tr("t = 0 at the first reference pulse"), static_cast<int>(CompareAlign::FirstPulse));
    connect(m_alignBox, qOverload<int>(&QComboBox::activated), this,
            [this](int i) { setAlignment(static_cast<CompareAlign>(m_alignBox->itemData(i).toInt())); });
    alignRow->addWidget(m_alignBox, 1);
    sideLayout->addLayout(alignRow);
    m_note = new QLabel(side);
    m_note->setObjectName(QStringLiteral("compareNote"));
    m_note->setWordWrap(true);
    sideLayout->addWidget(m_note);

    m_plot = new QCustomPlot(this);
    m_plot->setObjectName(QStringLiteral("comparePlot"));
    m_plot->setAutoAddPlottableToLegend(false);
    m_plot->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);

    m_metrics = new QTableWidget(this);
    m_metrics->setObjectName(QStringLiteral("compareMetrics"));
    m_metrics->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_metrics->setAlternatingRowColors(true);
    m_metrics->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    auto* right = new QSplitter(Qt::Vertical, this);
    right->addWidget(m_plot);
    right->addWidget(m_metrics);
    right->setStretchFactor(0, 3);
    right->setStretchFactor(1, 1);
    right->setSizes({540, 220});

    auto* split = new QSplitter(Qt::Horizontal, this);
    split->addWidget(side);
    split->addWidget(right);
    split->setStretchFactor(0, 0);
    split->setStretchFactor(1, 1);
    split->setSizes({300, 980});
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(split);

    m_liveTimer.setInterval(kLiveRefreshMs);
    connect(&m_liveTimer, &QTimer::timeout, this, &CompareWindow::rebuild);
    rebuild();
}

CompareWindow::~CompareWindow() = default;

bool CompareWindow::addFile(const QString& path, QString* error) {
    CompareRun run;
    QString why;
    if (!loadCompareRun(path, run, &why)) {
        emit message(tr("Compare: %1").arg(why), true);
        if (error != nullptr) {
            *error = why;
        }
        m_note->setText(tr("Not added: %1").arg(why));
        return false;
    }
    m_lastFolder = QFileInfo(path).absolutePath();
    m_files.push_back(std::move(run));
    rebuild();
    return true;
}

void CompareWindow::removeRun(int i) {
    if (i >= 0 && i < static_cast<int>(m_files.size())) {
        m_files.erase(m_files.begin() + i);
    } else if (i == static_cast<int>(m_files.size()) && includesLive()) {
        m_liveBox->setChecked(false);
        return;
    }
    rebuild();
}

void CompareWindow::setIncludeLive(bool on) {
    if (m_live == nullptr) {
        on = false;
    }
    if (m_liveBox->isChecked() != on) {
        m_liveBox->setChecked(on); // comes back here through toggled
        return;
    }
    if (on) {
        m_liveTimer.start();
    } else {
        m_liveTimer.stop();
    }
    rebuild();
}

bool CompareWindow::includesLive() const { return m_live != nullptr && m_liveBox->isChecked(); }

void CompareWindow::setAlignment(CompareAlign align) {
    m_align = align;
    m_alignBox->setCurrentIndex(m_alignBox->findData(static_cast<int>(align)));
    rebuild();
}

void CompareWindow::setAngleUnit(AngleUnit u) {
    m_unit = u;
    rebuild();
}

QString CompareWindow::legendText(int i) const {
    if (i < 0 || i >= static_cast<int>(m_shown.size())) {
        return {};
    }
    const CompareRun& r = m_shown[static_cast<std::size_t>(i)];
    const QString diff = differenceText(r, m_differing);
    return diff.isEmpty() ? r.name : tr("%1: %2").arg(r.name, diff);
}

void CompareWindow::addFilesDialog() {
    const QStringList paths = QFileDialog::getOpenFileNames(
        this, tr("Add recordings to compare"), m_lastFolder, tr("Recordings (*.csv);;All files (*)"));
    for (const QString& p : paths) {
        (void)addFile(p);
    }
}

void CompareWindow::updateList() {
    m_list->clear();
    for (int i = 0; i < static_cast<int>(m_shown.size()); ++i) {
        const CompareRun& r = m_shown[static_cast<std::size_t>(i)];
        QString pulse = r.firstPulse ? tr("first pulse at %1 s").arg(*r.firstPulse - r.startTime(), 0, 'f', 3)
                                     : tr("no reference pulse");
        auto* item = new QListWidgetItem(runSwatch(i), tr("%1\n%2 samples, %3 s, %4")
                                                            .arg(legendText(i))
                                                            .arg(r.samples.size())
                                                            .arg(r.samples.empty() ? 0.0 : r.samples.back().t_s - r.startTime(), 0, 'f', 2)
                                                            .arg(pulse));
        item->setToolTip(r.isLive() ? tr("the live session") : r.path);
        m_list->addItem(item);
    }
}

void CompareWindow::rebuild() {
    m_shown = m_files;
    if (includesLive()) {
        m_shown.push_back(liveCompareRun(m_live->history(), m_live->link() != nullptr
                                                                ? m_live->link()->paramValues()
                                                                : recording::ParamTable()));
    }
    m_differing = differingParams(m_shown);
    updateList();
    if (m_shown.empty()) {
        m_note->setText(tr("Add two or more recordings to compare them."));
    } else if (m_shown.size() == 1) {
        m_note->setText(tr("One run: add another to compare."));
    } else if (m_differing.isEmpty()) {
        m_note->setText(tr("The runs have the same parameters."));
    } else {
        m_note->setText(tr("They differ in: %1").arg(m_differing.join(QStringLiteral(", "))));
    }
    if (m_align == CompareAlign::FirstPulse) {
        for (const CompareRun& r : m_shown) {
            if (!r.firstPulse) {
                m_note->setText(m_note->text() + QLatin1Char('\n') +
                                tr("%1 has no reference pulse: aligned at its start.").arg(r.name));
            }
        }
    }

    // plots: alpha, barrier, u on one time axis; one legend row on top
    m_plot->clearPlottables();
    m_plot->clearItems();
    m_plot->plotLayout()->clear();
    auto* legend = new QCPLegend;
    m_plot->plotLayout()->addElement(0, 0, legend);
    legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
    legend->setWrap(2);
    legend->setBorderPen(QPen(Qt::NoPen));
    legend->setIconSize(34, 10);
    m_plot->plotLayout()->setRowStretchFactor(0, 0.001);
    auto* group = new QCPMarginGroup(m_plot);
    std::array<QCPAxisRect*, kRows> rects{};
    const double fa = angleFactor(m_unit);
    const QString an = angleName(m_unit);
    const QString labels[kRows] = {tr("alpha [%1]").arg(an), tr("barrier h(x) or B_d"), tr("u [duty]")};
    for (int row = 0; row < kRows; ++row) {
        auto* r = new QCPAxisRect(m_plot);
        m_plot->plotLayout()->addElement(row + 1, 0, r);
        r->setMarginGroup(QCP::msLeft | QCP::msRight, group);
        r->setRangeDrag(Qt::Horizontal);
        r->setRangeZoom(Qt::Horizontal);
        r->axis(QCPAxis::atLeft)->setLabel(labels[row]);
        r->axis(QCPAxis::atBottom)->setTickLabels(row == kRows - 1);
        if (row == kRows - 1) {
            r->axis(QCPAxis::atBottom)->setLabel(m_align == CompareAlign::FirstPulse
                                                     ? tr("t since the first reference pulse [s]")
                                                     : tr("t since the start of the run [s]"));
        }
        rects[static_cast<std::size_t>(row)] = r;
    }
    for (int row = 1; row < kRows; ++row) {
        connect(rects[0]->axis(QCPAxis::atBottom), qOverload<const QCPRange&>(&QCPAxis::rangeChanged),
                rects[static_cast<std::size_t>(row)]->axis(QCPAxis::atBottom), qOverload<const QCPRange&>(&QCPAxis::setRange));
        connect(rects[static_cast<std::size_t>(row)]->axis(QCPAxis::atBottom), qOverload<const QCPRange&>(&QCPAxis::rangeChanged),
                rects[0]->axis(QCPAxis::atBottom), qOverload<const QCPRange&>(&QCPAxis::setRange));
    }
    double tLo = std::numeric_limits<double>::infinity();
    double tHi = -tLo;
    for (int i = 0; i < static_cast<int>(m_shown.size()); ++i) {
        const CompareRun& run = m_shown[static_cast<std::size_t>(i)];
        const RunStyle st = compareRunStyle(i);
        const double off = run.offset(m_align);
        const int n = static_cast<int>(run.samples.size());
        QVector<double> t(n);
        QVector<double> a(n);
        QVector<double> b(n);
        QVector<double> u(n);
        const bool discrete = run.mode == "lqr-dcbf" ||
                              (run.params.count("mode") != 0 && std::lround(run.params.at("mode")) == 2);
        for (int k = 0; k < n; ++k) {
            const recording::Sample& s = run.samples[static_cast<std::size_t>(k)];
            t[k] = s.t_s - off;
            a[k] = static_cast<double>(s.alpha) * fa;
            b[k] = static_cast<double>(s.barrier) * (discrete ? fa : 1.0);
            u[k] = static_cast<double>(s.u);
        }
        // a recorded gap draws no line across the hole
        for (const recording::GapEvent& g : run.gaps) {
            const auto at = static_cast<int>(g.beforeSample);
            if (at > 0 && at < n) {
                a[at - 1] = b[at - 1] = u[at - 1] = std::numeric_limits<double>::quiet_NaN();
            }
        }
        if (n > 0) {
            tLo = std::min(tLo, t.front());
            tHi = std::max(tHi, t.back());
        }
        const QVector<double>* ys[kRows] = {&a, &b, &u};
        for (int row = 0; row < kRows; ++row) {
            QCPAxisRect* r = rects[static_cast<std::size_t>(row)];
            QCPGraph* g = m_plot->addGraph(r->axis(QCPAxis::atBottom), r->axis(QCPAxis::atLeft));
            g->setPen(QPen(st.color, 1.4, st.dash));
            g->setData(t, *ys[row], true);
            g->setAdaptiveSampling(true);
            if (row == 0) {
                g->setName(legendText(i));
                g->addToLegend(legend);
            }
        }
    }
    // +-alpha_max and the barrier's zero, the limits every run is judged by
    const double am = alphaMaxOf(m_shown) * fa;
    for (double y : {am, -am}) {
        auto* l = new QCPItemStraightLine(m_plot);
        l->setClipAxisRect(rects[0]);
        for (QCPItemPosition* p : {l->point1, l->point2}) {
            p->setAxes(rects[0]->axis(QCPAxis::atBottom), rects[0]->axis(QCPAxis::atLeft));
        }
        l->point1->setCoords(0.0, y);
        l->point2->setCoords(1.0, y);
        l->setPen(QPen(palette::vermillion(), 1.0, Qt::DashDotLine));
    }
    auto* zero = new QCPItemStraightLine(m_plot);
    zero->setClipAxisRect(rects[1]);
    for (QCPItemPosition* p : {zero->point1, zero->point2}) {
        p->setAxes(rects[1]->axis(QCPAxis::atBottom), rects[1]->axis(QCPAxis::atLeft));
    }
    zero->point1->setCoords(0.0, 0.0);
    zero->point2->setCoords(1.0, 0.0);
    zero->setPen(QPen(palette::grey(), 1.0, Qt::DashDotLine));
    auto* limitLegend = m_plot->addGraph(rects[0]->axis(QCPAxis::atBottom), rects[0]->axis(QCPAxis::atLeft));
    limitLegend->setName(tr("±alpha_max (safe set limit)"));
    limitLegend->setPen(QPen(palette::vermillion(), 1.0, Qt::DashDotLine));
    limitLegend->addToLegend(legend);

    for (int row = 0; row < kRows; ++row) {
        QCPAxisRect* r = rects[static_cast<std::size_t>(row)];
        bool found = false;
        QCPRange yr;
        for (QCPGraph* g : r->graphs()) {
            bool f = false;
            const QCPRange gr = g->getValueRange(f);
            if (f) {
                yr = found ? QCPRange(std::min(yr.lower, gr.lower), std::max(yr.upper, gr.upper)) : gr;
                found = true;
            }
        }
        if (row == 0) {
            yr = found ? QCPRange(std::min(yr.lower, -1.2 * am), std::max(yr.upper, 1.2 * am)) : QCPRange(-1.2 * am, 1.2 * am);
            found = true;
        }
        if (found && yr.size() > 0.0) {
            r->axis(QCPAxis::atLeft)->setRange(yr.lower - 0.05 * yr.size(), yr.upper + 0.05 * yr.size());
        }
    }
    if (std::isfinite(tLo) && tHi > tLo) {
        rects[0]->axis(QCPAxis::atBottom)->setRange(tLo, tHi);
    }
    m_remove->setEnabled(!m_shown.empty());
    m_plot->replot();
    updateMetrics();
}

void CompareWindow::updateMetrics() {
    const double fa = angleFactor(m_unit);
    const QString an = angleName(m_unit);
    const int angleDecimals = m_unit == AngleUnit::Degree ? 2 : 4;
    struct Row {
        QString name;
        std::function<QString(const CompareRun&)> value;
    };
    auto fixed = [](double v, int d) { return std::isfinite(v) ? QString::number(v, 'f', d) : QStringLiteral("–"); };
    std::vector<Row> rows = {
        {tr("pulses found"), [](const CompareRun& r) { return QString::number(r.metrics.run.pulses); }},
        {tr("peak |alpha| [%1]").arg(an), [=](const CompareRun& r) { return fixed(r.metrics.run.peakAbsAlpha * fa, angleDecimals); }},
        {tr("safety margin alpha_max − peak [%1]").arg(an), [=](const CompareRun& r) { return fixed(r.metrics.run.margin * fa, angleDecimals); }},
        {tr("min barrier"), [](const CompareRun& r) { return QString::number(r.metrics.run.minBarrier, 'g', 4); }},
        {tr("time outside the safe set [s]"), [=](const CompareRun& r) { return fixed(r.metrics.run.timeUnsafe, 3); }},
        {tr("peak |u| [duty]"), [=](const CompareRun& r) { return fixed(r.metrics.run.peakAbsU, 3); }},
        {tr("time saturated [s]"), [=](const CompareRun& r) { return fixed(r.metrics.run.timeSaturated, 3); }},
        {tr("time the filter changed u [s]"), [=](const CompareRun& r) { return fixed(r.metrics.run.timeFiltered, 3); }},
        {tr("u steps while the filter acts: mean / p99 [duty]"), [=](const CompareRun& r) {
             return QStringLiteral("%1 / %2").arg(fixed(r.metrics.run.duActiveMean, 3), fixed(r.metrics.run.duActiveP99, 3));
         }},
        {tr("u steps > 0.5 while the filter acts"), [](const CompareRun& r) { return QString::number(r.metrics.run.duActiveOver); }},
    };
    std::size_t maxPulses = 0;
    for (const CompareRun& r : m_shown) {
        maxPulses = std::max(maxPulses, r.metrics.pulses.size());
    }
    for (std::size_t k = 0; k < maxPulses; ++k) {
        auto pulse = [k](const CompareRun& r) -> const metrics::PulseMetrics* {
            return k < r.metrics.pulses.size() ? &r.metrics.pulses[k] : nullptr;
        };
        const int n = static_cast<int>(k) + 1;
        rows.push_back({tr("pulse %1: peak |alpha| [%2]").arg(n).arg(an), [=](const CompareRun& r) {
                            const metrics::PulseMetrics* p = pulse(r);
                            return p != nullptr ? fixed(p->peakAbsAlpha * fa, angleDecimals) : QStringLiteral("–");
                        }});
        rows.push_back({tr("pulse %1: overshoot [%]").arg(n), [=](const CompareRun& r) {
                            const metrics::PulseMetrics* p = pulse(r);
                            return p != nullptr ? fixed(100.0 * p->overshoot, 1) : QStringLiteral("–");
                        }});
        rows.push_back({tr("pulse %1: settling time [s]").arg(n), [=](const CompareRun& r) {
                            const metrics::PulseMetrics* p = pulse(r);
                            if (p == nullptr) {
                                return QStringLiteral("–");
                            }
                            return p->settled ? fixed(p->settlingTime, 3) : tr("not settled");
                        }});
    }
    m_metrics->clear();
    m_metrics->setRowCount(static_cast<int>(rows.size()));
    m_metrics->setColumnCount(static_cast<int>(m_shown.size()));
    for (int c = 0; c < static_cast<int>(m_shown.size()); ++c) {
        auto* head = new QTableWidgetItem(runSwatch(c), m_shown[static_cast<std::size_t>(c)].name);
        head->setToolTip(legendText(c));
        m_metrics->setHorizontalHeaderItem(c, head);
        for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
            auto* it = new QTableWidgetItem(rows[static_cast<std::size_t>(r)].value(m_shown[static_cast<std::size_t>(c)]));
            it->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
            m_metrics->setItem(r, c, it);
        }
    }
    for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
        m_metrics->setVerticalHeaderItem(r, new QTableWidgetItem(rows[static_cast<std::size_t>(r)].name));
    }
}

bool CompareWindow::savePlot(const QString& path, QString* error) {
    const QString ext = QFileInfo(path).suffix().toLower();
    bool ok = false;
    if (ext == QLatin1String("pdf")) {
        ok = m_plot->savePdf(path, m_plot->width(), m_plot->height());
    } else {
        ok = m_plot->savePng(path, m_plot->width(), m_plot->height());
    }
    if (!ok && error != nullptr) {
        *error = tr("%1 could not be written").arg(path);
    }
    return ok;
}

} // namespace rwp::ui
