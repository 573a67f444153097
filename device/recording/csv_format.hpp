#pragma once
/// The recording format (docs/device.md "CSV recordings"): what a file looks like, its column
/// names and the summary every file ends with. Written by csv_writer.hpp (the Recorder, rwpsim),
/// read by csv_reader.hpp (ReplayLink, reports, rwpsim). Plain C++17, no Qt.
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
#include "device/recording/sample.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace rwp::recording {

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
/// Why samples are missing.
enum class GapReason : std::uint8_t {
    Queue, ///< the recorder's queue overflowed (samples dropped on the host)
    Link,  ///< the link lost frames (telemetry sequence numbers skipped)
    LinkDown, ///< the link itself was lost ('# link_lost'): nothing came until '# link_restored'
};
[[nodiscard]] const char* toString(GapReason r);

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

} // namespace rwp::recording
