#pragma once
/// ReplayLink: plays a recorded CSV (Recorder format) back through the Link interface, at 1x or
/// faster, with pause and seek, so a recorded experiment can be reviewed in the live GUI.
/// The file is parsed completely by open(); a malformed file is refused (state Disconnected,
/// reason "FILE:LINE: what is wrong"). Parameters come from the file's metadata and its
/// '# param' lines; commands and parameter writes are refused (a recording is read-only).

#include "device/recording/csv_reader.hpp"
#include "device/links/link.hpp"
#include "device/links/playback.hpp"

#include <QElapsedTimer>
#include <QString>
#include <QTimer>

namespace rwp::links {

class ReplayLink final : public Link, public PlaybackControl {
    Q_OBJECT
public:
    explicit ReplayLink(const QString& csvPath, QObject* parent = nullptr);
    ~ReplayLink() override;

    [[nodiscard]] LinkKind kind() const override { return LinkKind::Replay; }
    [[nodiscard]] QString description() const override;

    /// Parse the file now (open() does it too). @return false with *error = "FILE:LINE: reason"
    bool load(QString* error = nullptr);
    [[nodiscard]] const recording::Recording& recording() const { return m_rec; }
    /// First and last sample time of the file [s].
    [[nodiscard]] double startTime() const;
    [[nodiscard]] double endTime() const;

    void open() override;
    void close() override;
    /// Playback rate (1 = real time, > 1 faster) [-].
    [[nodiscard]] PlaybackControl* playback() override { return this; }
    void setSpeed(double factor) override;
    [[nodiscard]] double speed() const override { return m_speed; }
    void pause() override;
    void resume() override;
    [[nodiscard]] bool isPaused() const override { return m_paused; }
    [[nodiscard]] bool canSeek() const override { return true; }
    /// Continue from source time t_s [s] (clamped to the file); emits no samples before it.
    void seek(double t_s) override;
    [[nodiscard]] double seekStart() const override { return startTime(); }
    [[nodiscard]] double seekEnd() const override { return endTime(); }
    /// Emit every remaining sample at once (tests, export).
    void playToEnd();

    std::uint32_t writeParams(const ParamGroupWrite& group) override;
    void refreshParams() override;
    std::uint32_t setMode(protocol::ControlMode mode) override;
    std::uint32_t setReference(const ReferenceProgram& program) override;
    std::uint32_t arm() override;
    std::uint32_t disarm() override;
    std::uint32_t clearFault(std::uint32_t mask = 0xFFFFFFFFu) override;

signals:
    /// The end of the file was reached.
    void finished();

private slots:
    void tick();

private:
    void emitUpTo(double t_s);
    void refuse(std::uint32_t id, Command c);
    void publishParamsAt(double t_s);

    QString m_path;
    recording::Recording m_rec;
    bool m_loaded = false;
    QTimer m_timer;
    QElapsedTimer m_clock;
    double m_speed = 1.0;
    bool m_paused = false;
    std::size_t m_next = 0;       ///< index of the next sample to emit
    std::size_t m_nextParam = 0;  ///< index of the next param event
    double m_position = 0.0;      ///< source time reached [s]
    double m_wallBase = 0.0;      ///< source time at m_clock start [s]
};

} // namespace rwp::links
