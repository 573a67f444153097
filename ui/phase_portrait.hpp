#pragma once
/// Phase portrait alpha vs alpha_dot: the safe set of the continuous barrier,
/// h(x) = c1 (alpha_max^2 - alpha^2 - c2 alpha_dot^2) >= 0 (eq. 32), is the ellipse
/// alpha^2 + c2 alpha_dot^2 <= alpha_max^2 drawn for the parameters in force; the discrete
/// barrier's boundary B_d = 0 (eq. 37) is |alpha| = alpha_max. The live trajectory of the last
/// few seconds (ending where the time plots end) is drawn on it, with the current state marked.
/// Next to that state (the estimate the controller used) the measurement can be shown: the
/// encoder angle against its backward-Euler difference (TELEMETRY alpha_measured /
/// alpha_dot_measured), as dots, so the gap between what the sensor says and what the Kalman
/// filter believes is visible.

#include "core/protocol/faults.hpp"
#include "ui/plot_history.hpp"
#include "ui/units.hpp"

#include <QWidget>

#include <vector>

class QCheckBox;
class QCPCurve;
class QCPItemLine;
class QCPItemRect;
class QCPGraph;
class QCPItemStraightLine;
class QCPItemText;
class QCustomPlot;

namespace rwp::ui {

class PhasePortrait final : public QWidget {
    Q_OBJECT
public:
    explicit PhasePortrait(QWidget* parent = nullptr);

    void setHistory(const PlotHistory* history) { m_history = history; m_dirty = true; }
    void setAngleUnit(AngleUnit u);
    /// Barrier parameters: alpha_max [rad], c2 [s^2].
    void setBarrier(double alphaMax, double c2);
    /// The mode in force: its boundary is drawn and listed, the other one is not.
    void setMode(protocol::ControlMode mode);
    /// Trail length [s].
    void setTrail(double seconds);
    [[nodiscard]] double trail() const { return m_trail; }
    /// Show the measured angle and its backward-Euler rate next to the estimate.
    void setShowMeasured(bool on);
    [[nodiscard]] bool showMeasured() const { return m_showMeasured; }
    /// Measurements shown by the last refresh (0 if hidden or the source does not send them).
    [[nodiscard]] int measuredPointCount() const { return m_measuredCount; }
    /// Dots drawn for them: at most three per kDotCellPixels x kDotCellPixels cell of the plot.
    [[nodiscard]] int measuredDotCount() const { return m_measuredDots; }
    /// Cell of the measured dots [px].
    static constexpr int kDotCellPixels = 2;
    /// Trajectory parts of equal duration, older ones fainter.
    static constexpr int kTrailSegments = 6;
    /// Redraw the trajectory up to source time tEnd [s] if anything changed.
    bool refresh(double tEnd, bool force = false);
    /// Samples of the trail the trajectory went through in the last refresh.
    [[nodiscard]] int trajectoryPointCount() const;
    /// Trajectory points handed to QCustomPlot: a sample that moves the line by less than half
    /// a pixel is left out, so this grows with the line's length in pixels, not with the rate.
    [[nodiscard]] int trajectoryDrawnPoints() const { return m_drawnPoints; }
    [[nodiscard]] QCustomPlot* plot() const { return m_plot; }
    /// Points of the h = 0 boundary in display units (tests).
    [[nodiscard]] int boundaryPointCount() const;
    [[nodiscard]] double lastReplotMs() const { return m_lastReplotMs; }

private:
    void updateBoundary();

    QCustomPlot* m_plot = nullptr;
    QCPCurve* m_ellipse = nullptr;
    QCPCurve* m_trajectory = nullptr; ///< the newest segment (in the legend)
    QCPCurve* m_measured = nullptr;   ///< encoder angle vs backward-Euler rate (dots)
    QCheckBox* m_measuredBox = nullptr;
    bool m_showMeasured = true;
    int m_measuredCount = 0;
    int m_measuredDots = 0;
    int m_drawnPoints = 0;
    std::vector<unsigned char> m_dotCells; ///< scratch: cells holding a dot this frame
    std::vector<QCPCurve*> m_segments;
    QCPItemRect* m_band = nullptr;
    QCPItemLine* m_arrow = nullptr;
    QCPGraph* m_discreteLegend = nullptr;
    protocol::ControlMode m_mode = protocol::ControlMode::LqrContinuousCbf;
    bool m_modeSet = false;
    int m_pointCount = 0;
    QCPGraph* m_head = nullptr;
    QCPItemStraightLine* m_discreteHigh = nullptr;
    QCPItemStraightLine* m_discreteLow = nullptr;
    QCPItemText* m_info = nullptr;
    const PlotHistory* m_history = nullptr;
    AngleUnit m_unit = AngleUnit::Radian;
    double m_alphaMax = 0.087;
    double m_c2 = 0.001;
    double m_trail = 5.0;
    double m_drawnEnd = -1.0;
    bool m_dirty = true;
    double m_lastReplotMs = 0.0;
};

} // namespace rwp::ui
