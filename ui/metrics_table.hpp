#pragma once
/// MetricsTable: the per-pulse metrics of a run (core/metrics, docs/metrics.md) as a table, one
/// row per reference pulse and a last row for the whole run; angles in the display unit,
/// times in seconds, overshoot in percent. Used under the live plots (fed incrementally), for a
/// replayed file, and side by side in Compare. Export writes metrics::reportToCsv (SI units).

#include "core/metrics/metrics.hpp"
#include "ui/units.hpp"

#include <QTableWidget>

#include <optional>

namespace rwp::ui {

class MetricsTable final : public QTableWidget {
    Q_OBJECT
public:
    explicit MetricsTable(QWidget* parent = nullptr);

    /// Show these metrics. open: the pulse still in progress (shown last among the pulses,
    /// marked "running").
    void setReport(const metrics::Report& report, const std::optional<metrics::PulseMetrics>& open = std::nullopt);
    void setAngleUnit(AngleUnit u);
    [[nodiscard]] const metrics::Report& report() const { return m_report; }
    /// Rows for pulses (finished ones; the running one not counted).
    [[nodiscard]] int pulseRows() const { return static_cast<int>(m_report.pulses.size()); }
    /// Write the shown report as CSV (pulse table, empty line, run table). @return false + *error
    bool exportCsv(const QString& path, QString* error = nullptr) const;
    /// Column index of a metric (tests): "peak", "margin", "overshoot", "settling", "min_barrier", ...
    [[nodiscard]] int column(const QString& key) const;

private:
    void rebuild();

    metrics::Report m_report;
    std::optional<metrics::PulseMetrics> m_open;
    AngleUnit m_unit = AngleUnit::Radian;
};

} // namespace rwp::ui
