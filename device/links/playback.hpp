#pragma once
/// PlaybackControl: the teaching controls a link may offer on top of the Link contract (the
/// simulated board and a replayed recording do; a real board does not). The GUI asks
/// Link::playback() and shows the controls only when it is not nullptr. Called in the Link's
/// thread; the effect is asynchronous (the next pacing tick).

namespace rwp::links {

class PlaybackControl {
public:
    virtual void pause() = 0;
    virtual void resume() = 0;
    [[nodiscard]] virtual bool isPaused() const = 0;
    /// Source seconds per wall-clock second (> 0).
    virtual void setSpeed(double factor) = 0;
    [[nodiscard]] virtual double speed() const = 0;
    /// While paused: advance exactly n control ticks (false: not offered, e.g. a replay).
    [[nodiscard]] virtual bool canStep() const { return false; }
    virtual void step(int ticks) { (void)ticks; }
    /// Continue from source time t_s [s] (false: not offered, e.g. a live simulation).
    [[nodiscard]] virtual bool canSeek() const { return false; }
    virtual void seek(double t_s) { (void)t_s; }
    /// The source times a seek can reach, first and last [s] (both 0 when canSeek() is false):
    /// a replay's first and last sample, for a seek bar over the file.
    [[nodiscard]] virtual double seekStart() const { return 0.0; }
    [[nodiscard]] virtual double seekEnd() const { return 0.0; }
    /// Stand the virtual pendulum up again (false: not offered, e.g. a replay).
    [[nodiscard]] virtual bool canResetPlant() const { return false; }
    virtual void resetPlant() {}

protected:
    PlaybackControl() = default;
    PlaybackControl(const PlaybackControl&) = default;
    PlaybackControl& operator=(const PlaybackControl&) = default;
    ~PlaybackControl() = default;
};

} // namespace rwp::links
