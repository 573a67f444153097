#pragma once
/// Recorder: writes telemetry to CSV (csv_format.hpp) from a writer thread, losing nothing
/// silently.
///  - writes NAME.csv.part, flushed to the OS at least every flushIntervalMs (100 ms) and
///    fsync'd at least every syncIntervalMs (1 s); stop() renames it to NAME.csv;
///  - append() never blocks: it puts samples into a bounded queue; on overflow the samples are
///    dropped and an explicit gap row (with the count) is written where they were missing;
///  - where the link lost frames (Sample::lostBefore, a telemetry sequence gap) it writes
///    '# gap t_s=<from> until_s=<to> lost=<n> reason=link' and an empty row; stop() ends the
///    file with '# frames received= lost= rejected= dropped= coverage=' (csv_format.hpp);
///  - a write error (full disk, file-size limit: SIGXFSZ is ignored so write() fails with
///    EFBIG) stops the writing, is reported in words (writeError, summary(), stop()'s error),
///    keeps every row already written (the file is still renamed to NAME.csv), never blocks;
///  - parameter changes (noteParam, or links::followLink) are written as '# param' lines in
///    order, before the first sample at or after the time they took effect: samples are held
///    back holdbackMs before they are written, so a readback that arrives after the samples of
///    its tick still lands at the right place.
/// A killed recorder leaves a NAME.csv.part that parses, has its header, lacks at most the last
/// second, and has at most its final line cut.

#include "device/recording/csv_format.hpp"
#include "device/recording/param_table.hpp"
#include "device/recording/sample_batch.hpp"

#include <QObject>
#include <QString>
#include <QVector>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace rwp::recording {

/// What goes into the '#' lines at the top of a recording.
struct RecordingMetadata {
    QString appVersion;          ///< default: this build's version
    QString firmware;            ///< FirmwareIdentity::summary()
    QString firmwareVersion;     ///< "0.1.0"
    int protocolVersion = 0;
    std::uint32_t schemaHash = 0;
    std::uint32_t paramHash = 0;
    QString mode;                ///< "lqr", "lqr+ccbf", "lqr+dcbf"
    QString linkKind;            ///< "serial", "simulated", "replay"
    QString linkDescription;
    double supplyVoltage = kDefaultSupplyVoltage; ///< for voltage_V [V]
    ParamTable params;           ///< every parameter value at the start
    QVector<QPair<QString, QString>> extra; ///< anything else, written as "# key=value"
    // (links::recordingMetadata(link) fills all of this from a Link)
};

struct RecorderOptions {
    int flushIntervalMs = 100;   ///< fflush at least this often [ms]
    int syncIntervalMs = 1000;   ///< fsync at least this often [ms]
    int holdbackMs = 150;        ///< samples wait this long for late parameter readbacks [ms]
    std::size_t queueCapacity = 200000; ///< samples in the queue (200 s at 1 kHz)
};

class Recorder final : public QObject {
    Q_OBJECT
public:
    explicit Recorder(const RecorderOptions& options = {}, QObject* parent = nullptr);
    ~Recorder() override; ///< stops (and renames) a running recording

    /// Create NAME.csv.part (path must end in ".csv") and start the writer thread.
    /// @return false with *error if the file cannot be created or a recording is running
    bool start(const QString& path, const RecordingMetadata& metadata, QString* error = nullptr);
    /// Write everything queued, fsync, close, rename NAME.csv.part -> NAME.csv.
    /// @return false with *error if writing or renaming failed
    bool stop(QString* error = nullptr);
    /// The same, for a run that was cut short: the file ends with '# aborted <reason>' before
    /// its footer, so the file itself says it is incomplete and why.
    bool stopAborted(const QString& reason, QString* error = nullptr);
    [[nodiscard]] bool isRecording() const;

    /// Follow a source: keep these connections (made by links::followLink, which feeds a
    /// Link's samples, parameter changes, state and board replacement into the thread-safe
    /// calls below) until detach() or the next follow(). Disconnects the previous source.
    void follow(const QVector<QMetaObject::Connection>& connections);
    void detach();

    /// Thread-safe, never blocks on I/O.
    void append(const SampleBatch& batch);
    void append(const Sample& s);
    /// A parameter took effect at source time t_s [s] (thread-safe).
    void noteParam(double t_s, std::uint16_t id, float value);
    /// The link left Connected (connected = false, why in words) or came back (thread-safe):
    /// the file gets '# link_lost' after the last sample (and an empty marker row), then
    /// '# link_restored' with the next sample; the footer counts the time without a link and
    /// the frames that would have come in it (links::followLink does this for a Link).
    void noteLinkState(bool connected, const QString& why);
    /// The board behind the link is another one (or rebooted) since the loss (thread-safe;
    /// links::followLink does this on Link::boardReplaced): nothing more is appended (the file ends at
    /// the loss, its '# link_lost' the last mark), and stop() writes '# aborted <why>' before
    /// the footer, so the file itself says why it ends there.
    void noteSourceReplaced(const QString& why);
    /// noteSourceReplaced() came: samples and parameter events are refused until the next start().
    [[nodiscard]] bool sourceReplaced() const;
    /// From now on, samples after source time t_s are not written (thread-safe): an
    /// experiment's wait that ends the recording ends it at its own target time, however far
    /// the board ran before the stop came (the simulated board's batches grow with its speed).
    void setEndTime(double t_s);

    /// NAME.csv (the final name).
    [[nodiscard]] QString path() const;
    /// The file being written now (NAME.csv.part while recording).
    [[nodiscard]] QString currentFilePath() const;
    [[nodiscard]] std::uint64_t samplesWritten() const { return m_samplesWritten.load(); }
    [[nodiscard]] std::uint64_t samplesDropped() const { return m_samplesDropped.load(); }
    [[nodiscard]] std::uint64_t gapRows() const { return m_gapRows.load(); }
    [[nodiscard]] std::uint64_t bytesWritten() const { return m_bytesWritten.load(); }
    /// Frames the link lost (sequence gaps) and refused (damaged) while recording.
    [[nodiscard]] std::uint64_t framesLost() const { return m_framesLost.load(); }
    [[nodiscard]] std::uint64_t framesRejected() const { return m_framesRejected.load(); }
    /// What the file holds and misses (also after stop()); writeFailed/writeError say whether
    /// a write error stopped it, in words.
    [[nodiscard]] RecordingSummary summary() const;
    /// True once a write error stopped the writing (until the next start()).
    [[nodiscard]] bool writeFailed() const;
    /// The write error in words ("" if none): "cannot write F: File too large; ...".
    [[nodiscard]] QString lastError() const;

signals:
    /// A write error (disk full, ...); the recording stops writing.
    void writeError(const QString& message);

private:
    struct Item {
        enum class Kind : std::uint8_t { SampleItem, Param, Gap, LinkDown, LinkUp } kind = Kind::SampleItem;
        Sample sample{};
        double t_s = 0.0;
        std::uint16_t id = 0;
        float value = 0.0f;
        std::uint64_t dropped = 0;
        std::string text;                         ///< LinkDown: why
        std::chrono::steady_clock::time_point wall{}; ///< LinkDown / LinkUp: when
    };
    void writerLoop();
    void pushLocked(Item&& item);

    RecorderOptions m_options;
    QString m_path;
    int m_fd = -1;
    std::thread m_thread;
    mutable std::mutex m_mutex;
    std::deque<Item> m_queue;        ///< guarded by m_mutex
    std::size_t m_queuedSamples = 0; ///< guarded by m_mutex
    std::uint64_t m_pendingDropped = 0; ///< guarded by m_mutex
    double m_firstDroppedT = 0.0;       ///< guarded by m_mutex
    bool m_stopRequested = false;       ///< guarded by m_mutex
    bool m_recording = false;           ///< guarded by m_mutex
    std::string m_writeError;           ///< guarded by m_mutex
    std::string m_abortReason;          ///< guarded by m_mutex ("" unless stopAborted)
    double m_supplyVoltage = kDefaultSupplyVoltage;
    std::atomic<std::uint64_t> m_samplesWritten{0};
    std::atomic<std::uint64_t> m_samplesDropped{0};
    std::atomic<std::uint64_t> m_gapRows{0};
    std::atomic<std::uint64_t> m_bytesWritten{0};
    std::atomic<std::uint64_t> m_framesLost{0};
    std::atomic<std::uint64_t> m_framesRejected{0};
    std::atomic<std::uint64_t> m_linkGaps{0};
    std::atomic<std::uint64_t> m_unwritten{0};   ///< samples after a write error
    std::atomic<std::uint64_t> m_linkDowns{0};   ///< '# link_lost' lines on disk
    std::atomic<std::uint64_t> m_missing{0};     ///< estimated frames missed without a link
    std::atomic<std::uint64_t> m_appended{0};    ///< samples handed to append()
    // (the counts above, m_samplesWritten and the times below describe the file on disk: they
    // change only after a successful write, so a summary never names a row the file lacks)
    double m_firstT = 0.0;     ///< guarded by m_mutex
    double m_lastT = 0.0;      ///< guarded by m_mutex
    double m_linkDownS = 0.0;  ///< guarded by m_mutex
    double m_appendedT = -1.0; ///< guarded by m_mutex: the last sample appended
    double m_endT = 0.0;       ///< guarded by m_mutex: setEndTime (when m_haveEnd)
    bool m_haveEnd = false;    ///< guarded by m_mutex
    bool m_linkUp = true;      ///< guarded by m_mutex
    bool m_sealed = false;     ///< guarded by m_mutex: noteSourceReplaced came
    std::chrono::steady_clock::time_point m_startWall{};
    QVector<QMetaObject::Connection> m_source; ///< follow()'s connections
};

} // namespace rwp::recording
