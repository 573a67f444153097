// The live plots' frames (issue 25), in a real X window (run under xvfb-run by ctest):
//  - what a replot hands the paint engine does not grow with the history: no outline longer
//    than a short polyline whatever is shown, and about as much drawing for the full
//    10-minute history as for a 10 s window (the time it takes is the bench's business:
//    rwp_bench_gui and the ctest ui_bench_replot_ratio);
//  - the dense-line drawing (ui/plot_lines) puts its ink where QCustomPlot's own would;
//  - the phase portrait draws at most a few measured dots per pixel cell;
//  - the live metrics table touches only what changed and measures as many cells with 1000
//    pulses as with 100;
//  - nothing is redrawn while nothing changes: the view paused with the telemetry running,
//    a replay paused, a replay at its end.
#include "device/recording/csv_writer.hpp"
#include "device/links/playback.hpp"
#include "device/recording/sample.hpp"
#include "ui/main_window.hpp"
#include "ui/metrics_table.hpp"
#include "ui/phase_portrait.hpp"
#include "ui/plot_history.hpp"
#include "ui/plot_lines.hpp"
#include "ui/signal_plots.hpp"

#include <QApplication>
#include <QFile>
#include <QImage>
#include <QPaintEngine>
#include <QPaintDevice>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QStyledItemDelegate>
#include <QTemporaryDir>
#include <QTest>
#include <qcustomplot.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace {

constexpr double kDt = 0.001; // 1 kHz telemetry

/// A sample of a pendulum swinging under pulses (as the bench's history), at time t [s].
rwp::recording::Sample swing(double t) {
    rwp::recording::Sample s;
    s.t_s = t;
    s.mode = rwp::protocol::ControlMode::LqrContinuousCbf;
    s.supervisor = rwp::protocol::SupervisorState::Armed;
    s.alpha = static_cast<float>(0.06 * std::sin(3.1 * t) + 0.002 * std::sin(97.0 * t));
    s.alphaDot = static_cast<float>(0.186 * std::cos(3.1 * t));
    s.alphaMeasured = static_cast<float>(std::round(static_cast<double>(s.alpha) * 650.0) / 650.0);
    s.alphaDotMeasured = static_cast<float>(static_cast<double>(s.alphaDot) + 0.4 * std::sin(1234.5 * t));
    s.alphaRef = std::fmod(t, 2.0) < 0.2 ? 0.04f : 0.0f;
    s.barrier = static_cast<float>(0.5 * (0.087 * 0.087 - static_cast<double>(s.alpha) * static_cast<double>(s.alpha)));
    s.u = static_cast<float>(0.3 * std::sin(5.0 * t));
    s.uNom = static_cast<float>(0.35 * std::sin(5.0 * t));
    s.thetaDot = static_cast<float>(8.0 * std::sin(0.7 * t));
    s.cbfActive = std::fmod(t, 2.0) < 0.1;
    return s;
}

void fillHistory(rwp::ui::PlotHistory& h, double seconds) {
    const auto n = static_cast<int>(std::lround(seconds / kDt));
    for (int i = 0; i < n; ++i) {
        (void)h.append(swing(static_cast<double>(i) * kDt));
    }
}

/// A paint engine that draws nothing and counts what it is asked to draw.
class CountingEngine final : public QPaintEngine {
public:
    CountingEngine() : QPaintEngine(QPaintEngine::AllFeatures) {}
    bool begin(QPaintDevice*) override { return true; }
    bool end() override { return true; }
    void updateState(const QPaintEngineState& s) override {
        if (s.state().testFlag(QPaintEngine::DirtyPen)) {
            m_cosmetic = s.pen().isCosmetic() || s.pen().widthF() <= 1.0;
        }
        if (s.state().testFlag(QPaintEngine::DirtyBrush)) {
            m_filled = s.brush().style() != Qt::NoBrush;
        }
    }
    void drawPixmap(const QRectF&, const QPixmap&, const QRectF&) override { ++calls; }
    void drawTextItem(const QPointF&, const QTextItem&) override { ++calls; }
    void drawPolygon(const QPointF*, int n, PolygonDrawMode) override { outline(n); }
    void drawPolygon(const QPoint*, int n, PolygonDrawMode) override { outline(n); }
    void drawPath(const QPainterPath& path) override { outline(path.elementCount()); }
    void drawLines(const QLineF*, int n) override { ++calls; primitives += n; }
    void drawLines(const QLine*, int n) override { ++calls; primitives += n; }
    void drawRects(const QRectF*, int n) override { ++calls; primitives += n; }
    void drawRects(const QRect*, int n) override { ++calls; primitives += n; }
    void drawEllipse(const QRectF&) override { ++calls; ++primitives; }
    void drawPoints(const QPointF*, int n) override { ++calls; primitives += n; }
    [[nodiscard]] Type type() const override { return QPaintEngine::User; }

    long calls = 0;
    long primitives = 0;  ///< points of outlines, lines, rectangles, ...
    int longestOutline = 0; ///< points of the longest polygon / polyline / path to be filled

private:
    void outline(int n) {
        ++calls;
        primitives += n;
        // an outline the rasterizer fills: a wide pen's or a brush's (a 1 px pen is drawn by
        // the cosmetic stroker, pixel by pixel)
        if (!m_cosmetic || m_filled) {
            longestOutline = std::max(longestOutline, n);
        }
    }
    bool m_cosmetic = true;
    bool m_filled = false;
};

class CountingDevice final : public QPaintDevice {
public:
    CountingDevice(int w, int h) : m_w(w), m_h(h) {}
    [[nodiscard]] QPaintEngine* paintEngine() const override { return &m_engine; }
    [[nodiscard]] CountingEngine& engine() const { return m_engine; }

protected:
    [[nodiscard]] int metric(PaintDeviceMetric m) const override {
        switch (m) {
        case PdmWidth: return m_w;
        case PdmHeight: return m_h;
        case PdmDpiX: case PdmDpiY: case PdmPhysicalDpiX: case PdmPhysicalDpiY: return 96;
        case PdmDepth: return 32;
        case PdmDevicePixelRatio: return 1;
        case PdmDevicePixelRatioScaled: return static_cast<int>(QPaintDevice::devicePixelRatioFScale());
        default: return QPaintDevice::metric(m);
        }
    }

private:
    int m_w;
    int m_h;
    mutable CountingEngine m_engine;
};

/// What one replot of the plot asks of a paint engine (as on screen: not a vector export).
struct Drawing {
    long primitives = 0;
    int longestOutline = 0;
};
Drawing countDrawing(QCustomPlot* plot) {
    CountingDevice dev(plot->width(), plot->height());
    {
        QCPPainter painter(&dev);
        plot->toPainter(&painter, plot->width(), plot->height());
    }
    return {dev.engine().primitives, dev.engine().longestOutline};
}

/// Renders one graph of these points with this pen into an image, as QCustomPlot's QCPGraph
/// (chunked = false) or as ChunkedGraph.
QImage renderGraph(bool chunked, const QVector<double>& x, const QVector<double>& y, const QPen& pen) {
    QCustomPlot plot;
    plot.resize(500, 200);
    plot.setNotAntialiasedElements(QCP::aeAll);
    plot.setPlottingHint(QCP::phFastPolylines, true);
    plot.axisRect()->setAutoMargins(QCP::msNone);
    plot.axisRect()->setMargins(QMargins(0, 0, 0, 0));
    for (QCPAxis* a : plot.axisRect()->axes()) {
        a->setVisible(false);
        a->grid()->setVisible(false);
    }
    QCPGraph* g = chunked ? new rwp::ui::ChunkedGraph(plot.xAxis, plot.yAxis) : plot.addGraph();
    g->setAdaptiveSampling(false);
    g->setPen(pen);
    g->setData(x, y, true);
    plot.xAxis->setRange(0.0, 500.0);
    plot.yAxis->setRange(-1.5, 1.5);
    // as on screen (toPixmap() would draw without QCustomPlot's fast line drawing)
    plot.replot();
    return plot.grab().toImage().convertToFormat(QImage::Format_RGB32);
}

struct Ink {
    long a = 0, b = 0, both = 0; ///< pixels inked in a, in b, in both
};
Ink compareInk(const QImage& a, const QImage& b) {
    Ink ink;
    const QRgb white = qRgb(255, 255, 255);
    for (int y = 0; y < a.height(); ++y) {
        for (int x = 0; x < a.width(); ++x) {
            const bool pa = a.pixel(x, y) != white;
            const bool pb = b.pixel(x, y) != white;
            ink.a += pa ? 1 : 0;
            ink.b += pb ? 1 : 0;
            ink.both += pa && pb ? 1 : 0;
        }
    }
    return ink;
}

/// Counts the cells a view measures (size hints), drawing them as usual.
class CountingDelegate final : public QStyledItemDelegate {
public:
    [[nodiscard]] QSize sizeHint(const QStyleOptionViewItem& option, const QModelIndex& index) const override {
        ++sizeHints;
        return QStyledItemDelegate::sizeHint(option, index);
    }
    mutable long sizeHints = 0;
};

/// A recording in the device format with `seconds` of the swing.
QString writeRecording(const QString& path, double seconds) {
    std::string out = std::string(rwp::recording::kCsvMagic) + "\n";
    out += "# app=test_plot_frames\n# firmware=rwp-fw-sim 0.1.0 (simulated), protocol v2\n# firmware_version=0.1.0\n";
    out += "# protocol_version=2\n# mode=lqr-ccbf\n# link_kind=simulated\n# supply_voltage_V=12\n";
    out += std::string(rwp::recording::kCsvHeader) + "\n";
    const auto n = static_cast<int>(std::lround(seconds / kDt));
    for (int i = 0; i < n; ++i) {
        rwp::recording::Sample s = swing(static_cast<double>(i) * kDt);
        s.tick = static_cast<std::uint32_t>(i);
        rwp::recording::appendCsvRow(out, s, 12.0);
    }
    QFile file(path);
    if (!file.open(QIODevice::WriteOnly)) {
        return {};
    }
    file.write(out.data(), static_cast<qint64>(out.size()));
    return path;
}

/// Replots of these plots during ms milliseconds of the event loop.
int replotsDuring(const QList<QCustomPlot*>& plots, int ms) {
    std::vector<std::unique_ptr<QSignalSpy>> spies;
    for (QCustomPlot* p : plots) {
        spies.push_back(std::make_unique<QSignalSpy>(p, &QCustomPlot::afterReplot));
    }
    QTest::qWait(ms);
    int n = 0;
    for (const auto& s : spies) {
        n += static_cast<int>(s->count());
    }
    return n;
}

} // namespace

class TestPlotFrames : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QVERIFY2(QGuiApplication::platformName() == QLatin1String("xcb"),
                 "run in a real X server (xvfb-run), not offscreen");
    }

    void drawingDoesNotGrowWithTheHistory() {
        rwp::ui::PlotHistory history;
        fillHistory(history, 600.0); // 10 minutes at 1 kHz
        rwp::ui::SignalPlots plots;
        plots.resize(1100, 700);
        plots.setHistory(&history);
        plots.show();
        QVERIFY(QTest::qWaitForWindowExposed(&plots));
        plots.setWindowLength(10.0);
        QVERIFY(plots.refresh(true));
        const Drawing window = countDrawing(plots.plot());
        plots.setWindowLength(720.0); // everything held
        QVERIFY(plots.refresh(true));
        QVERIFY(plots.viewEnd() - plots.viewStart() >= 600.0);
        const Drawing full = countDrawing(plots.plot());
        qInfo("10 s window: %ld primitives, longest outline %d points; full history: %ld, %d", window.primitives,
              window.longestOutline, full.primitives, full.longestOutline);
        // no outline the rasterizer must fill in one piece grows with what is shown ...
        QVERIFY2(full.longestOutline <= rwp::ui::kStrokeChunkPoints,
                 qPrintable(QStringLiteral("an outline of %1 points").arg(full.longestOutline)));
        QVERIFY(window.longestOutline <= rwp::ui::kStrokeChunkPoints);
        // ... and 60 times the samples ask for about as much drawing
        QVERIFY2(full.primitives <= 2 * window.primitives,
                 qPrintable(QStringLiteral("%1 primitives for the full history, %2 for 10 s")
                                .arg(full.primitives)
                                .arg(window.primitives)));
    }

    void chunkedLinesInkWhereQCustomPlotDoes_data() {
        QTest::addColumn<int>("shape");
        QTest::addColumn<double>("width");
        QTest::addColumn<int>("style");
        QTest::addColumn<int>("cap");
        for (int shape = 0; shape < 3; ++shape) {
            for (double width : {1.0, 1.4, 5.0}) {
                for (int style : {int(Qt::SolidLine), int(Qt::DashLine)}) {
                    QTest::addRow("shape %d, width %.1f, %s", shape, width, style == Qt::SolidLine ? "solid" : "dashed")
                        << shape << width << style << int(width > 4.0 ? Qt::FlatCap : Qt::SquareCap);
                }
            }
        }
    }
    void chunkedLinesInkWhereQCustomPlotDoes() {
        QFETCH(int, shape);
        QFETCH(double, width);
        QFETCH(int, style);
        QFETCH(int, cap);
        // 0: a smooth curve, a point per pixel; 1: min/max columns of a decimated sine;
        // 2: marker segments at one height with NaN gaps (the "filter changed u" strip)
        QVector<double> x;
        QVector<double> y;
        for (int i = 0; i < 500; ++i) {
            const double t = static_cast<double>(i) + 0.5;
            if (shape == 0) {
                x << t;
                y << std::sin(t * 0.03);
            } else if (shape == 1) {
                const double a = std::sin((t - 0.5) * 0.05);
                const double b = std::sin((t + 0.5) * 0.05);
                x << t << t;
                y << std::min(a, b) - 0.02 << std::max(a, b) + 0.02;
            } else {
                x << t;
                y << ((i / 40) % 2 == 0 ? 1.0 : std::numeric_limits<double>::quiet_NaN());
            }
        }
        const QPen pen(Qt::blue, width, static_cast<Qt::PenStyle>(style), static_cast<Qt::PenCapStyle>(cap));
        const QImage reference = renderGraph(false, x, y, pen);
        const QImage chunked = renderGraph(true, x, y, pen);
        const Ink ink = compareInk(reference, chunked);
        qInfo("QCPGraph %ld px, ChunkedGraph %ld px, both %ld px", ink.a, ink.b, ink.both);
        QVERIFY(ink.a > 100);
        const auto a = static_cast<double>(ink.a);
        if (style == Qt::SolidLine) {
            // the same line: QCustomPlot's ink is there, and not much more (a pixel more
            // across a slope or at a corner)
            QVERIFY2(static_cast<double>(ink.both) >= 0.9 * a, "ink missing");
            QVERIFY2(static_cast<double>(ink.b) <= 1.4 * a, "ink added");
        } else {
            // as much ink in dashes along the same line (the pattern may run a little ahead or
            // behind: QPainter counts a cosmetic dash in steps along the main axis)
            QVERIFY2(static_cast<double>(ink.b) >= 0.8 * a && static_cast<double>(ink.b) <= 1.25 * a, "dash ink");
            QVERIFY2(static_cast<double>(ink.both) >= 0.5 * a, "dashes off the line");
        }
    }

    void phasePortraitDotsBoundedByPixels() {
        rwp::ui::PlotHistory history;
        fillHistory(history, 130.0);
        rwp::ui::PhasePortrait phase;
        phase.resize(900, 600);
        phase.setHistory(&history);
        phase.show();
        QVERIFY(QTest::qWaitForWindowExposed(&phase));
        QVERIFY(phase.refresh(history.lastTime(), true)); // lays the plot out
        const QRect area = phase.plot()->axisRect()->rect();
        const long cells = static_cast<long>(area.width() / rwp::ui::PhasePortrait::kDotCellPixels + 1) *
                           static_cast<long>(area.height() / rwp::ui::PhasePortrait::kDotCellPixels + 1);
        int dotsShort = 0;
        for (double trail : {5.0, 120.0}) {
            phase.setTrail(trail);
            QVERIFY(phase.refresh(history.lastTime(), true));
            qInfo("trail %.0f s: %d samples, %d drawn; %d measurements, %d dots", trail, phase.trajectoryPointCount(),
                  phase.trajectoryDrawnPoints(), phase.measuredPointCount(), phase.measuredDotCount());
            QVERIFY(phase.measuredPointCount() > 1000);
            QVERIFY(phase.measuredDotCount() > 0);
            QVERIFY(phase.measuredDotCount() <= 3 * cells);
            QVERIFY(phase.trajectoryDrawnPoints() > 10);
            QVERIFY(phase.trajectoryDrawnPoints() <= phase.trajectoryPointCount());
            if (trail < 10.0) {
                dotsShort = phase.measuredDotCount();
                QVERIFY2(phase.measuredDotCount() < phase.measuredPointCount(), "one dot per measurement");
            } else {
                // many times the measurements over the same pixels: a bounded number of dots more
                QVERIFY(phase.measuredPointCount() > 3 * 5000);
                QVERIFY(phase.measuredDotCount() < 2 * dotsShort);
            }
        }
    }

    void metricsTableWorkDoesNotGrowWithThePulses() {
        // the live table while a pulse runs: how many cells it measures and touches per update,
        // with 100 and with 1000 finished pulses (a long session) above the running one
        long measured[2] = {0, 0};
        for (int run = 0; run < 2; ++run) {
            const int pulses = run == 0 ? 100 : 1000;
            rwp::metrics::Report report;
            for (int k = 1; k <= pulses; ++k) {
                rwp::metrics::PulseMetrics p;
                p.index = k;
                p.tStart = p.tOn = 2.0 * k;
                p.amplitude = 0.04;
                p.peakAbsAlpha = 0.05 + 0.00001 * k;
                p.margin = 0.087 - p.peakAbsAlpha;
                p.settlingTime = 0.3;
                p.settled = true;
                report.pulses.push_back(p);
            }
            report.run.pulses = report.pulses.size();
            rwp::metrics::PulseMetrics open = report.pulses.back();
            open.index = pulses + 1;
            open.tStart = open.tOn = 2.0 * (pulses + 1);
            rwp::ui::MetricsTable table;
            table.resize(900, 300);
            table.show();
            QVERIFY(QTest::qWaitForWindowExposed(&table));
            table.setReport(report, open);
            QTest::qWait(50);
            QCOMPARE(table.pulseRows(), pulses);
            QCOMPARE(table.item(pulses, 0)->text(), QStringLiteral("%1 (running)").arg(pulses + 1));
            CountingDelegate delegate;
            table.setItemDelegate(&delegate);
            QSignalSpy cells(table.model(), &QAbstractItemModel::dataChanged);
            // the same metrics again: nothing changes
            table.setReport(report, open);
            QTest::qWait(50);
            QCOMPARE(cells.count(), 0);
            // the running pulse grows: only its row and the run's row change
            delegate.sizeHints = 0;
            open.peakAbsAlpha = 0.08;
            open.margin = 0.007;
            report.run.peakAbsAlpha = 0.08;
            report.run.margin = 0.007;
            table.setReport(report, open);
            QTest::qWait(50);
            measured[run] = delegate.sizeHints;
            QVERIFY(cells.count() > 0);
            for (const QList<QVariant>& args : cells) {
                const int row = args.at(0).toModelIndex().row();
                QVERIFY2(row == pulses || row == pulses + 1, qPrintable(QStringLiteral("row %1 touched").arg(row)));
            }
            QCOMPARE(table.item(pulses, table.column(QStringLiteral("peak")))->text(), QStringLiteral("0.0800"));
            QVERIFY(table.item(pulses + 1, 0)->font().bold());
            QVERIFY(!table.item(pulses, 0)->font().bold());
            table.setItemDelegate(nullptr);
        }
        qInfo("cells measured for one update: %ld with 100 pulses, %ld with 1000", measured[0], measured[1]);
        QVERIFY2(measured[1] <= measured[0] + measured[0] / 2 + 50,
                 "the table measures more cells the more pulses it holds");
    }

    void nothingDrawnWhileThePausedViewCollects() {
        rwp::ui::AppOptions o;
        o.demo = true;
        o.noSettings = true;
        o.size = QSize(1280, 720);
        rwp::ui::MainWindow w(o);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 2000, 10000);
        const QList<QCustomPlot*> plots = {w.signalPlots()->plot(), w.phasePortrait()->plot()};
        QVERIFY(replotsDuring(plots, 500) > 0); // live: drawing
        w.signalPlots()->setLive(false);
        QTest::qWait(100); // the frame that shows "paused"
        const std::size_t n = w.history().store().size();
        const std::uint64_t frames = w.frameStats().frames;
        QCOMPARE(replotsDuring(plots, 1000), 0);
        QCOMPARE(w.frameStats().frames, frames);
        QVERIFY(w.history().store().size() > n + 100); // still collecting
        // the phase portrait of the paused view does not redraw either
        w.showPhasePortrait(true);
        QTest::qWait(100);
        QCOMPARE(replotsDuring(plots, 1000), 0);
        // back to live: drawing again
        w.signalPlots()->setLive(true);
        QVERIFY(replotsDuring(plots, 500) > 0);
    }

    void nothingDrawnByAReplayAtRest() {
        QTemporaryDir dir;
        const QString file = writeRecording(dir.filePath(QStringLiteral("rest.csv")), 12.0);
        QVERIFY(!file.isEmpty());
        rwp::ui::AppOptions o;
        o.noSettings = true;
        o.size = QSize(1280, 720);
        o.replay = file;
        rwp::ui::MainWindow w(o);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QTRY_VERIFY_WITH_TIMEOUT(w.history().store().size() > 500, 10000);
        rwp::links::PlaybackControl* play = w.link()->playback();
        QVERIFY(play != nullptr);
        const QList<QCustomPlot*> plots = {w.signalPlots()->plot(), w.phasePortrait()->plot()};
        QVERIFY(replotsDuring(plots, 400) > 0); // playing: drawing
        play->pause();
        QTest::qWait(100);
        QCOMPARE(replotsDuring(plots, 1000), 0);
        w.showPhasePortrait(true);
        QTest::qWait(100);
        QCOMPARE(replotsDuring(plots, 1000), 0);
        w.showPhasePortrait(false);
        // played to its end: at rest again
        play->setSpeed(8.0);
        play->resume();
        QTRY_VERIFY_WITH_TIMEOUT(w.link()->state() == rwp::links::LinkState::Disconnected, 10000);
        QTest::qWait(100);
        QCOMPARE(replotsDuring(plots, 1000), 0);
    }
};

QTEST_MAIN(TestPlotFrames)
#include "test_plot_frames.moc"
