#pragma once
/// The recording format (docs/device.md "CSV recordings"), written by Recorder and read by
/// ReplayLink. Plain C++17, no Qt.
///
///   # rwp-recording 1
///   # key=value                       metadata: app_version, firmware, protocol_version,
///   # ...                             schema_hash, param_hash, mode, start_time, link_kind, ...
///   # param_initial name=value        one per parameter
///   t_s,alpha_rad,...,faults          the header row (kCsvHeader), exactly once
///   0.001000,0.0690000,...            one row per sample
///   # param t_s=2.345 name=value      a parameter change, before the first sample it affects
///   # gap t_s=3.1 dropped=120 reason=queue   the recorder's queue overflowed here ...
///   3.1,,,,,,,,,,,,,,                 ... and an empty row marks the hole (NaN in pandas)
///   # gap t_s=4.2 until_s=4.205 lost=4 reason=link   the link lost 4 frames (sequence gap)
///   4.2,,,,,,,,,,,,,,                   between the samples at 4.2 s and 4.205 s
///   # aborted the link was lost ...  only when the run was cut short (before the footer)
///   # frames received=9000 lost=1000 rejected=990 dropped=0 coverage=0.9   the footer
///   # source_restart previous_t_s=9.8 the source's clock restarted (a reconnected firmware):
///   0.001,...                          t_s may go back only right after this line
///
/// Extra columns (a simulation's true state, ...) may follow the standard ones in the header and
/// in every row; readers keep them by name (Recording::extraColumns / extraValues).
///
/// On reading, the samples after a restart are shifted (Sample::t_s += offset) so that time
/// keeps increasing in the Recording; Recording::restarts lists where.
///
/// pandas.read_csv(path, comment='#') and MATLAB readtable(path, 'CommentStyle', '#') read it.

#include "core/protocol/faults.hpp"
#include "device/sample.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rwp::device {

/// The header row, exactly (no spaces).
inline constexpr const char* kCsvHeader =
    "t_s,alpha_rad,alpha_dot_rad_s,theta_rad,theta_dot_rad_s,alpha_ref_rad,u_duty,u_nom_duty,"
    "voltage_V,barrier,mode,cbf_active,qp_iterations,qp_status,faults";
inline constexpr std::size_t kCsvColumns = 15;
/// The measured-angle columns a device recording writes after the standard ones (TELEMETRY
/// alpha_measured / alpha_dot_measured: the encoder next to the estimate in alpha_rad and
/// alpha_dot_rad_s). Optional for readers: a file without them reads with NaN in
/// Sample::alphaMeasured / alphaDotMeasured.
inline constexpr const char* kCsvMeasuredHeader = "alpha_measured_rad,alpha_dot_measured_rad_s";
inline constexpr std::size_t kCsvMeasuredColumns = 2;
/// First line of every recording.
inline constexpr const char* kCsvMagic = "# rwp-recording 1";

/// Shortest text that reads back to exactly v (std::to_chars).
[[nodiscard]] std::string formatCsvNumber(double v);
[[nodiscard]] std::string formatCsvNumber(float v);

/// Appends one data row (with '\n') for a sample. voltage_V = u * supplyVoltage.
void appendCsvRow(std::string& out, const Sample& s, double supplyVoltage);
/// The same row followed by extra columns (n values; NaN is written empty).
void appendCsvRow(std::string& out, const Sample& s, double supplyVoltage, const double* extra,
                  std::size_t n);
/// The row followed by the measured-angle columns (kCsvMeasuredHeader), as a recorder writes it.
void appendCsvRowMeasured(std::string& out, const Sample& s, double supplyVoltage);
/// Why samples are missing.
enum class GapReason : std::uint8_t {
    Queue, ///< the recorder's queue overflowed (samples dropped on the host)
    Link,  ///< the link lost frames (telemetry sequence numbers skipped)
    LinkDown, ///< the link itself was lost ('# link_lost'): nothing came until '# link_restored'
};
[[nodiscard]] const char* toString(GapReason r);

/// Appends the '# gap' comment and the empty marker row for a hole starting at t_s
/// (reason=queue, the recorder's own overflow). extraColumns: how many columns the header has
/// after the standard ones (the marker row leaves them empty too).
void appendCsvGap(std::string& out, double t_s, std::uint64_t dropped,
                  std::size_t extraColumns = 0);
/// Appends '# gap t_s=<from> until_s=<to> lost=<n> reason=link' and the empty marker row at from.
void appendCsvLinkGap(std::string& out, double fromS, double untilS, std::uint64_t lost,
                      std::size_t extraColumns = 0);

/// Appends '# link_lost t_s=<t> <why>' and the empty marker row at t: the link was lost after the
/// sample at t (a killed board, a pulled cable); nothing follows until '# link_restored'.
void appendCsvLinkLost(std::string& out, double t_s, const std::string& why,
                       std::size_t extraColumns = 0);
/// Appends '# link_restored t_s=<t> down_s=<s>': the link is back, t is its first sample.
void appendCsvLinkRestored(std::string& out, double t_s, double downS);

/// What a recording holds and what it misses (the recorder's run summary and the file footer).
struct RecordingSummary {
    std::uint64_t samples = 0;        ///< data rows written
    std::uint64_t framesReceived = 0; ///< telemetry frames received (one per sample)
    std::uint64_t framesLost = 0;     ///< frames missing by sequence gap (link)
    std::uint64_t framesRejected = 0; ///< frames the host decoder refused (CRC, length, ...)
    std::uint64_t queueDropped = 0;   ///< samples dropped by the recorder's full queue
    std::uint64_t linkGaps = 0;       ///< '# gap reason=link' lines
    std::uint64_t queueGaps = 0;      ///< '# gap reason=queue' lines
    std::uint64_t linkDowns = 0;      ///< '# link_lost' lines (the link itself was lost)
    double linkDownSeconds = 0.0;     ///< wall time without a link while recording [s]
    /// Frames that would have come while the link was down (its wall time times the rate seen
    /// before), an estimate: footer key missing=.
    std::uint64_t missingFrames = 0;
    /// Samples received but not in the file because a write error had stopped the writing.
    std::uint64_t unwritten = 0;
    double firstT = 0.0;              ///< first sample [s]
    double lastT = 0.0;               ///< last sample [s]
    bool writeFailed = false;         ///< a write error stopped the recording
    std::string writeError;           ///< in words, "" if none
    /// samples / (samples + framesLost + queueDropped + missingFrames + unwritten): the fraction
    /// of the run in the file.
    [[nodiscard]] double coverage() const;
    /// One paragraph for a user: duration, rows, lost / rejected frames, coverage, write error.
    [[nodiscard]] std::string toText() const;
};
/// Appends the footer '# frames received=<n> lost=<n> rejected=<n> dropped=<n> coverage=<f>'.
void appendCsvFooter(std::string& out, const RecordingSummary& s);
/// Appends "# aborted <reason>\n" (the reason on one line): the run this file belongs to was cut
/// short (an experiment's STOP, fault or lost link), so the file holds less than was planned.
void appendCsvAborted(std::string& out, const std::string& reason);
/// Appends "# supervisor t_s=<t> state=disarmed|armed|fault_latched\n": the board's supervisor
/// state from the sample at t on (written before the first sample and at every change; readers
/// give it to Sample::supervisor; a file without such lines reads as before: fault_latched
/// where a fault bit is set, else armed).
void appendCsvSupervisor(std::string& out, double t_s, protocol::SupervisorState state);
/// Appends "# param t_s=<t> <name>=<value>\n".
void appendCsvParam(std::string& out, double t_s, const std::string& name, float value);

/// A parameter change recorded in a file.
struct ParamEvent {
    double t_s = 0.0;
    std::string name;
    float value = 0.0f;
    std::size_t beforeSample = 0; ///< index of the first sample it affects
};

/// A gap recorded in a file.
struct GapEvent {
    double t_s = 0.0;
    std::uint64_t dropped = 0;    ///< samples missing (queue: dropped=, link: lost=)
    std::size_t beforeSample = 0;
    GapReason reason = GapReason::Queue;
    double untilS = -1.0;         ///< first sample after the hole [s] (link gaps; -1 unknown)
};

/// A parsed recording.
struct Recording {
    std::vector<std::pair<std::string, std::string>> metadata; ///< "# key=value" lines, in order
    std::vector<std::pair<std::string, float>> initialParams;  ///< "# param_initial" lines
    std::vector<Sample> samples;
    std::vector<ParamEvent> params;
    std::vector<GapEvent> gaps;
    /// Indices of the first sample after each source restart, and the offset added from there [s].
    std::vector<std::pair<std::size_t, double>> restarts;
    bool truncatedLastLine = false; ///< the final line was cut (a killed recorder); it is ignored
    /// Names of the columns after the standard ones, and their values per sample (NaN if empty).
    std::vector<std::string> extraColumns;
    std::vector<std::vector<double>> extraValues; ///< [sample][extra column]
    bool haveFooter = false;      ///< the '# frames ...' footer was present
    bool aborted = false;         ///< a '# aborted' line: the run was cut short
    std::string abortReason;      ///< its reason, as written
    RecordingSummary footer;      ///< its numbers (received, lost, rejected, dropped)
    /// Index of an extra column, or -1.
    [[nodiscard]] int extraColumn(const std::string& name) const;
    /// Value of an initial parameter, or fallback.
    [[nodiscard]] double initialParam(const std::string& name, double fallback) const;
    /// The summary from the file itself: footer numbers if present, else counted from the rows
    /// and gap lines.
    [[nodiscard]] RecordingSummary summary() const;
    /// Metadata value or "" if absent.
    [[nodiscard]] std::string meta(const std::string& key) const;
    [[nodiscard]] double supplyVoltage() const;
};

/// A parse error: line (1-based) and what is wrong.
struct CsvError {
    std::size_t line = 0;
    std::string message;
    [[nodiscard]] std::string toString(const std::string& file = {}) const;
};

/// Parse a recording. Accepts a cut final line only when allowTruncatedTail (a recording that
/// was killed); every other malformed line is an error naming the line.
/// @return false with err filled on a malformed file
[[nodiscard]] bool parseRecording(const std::string& content, Recording& out, CsvError& err,
                                  bool allowTruncatedTail = true);
[[nodiscard]] bool parseRecordingFile(const std::string& path, Recording& out, CsvError& err,
                                      bool allowTruncatedTail = true);

} // namespace rwp::device
