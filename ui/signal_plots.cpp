#include "ui/signal_plots.hpp"

#include "ui/palette.hpp"
#include "ui/plot_lines.hpp"

#include <QElapsedTimer>
#include <QFileInfo>
#include <QVBoxLayout>
#include <qcustomplot.h>

#ifdef RWP_HAVE_QT_SVG
#include <QSvgGenerator>
#endif

#include <algorithm>
#include <cmath>
#include <limits>

namespace rwp::ui {

namespace {

// Okabe-Ito (ui/palette.hpp); within one plot no two series share colour and dash.
const QColor kAlphaColor = palette::blue();
const QColor kRefColor = palette::black();
const QColor kLimitColor = palette::vermillion();
const QColor kBarrierColor = palette::bluishGreen();
const QColor kUColor = palette::blue();
const QColor kUNomColor = palette::orange();
const QColor kActiveColor = palette::reddishPurple();
const QColor kWheelColor = palette::bluishGreen();
const QColor kULimitColor = palette::grey();
/// The unsafe side: hatched (reads without colour), lightly tinted.
QBrush unsafeBrush() {
    QColor c = palette::vermillion();
    c.setAlpha(70);
    return QBrush(c, Qt::BDiagPattern);
}

constexpr double kBig = 1e9;

QCPItemRect* shade(QCustomPlot* plot, QCPAxisRect* r) {
    auto* item = new QCPItemRect(plot);
    item->setLayer(QStringLiteral("shading"));
    item->setClipAxisRect(r);
    for (QCPItemPosition* p : {item->topLeft, item->bottomRight}) {
        p->setAxisRect(r);
        p->setAxes(r->axis(QCPAxis::atBottom), r->axis(QCPAxis::atLeft));
        p->setTypeX(QCPItemPosition::ptAxisRectRatio);
        p->setTypeY(QCPItemPosition::ptPlotCoords);
    }
    item->topLeft->setCoords(-0.1, 0.0);
    item->bottomRight->setCoords(1.1, 0.0);
    item->setPen(Qt::NoPen);
    item->setBrush(unsafeBrush());
    item->setSelectable(false);
    return item;
}

QCPItemStraightLine* hline(QCustomPlot* plot, QCPAxisRect* r, const QPen& pen) {
    auto* line = new QCPItemStraightLine(plot);
    line->setLayer(QStringLiteral("shading"));
    line->setClipAxisRect(r);
    for (QCPItemPosition* p : {line->point1, line->point2}) {
        p->setAxisRect(r);
        p->setAxes(r->axis(QCPAxis::atBottom), r->axis(QCPAxis::atLeft));
        p->setTypeX(QCPItemPosition::ptAxisRectRatio);
        p->setTypeY(QCPItemPosition::ptPlotCoords);
    }
    line->point1->setCoords(0.0, 0.0);
    line->point2->setCoords(1.0, 0.0);
    line->setPen(pen);
    line->setSelectable(false);
    return line;
}

void setY(QCPItemStraightLine* l, double y) {
    l->point1->setCoords(0.0, y);
    l->point2->setCoords(1.0, y);
}

} // namespace

SignalPlots::SignalPlots(QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("signalPlots"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    m_plot = new QCustomPlot(this);
    m_plot->setObjectName(QStringLiteral("signalPlot"));
    m_plot->setFocusPolicy(Qt::StrongFocus);
    layout->addWidget(m_plot);
    build();
}

SignalPlots::~SignalPlots() = default;

void SignalPlots::build() {
    m_plot->setAutoAddPlottableToLegend(false);
    m_plot->plotLayout()->clear();
    m_plot->plotLayout()->setRowSpacing(2);
    m_plot->plotLayout()->setColumnSpacing(4);
    m_plot->setNotAntialiasedElements(QCP::aeAll);
    m_plot->setPlottingHint(QCP::phFastPolylines, true);
    m_plot->setPlottingHint(QCP::phCacheLabels, true);
    // drag pans time, wheel zooms it (Ctrl + wheel: the value axis under the mouse); any of them
    // freezes the view (onXRangeChanged), double-click returns to live
    m_plot->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
    m_plot->addLayer(QStringLiteral("shading"), m_plot->layer(QStringLiteral("grid")), QCustomPlot::limAbove);
    auto* group = new QCPMarginGroup(m_plot);
    QFont tickFont = font();
    tickFont.setPointSize(std::max(7, static_cast<int>(std::lround(tickFont.pointSizeF() * 0.9))));
    QFont legendFont = tickFont;

    for (int row = 0; row < 4; ++row) {
        auto* r = new QCPAxisRect(m_plot);
        m_plot->plotLayout()->addElement(row, 0, r);
        r->setMarginGroup(QCP::msLeft | QCP::msRight, group);
        r->setRangeDrag(Qt::Horizontal);
        r->setRangeZoom(Qt::Horizontal);
        r->setAutoMargins(QCP::msLeft | QCP::msRight | (row == 3 ? QCP::msBottom : QCP::msNone));
        r->setMargins(QMargins(0, row == 0 ? 6 : 2, 0, row == 3 ? 0 : 2));
        r->setMinimumMargins(QMargins(0, 0, 0, 0));
        for (QCPAxis* ax : r->axes()) {
            ax->setLayer(QStringLiteral("axes"));
            ax->grid()->setLayer(QStringLiteral("grid"));
            ax->setTickLabelFont(tickFont);
            ax->setLabelFont(tickFont);
        }
        QCPAxis* x = r->axis(QCPAxis::atBottom);
        if (row != 3) {
            x->setTickLabels(false);
            x->setTicks(true);
        } else {
            x->setLabel(QStringLiteral("t [s]"));
        }
        r->axis(QCPAxis::atLeft)->setPadding(2);
        // right axis everywhere (volts on the u plot, blank elsewhere) so rects line up
        QCPAxis* right = r->axis(QCPAxis::atRight);
        right->setVisible(true);
        right->setTickLabels(row == 2);
        right->setTicks(row == 2);
        right->setBasePen(row == 2 ? right->basePen() : QPen(Qt::NoPen));
        // the legend sits right of its plot, never on the data (View > Legends hides them)
        auto* legend = new QCPLegend;
        m_plot->plotLayout()->addElement(row, 1, legend);
        legend->setLayer(QStringLiteral("legend"));
        legend->setFont(legendFont);
        legend->setBrush(QBrush(Qt::white));
        legend->setBorderPen(QPen(Qt::NoPen));
        legend->setFillOrder(QCPLayoutGrid::foRowsFirst);
        legend->setWrap(0);
        legend->setIconSize(16, 10);
        legend->setMargins(QMargins(5, 2, 5, 3));
        legend->setRowSpacing(2);
        legend->setColumnSpacing(10);
        m_rects[static_cast<std::size_t>(row)] = Rect{r, legend, true};
        connect(x, qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this,
                &SignalPlots::onXRangeChanged);
    }
    m_plot->plotLayout()->setColumnStretchFactor(0, 1.0);
    m_plot->plotLayout()->setColumnStretchFactor(1, 0.001); // the legends take only what they need
    auto graph = [this](int row, const QString& name, const QPen& pen, bool legend) {
        QCPAxisRect* r = m_rects[static_cast<std::size_t>(row)].rect;
        // dense min/max lines are stroked in short pieces (ui/plot_lines.hpp)
        QCPGraph* g = new ChunkedGraph(r->axis(QCPAxis::atBottom), r->axis(QCPAxis::atLeft));
        g->setName(name);
        g->setPen(pen);
        g->setAdaptiveSampling(false); // the history decimates already
        if (legend) {
            g->addToLegend(m_rects[static_cast<std::size_t>(row)].legend);
        }
        return g;
    };
    QCPAxisRect* ra = m_rects[0].rect;
    QCPAxisRect* rb = m_rects[1].rect;
    QCPAxisRect* ru = m_rects[2].rect;

    m_unsafeHigh = shade(m_plot, ra);
    m_unsafeLow = shade(m_plot, ra);
    m_alphaMaxHigh = hline(m_plot, ra, QPen(kLimitColor, 1.0, Qt::DashDotLine));
    m_alphaMaxLow = hline(m_plot, ra, QPen(kLimitColor, 1.0, Qt::DashDotLine));
    m_unsafeBarrier = shade(m_plot, rb);
    m_barrierZero = hline(m_plot, rb, QPen(kLimitColor, 1.0, Qt::DashDotLine));
    m_uMaxHigh = hline(m_plot, ru, QPen(kULimitColor, 1.0, Qt::DotLine));
    m_uMaxLow = hline(m_plot, ru, QPen(kULimitColor, 1.0, Qt::DotLine));

    m_alphaRef = graph(0, tr("alpha_ref (reference)"), QPen(kRefColor, 1.0, Qt::DashLine), true);
    m_alpha = graph(0, tr("alpha (pendulum)"), QPen(kAlphaColor, 1.4), true);
    m_limitLegendAlpha = graph(0, tr("±alpha_max (hatched: unsafe)"),
                               QPen(kLimitColor, 1.0, Qt::DashDotLine), true);
    m_limitLegendAlpha->setBrush(unsafeBrush());
    m_barrier = graph(1, QStringLiteral("h(x)"), QPen(kBarrierColor, 1.4), true);
    m_barrierLegendZero = graph(1, tr("0 (below: unsafe)"), QPen(kLimitColor, 1.0, Qt::DashDotLine), true);
    m_barrierLegendZero->setBrush(unsafeBrush());
    // u_nom is drawn after (above) u, dashed in a contrasting colour, so it shows where they differ
    m_u = graph(2, tr("u (to the motor)"), QPen(kUColor, 1.2), true);
    m_uNom = graph(2, tr("u_nom (LQR alone)"), QPen(kUNomColor, 1.4, Qt::DashLine), true);
    m_active = graph(2, tr("filter changed u"), QPen(kActiveColor, 5.0, Qt::SolidLine, Qt::FlatCap), true);
    m_limitLegendU = graph(2, tr("±u_max"), QPen(kULimitColor, 1.0, Qt::DotLine), true);
    m_wheel = graph(3, tr("theta_dot (wheel)"), QPen(kWheelColor, 1.2), true);
    // room below the text: QCustomPlot measures it with the widget's metrics and draws with the
    // buffer's, which cut descenders and underscores on some screens
    for (Rect& r : m_rects) {
        for (int i = 0; i < r.legend->itemCount(); ++i) {
            r.legend->item(i)->setMargins(QMargins(5, 1, 5, 4));
        }
    }

    // the volts axis follows the duty axis
    QCPAxis* duty = ru->axis(QCPAxis::atLeft);
    connect(duty, qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this, [this, ru](const QCPRange& r) {
        ru->axis(QCPAxis::atRight)->setRange(r.lower * m_supply, r.upper * m_supply);
    });
    for (std::size_t i = 0; i < m_rects.size(); ++i) {
        m_rects[i].rect->axis(QCPAxis::atLeft)->setRange(-1.0, 1.0);
    }
    duty->setRange(-1.2, 1.2);

    m_pausedText = new QCPItemText(m_plot);
    m_pausedText->setLayer(QStringLiteral("legend"));
    m_pausedText->setClipToAxisRect(false);
    m_pausedText->position->setAxisRect(ra);
    m_pausedText->position->setType(QCPItemPosition::ptAxisRectRatio);
    m_pausedText->position->setCoords(1.0, 0.0);
    m_pausedText->setPositionAlignment(Qt::AlignTop | Qt::AlignRight);
    m_pausedText->setText(tr("PAUSED VIEW: data keeps coming in; double-click or Space for live"));
    m_pausedText->setColor(Qt::white);
    m_pausedText->setBrush(QColor(0x37, 0x47, 0x4f, 210));
    m_pausedText->setPadding(QMargins(6, 2, 6, 2));
    m_pausedText->setFont(legendFont);
    m_pausedText->setVisible(false);

    connect(m_plot, &QCustomPlot::mouseDoubleClick, this, [this](QMouseEvent*) {
        for (Rect& r : m_rects) {
            r.autoY = true;
        }
        setLive(true);
    });
    connect(m_plot, &QCustomPlot::mouseWheel, this, [this](QWheelEvent* e) {
        // Ctrl + wheel zooms the value axis of the plot under the mouse; plain wheel zooms time.
        const bool vertical = (e->modifiers() & Qt::ControlModifier) != 0;
        for (Rect& r : m_rects) {
            r.rect->setRangeZoom(vertical ? Qt::Vertical : Qt::Horizontal);
            if (vertical && r.rect->rect().contains(e->position().toPoint())) {
                r.autoY = false;
            }
        }
    });
    updateLabels();
    updateLimitItems();
}

void SignalPlots::setHistory(const PlotHistory* history) {
    m_history = history;
    m_dirty = true;
}

void SignalPlots::setWindowLength(double seconds) {
    m_window = std::clamp(seconds, 0.5, 720.0);
    m_dirty = true;
}

void SignalPlots::setFitRange(double t0, double t1) {
    m_fitT0 = t0;
    m_fitT1 = t1;
    m_dirty = true;
}

void SignalPlots::setAngleUnit(AngleUnit u) {
    if (u == m_unit) {
        return;
    }
    const double k = angleFactor(u) / angleFactor(m_unit);
    m_unit = u;
    for (int row : {0, 3}) {
        QCPAxis* y = m_rects[static_cast<std::size_t>(row)].rect->axis(QCPAxis::atLeft);
        y->setRange(y->range().lower * k, y->range().upper * k);
    }
    updateLabels();
    updateLimitItems();
    m_dirty = true;
}

void SignalPlots::setLimits(double alphaMax, double uMax, double supplyVolts) {
    m_alphaMax = alphaMax;
    m_uMax = uMax;
    m_supply = supplyVolts;
    updateLimitItems();
    QCPAxis* duty = m_rects[2].rect->axis(QCPAxis::atLeft);
    duty->setRange(-1.2 * std::max(uMax, 0.05), 1.2 * std::max(uMax, 0.05));
    m_dirty = true;
}

void SignalPlots::setBarrierMode(protocol::ControlMode mode) {
    if (mode == m_barrierMode) {
        return;
    }
    m_barrierMode = mode;
    m_rects[1].autoY = true;
    updateLabels();
    m_dirty = true;
}

void SignalPlots::updateLabels() {
    const QString a = angleName(m_unit);
    const bool discrete = m_barrierMode == protocol::ControlMode::LqrDiscreteCbf;
    m_rects[0].rect->axis(QCPAxis::atLeft)->setLabel(QStringLiteral("alpha [%1]").arg(a));
    m_rects[1].rect->axis(QCPAxis::atLeft)->setLabel(
        discrete ? QStringLiteral("B_d [%1]").arg(a) : QStringLiteral("h(x) [-]"));
    m_barrier->setName(discrete ? tr("B_d (margin, eq. 37)")
                                : tr("h(x) (margin, eq. 32)"));
    m_rects[2].rect->axis(QCPAxis::atLeft)->setLabel(tr("u [duty]"));
    m_rects[2].rect->axis(QCPAxis::atRight)->setLabel(tr("voltage = u × %1 V [V]").arg(m_supply, 0, 'g', 3));
    m_rects[3].rect->axis(QCPAxis::atLeft)->setLabel(tr("wheel [%1/s]").arg(a));
}

void SignalPlots::updateLimitItems() {
    const double f = angleFactor(m_unit);
    const double am = m_alphaMax * f;
    m_unsafeHigh->topLeft->setCoords(-0.1, kBig);
    m_unsafeHigh->bottomRight->setCoords(1.1, am);
    m_unsafeLow->topLeft->setCoords(-0.1, -am);
    m_unsafeLow->bottomRight->setCoords(1.1, -kBig);
    setY(m_alphaMaxHigh, am);
    setY(m_alphaMaxLow, -am);
    m_unsafeBarrier->topLeft->setCoords(-0.1, 0.0);
    m_unsafeBarrier->bottomRight->setCoords(1.1, -kBig);
    setY(m_barrierZero, 0.0);
    setY(m_uMaxHigh, m_uMax);
    setY(m_uMaxLow, -m_uMax);
    m_dirty = true;
}

void SignalPlots::setReplay(bool replay) {
    // a file does not record anything: no "still recording" overlay over it (issue 23)
    m_replay = replay;
    m_pausedText->setVisible(!m_live && !m_replay);
    m_dirty = true;
}

void SignalPlots::setLive(bool live) {
    if (live == m_live) {
        return;
    }
    m_live = live;
    m_pausedText->setVisible(!live && !m_replay);
    m_dirty = true;
    emit liveChanged(live);
}

void SignalPlots::showRange(double t0, double t1) {
    setLive(false);
    m_settingRange = true;
    for (Rect& r : m_rects) {
        r.rect->axis(QCPAxis::atBottom)->setRange(t0, t1);
    }
    m_settingRange = false;
    m_dirty = true;
}

double SignalPlots::viewStart() const { return m_rects[0].rect->axis(QCPAxis::atBottom)->range().lower; }
double SignalPlots::viewEnd() const { return m_rects[0].rect->axis(QCPAxis::atBottom)->range().upper; }

void SignalPlots::onXRangeChanged() {
    if (m_settingRange) {
        return;
    }
    // The user dragged or zoomed one time axis: all follow, and the view stops scrolling.
    auto* src = qobject_cast<QCPAxis*>(sender());
    if (src == nullptr) {
        return;
    }
    const QCPRange r = src->range();
    m_settingRange = true;
    for (Rect& rect : m_rects) {
        QCPAxis* x = rect.rect->axis(QCPAxis::atBottom);
        if (x != src) {
            x->setRange(r);
        }
    }
    m_settingRange = false;
    setLive(false);
    m_dirty = true;
}

void SignalPlots::fill(QCPGraph* g, const std::vector<PlotPoint>& pts) {
    static_assert(sizeof(PlotPoint) == sizeof(QCPGraphData), "same layout: key, value");
    QVector<QCPGraphData> v(static_cast<qsizetype>(pts.size()));
    for (std::size_t i = 0; i < pts.size(); ++i) {
        v[static_cast<qsizetype>(i)] = QCPGraphData(pts[i].t, pts[i].v);
    }
    g->data()->set(v, true);
    m_lastPoints += pts.size();
}

void SignalPlots::autoscale(int row, double lo, double hi, double minSpan, bool symmetric) {
    Rect& r = m_rects[static_cast<std::size_t>(row)];
    if (!r.autoY || !std::isfinite(lo) || !std::isfinite(hi)) {
        return;
    }
    if (symmetric) {
        const double m = std::max({std::fabs(lo), std::fabs(hi), minSpan});
        lo = -m;
        hi = m;
    } else if (hi - lo < minSpan) {
        const double c = 0.5 * (hi + lo);
        lo = c - 0.5 * minSpan;
        hi = c + 0.5 * minSpan;
    }
    const double pad = 0.08 * (hi - lo);
    lo -= pad;
    hi += pad;
    QCPAxis* y = r.rect->axis(QCPAxis::atLeft);
    const QCPRange cur = y->range();
    // expand at once, shrink only when far too large (no jitter)
    const double span = cur.upper - cur.lower;
    const bool tooLarge = (hi - lo) < 0.55 * span;
    const bool outside = lo < cur.lower || hi > cur.upper;
    if (outside || tooLarge) {
        y->setRange(lo, hi);
    }
}

void SignalPlots::setLegendsVisible(bool on) {
    m_legendsVisible = on;
    for (Rect& r : m_rects) {
        r.legend->setVisible(on);
        // an invisible element keeps its column: let the column collapse
        r.legend->setMaximumSize(on ? QWIDGETSIZE_MAX : 0, QWIDGETSIZE_MAX);
    }
    m_plot->plotLayout()->setColumnSpacing(on ? 4 : 0);
    m_dirty = true;
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

QVector<SeriesStyle> SignalPlots::seriesStyles(int row) const {
    QVector<SeriesStyle> out;
    if (row < 0 || row >= static_cast<int>(m_rects.size())) {
        return out;
    }
    const QCPLegend* legend = m_rects[static_cast<std::size_t>(row)].legend;
    for (int i = 0; i < legend->itemCount(); ++i) {
        auto* item = qobject_cast<QCPPlottableLegendItem*>(legend->item(i));
        if (item == nullptr) {
            continue;
        }
        const QPen pen = item->plottable()->pen();
        out.push_back({item->plottable()->name(), pen.color(), pen.style(), pen.widthF()});
    }
    return out;
}

int SignalPlots::graphPointCount(int graph) const {
    const QCPGraph* g[] = {m_alpha, m_barrier, m_u, m_wheel, m_alphaRef, m_uNom, m_active};
    if (graph < 0 || graph >= 7) {
        return 0;
    }
    return g[graph]->data()->size();
}

bool SignalPlots::refresh(bool force) {
    if (m_history == nullptr) {
        return false;
    }
    const std::uint64_t end = m_history->store().endIndex();
    if (!force && !m_dirty && (end == m_drawnEnd || !m_live)) {
        return false;
    }
    QElapsedTimer timer;
    timer.start();
    m_lastPoints = 0;
    double t0 = viewStart();
    double t1 = viewEnd();
    if (m_live && fitsRange()) {
        // a recording shorter than the window: its whole span, filling as it plays
        t0 = m_fitT0;
        t1 = m_fitT1;
        m_settingRange = true;
        for (Rect& r : m_rects) {
            r.rect->axis(QCPAxis::atBottom)->setRange(t0, t1);
        }
        m_settingRange = false;
    } else if (m_live) {
        // fills from the left at the start, then scrolls with the newest sample
        t1 = m_history->empty() ? m_window
                                : std::max(m_history->lastTime(), m_history->firstTime() + m_window);
        t0 = t1 - m_window;
        m_settingRange = true;
        for (Rect& r : m_rects) {
            r.rect->axis(QCPAxis::atBottom)->setRange(t0, t1);
        }
        m_settingRange = false;
    }
    const int columns = std::max(50, m_rects[0].rect->width());
    const double fa = angleFactor(m_unit);
    const bool discrete = m_barrierMode == protocol::ControlMode::LqrDiscreteCbf;

    auto range = [](const std::vector<PlotPoint>& p, double* lo, double* hi) {
        for (const PlotPoint& q : p) {
            if (std::isfinite(q.v)) {
                *lo = std::min(*lo, q.v);
                *hi = std::max(*hi, q.v);
            }
        }
    };
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double lo = kInf;
    double hi = -kInf;
    m_history->decimate(Channel::Alpha, t0, t1, columns, fa, m_scratch);
    range(m_scratch, &lo, &hi);
    fill(m_alpha, m_scratch);
    m_history->decimate(Channel::AlphaRef, t0, t1, columns, fa, m_scratch);
    range(m_scratch, &lo, &hi);
    fill(m_alphaRef, m_scratch);
    autoscale(0, lo, hi, 1.35 * m_alphaMax * fa, true);

    lo = kInf;
    hi = -kInf;
    m_history->decimate(Channel::Barrier, t0, t1, columns, discrete ? fa : 1.0, m_scratch);
    range(m_scratch, &lo, &hi);
    fill(m_barrier, m_scratch);
    if (std::isfinite(lo)) {
        lo = std::min(lo, -0.12 * std::max(std::fabs(hi), 1e-6));
        hi = std::max(hi, 0.0);
    }
    autoscale(1, lo, hi, discrete ? 0.02 * fa : 1e-4, false);

    m_history->decimate(Channel::U, t0, t1, columns, 1.0, m_scratch);
    fill(m_u, m_scratch);
    m_history->decimate(Channel::UNom, t0, t1, columns, 1.0, m_scratch);
    fill(m_uNom, m_scratch);
    m_history->decimateFlag(Channel::CbfActive, t0, t1, columns, 1.1 * std::max(m_uMax, 0.05), m_scratch);
    fill(m_active, m_scratch);

    lo = kInf;
    hi = -kInf;
    m_history->decimate(Channel::ThetaDot, t0, t1, columns, fa, m_scratch);
    range(m_scratch, &lo, &hi);
    fill(m_wheel, m_scratch);
    autoscale(3, lo, hi, 5.0 * fa, true);

    m_plot->replot(QCustomPlot::rpImmediateRefresh);
    m_drawnEnd = end;
    m_drawnT0 = t0;
    m_drawnT1 = t1;
    m_dirty = false;
    m_lastReplotMs = static_cast<double>(timer.nsecsElapsed()) * 1e-6;
    return true;
}

bool SignalPlots::save(const QString& path, QString* error) {
    const QString ext = QFileInfo(path).suffix().toLower();
    const int w = std::max(m_plot->width(), 900);
    const int h = std::max(m_plot->height(), 700);
    bool ok = false;
    if (ext == QLatin1String("png")) {
        ok = m_plot->savePng(path, w, h, 2.0);
    } else if (ext == QLatin1String("pdf")) {
        ok = m_plot->savePdf(path, w, h);
    } else if (ext == QLatin1String("svg")) {
#ifdef RWP_HAVE_QT_SVG
        QSvgGenerator gen;
        gen.setFileName(path);
        gen.setSize(QSize(w, h));
        gen.setViewBox(QRect(0, 0, w, h));
        gen.setTitle(tr("RWP Bench signals"));
        QCPPainter painter;
        painter.begin(&gen);
        m_plot->toPainter(&painter, w, h);
        painter.end();
        ok = QFileInfo::exists(path);
#else
        if (error != nullptr) {
            *error = tr("SVG needs Qt Svg (qt6-svg-dev), which this build lacks; use PNG or PDF");
        }
        return false;
#endif
    } else {
        if (error != nullptr) {
            *error = tr("unknown format '.%1' (use .png, .pdf or .svg)").arg(ext);
        }
        return false;
    }
    if (!ok && error != nullptr) {
        *error = tr("could not write %1").arg(path);
    }
    return ok;
}

} // namespace rwp::ui
