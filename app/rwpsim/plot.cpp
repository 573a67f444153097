#include "app/rwpsim/plot.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#ifdef RWP_HAVE_QT
#include <QApplication>
#include <QFont>
#include <QPen>
#include <QVector>
#include <qcustomplot.h>

#include <clocale>
#include <memory>
#endif

namespace rwpsim {

namespace {

std::string lowerExtension(const std::string& path) {
    const std::size_t dot = path.rfind('.');
    if (dot == std::string::npos) {
        return {};
    }
    std::string e = path.substr(dot + 1);
    std::transform(e.begin(), e.end(), e.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return e;
}

} // namespace

bool isPlotPath(const std::string& path) {
    const std::string e = lowerExtension(path);
    return e == "png" || e == "pdf";
}

#ifdef RWP_HAVE_QT

namespace {

/// The QApplication for offscreen rendering, created on first use only (plotting is optional).
void ensureApplication() {
    if (QApplication::instance() != nullptr) {
        return;
    }
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
        qputenv("QT_QPA_PLATFORM", "offscreen");
    }
    static int argc = 1;
    static char name[] = "rwpsim";
    static char* argv[] = {name, nullptr};
    static std::unique_ptr<QApplication> app = std::make_unique<QApplication>(argc, argv);
    // Qt switches LC_NUMERIC to the user's locale; number formatting after plotting must stay "C".
    std::setlocale(LC_NUMERIC, "C");
}

constexpr int kWidth = 1100; // legends sit right of the plots

QCPAxisRect* addRect(QCustomPlot& plot, int row, QCPMarginGroup* group, const QString& yLabel,
                     double t0, double t1, bool xLabel) {
    auto* rect = new QCPAxisRect(&plot);
    plot.plotLayout()->addElement(row, 0, rect);
    rect->setMarginGroup(QCP::msLeft | QCP::msRight, group);
    rect->axis(QCPAxis::atLeft)->setLabel(yLabel);
    rect->axis(QCPAxis::atBottom)->setRange(t0, t1);
    if (xLabel) {
        rect->axis(QCPAxis::atBottom)->setLabel("t [s]");
    }
    for (QCPAxis* ax : rect->axes()) {
        ax->setLayer("axes");
        ax->grid()->setLayer("grid");
    }
    return rect;
}

/// The legend of a row sits right of its plot (never on the points or lines).
QCPLegend* addLegend(QCustomPlot& plot, int row) {
    auto* legend = new QCPLegend;
    plot.plotLayout()->addElement(row, 1, legend);
    plot.plotLayout()->setColumnStretchFactor(0, 1.0);
    plot.plotLayout()->setColumnStretchFactor(1, 0.001);
    legend->setLayer("legend");
    QFont f = legend->font();
    f.setPointSize(8);
    legend->setFont(f);
    legend->setBorderPen(QPen(Qt::NoPen));
    legend->setBrush(QBrush(Qt::white));
    return legend;
}

/// Room around [lo, hi] so that no peak touches the frame; always includes 0 - margin.
QCPRange padded(const QCPRange& r, double minHalf) {
    const double span = std::max(r.upper - r.lower, 1e-12);
    return QCPRange(std::min(r.lower - 0.08 * span, -minHalf), std::max(r.upper + 0.08 * span, minHalf));
}

// Okabe-Ito colours (colour-blind safe); dash styles differ within a plot.
const QColor kBlue(0x00, 0x72, 0xB2);
const QColor kOrange(0xE6, 0x9F, 0x00);
const QColor kVermillion(0xD5, 0x5E, 0x00);
const QColor kGreen(0x00, 0x9E, 0x73);
const QColor kBlack(0x00, 0x00, 0x00);

QCPGraph* addGraph(QCustomPlot& plot, QCPAxisRect* rect, QCPLegend* legend, const QString& name,
                   const QVector<double>& x, const QVector<double>& y, const QPen& pen) {
    QCPGraph* g = plot.addGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
    g->setData(x, y, true);
    g->setPen(pen);
    g->setName(name);
    if (legend != nullptr) {
        g->addToLegend(legend);
    }
    return g;
}

void save(QCustomPlot& plot, const std::string& path, int height) {
    const QString qpath = QString::fromStdString(path);
    const std::string ext = lowerExtension(path);
    bool ok = false;
    if (ext == "png") {
        ok = plot.savePng(qpath, kWidth, height, 1.0);
    } else if (ext == "pdf") {
        ok = plot.savePdf(qpath, kWidth, height);
    } else {
        throw std::runtime_error("--plot: file must end in .png or .pdf: " + path);
    }
    if (!ok) {
        throw std::runtime_error("--plot: could not write " + path);
    }
}

void addTitle(QCustomPlot& plot, const std::string& title) {
    plot.plotLayout()->insertRow(0);
    auto* t = new QCPTextElement(&plot, QString::fromStdString(title),
                                 QFont("sans", 11, QFont::Bold));
    plot.plotLayout()->addElement(0, 0, t);
}

} // namespace

void plotRun(const rwp::sim::Scenario& s, const rwp::sim::RunResult& r, const std::string& path,
             const std::string& title) {
    if (!isPlotPath(path)) {
        throw std::runtime_error("--plot: file must end in .png or .pdf: " + path);
    }
    if (r.log.empty()) {
        throw std::runtime_error("--plot: the run has no samples");
    }
    ensureApplication();
    QCustomPlot plot;
    plot.setAutoAddPlottableToLegend(false);
    plot.plotLayout()->clear();
    auto* group = new QCPMarginGroup(&plot);

    const auto n = static_cast<int>(r.log.size());
    QVector<double> t(n), alpha(n), ref(n), amaxP(n), amaxN(n), barrier(n), zero(n), u(n), unom(n);
    for (int i = 0; i < n; ++i) {
        const rwp::sim::Sample& smp = r.log[static_cast<std::size_t>(i)];
        t[i] = smp.t;
        alpha[i] = smp.alpha;
        ref[i] = smp.alphaRef;
        amaxP[i] = s.alphaMax;
        amaxN[i] = -s.alphaMax;
        barrier[i] = smp.barrier;
        zero[i] = 0.0;
        u[i] = smp.u;
        unom[i] = smp.uNom;
    }
    const double t0 = t.front();
    const double t1 = t.back();
    const bool discrete = s.mode == rwp::control::Mode::LqrDiscreteCbf ||
                          (s.mode == rwp::control::Mode::LqrOnly &&
                           s.effectiveNominal() == rwp::control::Nominal::Discrete);

    QCPAxisRect* ra = addRect(plot, 0, group, "alpha [rad]", t0, t1, false);
    QCPLegend* la = addLegend(plot, 0);
    addGraph(plot, ra, la, "alpha_ref", t, ref, QPen(kBlack, 1.0, Qt::DashLine));
    addGraph(plot, ra, la, "+-alpha_max", t, amaxP, QPen(kVermillion, 1.2, Qt::DashDotLine));
    addGraph(plot, ra, nullptr, "", t, amaxN, QPen(kVermillion, 1.2, Qt::DashDotLine));
    addGraph(plot, ra, la, "alpha", t, alpha, QPen(kBlue, 1.6));
    ra->axis(QCPAxis::atLeft)->rescale();
    ra->axis(QCPAxis::atLeft)->setRange(padded(ra->axis(QCPAxis::atLeft)->range(), 0.16));

    // the barrier axis always shows some of the negative (unsafe) side
    const bool ecbf = s.cbfForm == rwp::control::CbfForm::Ecbf;
    QCPAxisRect* rb = addRect(plot, 1, group, ecbf ? "alpha_max - |alpha| [rad]" : discrete ? "B_d [rad]" : "h(x)", t0, t1, false);
    QCPLegend* lb = addLegend(plot, 1);
    addGraph(plot, rb, lb, "0 (below: unsafe)", t, zero, QPen(kVermillion, 1.0, Qt::DashDotLine));
    addGraph(plot, rb, lb, ecbf ? "h0 = alpha_max - |alpha| (ECBF)" : discrete ? "B_d (eq. 37)" : "h(x) (eq. 32)", t, barrier, QPen(kGreen, 1.6));
    rb->axis(QCPAxis::atLeft)->rescale();
    {
        const QCPRange br = rb->axis(QCPAxis::atLeft)->range();
        const double span = std::max(br.upper - br.lower, 1e-9);
        rb->axis(QCPAxis::atLeft)->setRange(std::min(br.lower, 0.0) - 0.12 * span, br.upper + 0.08 * span);
    }

    // u switches every step: per-10 ms mean, with the min/max of each 10 ms as a light band
    QVector<double> bt, umean, umin, umax, unmean;
    {
        const double bin = 0.01;
        int i = 0;
        while (i < n) {
            const double tb = t[i];
            double su = 0.0;
            double sn = 0.0;
            double lo = u[i];
            double hi = u[i];
            int k = 0;
            for (; i < n && t[i] < tb + bin; ++i, ++k) {
                su += u[i];
                sn += unom[i];
                lo = std::min(lo, u[i]);
                hi = std::max(hi, u[i]);
            }
            bt << tb + 0.5 * bin;
            umean << su / k;
            unmean << sn / k;
            umin << lo;
            umax << hi;
        }
    }
    QCPAxisRect* ru = addRect(plot, 2, group, "u [duty]", t0, t1, true);
    QCPLegend* lu = addLegend(plot, 2);
    QColor band = kBlue;
    band.setAlpha(35);
    QCPGraph* gLo = addGraph(plot, ru, nullptr, "", bt, umin, QPen(Qt::NoPen));
    QCPGraph* gHi = addGraph(plot, ru, lu, "u: min..max per 10 ms", bt, umax, QPen(Qt::NoPen));
    gHi->setBrush(band);
    gHi->setChannelFillGraph(gLo);
    addGraph(plot, ru, lu, "u (10 ms mean)", bt, umean, QPen(kBlue, 1.3));
    // u_nom last: drawn above u, dashed in a contrasting colour
    addGraph(plot, ru, lu, "u_nom (LQR alone, 10 ms mean)", bt, unmean, QPen(kOrange, 1.4, Qt::DashLine));
    ru->axis(QCPAxis::atLeft)->setRange(-1.1 * s.uMax, 1.1 * s.uMax);

    // The barrier is only enforced after cbf.start_s: mark it.
    if (s.mode != rwp::control::Mode::LqrOnly) {
        for (QCPAxisRect* rect : {ra, rb, ru}) {
            auto* line = new QCPItemStraightLine(&plot);
            line->setClipAxisRect(rect);
            line->point1->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
            line->point2->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
            line->point1->setCoords(s.cbfStartS, 0.0);
            line->point2->setCoords(s.cbfStartS, 1.0);
            line->setPen(QPen(QColor(150, 150, 150), 1.0, Qt::DotLine));
        }
    }
    addTitle(plot, title);
    save(plot, path, 820);
}

void plotSweep(const std::string& param, const std::vector<double>& values,
               const std::vector<rwp::sim::Metrics>& metrics, const std::string& path,
               const std::string& title, bool logX) {
    if (!isPlotPath(path)) {
        throw std::runtime_error("--plot: file must end in .png or .pdf: " + path);
    }
    if (values.empty() || values.size() != metrics.size()) {
        throw std::runtime_error("--plot: nothing to plot");
    }
    ensureApplication();
    QCustomPlot plot;
    plot.setAutoAddPlottableToLegend(false);
    plot.plotLayout()->clear();
    auto* group = new QCPMarginGroup(&plot);
    const auto n = static_cast<int>(values.size());
    QVector<double> x(n), amax(n), lim(n), active(n), viol(n);
    for (int i = 0; i < n; ++i) {
        const auto iu = static_cast<std::size_t>(i);
        x[i] = values[iu];
        amax[i] = metrics[iu].maxAbsAlpha;
        lim[i] = metrics[iu].alphaMax;
        active[i] = metrics[iu].qpActiveFraction;
        viol[i] = static_cast<double>(metrics[iu].safetyViolations);
    }
    const double x0 = *std::min_element(values.begin(), values.end());
    const double x1 = *std::max_element(values.begin(), values.end());
    const QString xl = QString::fromStdString(param);

    QCPAxisRect* ra = addRect(plot, 0, group, "max |alpha| [rad]", x0, x1, false);
    QCPLegend* la = addLegend(plot, 0);
    addGraph(plot, ra, la, "alpha_max", x, lim, QPen(kVermillion, 1.2, Qt::DashDotLine));
    QCPGraph* g = addGraph(plot, ra, la, "max |alpha| (t >= cbf.start_s)", x, amax,
                           QPen(kBlue, 1.6));
    g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, 5));
    // log scale: the interesting part is near alpha_max, a fallen pendulum is at ~5 rad
    ra->axis(QCPAxis::atLeft)->setScaleType(QCPAxis::stLogarithmic);
    ra->axis(QCPAxis::atLeft)->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
    ra->axis(QCPAxis::atLeft)->rescale();
    QCPRange yr = ra->axis(QCPAxis::atLeft)->range();
    ra->axis(QCPAxis::atLeft)->setRange(yr.lower / 1.3, yr.upper * 1.3);

    QCPAxisRect* rb = addRect(plot, 1, group, "QP active fraction", x0, x1, false);
    QCPLegend* lb = addLegend(plot, 1);
    QCPGraph* gb = addGraph(plot, rb, lb, "intervention (barrier active)", x, active,
                            QPen(kGreen, 1.6));
    gb->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, 5));
    rb->axis(QCPAxis::atLeft)->rescale();
    QCPRange br = rb->axis(QCPAxis::atLeft)->range();
    rb->axis(QCPAxis::atLeft)->setRange(-0.05 * std::max(br.upper, 0.01), std::max(br.upper * 1.1, 0.01));

    QCPAxisRect* rc = addRect(plot, 2, group, "violating samples", x0, x1, false);
    rc->axis(QCPAxis::atBottom)->setLabel(xl);
    QCPLegend* lc = addLegend(plot, 2);
    QCPGraph* gc = addGraph(plot, rc, lc, "samples with |alpha| > alpha_max", x, viol,
                            QPen(kVermillion, 1.6));
    gc->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssSquare, 5));
    rc->axis(QCPAxis::atLeft)->rescale();
    QCPRange cr = rc->axis(QCPAxis::atLeft)->range();
    rc->axis(QCPAxis::atLeft)->setRange(-0.05 * std::max(cr.upper, 1.0), std::max(cr.upper * 1.1, 1.0));

    if (logX) {
        for (QCPAxisRect* rect : {ra, rb, rc}) {
            rect->axis(QCPAxis::atBottom)->setScaleType(QCPAxis::stLogarithmic);
            rect->axis(QCPAxis::atBottom)->setTicker(
                QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
        }
    }
    addTitle(plot, title);
    save(plot, path, 760);
}

#else // !RWP_HAVE_QT

void plotRun(const rwp::sim::Scenario&, const rwp::sim::RunResult&, const std::string&,
             const std::string&) {
    throw std::runtime_error("--plot: this rwpsim was built without Qt (RWP_BUILD_QT=OFF)");
}

void plotSweep(const std::string&, const std::vector<double>&,
               const std::vector<rwp::sim::Metrics>&, const std::string&, const std::string&,
               bool) {
    throw std::runtime_error("--plot: this rwpsim was built without Qt (RWP_BUILD_QT=OFF)");
}

#endif

} // namespace rwpsim
