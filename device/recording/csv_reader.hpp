#pragma once
/// Reading the recording format (csv_format.hpp) into a Recording: samples, metadata,
/// parameter events, gaps, restarts and the footer. Plain C++17, no Qt.

#include "device/recording/csv_format.hpp"
#include "device/recording/sample.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace rwp::recording {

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
} // namespace rwp::recording
