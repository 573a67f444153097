#include "ui/phase_portrait.hpp"

#include <QElapsedTimer>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <algorithm>
#include <cmath>

namespace rwp::ui {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr int kEllipsePoints = 240;
constexpr int kMaxTrajectoryPoints = 4000;
} // namespace

PhasePortrait::PhasePortrait(QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("phasePortrait"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    m_plot = new QCustomPlot(this);
    m_plot->setObjectName(QStringLiteral("phasePlot"));
    layout->addWidget(m_plot);
    m_plot->setAntialiasedElements(QCP::aePlottables | QCP::aeItems);
    m_plot->legend->setVisible(true);
    QFont small = font();
    small.setPointSize(std::max(7, static_cast<int>(std::lround(small.pointSizeF() * 0.9))));
    m_plot->legend->setFont(small);
    m_plot->legend->setBrush(QBrush(QColor(255, 255, 255, 210)));
    m_plot->axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignTop | Qt::AlignLeft);
    m_plot->setAutoAddPlottableToLegend(false);

    m_ellipse = new QCPCurve(m_plot->xAxis, m_plot->yAxis);
    m_ellipse->setName(QStringLiteral("safe set h(x) >= 0 (eq. 32)"));
    m_ellipse->setPen(QPen(QColor(0x2e, 0x7d, 0x32), 2.0));
    m_ellipse->setBrush(QColor(0x66, 0xbb, 0x6a, 40));
    m_ellipse->addToLegend();

    m_trajectory = new QCPCurve(m_plot->xAxis, m_plot->yAxis);
    m_trajectory->setName(QStringLiteral("trajectory"));
    m_trajectory->setPen(QPen(QColor(0x15, 0x65, 0xc0), 1.2));
    m_trajectory->addToLegend();

    m_head = m_plot->addGraph();
    m_head->setName(QStringLiteral("now"));
    m_head->setLineStyle(QCPGraph::lsNone);
    m_head->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, QColor(0xc6, 0x28, 0x28), 9));
    m_head->addToLegend();

    auto vline = [this] {
        auto* l = new QCPItemStraightLine(m_plot);
        l->setPen(QPen(QColor(0xc6, 0x28, 0x28), 1.0, Qt::DashLine));
        return l;
    };
    m_discreteHigh = vline();
    m_discreteLow = vline();
    QCPGraph* dLegend = m_plot->addGraph();
    dLegend->setName(QStringLiteral("|alpha| = alpha_max (B_d = 0, eq. 37)"));
    dLegend->setPen(QPen(QColor(0xc6, 0x28, 0x28), 1.0, Qt::DashLine));
    dLegend->addToLegend();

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
    m_plot->xAxis->setRange(-0.15, 0.15);
    m_plot->yAxis->setRange(-4, 4);
    setAngleUnit(AngleUnit::Radian);
    updateBoundary();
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
    m_discreteHigh->point1->setCoords(am, 0.0);
    m_discreteHigh->point2->setCoords(am, 1.0);
    m_discreteLow->point1->setCoords(-am, 0.0);
    m_discreteLow->point2->setCoords(-am, 1.0);
    m_info->setText(QStringLiteral("alpha_max = %1 %2,  c2 = %3 s²\nboundary: alpha² + c2·alpha_dot² = alpha_max²")
                        .arg(formatValue(am), angleName(m_unit), formatValue(m_c2)));
    m_dirty = true;
}

int PhasePortrait::trajectoryPointCount() const { return m_trajectory->data()->size(); }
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
    const std::uint64_t stride = std::max<std::uint64_t>(1, n / kMaxTrajectoryPoints + 1);
    QVector<QCPCurveData> pts;
    pts.reserve(static_cast<qsizetype>(n / stride + 2));
    double xmax = 1.4 * m_alphaMax * f;
    double ymax = 1.3 * m_alphaMax / std::sqrt(std::max(m_c2, 1e-12)) * f;
    double k = 0.0;
    for (std::uint64_t i = first; i < end; i += stride) {
        const device::Sample& s = m_history->store().at(i);
        const double x = static_cast<double>(s.alpha) * f;
        const double y = static_cast<double>(s.alphaDot) * f;
        pts.push_back(QCPCurveData(k, x, y));
        k += 1.0;
        xmax = std::max(xmax, std::fabs(x) * 1.1);
        ymax = std::max(ymax, std::fabs(y) * 1.1);
    }
    QVector<double> hx;
    QVector<double> hy;
    if (end > first) {
        const device::Sample& s = m_history->store().at(end - 1);
        if (pts.isEmpty() || (end - 1 - first) % stride != 0) {
            pts.push_back(QCPCurveData(k, static_cast<double>(s.alpha) * f, static_cast<double>(s.alphaDot) * f));
        }
        hx << static_cast<double>(s.alpha) * f;
        hy << static_cast<double>(s.alphaDot) * f;
    }
    m_trajectory->data()->set(pts, true);
    m_head->setData(hx, hy, true);
    // keep the ellipse large and centred; the axes only grow for excursions
    const QCPRange xr = m_plot->xAxis->range();
    const QCPRange yr = m_plot->yAxis->range();
    if (xmax > xr.upper || xmax < 0.6 * xr.upper || force || m_dirty) {
        m_plot->xAxis->setRange(-xmax, xmax);
    }
    if (ymax > yr.upper || ymax < 0.6 * yr.upper || force || m_dirty) {
        m_plot->yAxis->setRange(-ymax, ymax);
    }
    m_plot->replot(QCustomPlot::rpImmediateRefresh);
    m_drawnEnd = tEnd;
    m_dirty = false;
    m_lastReplotMs = static_cast<double>(timer.nsecsElapsed()) * 1e-6;
    return true;
}

} // namespace rwp::ui
