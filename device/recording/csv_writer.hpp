#pragma once
/// Writing the recording format (csv_format.hpp): numbers, rows and '#' lines, appended to a
/// string the caller writes out. Plain C++17, no Qt.

#include "core/protocol/faults.hpp"
#include "device/recording/csv_format.hpp"
#include "device/recording/sample.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace rwp::recording {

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
} // namespace rwp::recording
