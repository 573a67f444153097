#pragma once
/// The live time plots on one shared time axis, in the layout of the paper's Figs. 5-12:
///  (1) alpha with alpha_ref and +-alpha_max, the unsafe region |alpha| > alpha_max shaded;
///  (2) the barrier (h(x) in the continuous modes, B_d in the discrete mode) with its zero line,
///      the unsafe side (< 0) shaded;
///  (3) u and u_nom [duty] with a volts axis on the right (V = supply * u), the saturation
///      limits, and a marker strip where the safety filter changed the input;
///  (4) wheel speed theta_dot.
/// refresh() is called by the main window's 30-60 Hz timer: it decimates the visible window of
/// the PlotHistory to the pixel columns and replots once. The window scrolls with the newest
/// sample while live; dragging or zooming the time axis (or pause) freezes the view while the
/// history keeps collecting; double-click returns to live.

#include "core/model/paper.hpp"
#include "core/protocol/faults.hpp"
#include "ui/plot_history.hpp"
#include "ui/units.hpp"

#include <QColor>
#include <QString>
#include <QVector>
#include <QWidget>

#include <array>
#include <vector>

class QCPAxisRect;
class QCPGraph;
class QCPItemRect;
class QCPItemStraightLine;
class QCPItemText;
class QCPLegend;
class QCustomPlot;

namespace rwp::ui {

/// How one plotted series is drawn (tests: no two in one plot look the same).
struct SeriesStyle {
    QString name;
    QColor color;
    Qt::PenStyle dash = Qt::SolidLine;
    double width = 1.0;
};

class SignalPlots final : public QWidget {
    Q_OBJECT
public:
    explicit SignalPlots(QWidget* parent = nullptr);
    ~SignalPlots() override;

    void setHistory(const PlotHistory* history);
    /// Scrolling window length [s] (1 ... 720).
    void setWindowLength(double seconds);
    [[nodiscard]] double windowLength() const { return m_window; }
    /// A recording's time span [t0, t1] [s] (t1 <= t0: none). While it is shorter than the
    /// window, the live view shows exactly it (a 2.2 s file fills the plots, not a quarter of
    /// a 10 s window); a longer one scrolls in the window as a board does.
    void setFitRange(double t0, double t1);
    /// The live view shows the fit range now.
    [[nodiscard]] bool fitsRange() const { return m_fitT1 > m_fitT0 && m_fitT1 - m_fitT0 <= m_window; }
    void setAngleUnit(AngleUnit u);
    /// Barrier limit alpha_max [rad], saturation u_max [duty], supply voltage [V].
    void setLimits(double alphaMax, double uMax, double supplyVolts);
    /// Which barrier the plot labels (h(x) or B_d).
    void setBarrierMode(protocol::ControlMode mode);

    /// Follow the newest sample (true) or keep the current view (false).
    void setLive(bool live);
    /// The source is a recording: the paused-view overlay (which says data keeps coming in) is
    /// not shown.
    void setReplay(bool replay);
    [[nodiscard]] bool isLive() const { return m_live; }
    /// Shows [t0, t1] and leaves live mode.
    void showRange(double t0, double t1);
    /// The time range on screen [s].
    [[nodiscard]] double viewStart() const;
    [[nodiscard]] double viewEnd() const;

    /// Decimate + replot once if anything changed (new samples, view, limits). force: always.
    /// @return true if a replot was done
    bool refresh(bool force = false);
    /// Duration of the last replot (decimation + drawing) [ms].
    [[nodiscard]] double lastReplotMs() const { return m_lastReplotMs; }
    /// Points handed to QCustomPlot in the last refresh (all graphs).
    [[nodiscard]] std::size_t lastPointCount() const { return m_lastPoints; }
    /// Data points currently in a graph (tests): 0 alpha, 1 barrier, 2 u, 3 wheel speed,
    /// 4 alpha_ref, 5 u_nom, 6 filter markers.
    [[nodiscard]] int graphPointCount(int graph) const;

    [[nodiscard]] QCustomPlot* plot() const { return m_plot; }
    /// Legends (right of each plot) on or off.
    void setLegendsVisible(bool on);
    [[nodiscard]] bool legendsVisible() const { return m_legendsVisible; }
    /// The series listed in the legend of plot row (0 alpha, 1 barrier, 2 u, 3 wheel).
    [[nodiscard]] QVector<SeriesStyle> seriesStyles(int row) const;
    /// Save the plots as PNG, PDF or (with Qt Svg) SVG, by extension. @return false + *error
    bool save(const QString& path, QString* error = nullptr);

signals:
    /// Live mode changed (by the user dragging/zooming, double-click, or setLive()).
    void liveChanged(bool live);

private:
    struct Rect {
        QCPAxisRect* rect = nullptr;
        QCPLegend* legend = nullptr;
        bool autoY = true;
    };
    void build();
    void onXRangeChanged();
    void updateLimitItems();
    void autoscale(int row, double lo, double hi, double minSpan, bool symmetric);
    void fill(QCPGraph* g, const std::vector<PlotPoint>& pts);
    void updateLabels();

    QCustomPlot* m_plot = nullptr;
    const PlotHistory* m_history = nullptr;
    std::array<Rect, 4> m_rects{};
    QCPGraph* m_barrierLegendZero = nullptr;
    bool m_legendsVisible = true;
    QCPGraph* m_alpha = nullptr;
    QCPGraph* m_alphaRef = nullptr;
    QCPGraph* m_barrier = nullptr;
    QCPGraph* m_u = nullptr;
    QCPGraph* m_uNom = nullptr;
    QCPGraph* m_active = nullptr;
    QCPGraph* m_wheel = nullptr;
    QCPGraph* m_limitLegendAlpha = nullptr; ///< legend entry for +-alpha_max (no data)
    QCPGraph* m_limitLegendU = nullptr;
    QCPItemRect* m_unsafeHigh = nullptr;
    QCPItemRect* m_unsafeLow = nullptr;
    QCPItemRect* m_unsafeBarrier = nullptr;
    QCPItemStraightLine* m_alphaMaxHigh = nullptr;
    QCPItemStraightLine* m_alphaMaxLow = nullptr;
    QCPItemStraightLine* m_barrierZero = nullptr;
    QCPItemStraightLine* m_uMaxHigh = nullptr;
    QCPItemStraightLine* m_uMaxLow = nullptr;
    QCPItemText* m_pausedText = nullptr;

    AngleUnit m_unit = AngleUnit::Radian;
    protocol::ControlMode m_barrierMode = protocol::ControlMode::LqrContinuousCbf;
    double m_window = 10.0;
    double m_fitT0 = 0.0; ///< setFitRange [s]
    double m_fitT1 = 0.0;
    double m_alphaMax = 0.087;
    double m_uMax = 1.0;
    double m_supply = model::paper::kSupplyVoltage;
    bool m_replay = false;
    bool m_live = true;
    bool m_settingRange = false;
    bool m_dirty = true;
    std::uint64_t m_drawnEnd = 0;  ///< history endIndex at the last refresh
    double m_drawnT0 = 0.0;
    double m_drawnT1 = 0.0;
    double m_lastReplotMs = 0.0;
    std::size_t m_lastPoints = 0;
    std::vector<PlotPoint> m_scratch;
};

} // namespace rwp::ui
