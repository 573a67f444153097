#pragma once
/// AbCursors: two time cursors (A and B) on the time plots of SignalPlots, as QCustomPlot items
/// (a vertical line through every plot row, labelled "A" / "B" at the top). While they are on:
/// a click sets A, Shift+click sets B, and dragging a line moves it (the time axis does not pan
/// then). values() gives delta t and every plotted series at both cursors, read from the plot
/// history (the raw sample nearest to each cursor, not the decimated line).

#include "ui/plot_history.hpp"

#include <QObject>
#include <QPointF>

#include <array>
#include <optional>

class QCPItemStraightLine;
class QCPItemText;
class QMouseEvent;

namespace rwp::ui {

class SignalPlots;

/// The series read at a cursor, in plot order (alpha, alpha_ref, barrier, u, u_nom, wheel, filter).
inline constexpr std::array<Channel, 7> kCursorChannels = {
    Channel::Alpha, Channel::AlphaRef, Channel::Barrier, Channel::U,
    Channel::UNom,  Channel::ThetaDot, Channel::CbfActive};

/// What a cursor reads [SI, as recording::Sample].
struct CursorReading {
    bool valid = false;  ///< the cursor is set and the history has a sample near it
    double t = 0.0;      ///< cursor time [s]
    double sampleT = 0.0; ///< time of the sample read [s]
    std::array<double, kCursorChannels.size()> values{};
};

class AbCursors final : public QObject {
    Q_OBJECT
public:
    AbCursors(SignalPlots* plots, const PlotHistory* history, QObject* parent = nullptr);
    ~AbCursors() override;

    /// Cursors on (shown, mouse clicks set them) or off (hidden, mouse as before).
    void setEnabled(bool on);
    [[nodiscard]] bool isEnabled() const { return m_enabled; }
    /// Set cursor 0 (A) or 1 (B) at time t [s]. Turns the cursors on.
    void setCursor(int which, double t);
    /// Remove both cursors (they stay enabled).
    void clear();
    [[nodiscard]] std::optional<double> cursorTime(int which) const;
    /// Delta t = B - A [s] (empty unless both are set).
    [[nodiscard]] std::optional<double> deltaT() const;
    /// What cursor which reads now (from the history).
    [[nodiscard]] CursorReading reading(int which) const;

signals:
    /// A cursor moved, was set or cleared, or the cursors were switched on or off.
    void changed();

private:
    void onPress(QMouseEvent* e);
    void onMove(QMouseEvent* e);
    void onRelease(QMouseEvent* e);
    [[nodiscard]] double timeAt(double px) const;
    [[nodiscard]] int cursorNear(double px) const;
    void place();

    SignalPlots* m_plots = nullptr;
    const PlotHistory* m_history = nullptr;
    bool m_enabled = false;
    std::array<std::optional<double>, 2> m_t{};
    std::array<std::array<QCPItemStraightLine*, 4>, 2> m_lines{};
    std::array<QCPItemText*, 2> m_labels{};
    int m_dragging = -1;   ///< cursor being dragged, -1 none
    bool m_pressed = false;
    QPointF m_pressPos;
};

} // namespace rwp::ui
