#pragma once
/// Session: what one run of rwpbench is connected to and has seen, without any widget.
/// It owns the link (created from a description: demo, port path, recording), the recorder,
/// the plot history and the run summary, follows the link's signals and keeps the newest
/// sample, the supervisor state and per-second telemetry aggregates. Every CSV it writes goes
/// through recording::Recorder (the one writer of the recording format), exports included.
/// Qt Core only (library rwp_ui_core): the main window shows it, tests drive it directly.

#include "device/links/link.hpp"
#include "device/recording/recorder.hpp"
#include "ui/plot_history.hpp"
#include "ui/run_summary.hpp"

#include <QObject>
#include <QString>

#include <cstdint>
#include <optional>

namespace rwp::ui {

/// Telemetry aggregated since the last takeSecond() (the status bar's once-a-second figures).
struct SecondAggregates {
    std::uint64_t samples = 0;
    std::uint64_t qpIterations = 0; ///< sum over the samples
    int qpMax = 0;
    int loopMaxUs = 0;
    [[nodiscard]] double qpMean() const {
        return samples > 0 ? static_cast<double>(qpIterations) / static_cast<double>(samples) : 0.0;
    }
};

class Session final : public QObject {
    Q_OBJECT
public:
    explicit Session(QObject* parent = nullptr);
    ~Session() override;

    // --- links (one at a time; a new one replaces the old) ---
    /// Simulated seconds per second of startDemo() [-].
    void setDemoSpeed(double speed) { m_demoSpeed = speed; }
    /// The demo pendulum's start angle [rad] (the simulated board's alpha0, as rwp-fw-sil --alpha0).
    void setDemoAlpha0(double alpha0) { m_demoAlpha0 = alpha0; }
    /// Offline demo: a SimulatedLink with the paper's scenario.
    void startDemo();
    /// A serial port or PTY path; a discovered port is followed by its USB identity.
    /// @return the path used ("" with a message when path is empty)
    QString connectPort(const QString& path);
    /// Open a recording. @return false with *error ("FILE: line N: what") if it does not parse
    bool openReplay(const QString& path, QString* error = nullptr);
    /// Use this link (takes ownership; nullptr = none).
    void setLink(links::Link* link);
    /// Close the link (it stays, disconnected).
    void disconnectLink();
    [[nodiscard]] links::Link* link() const { return m_link; }
    /// The link can take commands (connected and not a replay).
    [[nodiscard]] bool canCommand() const;
    /// The link is of this kind and not disconnected.
    [[nodiscard]] bool isOpen(links::LinkKind kind) const;

    // --- what has been seen ---
    [[nodiscard]] PlotHistory& history() { return m_history; }
    [[nodiscard]] const PlotHistory& history() const { return m_history; }
    [[nodiscard]] bool haveSample() const { return m_haveSample; }
    /// The newest sample (default-constructed before any).
    [[nodiscard]] const recording::Sample& latest() const { return m_latest; }
    [[nodiscard]] protocol::SupervisorState supervisor() const { return m_supervisor; }
    [[nodiscard]] std::uint32_t faults() const { return m_faults; }
    /// Take the newest sample's supervisor state and faults. @return true if they changed
    bool syncSupervisorFromLatest();
    /// The aggregates since the last call, and start new ones.
    SecondAggregates takeSecond();

    // --- recording and export ---
    /// Start recording into path, or an automatic name in the folder if path is empty.
    /// @return false with *error
    bool startRecording(const QString& path = {}, QString* error = nullptr);
    /// Stop, rename .part -> .csv, keep the run summary. @return false with *error
    bool stopRecording(QString* error = nullptr);
    [[nodiscard]] bool isRecording() const { return m_recorder.isRecording(); }
    [[nodiscard]] const recording::Recorder& recorder() const { return m_recorder; }
    /// Summary of the running recording.
    [[nodiscard]] const RunSummary& summary() const { return m_summary; }
    [[nodiscard]] const RunSummary& lastRunSummary() const { return m_lastSummary; }
    [[nodiscard]] QString lastRecordingPath() const { return m_lastRecordingPath; }
    [[nodiscard]] QString recordingFolder() const { return m_recordFolder; }
    void setRecordingFolder(const QString& dir) { m_recordFolder = dir; }
    /// Automatic file name in the folder: rwp-YYYYMMDD-HHMMSS-<mode>.csv (never an existing one).
    [[nodiscard]] QString automaticRecordingPath() const;
    /// Write the samples of [t0, t1] as a recording (same format, same writer as a recording).
    /// @return false with *error; *written = samples written
    bool exportCsv(const QString& path, double t0, double t1, const QString& what,
                   QString* error = nullptr, std::uint64_t* written = nullptr);

    /// Version written into recordings ("rwpbench X.Y.Z").
    static QString appVersion();

signals:
    /// A new link (or nullptr) was set; emitted before it is opened.
    void linkChanged(links::Link* link);
    void linkStateChanged(links::LinkState state, const QString& reason);
    void identityChanged(const links::FirmwareIdentity& id);
    void commandFinished(std::uint32_t id, const links::CommandOutcome& outcome);
    /// Something for the log (error = shown as such).
    void message(const QString& text, bool error);
    void recordingStarted(const QString& path);
    /// ok = false: *error text in errorText.
    void recordingStopped(const QString& path, bool ok, const QString& errorText);
    /// The link came back to another board or another boot (Link::boardReplaced): why, and the
    /// recording that was ended at the loss ("" if none was running).
    void boardReplaced(const QString& why, const QString& endedRecording);

private:
    void onSamples(const recording::SampleBatch& batch);
    void onCommandFinished(std::uint32_t id, const links::CommandOutcome& o);
    void onBoardReplaced(const QString& why);

    PlotHistory m_history;
    links::Link* m_link = nullptr; ///< owned (child of this session)
    recording::Recorder m_recorder;
    RunSummary m_summary;
    RunSummary m_lastSummary;
    QString m_lastRecordingPath;
    QString m_recordFolder;
    double m_demoSpeed = 1.0;
    std::optional<double> m_demoAlpha0;
    recording::Sample m_latest;
    bool m_haveSample = false;
    protocol::SupervisorState m_supervisor = protocol::SupervisorState::Disarmed;
    std::uint32_t m_faults = 0;
    bool m_supervisorStale = false; ///< another board since: show its first sample's state
    SecondAggregates m_second;
};

/// "512 B", "3.4 KiB", "1.25 MiB".
[[nodiscard]] QString humanBytes(std::uint64_t bytes);

} // namespace rwp::ui
