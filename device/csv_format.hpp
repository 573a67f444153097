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
///   # gap t_s=3.1 dropped=120         the recorder's queue overflowed here ...
///   3.1,,,,,,,,,,,,,,                 ... and an empty row marks the hole (NaN in pandas)
///   # source_restart previous_t_s=9.8 the source's clock restarted (a reconnected firmware):
///   0.001,...                          t_s may go back only right after this line
///
/// On reading, the samples after a restart are shifted (Sample::t_s += offset) so that time
/// keeps increasing in the Recording; Recording::restarts lists where.
///
/// pandas.read_csv(path, comment='#') and MATLAB readtable(path, 'CommentStyle', '#') read it.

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
/// First line of every recording.
inline constexpr const char* kCsvMagic = "# rwp-recording 1";

/// Shortest text that reads back to exactly v (std::to_chars).
[[nodiscard]] std::string formatCsvNumber(double v);
[[nodiscard]] std::string formatCsvNumber(float v);

/// Appends one data row (with '\n') for a sample. voltage_V = u * supplyVoltage.
void appendCsvRow(std::string& out, const Sample& s, double supplyVoltage);
/// Appends the '# gap' comment and the empty marker row for a hole starting at t_s.
void appendCsvGap(std::string& out, double t_s, std::uint64_t dropped);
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
    std::uint64_t dropped = 0;
    std::size_t beforeSample = 0;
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
