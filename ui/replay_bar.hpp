#pragma once
/// ReplayBar: the transport of a replayed recording (or any link whose playback can seek):
/// play/pause, speed 0.25x..8x, a seek bar over the file's duration and the current time.
/// It sees only links::Link and its PlaybackControl capability (never a ReplayLink). The
/// position shown is the newest sample time the link delivered (Link::lastSampleTime()),
/// polled by a 10 Hz timer, never per sample.

#include <QToolBar>
#include <QTimer>

class QAction;
class QComboBox;
class QLabel;
class QSlider;

namespace rwp::links {
class Link;
class PlaybackControl;
} // namespace rwp::links

namespace rwp::ui {

class ReplayBar final : public QToolBar {
    Q_OBJECT
public:
    explicit ReplayBar(QWidget* parent = nullptr);

    /// Follow this link (nullptr or a link that cannot seek: the bar hides itself).
    void setLink(links::Link* link);
    /// The bar has a seekable link to control.
    [[nodiscard]] bool active() const { return m_link != nullptr; }

    /// Seek to source time t_s [s] (clamped to the file); the plot history starts again there.
    void seekTo(double t_s);
    /// Play or pause.
    void setPlaying(bool play);
    [[nodiscard]] bool isPlaying() const;
    /// Playback speed factor (one of kSpeeds) [-].
    void setSpeed(double factor);
    [[nodiscard]] double speed() const;

    /// Speeds offered [-].
    static constexpr double kSpeeds[] = {0.25, 0.5, 1.0, 2.0, 4.0, 8.0};

    // widgets for tests
    [[nodiscard]] QSlider* seekSlider() const { return m_slider; }
    [[nodiscard]] QLabel* timeLabel() const { return m_time; }
    [[nodiscard]] QAction* playAction() const { return m_play; }
    [[nodiscard]] QComboBox* speedBox() const { return m_speed; }

    /// Update the slider and the time from the link now (the timer does it at 10 Hz).
    void poll();

signals:
    /// A seek is about to happen (the owner clears what was plotted).
    void aboutToSeek(double t_s);

private:
    void updatePlayText();
    [[nodiscard]] links::PlaybackControl* control() const;

    links::Link* m_link = nullptr;
    double m_t0 = 0.0; ///< first sample of the file [s]
    double m_t1 = 0.0; ///< last sample [s]
    QAction* m_play = nullptr;
    QComboBox* m_speed = nullptr;
    QSlider* m_slider = nullptr;
    QLabel* m_time = nullptr;
    QTimer m_poll;
    bool m_dragging = false;
    bool m_seekPending = false; ///< a seek was asked and no sample has arrived since
    double m_seekedTo = 0.0;    ///< target of the last seek [s]
    double m_timeAtSeek = -1.0; ///< lastSampleTime() when it was asked [s]
};

/// "m:ss.s" for a time in seconds (negative: "-m:ss.s").
[[nodiscard]] QString formatPlayTime(double seconds);

} // namespace rwp::ui
