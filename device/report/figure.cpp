// The figure of one recording (figure.hpp): layout, SVG and image.
#include "device/report/figure.hpp"

#include <QFont>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>
#include <limits>

namespace rwp::report::detail {

namespace {

// ---------------------------------------------------------------------------------------------
// Figures: one layout (pixel-space polylines and labels), two renderers (SVG for the HTML,
// QPainter into an image for the PDF).
// ---------------------------------------------------------------------------------------------


/// A "nice" tick step for a span.
double tickStep(double span, int wanted) {
    if (!(span > 0.0)) {
        return 1.0;
    }
    const double raw = span / wanted;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / mag;
    return mag * (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0);
}

/// Add one panel (y label, series over t) at row `row` of the figure.
void addPanel(Figure& fig, int row, const QString& yLabel, const std::vector<Series>& series,
              double t0, double t1) {
    const double left = 70.0;
    const double top = 22.0 + row * (fig.panelH + 52.0);
    fig.frameRects.emplace_back(left, top);
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const Series& s : series) {
        for (double v : s.v) {
            if (std::isfinite(v)) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
        }
    }
    if (!std::isfinite(lo)) {
        lo = -1.0;
        hi = 1.0;
    }
    if (hi - lo < 1e-12) {
        lo -= 0.5;
        hi += 0.5;
    }
    const double pad = 0.05 * (hi - lo);
    lo -= pad;
    hi += pad;
    if (!(t1 > t0)) {
        t1 = t0 + 1.0;
    }
    auto px = [&](double t) { return left + (t - t0) / (t1 - t0) * fig.panelW; };
    auto py = [&](double v) { return top + (hi - v) / (hi - lo) * fig.panelH; };
    // grid and ticks
    const double ys = tickStep(hi - lo, 4);
    for (double v = std::ceil(lo / ys) * ys; v <= hi; v += ys) {
        Polyline g;
        g.points = {{left, py(v)}, {left + fig.panelW, py(v)}};
        g.colour = QStringLiteral("#dddddd");
        g.width = 0.6;
        fig.grid.push_back(g);
        fig.labels.push_back({left - 5.0, py(v) + 4.0, num(std::fabs(v) < ys * 1e-6 ? 0.0 : v, 3), -1});
    }
    const double ts = tickStep(t1 - t0, 8);
    for (double t = std::ceil(t0 / ts) * ts; t <= t1 + 1e-9; t += ts) {
        Polyline g;
        g.points = {{px(t), top}, {px(t), top + fig.panelH}};
        g.colour = QStringLiteral("#dddddd");
        g.width = 0.6;
        fig.grid.push_back(g);
        fig.labels.push_back({px(t), top + fig.panelH + 14.0, num(t, 4), 0});
    }
    fig.labels.push_back({left, top - 5.0, yLabel, 1, true});
    // series, decimated to at most ~2 points per pixel column (min and max kept)
    double legendX = left + 120.0;
    for (const Series& s : series) {
        Polyline p;
        p.colour = s.colour;
        p.dashed = s.dashed;
        const std::size_t n = s.t.size();
        const std::size_t per = std::max<std::size_t>(1, n / static_cast<std::size_t>(fig.panelW));
        for (std::size_t i = 0; i < n; i += per) {
            std::size_t iMin = i;
            std::size_t iMax = i;
            for (std::size_t j = i; j < std::min(n, i + per); ++j) {
                if (!std::isfinite(s.v[j])) {
                    continue;
                }
                if (!std::isfinite(s.v[iMin]) || s.v[j] < s.v[iMin]) {
                    iMin = j;
                }
                if (!std::isfinite(s.v[iMax]) || s.v[j] > s.v[iMax]) {
                    iMax = j;
                }
            }
            for (std::size_t j : {std::min(iMin, iMax), std::max(iMin, iMax)}) {
                if (std::isfinite(s.v[j])) {
                    p.points.emplace_back(px(s.t[j]), py(s.v[j]));
                } else if (!p.points.empty()) { // a hole: end this polyline
                    fig.lines.push_back(p);
                    p.points.clear();
                }
            }
        }
        fig.lines.push_back(p);
        if (!s.name.isEmpty()) {
            Polyline key;
            key.colour = s.colour;
            key.dashed = s.dashed;
            key.points = {{legendX, top - 9.0}, {legendX + 18.0, top - 9.0}};
            fig.lines.push_back(key);
            fig.labels.push_back({legendX + 22.0, top - 5.0, s.name, 1});
            legendX += 30.0 + 7.0 * static_cast<double>(s.name.size());
        }
    }
    if (row == 2) {
        fig.labels.push_back({left + fig.panelW / 2.0, top + fig.panelH + 30.0,
                              QStringLiteral("t [s]"), 0, true});
    }
}

} // namespace

/// The three panels of one recording: alpha with the reference and +-alpha_max, the barrier,
/// u and u_nom.
Figure runFigure(const ReportRun& run) {
    Figure fig;
    fig.panelW = fig.width - 90.0;
    fig.panelH = 120.0;
    const auto& samples = run.recording.samples;
    Series alpha{{}, {}, QStringLiteral("#1f5fbf"), QStringLiteral("alpha")};
    Series ref{{}, {}, QStringLiteral("#333333"), QStringLiteral("alpha_ref"), true};
    Series barrier{{}, {}, QStringLiteral("#2a8a3a"), QStringLiteral("barrier")};
    Series u{{}, {}, QStringLiteral("#c0392b"), QStringLiteral("u")};
    Series uNom{{}, {}, QStringLiteral("#777777"), QStringLiteral("u_nom"), true};
    Series amaxP{{}, {}, QStringLiteral("#e67e22"), QStringLiteral("+-alpha_max"), true};
    Series amaxN{{}, {}, QStringLiteral("#e67e22"), QString(), true};
    Series zero{{}, {}, QStringLiteral("#e67e22"), QString(), true};
    double t0 = 0.0;
    double t1 = 1.0;
    if (!samples.empty()) {
        t0 = samples.front().t_s;
        t1 = samples.back().t_s;
    }
    const double alphaMax = run.recording.initialParam("alpha_max", run.metrics.options.alphaMax);
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const recording::Sample& s = samples[i];
        if ((s.gap || s.lostBefore > 0) && i > 0) { // break the lines at a hole
            for (Series* se : {&alpha, &ref, &barrier, &u, &uNom}) {
                se->t.push_back(s.t_s);
                se->v.push_back(std::numeric_limits<double>::quiet_NaN());
            }
        }
        alpha.t.push_back(s.t_s);
        alpha.v.push_back(static_cast<double>(s.alpha));
        ref.t.push_back(s.t_s);
        ref.v.push_back(static_cast<double>(s.alphaRef));
        barrier.t.push_back(s.t_s);
        barrier.v.push_back(static_cast<double>(s.barrier));
        u.t.push_back(s.t_s);
        u.v.push_back(static_cast<double>(s.u));
        uNom.t.push_back(s.t_s);
        uNom.v.push_back(static_cast<double>(s.uNom));
    }
    amaxP.t = {t0, t1};
    amaxP.v = {alphaMax, alphaMax};
    amaxN.t = {t0, t1};
    amaxN.v = {-alphaMax, -alphaMax};
    zero.t = {t0, t1};
    zero.v = {0.0, 0.0};
    addPanel(fig, 0, QStringLiteral("alpha [rad]"), {amaxP, amaxN, ref, alpha}, t0, t1);
    addPanel(fig, 1, QStringLiteral("barrier [-]"), {zero, barrier}, t0, t1);
    addPanel(fig, 2, QStringLiteral("u [duty]"), {uNom, u}, t0, t1);
    fig.height = 22.0 + 3.0 * (fig.panelH + 52.0);
    return fig;
}

QString svg(const Figure& fig) {
    QString o;
    o += QStringLiteral("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%1\" height=\"%2\" "
                        "viewBox=\"0 0 %1 %2\" font-family=\"sans-serif\" font-size=\"11\">\n")
             .arg(fig.width)
             .arg(fig.height);
    auto poly = [&o](const Polyline& p) {
        if (p.points.size() < 2) {
            return;
        }
        o += QStringLiteral("<polyline fill=\"none\" stroke=\"%1\" stroke-width=\"%2\"%3 points=\"")
                 .arg(p.colour)
                 .arg(p.width)
                 .arg(p.dashed ? QStringLiteral(" stroke-dasharray=\"5,3\"") : QString());
        for (const auto& pt : p.points) {
            o += QString::number(pt.first, 'f', 1) + QLatin1Char(',') +
                 QString::number(pt.second, 'f', 1) + QLatin1Char(' ');
        }
        o += QStringLiteral("\"/>\n");
    };
    for (const Polyline& g : fig.grid) {
        poly(g);
    }
    for (const auto& r : fig.frameRects) {
        o += QStringLiteral("<rect x=\"%1\" y=\"%2\" width=\"%3\" height=\"%4\" fill=\"none\" "
                            "stroke=\"#444444\" stroke-width=\"0.8\"/>\n")
                 .arg(r.first)
                 .arg(r.second)
                 .arg(fig.panelW)
                 .arg(fig.panelH);
    }
    for (const Polyline& p : fig.lines) {
        poly(p);
    }
    for (const Label& l : fig.labels) {
        o += QStringLiteral("<text x=\"%1\" y=\"%2\" text-anchor=\"%3\"%4>%5</text>\n")
                 .arg(l.x, 0, 'f', 1)
                 .arg(l.y, 0, 'f', 1)
                 .arg(l.anchor < 0 ? QStringLiteral("end")
                                   : l.anchor > 0 ? QStringLiteral("start")
                                                  : QStringLiteral("middle"))
                 .arg(l.bold ? QStringLiteral(" font-weight=\"bold\"") : QString())
                 .arg(esc(l.text));
    }
    o += QStringLiteral("</svg>\n");
    return o;
}

QImage image(const Figure& fig, double scale) {
    QImage img(static_cast<int>(fig.width * scale), static_cast<int>(fig.height * scale),
               QImage::Format_RGB32);
    img.fill(Qt::white);
    QPainter p(&img);
    p.setRenderHint(QPainter::Antialiasing);
    p.scale(scale, scale);
    QFont f(QStringLiteral("sans-serif"));
    f.setPixelSize(11);
    p.setFont(f);
    auto poly = [&p](const Polyline& l) {
        if (l.points.size() < 2) {
            return;
        }
        QPen pen{QColor(l.colour)};
        pen.setWidthF(l.width);
        if (l.dashed) {
            pen.setDashPattern({5.0 / l.width, 3.0 / l.width});
        }
        p.setPen(pen);
        QPainterPath path;
        path.moveTo(l.points[0].first, l.points[0].second);
        for (std::size_t i = 1; i < l.points.size(); ++i) {
            path.lineTo(l.points[i].first, l.points[i].second);
        }
        p.drawPath(path);
    };
    for (const Polyline& g : fig.grid) {
        poly(g);
    }
    p.setPen(QPen(QColor(0x44, 0x44, 0x44), 0.8));
    for (const auto& r : fig.frameRects) {
        p.drawRect(QRectF(r.first, r.second, fig.panelW, fig.panelH));
    }
    for (const Polyline& l : fig.lines) {
        poly(l);
    }
    p.setPen(Qt::black);
    for (const Label& l : fig.labels) {
        QFont lf = f;
        lf.setBold(l.bold);
        p.setFont(lf);
        const double w = p.fontMetrics().horizontalAdvance(l.text);
        const double x = l.anchor < 0 ? l.x - w : l.anchor > 0 ? l.x : l.x - w / 2.0;
        p.drawText(QPointF(x, l.y), l.text);
    }
    return img;
}

} // namespace rwp::report::detail
