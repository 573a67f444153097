#include "ui/ab_cursors.hpp"

#include "ui/palette.hpp"
#include "ui/signal_plots.hpp"

#include <QMouseEvent>
#include <qcustomplot.h>

#include <cmath>

namespace rwp::ui {

namespace {
constexpr double kGrabPixels = 6.0;  // a press this close to a line drags it
constexpr double kClickPixels = 4.0; // a release this close to the press is a click
QColor cursorColor(int which) { return which == 0 ? palette::vermillion() : palette::reddishPurple(); }
Qt::PenStyle cursorDash(int which) { return which == 0 ? Qt::SolidLine : Qt::DashLine; }
} // namespace

AbCursors::AbCursors(SignalPlots* plots, const PlotHistory* history, QObject* parent)
    : QObject(parent), m_plots(plots), m_history(history) {
    setObjectName(QStringLiteral("abCursors"));
    QCustomPlot* plot = m_plots->plot();
    const QList<QCPAxisRect*> rects = plot->axisRects();
    for (int c = 0; c < 2; ++c) {
        for (int row = 0; row < 4 && row < rects.size(); ++row) {
            QCPAxisRect* r = rects[row];
            auto* line = new QCPItemStraightLine(plot);
            line->setClipAxisRect(r);
            for (QCPItemPosition* p : {line->point1, line->point2}) {
                p->setAxisRect(r);
                p->setAxes(r->axis(QCPAxis::atBottom), r->axis(QCPAxis::atLeft));
                p->setTypeX(QCPItemPosition::ptPlotCoords);
                p->setTypeY(QCPItemPosition::ptAxisRectRatio);
            }
            line->point1->setCoords(0.0, 0.0);
            line->point2->setCoords(0.0, 1.0);
            line->setPen(QPen(cursorColor(c), 1.5, cursorDash(c)));
            line->setSelectable(false);
            line->setVisible(false);
            m_lines[static_cast<std::size_t>(c)][static_cast<std::size_t>(row)] = line;
        }
        auto* label = new QCPItemText(plot);
        label->setClipToAxisRect(false);
        label->position->setAxisRect(rects.value(0));
        label->position->setAxes(rects.value(0)->axis(QCPAxis::atBottom), rects.value(0)->axis(QCPAxis::atLeft));
        label->position->setTypeX(QCPItemPosition::ptPlotCoords);
        label->position->setTypeY(QCPItemPosition::ptAxisRectRatio);
        label->setPositionAlignment(Qt::AlignTop | Qt::AlignHCenter);
        label->setText(c == 0 ? QStringLiteral("A") : QStringLiteral("B"));
        label->setColor(Qt::white);
        label->setBrush(cursorColor(c));
        label->setPadding(QMargins(4, 1, 4, 1));
        QFont f = label->font();
        f.setBold(true);
        label->setFont(f);
        label->setSelectable(false);
        label->setVisible(false);
        m_labels[static_cast<std::size_t>(c)] = label;
    }
    connect(plot, &QCustomPlot::mousePress, this, &AbCursors::onPress);
    connect(plot, &QCustomPlot::mouseMove, this, &AbCursors::onMove);
    connect(plot, &QCustomPlot::mouseRelease, this, &AbCursors::onRelease);
}

AbCursors::~AbCursors() = default;

void AbCursors::setEnabled(bool on) {
    if (on == m_enabled) {
        return;
    }
    m_enabled = on;
    place();
    emit changed();
}

void AbCursors::setCursor(int which, double t) {
    if (which < 0 || which > 1 || !std::isfinite(t)) {
        return;
    }
    m_enabled = true;
    m_t[static_cast<std::size_t>(which)] = t;
    place();
    emit changed();
}

void AbCursors::clear() {
    m_t = {};
    place();
    emit changed();
}

std::optional<double> AbCursors::cursorTime(int which) const {
    if (which < 0 || which > 1) {
        return std::nullopt;
    }
    return m_t[static_cast<std::size_t>(which)];
}

std::optional<double> AbCursors::deltaT() const {
    if (!m_t[0] || !m_t[1]) {
        return std::nullopt;
    }
    return *m_t[1] - *m_t[0];
}

CursorReading AbCursors::reading(int which) const {
    CursorReading r;
    const std::optional<double> t = cursorTime(which);
    if (!t || m_history == nullptr || m_history->empty()) {
        return r;
    }
    r.t = *t;
    const recording::SampleStore& store = m_history->store();
    if (*t < m_history->firstTime() || *t > m_history->lastTime()) {
        return r; // outside what the history holds: nothing to read
    }
    std::uint64_t i = store.lowerBound(*t);
    if (i >= store.endIndex()) {
        i = store.endIndex() - 1;
    }
    if (i > store.firstIndex() && std::fabs(store.at(i - 1).t_s - *t) < std::fabs(store.at(i).t_s - *t)) {
        --i; // the nearer neighbour
    }
    const recording::Sample& s = store.at(i);
    r.valid = true;
    r.sampleT = s.t_s;
    for (std::size_t k = 0; k < kCursorChannels.size(); ++k) {
        r.values[k] = static_cast<double>(channelValue(s, kCursorChannels[k]));
    }
    return r;
}

void AbCursors::place() {
    for (std::size_t c = 0; c < 2; ++c) {
        const bool show = m_enabled && m_t[c].has_value();
        const double t = m_t[c].value_or(0.0);
        for (QCPItemStraightLine* line : m_lines[c]) {
            if (line == nullptr) {
                continue;
            }
            line->point1->setCoords(t, 0.0);
            line->point2->setCoords(t, 1.0);
            line->setVisible(show);
        }
        m_labels[c]->position->setCoords(t, 0.0);
        m_labels[c]->setVisible(show);
    }
    m_plots->plot()->replot(QCustomPlot::rpQueuedReplot);
}

double AbCursors::timeAt(double px) const {
    return m_plots->plot()->axisRect(0)->axis(QCPAxis::atBottom)->pixelToCoord(px);
}

int AbCursors::cursorNear(double px) const {
    QCPAxis* x = m_plots->plot()->axisRect(0)->axis(QCPAxis::atBottom);
    int best = -1;
    double bestD = kGrabPixels;
    for (int c = 0; c < 2; ++c) {
        if (!m_t[static_cast<std::size_t>(c)]) {
            continue;
        }
        const double d = std::fabs(x->coordToPixel(*m_t[static_cast<std::size_t>(c)]) - px);
        if (d <= bestD) {
            bestD = d;
            best = c;
        }
    }
    return best;
}

void AbCursors::onPress(QMouseEvent* e) {
    if (!m_enabled || e->button() != Qt::LeftButton) {
        return;
    }
    m_pressed = true;
    m_pressPos = e->position();
    m_dragging = cursorNear(e->position().x());
    if (m_dragging >= 0) {
        // this press moves a cursor, not the time axis (QCustomPlot reads the flag on move)
        for (QCPAxisRect* r : m_plots->plot()->axisRects()) {
            r->setRangeDrag(Qt::Orientations());
        }
    }
}

void AbCursors::onMove(QMouseEvent* e) {
    if (m_dragging < 0) {
        return;
    }
    m_t[static_cast<std::size_t>(m_dragging)] = timeAt(e->position().x());
    place();
    emit changed();
}

void AbCursors::onRelease(QMouseEvent* e) {
    if (!m_pressed) {
        return;
    }
    m_pressed = false;
    if (m_dragging >= 0) {
        for (QCPAxisRect* r : m_plots->plot()->axisRects()) {
            r->setRangeDrag(Qt::Horizontal);
        }
        m_dragging = -1;
        return;
    }
    const QPointF d = e->position() - m_pressPos;
    if (std::hypot(d.x(), d.y()) > kClickPixels) {
        return; // a pan, not a click
    }
    if (m_plots->plot()->axisRectAt(e->position()) == nullptr) {
        return; // on a legend or a margin
    }
    const int which = (e->modifiers() & Qt::ShiftModifier) != 0 ? 1 : 0;
    setCursor(which, timeAt(e->position().x()));
}

} // namespace rwp::ui
