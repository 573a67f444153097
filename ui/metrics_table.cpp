#include "ui/metrics_table.hpp"

#include <QFile>
#include <QHeaderView>
#include <QSaveFile>
#include <QScrollBar>

#include <cmath>

namespace rwp::ui {

namespace {
struct Column {
    const char* key;
    const char* title; ///< translated in rebuild()
    const char* tip;
};
// the order of the table's columns
constexpr Column kColumns[] = {
    {"pulse", QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "pulse"), QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "reference pulse number, or the whole run")},
    {"t_on", QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "starts [s]"), QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "time the pulse (or the run) starts")},
    {"amplitude", QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "amplitude [%1]"), QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "reference step of the pulse")},
    {"peak", QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "peak |alpha| [%1]"), QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "largest |alpha| in the pulse's window")},
    {"margin", QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "margin [%1]"), QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "alpha_max - peak |alpha|; negative: the safe set was left")},
    {"overshoot", QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "overshoot [%]"), QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "how far alpha went beyond the reference, relative to the amplitude")},
    {"settling", QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "settling [s]"), QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "time until alpha stays within the band around the reference")},
    {"min_barrier", QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "min barrier"), QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "smallest h(x) or B_d; below 0 is outside the safe set")},
    {"time_unsafe", QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "unsafe [s]"), QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "time outside the safe set (barrier < 0)")},
    {"peak_u", QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "peak |u| [duty]"), QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "largest motor command")},
    {"time_saturated", QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "saturated [s]"), QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "time at the limit u_max")},
    {"time_filtered", QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "filter on [s]"), QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "time the safety filter changed u")},
    {"du_active", QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "u steps while the filter acts: mean / p99 [duty]"), QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "|u_k - u_k-1| between controller ticks of which one had the barrier active (the active ticks plus one either side): mean and 99th percentile; a smooth filter keeps them small")},
    {"du_active_large", QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "u steps > 0.5"), QT_TRANSLATE_NOOP("rwp::ui::MetricsTable", "steps larger than half the range while the filter acts (a 6 V swing per tick at 12 V: bang-bang)")},
};
constexpr int kColumnCount = static_cast<int>(sizeof(kColumns) / sizeof(kColumns[0]));
constexpr int kSizedRows = 64; ///< rows the column widths are fitted to (plus the visible ones)

QString num(double v, int decimals) { return std::isfinite(v) ? QString::number(v, 'f', decimals) : QStringLiteral("–"); }
} // namespace

MetricsTable::MetricsTable(QWidget* parent) : QTableWidget(0, kColumnCount, parent) {
    setObjectName(QStringLiteral("metricsTable"));
    setEditTriggers(QAbstractItemView::NoEditTriggers);
    setSelectionBehavior(QAbstractItemView::SelectRows);
    verticalHeader()->setVisible(false);
    verticalHeader()->setDefaultSectionSize(fontMetrics().height() + 6);
    horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    // the columns fit the first kSizedRows rows and the visible ones, not all of a long
    // session's pulses (a resize measures every row it considers)
    horizontalHeader()->setResizeContentsPrecision(kSizedRows);
    horizontalHeader()->setStretchLastSection(true);
    setAlternatingRowColors(true);
    rebuild();
}

int MetricsTable::column(const QString& key) const {
    for (int i = 0; i < kColumnCount; ++i) {
        if (key == QLatin1String(kColumns[i].key)) {
            return i;
        }
    }
    return -1;
}

void MetricsTable::setReport(const metrics::Report& report, const std::optional<metrics::PulseMetrics>& open) {
    m_report = report;
    m_open = open;
    rebuild();
}

void MetricsTable::setAngleUnit(AngleUnit u) {
    m_unit = u;
    rebuild();
}

void MetricsTable::rebuild() {
    // Only what changed is set: a finished pulse's row stays as it is, and while the columns
    // are sized to their contents every changed cell makes the header measure its column.
    // During the update the columns keep their widths; they are fitted once at the end.
    QHeaderView* header = horizontalHeader();
    header->setSectionResizeMode(QHeaderView::Interactive);
    const double fa = angleFactor(m_unit);
    const QString an = angleName(m_unit);
    for (int c = 0; c < kColumnCount; ++c) {
        QString h = tr(kColumns[c].title);
        if (h.contains(QLatin1String("%1"))) {
            h = h.arg(an);
        }
        QTableWidgetItem* head = horizontalHeaderItem(c);
        if (head == nullptr || head->text() != h) {
            head = new QTableWidgetItem(h);
            head->setToolTip(tr(kColumns[c].tip));
            setHorizontalHeaderItem(c, head);
        }
    }
    const int pulses = static_cast<int>(m_report.pulses.size()) + (m_open ? 1 : 0);
    // follow new rows while the user looks at the newest ones (issue 23: 11 pulses finished,
    // rows 1-3 visible); a user who scrolled up to read an older pulse keeps that view
    const bool atBottom = verticalScrollBar()->value() >= verticalScrollBar()->maximum();
    const bool grew = rowCount() < pulses + 1;
    if (rowCount() != pulses + 1) {
        setRowCount(pulses + 1);
    }
    const QFont plain = font();
    QFont boldFont = plain;
    boldFont.setBold(true);
    auto put = [&](int r, int c, const QString& text, bool bold = false) {
        QTableWidgetItem* it = item(r, c);
        if (it == nullptr) {
            it = new QTableWidgetItem;
            it->setTextAlignment((c == 0 ? Qt::AlignLeft : Qt::AlignRight) | Qt::AlignVCenter);
            setItem(r, c, it);
        }
        if (it->text() != text) {
            it->setText(text);
        }
        if (it->font().bold() != bold) {
            it->setFont(bold ? boldFont : plain);
        }
    };
    auto interval = [&](int r, const metrics::IntervalMetrics& m) {
        put(r, 1, num(m.tStart, 3));
        put(r, 3, num(m.peakAbsAlpha * fa, m_unit == AngleUnit::Degree ? 2 : 4));
        put(r, 4, num(m.margin * fa, m_unit == AngleUnit::Degree ? 2 : 4));
        put(r, 7, QString::number(m.minBarrier, 'g', 4));
        put(r, 8, num(m.timeUnsafe, 3));
        put(r, 9, num(m.peakAbsU, 3));
        put(r, 10, num(m.timeSaturated, 3));
        put(r, 11, num(m.timeFiltered, 3));
        put(r, 12, m.duActiveSteps == 0 ? QStringLiteral("–")
                                        : QStringLiteral("%1 / %2").arg(num(m.duActiveMean, 3), num(m.duActiveP99, 3)));
        put(r, 13, QString::number(m.duActiveOver));
    };
    auto pulse = [&](int r, const metrics::PulseMetrics& p, bool running) {
        put(r, 0, running ? tr("%1 (running)").arg(p.index) : QString::number(p.index));
        interval(r, p);
        put(r, 2, num(p.amplitude * fa, m_unit == AngleUnit::Degree ? 2 : 4));
        put(r, 5, num(100.0 * p.overshoot, 1));
        put(r, 6, p.settled ? num(p.settlingTime, 3) : tr("not settled"));
    };
    int r = 0;
    for (const metrics::PulseMetrics& p : m_report.pulses) {
        pulse(r++, p, false);
    }
    if (m_open) {
        pulse(r++, *m_open, true);
    }
    put(r, 0, tr("whole run (%1 pulses)").arg(m_report.run.pulses), true);
    interval(r, m_report.run);
    put(r, 2, QString());
    put(r, 5, QString());
    put(r, 6, QString());
    header->setSectionResizeMode(QHeaderView::ResizeToContents);
    if (grew && atBottom) {
        scrollToBottom();
    }
}

bool MetricsTable::exportCsv(const QString& path, QString* error) const {
    const std::string text = metrics::reportToCsv(m_report);
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly) || f.write(text.data(), static_cast<qint64>(text.size())) != static_cast<qint64>(text.size()) ||
        !f.commit()) {
        if (error != nullptr) {
            *error = tr("%1 could not be written: %2").arg(path, f.errorString());
        }
        return false;
    }
    return true;
}

} // namespace rwp::ui
