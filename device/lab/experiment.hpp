#pragma once
/// Experiments as files (docs/experiments.md): a JSON list of steps (load a scenario, set
/// parameters, set the mode, set the reference, arm, wait, record to a file-name pattern,
/// disarm, repeat over parameter values), parsed into a flat plan, and the ExperimentRunner
/// that executes a plan on any links::Link (simulated board, rwp-fw-sil, rwp-fw-qemu, a
/// Teensy) with a readback for every step.
///
/// Threading: the runner lives in the Link's thread (the GUI thread); every signal is emitted
/// there. It never blocks: each step is a request to the link and the step ends when its
/// readback (paramWriteFinished / commandFinished) or, for a wait, a sample at the target source
/// time arrives.
///
/// Safety: a fault latched by the board, a lost link, a recording write error or stop() abort
/// the run: the board is disarmed (Link::disarm jumps the request queue), the current recording
/// is closed with the rows it has (finished recordings are complete files), and finished() says
/// why. Parameters locked by the instructor (Experiment::locked, ExperimentRunnerOptions::locked)
/// are checked by start() before anything is sent. The runner always ends with the board
/// disarmed (a completed run disarms too).

#include "core/protocol/faults.hpp"
#include "device/links/link.hpp"
#include "device/recording/csv_format.hpp"
#include "device/recording/recorder.hpp"

#include <QElapsedTimer>
#include <QObject>
#include <QPair>
#include <QHash>
#include <QString>
#include <QStringList>
#include <QTimer>
#include <QVector>

#include <cstdint>
#include <memory>

namespace rwp::lab {

/// The language of the step words in force ("en", or the code of the installed translation:
/// the translators give it), which picks a lab file's title_<code>, description_<code> and
/// label_<code>.
[[nodiscard]] QString textLanguage();

/// What one planned step does.
enum class ExperimentStepKind : std::uint8_t {
    SetParams = 0,     ///< one atomic parameter group write, complete on readback
    SetMode = 1,       ///< MODE_SET
    SetReference = 2,  ///< REFERENCE_PROGRAM
    Arm = 3,           ///< ARM (repeated while the board says the link is not healthy yet)
    Disarm = 4,        ///< DISARM
    ClearFault = 5,    ///< CLEAR_FAULT (all bits)
    Wait = 6,          ///< wait `seconds` of source time
    WaitReference = 7, ///< wait until the reference program in force ends, plus `seconds`
    RecordStart = 8,   ///< start a recording to `fileName` (in the output directory)
    RecordStop = 9,    ///< finish the current recording
};
/// "set", "mode", "reference", "arm", "disarm", "clear_fault", "wait", "wait_reference",
/// "record", "stop_record".
[[nodiscard]] const char* toString(ExperimentStepKind k);

/// One step of the flat plan (repeats expanded, scenarios turned into set/mode/reference steps).
struct ExperimentStep {
    ExperimentStepKind kind = ExperimentStepKind::Wait;
    int line = 0;        ///< line of the step in the experiment file (1-based, 0 if unknown)
    QString where;       ///< JSON path of the step in the file, e.g. "steps[3].steps[1]"
    QString label;       ///< the file's "label" of the step, or empty
    /// "label_<lang>" of the file (issue 23: lab text in the window's language), by language code
    QHash<QString, QString> labelTr;
    /// The label in the window's language (textLanguage()), else the English one.
    [[nodiscard]] QString localLabel() const;
    links::ParamGroupWrite params;  ///< SetParams: the group (table units)
    protocol::ControlMode mode = protocol::ControlMode::LqrOnly; ///< SetMode
    links::ReferenceProgram reference; ///< SetReference
    double seconds = 0.0;       ///< Wait: duration; WaitReference: extra time after the end [s]
    QString fileName;           ///< RecordStart: file name, variables substituted (relative)
    int iteration = -1;         ///< 0-based iteration of the innermost repeat, -1 outside
    /// Repeat variables in force at this step (parameter name, value), outermost first.
    QVector<QPair<QString, double>> variables;
    /// One line for a step list: "set gamma = 5", "arm", "wait 3 s", "record gamma-5.csv".
    [[nodiscard]] QString text() const;
};

/// Limits an experiment file cannot exceed, checked when it is parsed (docs/experiments.md
/// "Limits"): a file that would exhaust the machine or the disk is refused before anything is
/// sent.
namespace experiment_limits {
inline constexpr int kMaxSteps = 10000;        ///< steps of the plan, repeats expanded
inline constexpr int kMaxRecordings = 200;     ///< record steps, repeats expanded
inline constexpr double kMaxBoardSeconds = 7200.0; ///< planned board time (sum of the waits) [s]
/// Estimated output (recordings at the fastest telemetry rate, 2 kHz at control_period =
/// 0.5 ms, kRowBytes each, plus kReportBytesPerRecording of report per recording) [bytes].
inline constexpr double kMaxOutputBytes = 1024.0 * 1024.0 * 1024.0;
inline constexpr double kRowBytes = 256.0;      ///< upper bound of one CSV row [bytes]
inline constexpr double kMaxRowsPerSecond = 2000.0; ///< fastest telemetry [1/s]
inline constexpr double kReportBytesPerRecording = 1024.0 * 1024.0; ///< report share [bytes]
inline constexpr int kMaxFileNameBytes = 200;  ///< a recording's name, UTF-8 [bytes]
} // namespace experiment_limits

/// A parsed experiment.
struct Experiment {
    QString name;        ///< "lab2-cbf-gamma" (the file's "name", else the file's base name)
    QString title;       ///< one line for a window title / the report
    QString description;
    /// "title_<lang>", "description_<lang>" of the file, by language code ("pt_BR")
    QHash<QString, QString> titleTr;
    QHash<QString, QString> descriptionTr;
    /// The title and the description in the window's language (textLanguage()), else English.
    [[nodiscard]] QString localTitle() const;
    [[nodiscard]] QString localDescription() const;
    QString sourcePath;  ///< the file it came from (empty when parsed from text)
    QStringList locked;  ///< parameter names the experiment itself locks
    QVector<ExperimentStep> steps; ///< the flat plan, in execution order
    /// Sum of the waits (reference waits use the program's end) [s]: a lower bound of the run
    /// time in source seconds.
    [[nodiscard]] double plannedSeconds() const;
    /// Board seconds during which a recording is open (waits between record and stop_record)
    /// [s], and the output size estimated from it (experiment_limits) [bytes].
    [[nodiscard]] double recordedSeconds() const;
    [[nodiscard]] double estimatedOutputBytes() const;
    [[nodiscard]] int recordingCount() const;
};

/// Why a recording name is not a portable file name ("" when it is one): not empty, at most
/// experiment_limits::kMaxFileNameBytes bytes, only the characters A-Z a-z 0-9 . _ - + (no
/// control character, no separator, no space), not starting with '.' or '-', ending in ".csv".
[[nodiscard]] QString recordingNameProblem(const QString& name);

/// A malformed experiment: the line and the step where, and what is wrong.
struct ExperimentError {
    QString source;  ///< file name
    int line = 0;    ///< 1-based, 0 if not known
    QString where;   ///< JSON path ("steps[2]"), empty for the file as a whole
    QString message;
    /// "lab.json:14: steps[2]: unknown parameter 'gama'".
    [[nodiscard]] QString toString() const;
};

/// Where scenario names ("paper-fig6") are looked up: $RWP_SCENARIO_DIR (colon-separated),
/// the directory "scenarios" next to the experiment's directory (resources/labs ->
/// resources/scenarios), then the data folder's scenarios/ (rwp::platform::findData:
/// <exe>/../share/rwp-bench/scenarios, installed, in the build tree or unpacked anywhere).
[[nodiscard]] QStringList defaultScenarioDirs(const QString& experimentPath = {});

/// Parse an experiment text. Every error names the line and the step.
/// @param scenarioDirs where {"scenario": NAME} steps are looked up
/// @return false with err filled
[[nodiscard]] bool parseExperiment(const QString& text, const QString& sourceName,
                                   const QStringList& scenarioDirs, Experiment& out,
                                   ExperimentError& err);
/// Read and parse a file (scenarios looked up in defaultScenarioDirs(path)).
[[nodiscard]] bool loadExperimentFile(const QString& path, Experiment& out, ExperimentError& err);

/// An instructor file: {"locked": ["u_max", "fallen_alpha", "wheel_overspeed"]}.
/// @return false with *error (line and reason) on a malformed file or an unknown name
[[nodiscard]] bool loadInstructorFile(const QString& path, QStringList& locked, QString* error);

/// The steps of `experiment` that would change a locked parameter, one sentence each
/// ("lab.json:14: steps[2]: u_max is locked by the instructor"); empty when none.
[[nodiscard]] QStringList lockedViolations(const Experiment& experiment, const QStringList& locked);

/// Source time after which a reference program has nothing left to do, counted from the tick at
/// which it took effect [s]; -1 for a program that never ends (unbounded periodic) or that the
/// board would refuse. (protocol::ReferenceSchedule decides, as on the board.)
[[nodiscard]] double referenceEndSeconds(const links::ReferenceProgram& program);

/// One recording made by a run.
struct ExperimentRecording {
    QString path;            ///< the final NAME.csv
    bool complete = false;   ///< finished by its stop step or the end of the run (not an abort)
    bool writeOk = true;     ///< no write error (disk full, ...)
    QString error;           ///< the write error in words, if any
    std::uint64_t samples = 0; ///< rows written
    int iteration = -1;      ///< repeat iteration it belongs to
    QVector<QPair<QString, double>> variables; ///< repeat variables in force
    double startT_s = -1.0;  ///< source time of the first step after the start [s]
    double endT_s = -1.0;    ///< source time at the stop [s]
    /// What the file holds and misses (the recorder's summary: frames lost / rejected by the
    /// link, coverage), and the same in words.
    recording::RecordingSummary summary;
    QString summaryText;
};

/// How a run ended.
struct ExperimentResult {
    bool ok = false;         ///< every step done
    bool aborted = false;    ///< stopped by a fault, a lost link, a write error or stop()
    /// The run never started (a locked parameter, link not connected, output directory):
    /// nothing was sent.
    bool refused = false;
    QString message;         ///< "completed", or the reason in words
    int failedStep = -1;     ///< index of the step in force at the abort, -1 if none
    /// The board reported Disarmed (or a latched fault, also output 0) after the run; false when
    /// the disarm was not confirmed (the link was lost: the board then fails safe by its own
    /// link timeout).
    bool disarmConfirmed = false;
    std::uint32_t faults = 0; ///< fault flags seen at the end
    QVector<ExperimentRecording> recordings;
    links::LinkStats stats;         ///< link counters at the end
    double elapsedWall_s = 0.0;
};

/// Tunables of a run.
struct ExperimentRunnerOptions {
    QString outputDir;       ///< where recordings go (created if missing); required when recording
    QStringList locked;      ///< the instructor's locked parameters (added to Experiment::locked)
    int armRetryMs = 3000;   ///< how long ARM is repeated while the link is not healthy yet [ms]
    int requestTimeoutMs = 8000; ///< wall-clock bound of one request step (the link retries) [ms]
    /// Abort when no telemetry arrived for this long while a step waits [ms] (0: never; a paused
    /// simulated link sends nothing).
    int stallTimeoutMs = 3000;
    /// Wall-clock bound of the final disarm [ms]: resent while unanswered and when a lost link
    /// comes back within it.
    int disarmTimeoutMs = 3000;
    recording::RecorderOptions recorder;   ///< options of the recordings
    QString appVersion;         ///< written into the recordings (empty: this build's)
    /// A record step of an armed board first waits until the pendulum is still (alpha stays
    /// within a band settleBand wide for settleHold_s of board time: encoder noise and the
    /// estimator's alpha_dot do not count as motion), at most settleTimeout_s of board time
    /// (then the step fails, saying so): a sweep's runs start from rest, not from the one
    /// before (issue 23). settleTimeout_s = 0: no wait.
    double settleBand = 0.01;      ///< max - min of alpha over the hold [rad]
    double settleHold_s = 0.5;     ///< [s]
    double settleTimeout_s = 10.0; ///< [s]
};

/// Runs an Experiment on a Link. See the file comment.
class ExperimentRunner final : public QObject {
    Q_OBJECT
public:
    /// @param link must outlive the runner and live in the runner's thread
    explicit ExperimentRunner(links::Link& link, QObject* parent = nullptr);
    ~ExperimentRunner() override; ///< aborts a running experiment (disarm sent, recording closed)

    /// Check and start (asynchronous). Refused, with nothing sent, when a step changes a locked
    /// parameter, the link is not Connected, a run is in progress, or a recording step has no
    /// usable output directory.
    /// @return false with *error when refused (finished() is not emitted then)
    bool start(const Experiment& experiment, const ExperimentRunnerOptions& options,
               QString* error = nullptr);
    /// Abort (the STOP button): disarm, close the recording, finished() with aborted = true.
    void stop(const QString& why = QStringLiteral("stopped by the user"));

    [[nodiscard]] bool isRunning() const { return m_running; }
    /// Index of the step in force (-1 when idle).
    [[nodiscard]] int currentStep() const { return m_index; }
    [[nodiscard]] const Experiment& experiment() const { return m_experiment; }
    /// The last run's result (valid after finished()).
    [[nodiscard]] const ExperimentResult& result() const { return m_result; }
    /// The recorder of the current recording (for a live view of its counters).
    [[nodiscard]] const recording::Recorder* recorder() const { return m_recorder.get(); }

signals:
    void started(int stepCount);
    void stepStarted(int index, const QString& text);
    /// ok false: the step failed and the run aborts; message is the readback or the reason.
    void stepFinished(int index, bool ok, const QString& message);
    /// Overall progress 0..1 (steps done, waits by their source time) and the source time of
    /// the run so far [s]; at most about 10 per second.
    void progress(double fraction, double runTime_s);
    void recordingStarted(const QString& path);
    void recordingFinished(const rwp::lab::ExperimentRecording& recording);
    /// The run is aborting (emitted once, before the disarm); finished() follows.
    void aborting(const QString& reason);
    /// The run ended (completed or aborted); the board has been disarmed (see disarmConfirmed).
    void finished(const rwp::lab::ExperimentResult& result);

private:
    void beginStep();
    void endStep(bool ok, const QString& message);
    void abortRun(const QString& reason);
    void finishRun();
    void sendArm();
    /// A wait that ends at source time t_s is followed by stop_record: nothing after t_s goes in.
    void endRecordingAtWait(double t_s);
    void closeRecording(bool complete);
    void onSamples(const recording::SampleBatch& batch);
    void onParamWrite(std::uint32_t id, const links::ParamWriteResult& r);
    void onCommand(std::uint32_t id, const links::CommandOutcome& o);
    void onState(links::LinkState s, const QString& reason);
    void onWatchdog();
    void emitProgress(bool force);
    [[nodiscard]] double stepWeight(int i) const;

    enum class Phase : std::uint8_t { Idle, Step, Disarming };
    /// What the current step waits for besides its own request (issue 23: labs from any state).
    enum class Prep : std::uint8_t {
        None,
        DisarmForWrite, ///< SetParams: a value that changes only while disarmed; DISARM first
        ResetBeforeArm, ///< Arm of a disarmed board whose pendulum is not at rest upright:
                        ///< a virtual board stands it up first (a real one says unsupported)
        PlantReset,     ///< Arm refused for a fault: stand the virtual pendulum up
        ClearFault,     ///< then clear the fault
        Rearm,          ///< then ARM again (once)
        Settle,         ///< RecordStart: wait until the pendulum is still
    };
    Prep m_prep = Prep::None;
    links::ParamGroupWrite m_group;        ///< SetParams: the entries that change a value in force
    QString m_prepNote;             ///< what the preparation did, for the step's message
    double m_settleFrom_s = -1.0;   ///< Settle: board time of the wait's start [s]
    double m_stillSince_s = -1.0;   ///< Settle: board time since which it is still [s]
    float m_stillMin = 0.0f;        ///< Settle: alpha range since then [rad]
    float m_stillMax = 0.0f;
    void startRecording();
    /// An answered ARM / DISARM: its state is the board's from its tick on.
    void noteAnsweredState(const links::CommandOutcome& o);
    double m_stateAt_s = -1.0;      ///< board time of the last answered state [s]
    float m_lastAlpha = 0.0f;       ///< newest sample's alpha [rad] and alpha_dot [rad/s]
    float m_lastAlphaDot = 0.0f;

    links::Link& m_link;
    Experiment m_experiment;
    ExperimentRunnerOptions m_options;
    ExperimentResult m_result;
    std::unique_ptr<recording::Recorder> m_recorder;
    ExperimentRecording m_current;  ///< the recording in progress
    bool m_recordingOpen = false;
    bool m_running = false;
    Phase m_phase = Phase::Idle;
    int m_index = -1;
    std::uint32_t m_pending = 0;    ///< request id the step waits for
    double m_waitFrom_s = -1.0;     ///< source time at which a wait started [s]
    double m_waitUntil_s = -1.0;    ///< source time at which a wait ends [s]
    double m_referenceEnd_s = -1.0; ///< source time at which the reference in force ends [s]
    double m_stepDoneT_s = -1.0;    ///< source time at which the last step ended (waits count from it) [s]
    double m_runStart_s = -1.0;
    double m_lastT_s = -1.0;
    protocol::SupervisorState m_supervisor = protocol::SupervisorState::Disarmed;
    std::uint32_t m_faults = 0;
    bool m_haveSample = false;
    QElapsedTimer m_stepClock;      ///< wall time in the current step
    QElapsedTimer m_sampleClock;    ///< wall time since the last sample
    QElapsedTimer m_runClock;
    QElapsedTimer m_progressClock;
    QTimer m_watchdog;
    double m_lastFraction = 0.0;
    bool m_stepOpen = false;        ///< stepStarted emitted, stepFinished not yet
    bool m_disarmAcked = false;     ///< the final DISARM was answered; waiting for telemetry
    double m_totalWeight = 1.0;
    double m_doneWeight = 0.0;
    QString m_abortReason;
    QVector<QMetaObject::Connection> m_connections;
};

} // namespace rwp::lab

Q_DECLARE_METATYPE(rwp::lab::ExperimentRecording)
Q_DECLARE_METATYPE(rwp::lab::ExperimentResult)
