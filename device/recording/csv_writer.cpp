#include "device/recording/csv_writer.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <system_error>

namespace rwp::recording {
namespace {

void appendNumber(std::string& out, double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v); // shortest round-trip form
    out.append(buf, r.ptr);
}

void appendNumber(std::string& out, float v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v);
    out.append(buf, r.ptr);
}

void appendNumber(std::string& out, std::uint64_t v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v);
    out.append(buf, r.ptr);
}

} // namespace

std::string formatCsvNumber(double v) {
    std::string s;
    appendNumber(s, v);
    return s;
}

std::string formatCsvNumber(float v) {
    std::string s;
    appendNumber(s, v);
    return s;
}

void appendCsvRow(std::string& out, const Sample& s, double supplyVoltage) {
    appendNumber(out, s.t_s);
    out.push_back(',');
    const float fields[] = {s.alpha, s.alphaDot, s.theta, s.thetaDot, s.alphaRef, s.u, s.uNom};
    for (float f : fields) {
        appendNumber(out, f);
        out.push_back(',');
    }
    appendNumber(out, static_cast<float>(static_cast<double>(s.u) * supplyVoltage));
    out.push_back(',');
    appendNumber(out, s.barrier);
    out.push_back(',');
    appendNumber(out, std::uint64_t{static_cast<std::uint8_t>(s.mode)});
    out.push_back(',');
    out.push_back(s.cbfActive ? '1' : '0');
    out.push_back(',');
    appendNumber(out, std::uint64_t{s.qpIterations});
    out.push_back(',');
    appendNumber(out, std::uint64_t{static_cast<std::uint8_t>(s.qpStatus)});
    out.push_back(',');
    appendNumber(out, std::uint64_t{s.faults});
    out.push_back('\n');
}

void appendCsvRow(std::string& out, const Sample& s, double supplyVoltage, const double* extra,
                  std::size_t n) {
    appendCsvRow(out, s, supplyVoltage);
    out.pop_back(); // the '\n'
    for (std::size_t i = 0; i < n; ++i) {
        out.push_back(',');
        if (std::isfinite(extra[i])) {
            appendNumber(out, extra[i]);
        }
    }
    out.push_back('\n');
}

void appendCsvRowMeasured(std::string& out, const Sample& s, double supplyVoltage) {
    const double measured[kCsvMeasuredColumns] = {static_cast<double>(s.alphaMeasured),
                                                  static_cast<double>(s.alphaDotMeasured)};
    appendCsvRow(out, s, supplyVoltage, measured, kCsvMeasuredColumns);
}

namespace {
/// The row under a '# gap' line: its time and every other column empty (NaN in pandas).
void appendEmptyRow(std::string& out, double t_s, std::size_t extraColumns) {
    appendNumber(out, t_s);
    out.append(kCsvColumns - 1 + extraColumns, ',');
    out.push_back('\n');
}
} // namespace

void appendCsvGap(std::string& out, double t_s, std::uint64_t dropped, std::size_t extraColumns) {
    out += "# gap t_s=";
    appendNumber(out, t_s);
    out += " dropped=";
    appendNumber(out, dropped);
    out += " reason=queue\n";
    appendEmptyRow(out, t_s, extraColumns);
}

void appendCsvLinkGap(std::string& out, double fromS, double untilS, std::uint64_t lost,
                      std::size_t extraColumns) {
    out += "# gap t_s=";
    appendNumber(out, fromS);
    out += " until_s=";
    appendNumber(out, untilS);
    out += " lost=";
    appendNumber(out, lost);
    out += " reason=link\n";
    appendEmptyRow(out, fromS, extraColumns);
}

void appendCsvLinkLost(std::string& out, double t_s, const std::string& why, std::size_t extraColumns) {
    out += "# link_lost t_s=";
    appendNumber(out, t_s);
    out += " reason=";
    for (char c : why) {
        out.push_back(c == '\n' || c == '\r' ? ' ' : c);
    }
    out.push_back('\n');
    appendEmptyRow(out, t_s, extraColumns);
}

void appendCsvLinkRestored(std::string& out, double t_s, double downS) {
    out += "# link_restored t_s=";
    appendNumber(out, t_s);
    out += " down_s=";
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.3f", downS);
    out += buf;
    out.push_back('\n');
}

void appendCsvAborted(std::string& out, const std::string& reason) {
    out += "# aborted ";
    for (char c : reason) {
        out.push_back(c == '\n' || c == '\r' ? ' ' : c);
    }
    out.push_back('\n');
}

void appendCsvFooter(std::string& out, const RecordingSummary& s) {
    out += "# frames received=";
    appendNumber(out, s.framesReceived);
    out += " lost=";
    appendNumber(out, s.framesLost);
    out += " rejected=";
    appendNumber(out, s.framesRejected);
    out += " dropped=";
    appendNumber(out, s.queueDropped);
    if (s.linkDowns > 0) {
        out += " link_down=";
        appendNumber(out, s.linkDowns);
        char b[32];
        std::snprintf(b, sizeof(b), " link_down_s=%.3f", s.linkDownSeconds);
        out += b;
        out += " missing=";
        appendNumber(out, s.missingFrames);
    }
    out += " coverage=";
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.6f", s.coverage());
    out += buf;
    out.push_back('\n');
}

void appendCsvSupervisor(std::string& out, double t_s, protocol::SupervisorState state) {
    out += "# supervisor t_s=";
    appendNumber(out, t_s);
    out += state == protocol::SupervisorState::Armed          ? " state=armed\n"
           : state == protocol::SupervisorState::FaultLatched ? " state=fault_latched\n"
                                                              : " state=disarmed\n";
}

void appendCsvParam(std::string& out, double t_s, const std::string& name, float value) {
    out += "# param t_s=";
    appendNumber(out, t_s);
    out.push_back(' ');
    out += name;
    out.push_back('=');
    appendNumber(out, value);
    out.push_back('\n');
}

} // namespace rwp::recording
