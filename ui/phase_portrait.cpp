#include "ui/phase_portrait.hpp"

#include "ui/palette.hpp"
#include "ui/plot_lines.hpp"

#include <QCheckBox>
#include <QElapsedTimer>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace rwp::ui {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr int kEllipsePoints = 240;
constexpr std::uint64_t kMaxScanSamples = 24000; ///< samples read a frame (a 24 s trail at 1 kHz)
constexpr double kMinStepPixels = 0.5;            ///< a trajectory point moves the line by this much
constexpr unsigned char kDotsPerCell = 3;         ///< measured dots stacked in one cell at most
constexpr double kViewX = 2.0; ///< the view spans +-kViewX alpha_max ...
constexpr double kViewY = 1.6; ///< ... and +-kViewY alpha_max / sqrt(c2)
} // namespace

PhasePortrait::PhasePortrait(QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("phasePortrait"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    m_measuredBox = new QCheckBox(tr("Show the measurement next to the estimate (encoder angle, "
                                     "backward-Euler rate)"), this);
    m_measuredBox->setObjectName(QStringLiteral("phaseShowMeasured"));
    m_measuredBox->setChecked(m_showMeasured);
    m_measuredBox->setToolTip(
        tr("The trajectory is the state the controller used: the Kalman filter's estimate, or "
           "the backward-Euler difference when that estimator is chosen. The dots are what the "
           "encoder gives, the angle against its difference over one tick: the spread of the "
           "dots along alpha_dot is the speed noise the filter removes."));
    connect(m_measuredBox, &QCheckBox::toggled, this, &PhasePortrait::setShowMeasured);
    layout->addWidget(m_measuredBox);
    m_plot = new QCustomPlot(this);
    m_plot->setObjectName(QStringLiteral("phasePlot"));
    layout->addWidget(m_plot, 1);
    m_plot->setAntialiasedElements(QCP::aePlottables | QCP::aeItems);
    m_plot->legend->setVisible(true);
    QFont small = font();
    small.setPointSize(std::max(7, static_cast<int>(std::lround(small.pointSizeF() * 0.9))));
    m_plot->legend->setFont(small);
    m_plot->legend->setBrush(QBrush(QColor(255, 255, 255, 210)));
    m_plot->axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignTop | Qt::AlignLeft);
    m_plot->setAutoAddPlottableToLegend(false);

    // The unsafe side is hatched: the whole background, covered by the safe set of the mode in
    // force (the ellipse h(x) >= 0, or the band |alpha| <= alpha_max of the discrete barrier).
    {
        QColor hatch = palette::vermillion();
        hatch.setAlpha(80);
        m_plot->axisRect()->setBackground(QBrush(hatch, Qt::BDiagPattern));
    }
    m_band = new QCPItemRect(m_plot);
    m_band->setPen(Qt::NoPen);
    m_band->setBrush(QColor(0xE6, 0xF5, 0xEF));
    m_band->topLeft->setTypeY(QCPItemPosition::ptAxisRectRatio);
    m_band->bottomRight->setTypeY(QCPItemPosition::ptAxisRectRatio);

    m_ellipse = new QCPCurve(m_plot->xAxis, m_plot->yAxis);
    m_ellipse->setName(tr("safe set h(x) ≥ 0 (outside hatched, eq. 32)"));
    m_ellipse->setPen(QPen(palette::bluishGreen(), 2.0));
    m_ellipse->setBrush(QColor(0xE6, 0xF5, 0xEF));
    m_ellipse->addToLegend();

    // the trajectory in segments, older ones lighter: time reads as colour and as line width
    for (int i = 0; i < kTrailSegments; ++i) {
        auto* c = new ChunkedCurve(m_plot->xAxis, m_plot->yAxis); // ui/plot_lines.hpp
        QColor col = palette::blue();
        col.setAlphaF(static_cast<float>(0.2 + 0.8 * static_cast<double>(i + 1) / kTrailSegments));
        c->setPen(QPen(col, 0.8 + 0.8 * static_cast<double>(i) / kTrailSegments));
        m_segments.push_back(c);
    }
    // the measurement under the estimate: small dots, no line (its rate is noise-dominated)
    m_measured = new QCPCurve(m_plot->xAxis, m_plot->yAxis);
    m_measured->setName(tr("measured: encoder angle, backward-Euler rate"));
    m_measured->setLineStyle(QCPCurve::lsNone);
    {
        // one dot drawn once into a pixmap, then copied: a few thousand antialiased ellipses a
        // frame were a third of the phase portrait's replot
        QColor dots = palette::grey();
        dots.setAlpha(150);
        const QCPScatterStyle disc(QCPScatterStyle::ssDisc, dots, dots, 3);
        QPixmap dot(6, 6);
        dot.fill(Qt::transparent);
        {
            QCPPainter painter(&dot);
            painter.setAntialiasing(true);
            disc.applyTo(&painter, QPen(dots));
            disc.drawShape(&painter, 3.0, 3.0);
        }
        m_measured->setScatterStyle(QCPScatterStyle(dot));
    }
    m_measured->setVisible(false); // shown by refresh() once there are measured points
    m_trajectory = m_segments.back();
    m_trajectory->setName(tr("trajectory, last %1 s (fainter = older)").arg(m_trail, 0, 'g', 3));
    m_trajectory->addToLegend();

    m_head = m_plot->addGraph();
    m_head->setName(tr("now (arrow: direction)"));
    m_head->setLineStyle(QCPGraph::lsNone);
    m_head->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, palette::vermillion(), 9));
    m_head->addToLegend();
    m_arrow = new QCPItemLine(m_plot);
    m_arrow->setPen(QPen(palette::vermillion(), 2.0));
    m_arrow->setHead(QCPLineEnding(QCPLineEnding::esSpikeArrow, 12, 14));
    m_arrow->setVisible(false);

    auto vline = [this] {
        auto* l = new QCPItemStraightLine(m_plot);
        l->setPen(QPen(palette::vermillion(), 1.5, Qt::DashDotLine));
        return l;
    };
    m_discreteHigh = vline();
    m_discreteLow = vline();
    m_discreteLegend = m_plot->addGraph();
    m_discreteLegend->setName(tr("|alpha| = alpha_max: B_d = 0 (outside hatched, eq. 37)"));
    m_discreteLegend->setPen(QPen(palette::vermillion(), 1.5, Qt::DashDotLine));

    m_info = new QCPItemText(m_plot);
    m_info->position->setType(QCPItemPosition::ptAxisRectRatio);
    m_info->position->setCoords(0.99, 0.99);
    m_info->setPositionAlignment(Qt::AlignBottom | Qt::AlignRight);
    m_info->setFont(small);
    m_info->setColor(QColor(0x37, 0x47, 0x4f));
    m_info->setBrush(QBrush(QColor(255, 255, 255, 200)));
    m_info->setPadding(QMargins(4, 2, 4, 2));

    QCPItemStraightLine* xZero = vline();
    xZero->setPen(QPen(QColor(180, 180, 180), 1.0));
    xZero->point1->setCoords(0, 0);
    xZero->point2->setCoords(0, 1);
    setAngleUnit(AngleUnit::Radian);
    setMode(protocol::ControlMode::LqrContinuousCbf);
    updateBoundary();
}

void PhasePortrait::setMode(protocol::ControlMode mode) {
    if (m_modeSet && mode == m_mode) {
        return;
    }
    m_modeSet = true;
    m_mode = mode;
    const bool discrete = mode == protocol::ControlMode::LqrDiscreteCbf;
    m_ellipse->setVisible(!discrete);
    m_band->setVisible(discrete);
    m_discreteHigh->setVisible(discrete);
    m_discreteLow->setVisible(discrete);
    // only the boundary of the mode in force is in the legend
    if (discrete) {
        m_ellipse->removeFromLegend();
        m_discreteLegend->addToLegend();
    } else {
        m_discreteLegend->removeFromLegend();
        m_ellipse->addToLegend();
    }
    m_ellipse->setName(mode == protocol::ControlMode::LqrOnly
                           ? tr("h(x) ≥ 0 (not enforced in LQR only, eq. 32)")
                           : tr("safe set h(x) ≥ 0 (outside hatched, eq. 32)"));
    updateBoundary();
}

void PhasePortrait::setShowMeasured(bool on) {
    if (on == m_showMeasured) {
        return;
    }
    m_showMeasured = on;
    {
        const QSignalBlocker block(m_measuredBox);
        m_measuredBox->setChecked(on);
    }
    m_dirty = true; // the next refresh draws or hides the dots
}

void PhasePortrait::setAngleUnit(AngleUnit u) {
    m_unit = u;
    const QString a = angleName(u);
    m_plot->xAxis->setLabel(QStringLiteral("alpha [%1]").arg(a));
    m_plot->yAxis->setLabel(QStringLiteral("alpha_dot [%1/s]").arg(a));
    updateBoundary();
}

void PhasePortrait::setBarrier(double alphaMax, double c2) {
    if (alphaMax == m_alphaMax && c2 == m_c2) {
        return;
    }
    m_alphaMax = alphaMax;
    m_c2 = c2;
    updateBoundary();
}

void PhasePortrait::setTrail(double seconds) {
    m_trail = std::clamp(seconds, 0.2, 120.0);
    m_dirty = true;
}

void PhasePortrait::updateBoundary() {
    const double f = angleFactor(m_unit);
    const double am = m_alphaMax * f;
    const double rateMax = m_alphaMax / std::sqrt(std::max(m_c2, 1e-12)) * f;
    QVector<double> t(kEllipsePoints + 1);
    QVector<double> x(kEllipsePoints + 1);
    QVector<double> y(kEllipsePoints + 1);
    for (int i = 0; i <= kEllipsePoints; ++i) {
        const double phi = 2.0 * kPi * static_cast<double>(i) / kEllipsePoints;
        t[i] = static_cast<double>(i);
        x[i] = am * std::cos(phi);
        y[i] = rateMax * std::sin(phi);
    }
    m_ellipse->setData(t, x, y, true);
    m_band->topLeft->setCoords(-am, 0.0);
    m_band->bottomRight->setCoords(am, 1.0);
    // fixed limits derived from alpha_max (and c2): the view does not rescale between frames
    m_plot->xAxis->setRange(-kViewX * am, kViewX * am);
    m_plot->yAxis->setRange(-kViewY * rateMax, kViewY * rateMax);
    m_discreteHigh->point1->setCoords(am, 0.0);
    m_discreteHigh->point2->setCoords(am, 1.0);
    m_discreteLow->point1->setCoords(-am, 0.0);
    m_discreteLow->point2->setCoords(-am, 1.0);
    if (m_mode == protocol::ControlMode::LqrDiscreteCbf) {
        m_info->setText(tr("alpha_max = %1 %2\nboundary: |alpha| = alpha_max (B_d = 0)")
                            .arg(QString::number(am, 'g', 3), angleName(m_unit)));
    } else {
        m_info->setText(tr("alpha_max = %1 %2,  c2 = %3 s²\nboundary: alpha² + c2·alpha_dot² = alpha_max²")
                            .arg(QString::number(am, 'g', 3), angleName(m_unit), QString::number(m_c2, 'g', 3)));
    }
    m_dirty = true;
}

int PhasePortrait::trajectoryPointCount() const { return m_pointCount; }
int PhasePortrait::boundaryPointCount() const { return m_ellipse->data()->size(); }

bool PhasePortrait::refresh(double tEnd, bool force) {
    if (m_history == nullptr) {
        return false;
    }
    if (!force && !m_dirty && tEnd == m_drawnEnd) {
        return false;
    }
    QElapsedTimer timer;
    timer.start();
    const double f = angleFactor(m_unit);
    std::uint64_t first = 0;
    std::uint64_t end = 0;
    m_history->indexRange(tEnd - m_trail, tEnd, &first, &end);
    const std::uint64_t n = end - first;
    // A long trail is read with a stride (at most kMaxScanSamples samples a frame) ...
    const std::uint64_t stride = std::max<std::uint64_t>(1, (n + kMaxScanSamples - 1) / kMaxScanSamples);
    // ... and reduced to what the pixels resolve: a trajectory point closer than
    // kMinStepPixels to the last one kept adds nothing to the line; a measurement in a
    // kDotCellPixels cell that has kDotsPerCell dots already adds nothing to the cloud (the
    // translucent dots stacked that often are as dark as a dense stack). So the dots drawn are
    // bounded by the plot's pixels and the line's points by its length in pixels (and the
    // stride), whatever the history.
    QCPAxis* xa = m_plot->xAxis;
    QCPAxis* ya = m_plot->yAxis;
    const QRect area = m_plot->axisRect()->rect();
    const bool laidOut = area.width() > 1 && area.height() > 1; // else (never drawn yet): keep all
    const int cellsX = std::max(1, area.width() / kDotCellPixels + 1);
    const int cellsY = std::max(1, area.height() / kDotCellPixels + 1);
    m_dotCells.assign(static_cast<std::size_t>(cellsX) * static_cast<std::size_t>(cellsY), 0);
    // the trail in kTrailSegments parts of equal duration, oldest first (sharing end points)
    std::array<QVector<QCPCurveData>, kTrailSegments> parts;
    const double t0 = tEnd - m_trail;
    QVector<QCPCurveData> measured;
    int shownMeasured = 0;
    int kept = 0;
    double lastPx = 0.0;
    double lastPy = 0.0;
    int lastPart = -1;
    QCPCurveData lastPoint;
    for (std::uint64_t i = first; i < end; i += stride) {
        const bool newest = i + stride >= end;
        const recording::Sample& s = m_history->store().at(newest ? end - 1 : i);
        const double x = static_cast<double>(s.alpha) * f;
        const double y = static_cast<double>(s.alphaDot) * f;
        const double px = xa->coordToPixel(x);
        const double py = ya->coordToPixel(y);
        const int part = std::clamp(static_cast<int>(std::floor((s.t_s - t0) / m_trail * kTrailSegments)), 0,
                                    kTrailSegments - 1);
        const QCPCurveData point(static_cast<double>(kept), x, y);
        if (part != lastPart) {
            if (lastPart >= 0) {
                parts[static_cast<std::size_t>(part)].push_back(lastPoint); // joins the parts
            }
            lastPart = part;
        }
        if (!laidOut || kept == 0 || newest || std::fabs(px - lastPx) >= kMinStepPixels ||
            std::fabs(py - lastPy) >= kMinStepPixels) {
            parts[static_cast<std::size_t>(part)].push_back(point);
            lastPoint = point;
            lastPx = px;
            lastPy = py;
            ++kept;
        }
        if (m_showMeasured && std::isfinite(s.alphaMeasured) && std::isfinite(s.alphaDotMeasured)) {
            ++shownMeasured;
            const double mx = static_cast<double>(s.alphaMeasured) * f;
            const double my = static_cast<double>(s.alphaDotMeasured) * f;
            const double cx = std::floor((xa->coordToPixel(mx) - area.left()) / kDotCellPixels);
            const double cy = std::floor((ya->coordToPixel(my) - area.top()) / kDotCellPixels);
            if (!laidOut) {
                measured.push_back(QCPCurveData(static_cast<double>(measured.size()), mx, my));
            } else if (cx >= 0.0 && cy >= 0.0 && cx < cellsX && cy < cellsY) { // outside: clipped anyway
                unsigned char& cell = m_dotCells[static_cast<std::size_t>(cy) * static_cast<std::size_t>(cellsX) +
                                                 static_cast<std::size_t>(cx)];
                if (cell < kDotsPerCell) {
                    ++cell;
                    measured.push_back(QCPCurveData(static_cast<double>(measured.size()), mx, my));
                }
            }
        }
    }
    m_pointCount = static_cast<int>(n / stride + (n % stride != 0 ? 1 : 0));
    m_drawnPoints = kept;
    m_measuredCount = shownMeasured;
    m_measuredDots = static_cast<int>(measured.size());
    m_measured->data()->set(measured, true);
    // in the legend only while there is something to see (an older recording has no
    // measurement columns)
    const bool showDots = m_measuredCount > 0;
    if (showDots != m_measured->visible()) {
        m_measured->setVisible(showDots);
        if (showDots) {
            m_measured->addToLegend();
        } else {
            m_measured->removeFromLegend();
        }
    }
    for (int i = 0; i < kTrailSegments; ++i) {
        m_segments[static_cast<std::size_t>(i)]->data()->set(parts[static_cast<std::size_t>(i)], true);
    }
    QVector<double> hx;
    QVector<double> hy;
    m_arrow->setVisible(false);
    if (end > first) {
        const recording::Sample& s = m_history->store().at(end - 1);
        hx << static_cast<double>(s.alpha) * f;
        hy << static_cast<double>(s.alphaDot) * f;
        // the arrow points along the motion of the last ~50 samples (50 ms at 1 kHz)
        const recording::Sample& b = m_history->store().at(end - 1 - std::min<std::uint64_t>(n - 1, 50));
        const double bx = static_cast<double>(b.alpha) * f;
        const double by = static_cast<double>(b.alphaDot) * f;
        m_arrow->start->setCoords(bx, by);
        m_arrow->end->setCoords(hx.front(), hy.front());
        m_arrow->setVisible(bx != hx.front() || by != hy.front());
    }
    m_head->setData(hx, hy, true);
    m_plot->replot(QCustomPlot::rpImmediateRefresh);
    m_drawnEnd = tEnd;
    m_dirty = false;
    m_lastReplotMs = static_cast<double>(timer.nsecsElapsed()) * 1e-6;
    return true;
}

} // namespace rwp::ui
