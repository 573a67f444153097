#include "ui/plot_lines.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rwp::ui {

namespace {

bool finitePoint(const QPointF& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

double polylineLength(const QPointF* p, int n) {
    double len = 0.0;
    for (int i = 1; i < n; ++i) {
        len += std::hypot(p[i].x() - p[i - 1].x(), p[i].y() - p[i - 1].y());
    }
    return len;
}

/// An aliased wide line as axis-aligned rectangles: each segment is cut where it crosses a
/// pixel edge across its main direction, and each piece is the rectangle of the pen's width
/// around it (vertical pieces for a steep segment, horizontal ones for a flat one): what the
/// rasterizer would fill for the stroked outline, give or take a pixel at a corner. Dashes
/// cut the pieces where the pattern (along the line's length) is off.
class RunRasterizer {
public:
    RunRasterizer(const QPen& pen, QVector<QRectF>& out) : m_out(out) {
        m_width = pen.widthF();
        m_cap = pen.capStyle() == Qt::FlatCap ? 0.0 : 0.5 * m_width;
        m_solid = pen.style() == Qt::SolidLine;
        if (pen.style() != Qt::SolidLine) {
            for (const qreal d : pen.dashPattern()) {
                m_pattern.push_back(d * m_width); // [px]
            }
            m_period = std::accumulate(m_pattern.begin(), m_pattern.end(), 0.0);
            m_arc = std::fmod(pen.dashOffset() * m_width, m_period > 0.0 ? m_period : 1.0);
        }
    }
    /// [px]: the length drawn so far plus the pen's dash offset
    [[nodiscard]] double arc() const { return m_arc; }

    /// Segment a -> b; first / last: it starts / ends the line (pen cap), else a join.
    void segment(const QPointF& a, const QPointF& b, bool first, bool last) {
        const double dx = b.x() - a.x();
        const double dy = b.y() - a.y();
        const double len = std::hypot(dx, dy);
        if (!(len > 1e-9)) {
            return;
        }
        m_a = a;
        m_dx = dx;
        m_dy = dy;
        m_len = len;
        m_steep = std::fabs(dy) >= std::fabs(dx);
        // the pen's cap at the ends of the line; a solid line gets it at every point too, as
        // QCustomPlot draws it on screen (segment by segment, each with its caps); a dashed one
        // is one polyline there, its pieces meet at a join
        m_extA = first || m_solid ? m_cap : 0.0;
        m_extB = last || m_solid ? m_cap : 0.0;
        const double m0 = m_steep ? a.x() : a.y();
        const double m1 = m_steep ? b.x() : b.y();
        double ta = 0.0;
        if (m1 != m0) {
            // pixel edges (integers) strictly between m0 and m1, in the order of travel
            const double step = m1 > m0 ? 1.0 : -1.0;
            double edge = m1 > m0 ? std::floor(m0) + 1.0 : std::ceil(m0) - 1.0;
            while ((m1 - edge) * step > 0.0) {
                const double tb = (edge - m0) / (m1 - m0);
                piece(ta, tb);
                ta = tb;
                edge += step;
            }
        }
        piece(ta, 1.0);
        m_arc += len;
    }

private:
    void piece(double ta, double tb) {
        if (m_pattern.isEmpty() || !(m_period > 0.0)) {
            rect(ta, tb, ta == 0.0 ? m_extA : 0.0, tb == 1.0 ? m_extB : 0.0);
            return;
        }
        // the dashes that overlap [sa, sb] along the line
        const double sa = m_arc + ta * m_len;
        const double sb = m_arc + tb * m_len;
        double start = std::floor(sa / m_period) * m_period;
        for (; start < sb; start += m_period) {
            double u = start;
            for (int k = 0; k < m_pattern.size(); ++k) {
                const double v = u + m_pattern[k];
                if (k % 2 == 0 && v > sa && u < sb) {
                    const double ua = std::max(u, sa);
                    const double ub = std::min(v, sb);
                    rect((ua - m_arc) / m_len, (ub - m_arc) / m_len, ua == u ? m_cap : 0.0, ub == v ? m_cap : 0.0);
                }
                u = v;
            }
        }
    }
    /// Thickness across the main direction [px] for an outline this thick: a solid line in
    /// whole pixels (as QCustomPlot's segments come out on screen), a dashed one as is.
    [[nodiscard]] double across(double outline) const { return m_solid ? std::ceil(outline - 1e-6) : outline; }
    /// The piece t in [ta, tb] of the segment, extended by ea / eb [px along the line].
    void rect(double ta, double tb, double ea, double eb) {
        const double xa = m_a.x() + ta * m_dx;
        const double ya = m_a.y() + ta * m_dy;
        const double xb = m_a.x() + tb * m_dx;
        const double yb = m_a.y() + tb * m_dy;
        // across the main direction the outline is width / cos(slope) thick (<= sqrt(2) width)
        if (m_steep) {
            const double s = m_dy > 0.0 ? 1.0 : -1.0;
            const double k = std::fabs(m_dy) / m_len; // px of y per px along the line
            const double thick = across(m_width / k);
            const double y0 = ya - s * ea * k;
            const double y1 = yb + s * eb * k;
            m_out.push_back(QRectF(0.5 * (xa + xb - thick), std::min(y0, y1), thick, std::fabs(y1 - y0)));
        } else {
            const double s = m_dx > 0.0 ? 1.0 : -1.0;
            const double k = std::fabs(m_dx) / m_len;
            const double thick = across(m_width / k);
            const double x0 = xa - s * ea * k;
            const double x1 = xb + s * eb * k;
            m_out.push_back(QRectF(std::min(x0, x1), 0.5 * (ya + yb - thick), std::fabs(x1 - x0), thick));
        }
    }

    QVector<QRectF>& m_out;
    QVector<double> m_pattern; ///< [px], on / off alternating; empty: solid
    double m_period = 0.0;
    double m_width = 1.0;
    double m_cap = 0.0;
    double m_arc = 0.0;
    QPointF m_a;
    double m_dx = 0.0, m_dy = 0.0, m_len = 0.0, m_extA = 0.0, m_extB = 0.0;
    bool m_steep = false;
    bool m_solid = true;
};

} // namespace

int strokeChunked(QCPPainter* painter, const QVector<QPointF>& pts) {
    QPen pen = painter->pen();
    if (pen.style() == Qt::NoPen || pts.size() < 2) {
        return 0;
    }
    const bool vector = painter->modes().testFlag(QCPPainter::pmVectorized);
    if (!vector && qFuzzyCompare(pen.widthF(), 1.0)) {
        pen.setWidth(0); // cosmetic, as QCustomPlot draws a 1 px line on screen
    }
    const auto n = static_cast<int>(pts.size());
    const QPointF* p = pts.constData();
    // Aliased and wider than a pixel: the line as rectangles, filled in one call.
    if (!vector && !painter->antialiasing() && pen.widthF() > 1.0 && pen.style() != Qt::CustomDashLine) {
        QVector<QRectF> fills;
        fills.reserve(3 * n);
        RunRasterizer runs(pen, fills);
        int i = 0;
        while (i < n) {
            while (i < n && !finitePoint(p[i])) {
                ++i;
            }
            int end = i;
            while (end < n && finitePoint(p[end])) {
                ++end;
            }
            for (int k = i; k + 1 < end; ++k) {
                runs.segment(p[k], p[k + 1], k == i, k + 2 == end);
            }
            i = end;
        }
        // in whole pixels (those whose centre is inside, as the rasterizer picks them): the
        // raster engine fills integer rectangles row by row, QRectF ones through its rasterizer
        QVector<QRect> pixels;
        pixels.reserve(fills.size());
        for (const QRectF& r : fills) {
            const int x0 = qRound(r.left());
            const int y0 = qRound(r.top());
            const int x1 = qRound(r.right());
            const int y1 = qRound(r.bottom());
            if (x1 > x0 && y1 > y0) {
                pixels.push_back(QRect(x0, y0, x1 - x0, y1 - y0));
            }
        }
        if (pixels.isEmpty()) {
            return 0;
        }
        painter->save();
        painter->setPen(Qt::NoPen);
        painter->setBrush(pen.brush());
        painter->drawRects(pixels.constData(), static_cast<int>(pixels.size()));
        painter->restore();
        return 1;
    }
    // Otherwise polylines of kStrokeChunkPoints points, the dash pattern carried on.
    const bool dashed = pen.style() != Qt::SolidLine;
    const double unit = pen.widthF() > 0.0 ? pen.widthF() : 1.0; // dashes are in pen widths
    double patternLength = 0.0;
    if (dashed) {
        const QVector<qreal> pattern = pen.dashPattern();
        patternLength = std::accumulate(pattern.begin(), pattern.end(), 0.0);
    }
    double offset = pen.dashOffset(); // [pen widths]
    int drawn = 0;
    int i = 0;
    while (i < n) {
        while (i < n && !finitePoint(p[i])) {
            ++i; // a gap
        }
        int end = i;
        while (end < n && finitePoint(p[end])) {
            ++end;
        }
        for (int a = i; a + 1 < end; a += kStrokeChunkPoints - 1) {
            const int count = std::min(kStrokeChunkPoints, end - a);
            if (dashed) {
                pen.setDashOffset(offset);
                painter->setPen(pen);
                if (patternLength > 0.0) {
                    offset = std::fmod(offset + polylineLength(p + a, count) / unit, patternLength);
                }
            } else if (drawn == 0) {
                painter->setPen(pen);
            }
            painter->drawPolyline(p + a, count);
            ++drawn;
        }
        i = end;
    }
    return drawn;
}

void ChunkedGraph::drawLinePlot(QCPPainter* painter, const QVector<QPointF>& lines) const {
    if (painter->pen().style() == Qt::NoPen || painter->pen().color().alpha() == 0) {
        return;
    }
    // one path in a PDF or SVG; a 1 px (cosmetic) pen QCustomPlot draws fast itself (the
    // cosmetic stroker has no outline to fill), and so exactly as before
    if (painter->modes().testFlag(QCPPainter::pmVectorized) || painter->pen().widthF() <= 1.0 + 1e-9) {
        QCPGraph::drawLinePlot(painter, lines);
        return;
    }
    applyDefaultAntialiasingHint(painter);
    (void)strokeChunked(painter, lines);
}

void ChunkedCurve::drawCurveLine(QCPPainter* painter, const QVector<QPointF>& lines) const {
    if (painter->pen().style() == Qt::NoPen || painter->pen().color().alpha() == 0) {
        return;
    }
    if (painter->modes().testFlag(QCPPainter::pmVectorized)) {
        QCPCurve::drawCurveLine(painter, lines);
        return;
    }
    applyDefaultAntialiasingHint(painter);
    (void)strokeChunked(painter, lines);
}

} // namespace rwp::ui
