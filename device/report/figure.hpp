#pragma once
// Internal to rwp_report: the figure of one recording. One layout (pixel-space polylines and
// labels), two renderers: SVG for the HTML, a QPainter image for the PDF.

#include "device/report/report.hpp"

#include <QImage>
#include <QString>

#include <utility>
#include <vector>

namespace rwp::report::detail {

struct Polyline {
    std::vector<std::pair<double, double>> points; ///< pixel coordinates
    QString colour;
    bool dashed = false;
    double width = 1.2;
};

struct Label {
    double x = 0.0;
    double y = 0.0;
    QString text;
    int anchor = 0; ///< -1 end, 0 middle, 1 start
    bool bold = false;
};

struct Figure {
    double width = 720.0;
    double height = 0.0;
    std::vector<std::pair<double, double>> frameRects; ///< top-left corners of the panels
    double panelW = 0.0;
    double panelH = 0.0;
    std::vector<Polyline> lines;
    std::vector<Polyline> grid;
    std::vector<Label> labels;
};

struct Series {
    std::vector<double> t;
    std::vector<double> v;
    QString colour;
    QString name;
    bool dashed = false;
};

/// The three panels of one recording: alpha with the reference and +-alpha_max, the barrier,
/// u and u_nom.
[[nodiscard]] Figure runFigure(const ReportRun& run);
/// The figure as an SVG element (for the HTML).
[[nodiscard]] QString svg(const Figure& fig);
/// The figure drawn into an image `scale` times its pixel size (for the PDF).
[[nodiscard]] QImage image(const Figure& fig, double scale);

/// A number as the report prints it.
[[nodiscard]] inline QString num(double v, int digits = 4) { return QString::number(v, 'g', digits); }
/// Text as HTML.
[[nodiscard]] inline QString esc(const QString& s) { return s.toHtmlEscaped(); }

} // namespace rwp::report::detail
