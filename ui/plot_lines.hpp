#pragma once
/// Line drawing for dense plot data (issue 25). QPainter strokes a polyline with a wide or
/// dashed pen by turning the whole line into one outline and filling it; the rasterizer keeps
/// the cells of each scan line in a sorted list, so a decimated min/max series (a zigzag
/// through every pixel column, each scan line crossed at every column) costs about
/// (crossings per scan line)^2: for the full 10-minute history the dashed u_nom alone took
/// three quarters of the frame, and every wide pen goes through the stroker's joins.
/// Here an aliased line wider than a pixel is cut into pieces at the pixel edges across its
/// main direction, each piece the rectangle of the pen's width around it (what the rasterizer
/// fills for the outline, give or take a pixel at a corner; dashes cut the pieces), all filled
/// in one call; any other line (antialiased, cosmetic) is stroked as a chain of short
/// polylines sharing their end points, the dash pattern carried on. The cost grows with the
/// drawn length in pixels only.
/// Vector output (PDF, SVG) keeps QCustomPlot's one path.
///
/// ChunkedGraph and ChunkedCurve are QCPGraph and QCPCurve that draw their lines this way;
/// they look as the QCustomPlot originals (same pen, same points).

#include <QPointF>
#include <QVector>
#include <qcustomplot.h>

namespace rwp::ui {

/// Points per short polyline of strokeChunked (consecutive ones share an end point).
inline constexpr int kStrokeChunkPoints = 32;

/// Strokes pts [px] with the painter's pen: as rectangles (aliased, pen wider than 1 px) or
/// as short polylines of kStrokeChunkPoints points; NaN or infinite points break the line (as
/// in QCustomPlot). A pen of width 1 is drawn cosmetic (as QCustomPlot does on screen).
/// @return the number of drawing calls
int strokeChunked(QCPPainter* painter, const QVector<QPointF>& pts);

class ChunkedGraph final : public QCPGraph {
public:
    ChunkedGraph(QCPAxis* keyAxis, QCPAxis* valueAxis) : QCPGraph(keyAxis, valueAxis) {}

protected:
    void drawLinePlot(QCPPainter* painter, const QVector<QPointF>& lines) const override;
};

class ChunkedCurve final : public QCPCurve {
public:
    ChunkedCurve(QCPAxis* keyAxis, QCPAxis* valueAxis) : QCPCurve(keyAxis, valueAxis) {}

protected:
    void drawCurveLine(QCPPainter* painter, const QVector<QPointF>& lines) const override;
};

} // namespace rwp::ui
