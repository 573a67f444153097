#include "device/recording/csv_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <system_error>

namespace rwp::recording {
namespace {

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
        s.remove_prefix(1);
    }
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
        s.remove_suffix(1);
    }
    return s;
}

bool parseDouble(std::string_view s, double& v) {
    s = trim(s);
    if (s.empty()) {
        return false;
    }
    if (s.front() == '+') {
        s.remove_prefix(1);
    }
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parseFloat(std::string_view s, float& v) {
    double d = 0.0;
    if (!parseDouble(s, d)) {
        return false;
    }
    v = static_cast<float>(d);
    return true;
}

bool parseUnsigned(std::string_view s, std::uint64_t& v) {
    s = trim(s);
    if (s.empty()) {
        return false;
    }
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

/// "key=value" -> (key, value); false without '='.
bool splitKeyValue(std::string_view s, std::string_view& key, std::string_view& value) {
    const std::size_t eq = s.find('=');
    if (eq == std::string_view::npos) {
        return false;
    }
    key = trim(s.substr(0, eq));
    value = trim(s.substr(eq + 1));
    return !key.empty();
}

/// Calls f(key, value) for each space-separated key=value token.
template <typename F> void forEachToken(std::string_view s, F&& f) {
    while (!s.empty()) {
        s = trim(s);
        const std::size_t sp = s.find(' ');
        const std::string_view tok = s.substr(0, sp);
        std::string_view k;
        std::string_view v;
        if (splitKeyValue(tok, k, v)) {
            f(k, v);
        }
        s = sp == std::string_view::npos ? std::string_view() : s.substr(sp + 1);
    }
}

const char* kColumnNames[kCsvColumns] = {
    "t_s",   "alpha_rad", "alpha_dot_rad_s", "theta_rad",  "theta_dot_rad_s",
    "alpha_ref_rad", "u_duty", "u_nom_duty", "voltage_V", "barrier",
    "mode",  "cbf_active", "qp_iterations", "qp_status", "faults"};

} // namespace

std::string Recording::meta(const std::string& key) const {
    for (const auto& kv : metadata) {
        if (kv.first == key) {
            return kv.second;
        }
    }
    return {};
}

int Recording::extraColumn(const std::string& name) const {
    for (std::size_t i = 0; i < extraColumns.size(); ++i) {
        if (extraColumns[i] == name) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

double Recording::initialParam(const std::string& name, double fallback) const {
    for (const auto& p : initialParams) {
        if (p.first == name) {
            return static_cast<double>(p.second);
        }
    }
    return fallback;
}

RecordingSummary Recording::summary() const {
    RecordingSummary s;
    if (haveFooter) {
        s = footer;
    }
    s.samples = samples.size();
    if (!haveFooter) {
        s.framesReceived = s.samples;
    }
    s.linkGaps = 0;
    s.queueGaps = 0;
    std::uint64_t lost = 0;
    std::uint64_t dropped = 0;
    for (const GapEvent& g : gaps) {
        if (g.reason == GapReason::LinkDown) {
            if (!haveFooter) {
                ++s.linkDowns;
            }
        } else if (g.reason == GapReason::Link) {
            ++s.linkGaps;
            lost += g.dropped;
        } else {
            ++s.queueGaps;
            dropped += g.dropped;
        }
    }
    if (!haveFooter) {
        s.framesLost = lost;
        s.queueDropped = dropped;
    }
    if (!samples.empty()) {
        s.firstT = samples.front().t_s;
        s.lastT = samples.back().t_s;
    }
    return s;
}

double Recording::supplyVoltage() const {
    double v = 0.0;
    const std::string s = meta("supply_voltage_V");
    if (!s.empty() && parseDouble(s, v) && v > 0.0) {
        return v;
    }
    return kDefaultSupplyVoltage;
}

std::string CsvError::toString(const std::string& file) const {
    std::string o;
    if (!file.empty()) {
        o = file + ":";
    }
    return o + std::to_string(line) + ": " + message;
}

namespace {

bool fail(CsvError& err, std::size_t line, std::string msg) {
    err.line = line;
    err.message = std::move(msg);
    return false;
}

/// Parses a data row into s (and its extra columns into extra); gap rows set isGap.
/// Returns an error message or "" if fine.
std::string parseRow(std::string_view line, std::size_t nExtra, Sample& s, bool& isGap,
                     std::vector<std::string_view>& fields, std::vector<double>& extra) {
    const std::size_t expected = kCsvColumns + nExtra;
    fields.clear();
    std::size_t start = 0;
    for (std::size_t i = 0; i <= line.size(); ++i) {
        if (i == line.size() || line[i] == ',') {
            if (fields.size() == expected) {
                return "too many columns (expected " + std::to_string(expected) + ")";
            }
            fields.push_back(line.substr(start, i - start));
            start = i + 1;
        }
    }
    if (fields.size() != expected) {
        return "expected " + std::to_string(expected) + " columns, found " +
               std::to_string(fields.size());
    }
    extra.assign(nExtra, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < nExtra; ++i) {
        const std::string_view f = trim(fields[kCsvColumns + i]);
        if (!f.empty() && !parseDouble(f, extra[i])) {
            return "extra column " + std::to_string(i + 1) + ": not a number: '" +
                   std::string(f) + "'";
        }
    }
    if (!parseDouble(fields[0], s.t_s) || !std::isfinite(s.t_s)) {
        return "column t_s: not a finite number: '" + std::string(fields[0]) + "'";
    }
    bool allEmpty = true;
    for (std::size_t i = 1; i < expected; ++i) {
        allEmpty = allEmpty && trim(fields[i]).empty();
    }
    if (allEmpty) {
        isGap = true;
        return {};
    }
    isGap = false;
    float* floats[] = {&s.alpha, &s.alphaDot, &s.theta, &s.thetaDot, &s.alphaRef, &s.u, &s.uNom};
    for (std::size_t i = 0; i < 7; ++i) {
        if (!parseFloat(fields[i + 1], *floats[i])) {
            return std::string("column ") + kColumnNames[i + 1] + ": not a number: '" +
                   std::string(fields[i + 1]) + "'";
        }
    }
    float volts = 0.0f;
    if (!parseFloat(fields[8], volts)) {
        return "column voltage_V: not a number: '" + std::string(fields[8]) + "'";
    }
    if (!parseFloat(fields[9], s.barrier)) {
        return "column barrier: not a number: '" + std::string(fields[9]) + "'";
    }
    std::uint64_t v = 0;
    if (!parseUnsigned(fields[10], v) || v >= protocol::kControlModeCount) {
        return "column mode: not 0, 1 or 2: '" + std::string(fields[10]) + "'";
    }
    s.mode = static_cast<protocol::ControlMode>(v);
    if (!parseUnsigned(fields[11], v) || v > 1) {
        return "column cbf_active: not 0 or 1: '" + std::string(fields[11]) + "'";
    }
    s.cbfActive = v == 1;
    if (!parseUnsigned(fields[12], v) || v > 255) {
        return "column qp_iterations: not an integer 0..255: '" + std::string(fields[12]) + "'";
    }
    s.qpIterations = static_cast<std::uint8_t>(v);
    if (!parseUnsigned(fields[13], v) || v >= protocol::kQpStatusCount) {
        return "column qp_status: not 0..3: '" + std::string(fields[13]) + "'";
    }
    s.qpStatus = static_cast<protocol::QpStatus>(v);
    if (!parseUnsigned(fields[14], v) || v > 0xFFFFFFFFull) {
        return "column faults: not an unsigned 32-bit integer: '" + std::string(fields[14]) + "'";
    }
    s.faults = static_cast<std::uint32_t>(v);
    s.supervisor = s.faults != 0 ? protocol::SupervisorState::FaultLatched
                                 : protocol::SupervisorState::Armed;
    return {};
}

} // namespace

bool parseRecording(const std::string& content, Recording& out, CsvError& err,
                    bool allowTruncatedTail) {
    out = Recording{};
    if (content.empty()) {
        return fail(err, 1, "empty file (no header row)");
    }
    bool haveHeader = false;
    bool pendingGap = false;
    bool haveSupervisor = false; // '# supervisor' lines give the state (else derived per row)
    protocol::SupervisorState supervisor = protocol::SupervisorState::Disarmed;
    bool restartPending = false;
    double offset = 0.0;
    double lastT = -std::numeric_limits<double>::infinity();
    int measuredAt = -1;     // extra column index of alpha_measured_rad, if the file has it
    int measuredRateAt = -1; // and of alpha_dot_measured_rad_s
    std::vector<std::string_view> rowFields;
    std::vector<double> rowExtra;
    std::size_t lineNo = 0;
    std::size_t pos = 0;
    while (pos < content.size()) {
        ++lineNo;
        const std::size_t nl = content.find('\n', pos);
        const bool terminated = nl != std::string::npos;
        std::string_view line(content.data() + pos, (terminated ? nl : content.size()) - pos);
        pos = terminated ? nl + 1 : content.size();
        if (!terminated && allowTruncatedTail) {
            out.truncatedLastLine = true; // a killed writer: the final line may be cut anywhere
            break;
        }
        if (!line.empty() && line.back() == '\r') {
            line.remove_suffix(1);
        }
        if (line.empty()) {
            continue;
        }
        if (line.front() == '#') {
            std::string_view body = trim(line.substr(1));
            std::string_view key;
            std::string_view value;
            if (body.rfind("param_initial ", 0) == 0) {
                if (!splitKeyValue(body.substr(14), key, value)) {
                    return fail(err, lineNo, "param_initial line without name=value");
                }
                float f = 0.0f;
                if (!parseFloat(value, f)) {
                    return fail(err, lineNo, "param_initial " + std::string(key) +
                                                 ": not a number: '" + std::string(value) + "'");
                }
                out.initialParams.emplace_back(std::string(key), f);
            } else if (body.rfind("param ", 0) == 0) {
                if (!haveHeader) {
                    return fail(err, lineNo, "'# param' line before the header row");
                }
                // "param t_s=<t> <name>=<value>"
                std::string_view rest = trim(body.substr(6));
                const std::size_t sp = rest.find(' ');
                std::string_view k1;
                std::string_view v1;
                if (sp == std::string_view::npos || !splitKeyValue(rest.substr(0, sp), k1, v1) ||
                    k1 != "t_s" || !splitKeyValue(rest.substr(sp + 1), key, value)) {
                    return fail(err, lineNo, "malformed '# param' line (expected "
                                             "'# param t_s=<s> <name>=<value>')");
                }
                ParamEvent ev;
                if (!parseDouble(v1, ev.t_s) || !parseFloat(value, ev.value)) {
                    return fail(err, lineNo, "'# param' line: t_s or value is not a number");
                }
                ev.t_s += offset;
                ev.name = std::string(key);
                ev.beforeSample = out.samples.size();
                out.params.push_back(std::move(ev));
            } else if (body.rfind("gap ", 0) == 0) {
                if (!haveHeader) {
                    return fail(err, lineNo, "'# gap' line before the header row");
                }
                GapEvent g;
                bool haveT = false;
                bool haveCount = false;
                bool bad = false;
                forEachToken(body.substr(4), [&](std::string_view k, std::string_view v) {
                    std::uint64_t n = 0;
                    if (k == "t_s") {
                        haveT = parseDouble(v, g.t_s);
                        bad = bad || !haveT;
                    } else if (k == "until_s") {
                        bad = bad || !parseDouble(v, g.untilS);
                    } else if (k == "dropped" || k == "lost") {
                        haveCount = parseUnsigned(v, n);
                        bad = bad || !haveCount;
                        g.dropped = n;
                        g.reason = k == "lost" ? GapReason::Link : GapReason::Queue;
                    } else if (k == "reason") {
                        if (v == "queue") {
                            g.reason = GapReason::Queue;
                        } else if (v == "link") {
                            g.reason = GapReason::Link;
                        } else {
                            bad = true;
                        }
                    } // other keys: ignored (a newer writer)
                });
                if (bad || !haveT || !haveCount) {
                    return fail(err, lineNo, "malformed '# gap' line (expected "
                                             "'# gap t_s=<s> dropped=<n>' or "
                                             "'# gap t_s=<s> until_s=<s> lost=<n> reason=link')");
                }
                g.t_s += offset;
                if (g.untilS >= 0.0) {
                    g.untilS += offset;
                }
                g.beforeSample = out.samples.size();
                out.gaps.push_back(g);
                pendingGap = true;
            } else if (body.rfind("frames ", 0) == 0) {
                RecordingSummary& f = out.footer;
                bool bad = false;
                forEachToken(body.substr(7), [&](std::string_view k, std::string_view v) {
                    std::uint64_t n = 0;
                    const bool isCount = k == "received" || k == "lost" || k == "rejected" ||
                                         k == "dropped" || k == "link_down" || k == "missing";
                    if (isCount && !parseUnsigned(v, n)) {
                        bad = true;
                    }
                    if (k == "received") {
                        f.framesReceived = n;
                    } else if (k == "lost") {
                        f.framesLost = n;
                    } else if (k == "rejected") {
                        f.framesRejected = n;
                    } else if (k == "dropped") {
                        f.queueDropped = n;
                    } else if (k == "link_down") {
                        f.linkDowns = n;
                    } else if (k == "missing") {
                        f.missingFrames = n;
                    } else if (k == "link_down_s") {
                        bad = bad || !parseDouble(v, f.linkDownSeconds);
                    }
                });
                if (bad) {
                    return fail(err, lineNo, "malformed '# frames' footer (expected "
                                             "'# frames received=<n> lost=<n> rejected=<n> ...')");
                }
                out.haveFooter = true;
            } else if (haveHeader && body.rfind("link_lost ", 0) == 0) {
                GapEvent g;
                g.reason = GapReason::LinkDown;
                bool haveT = false;
                forEachToken(body.substr(10), [&](std::string_view k, std::string_view v) {
                    if (k == "t_s") {
                        haveT = parseDouble(v, g.t_s);
                    }
                });
                if (!haveT) {
                    return fail(err, lineNo, "malformed '# link_lost' line (expected "
                                             "'# link_lost t_s=<s> reason=<why>')");
                }
                g.t_s += offset;
                g.beforeSample = out.samples.size();
                out.gaps.push_back(g);
                pendingGap = true;
            } else if (haveHeader && body.rfind("supervisor ", 0) == 0) {
                bool ok = false;
                forEachToken(body.substr(11), [&](std::string_view k, std::string_view v) {
                    if (k == "state") {
                        ok = true;
                        if (v == "armed") {
                            supervisor = protocol::SupervisorState::Armed;
                        } else if (v == "fault_latched") {
                            supervisor = protocol::SupervisorState::FaultLatched;
                        } else if (v == "disarmed") {
                            supervisor = protocol::SupervisorState::Disarmed;
                        } else {
                            ok = false;
                        }
                    }
                });
                if (!ok) {
                    return fail(err, lineNo, "malformed '# supervisor' line (expected "
                                             "'# supervisor t_s=<s> state=disarmed|armed|fault_latched')");
                }
                haveSupervisor = true;
            } else if (haveHeader && body.rfind("link_restored ", 0) == 0) {
                double t = 0.0;
                forEachToken(body.substr(14), [&](std::string_view k, std::string_view v) {
                    if (k == "t_s" && parseDouble(v, t)) {
                        for (auto it = out.gaps.rbegin(); it != out.gaps.rend(); ++it) {
                            if (it->reason == GapReason::LinkDown) {
                                it->untilS = t; // (a restart after it shifts the samples, not this)
                                break;
                            }
                        }
                    }
                });
            } else if (haveHeader && body.rfind("aborted", 0) == 0) {
                out.aborted = true;
                out.abortReason = std::string(trim(body.substr(7)));
            } else if (body.rfind("source_restart", 0) == 0) {
                restartPending = true;
            } else if (!haveHeader && body != "rwp-recording 1" && splitKeyValue(body, key, value)) {
                out.metadata.emplace_back(std::string(key), std::string(value));
            }
            continue; // any other comment is ignored
        }
        if (!haveHeader) {
            const std::string_view std(kCsvHeader);
            if (line.substr(0, std.size()) != std ||
                (line.size() > std.size() && line[std.size()] != ',')) {
                return fail(err, lineNo, std::string("expected the header row '") + kCsvHeader +
                                             "' (optionally followed by extra columns), found '" +
                                             std::string(line.substr(0, 80)) + "'");
            }
            std::string_view rest = line.substr(std.size());
            while (!rest.empty()) {
                rest.remove_prefix(1); // ','
                const std::size_t c = rest.find(',');
                const std::string_view name = trim(rest.substr(0, c));
                if (name.empty()) {
                    return fail(err, lineNo, "empty extra column name in the header row");
                }
                out.extraColumns.emplace_back(name);
                rest = c == std::string_view::npos ? std::string_view() : rest.substr(c);
            }
            haveHeader = true;
            measuredAt = out.extraColumn("alpha_measured_rad");
            measuredRateAt = out.extraColumn("alpha_dot_measured_rad_s");
            continue;
        }
        Sample s;
        bool isGap = false;
        const std::string msg =
            parseRow(line, out.extraColumns.size(), s, isGap, rowFields, rowExtra);
        if (!msg.empty()) {
            return fail(err, lineNo, msg);
        }
        if (restartPending) {
            restartPending = false;
            if (std::isfinite(lastT) && s.t_s + offset <= lastT) {
                // keep the recording's time increasing: continue one mean period later
                double step = 0.001;
                if (out.samples.size() >= 2) {
                    const std::size_t n = out.samples.size();
                    step = std::max(1e-6, out.samples[n - 1].t_s - out.samples[n - 2].t_s);
                }
                offset = lastT + step - s.t_s;
                out.restarts.emplace_back(out.samples.size(), offset);
            }
        }
        s.t_s += offset;
        if (s.t_s < lastT) {
            return fail(err, lineNo, "t_s goes backwards (" + std::to_string(s.t_s) + " after " +
                                         std::to_string(lastT) + ")");
        }
        lastT = s.t_s;
        if (isGap) {
            pendingGap = true;
            continue;
        }
        s.gap = pendingGap;
        pendingGap = false;
        if (haveSupervisor) {
            s.supervisor = supervisor;
        }
        if (measuredAt >= 0) { // NaN (an empty cell) stays NaN: not measured
            s.alphaMeasured = static_cast<float>(rowExtra[static_cast<std::size_t>(measuredAt)]);
        }
        if (measuredRateAt >= 0) {
            s.alphaDotMeasured =
                static_cast<float>(rowExtra[static_cast<std::size_t>(measuredRateAt)]);
        }
        out.samples.push_back(s);
        if (!out.extraColumns.empty()) {
            out.extraValues.push_back(rowExtra);
        }
    }
    if (!haveHeader) {
        return fail(err, lineNo == 0 ? 1 : lineNo, "no header row");
    }
    return true;
}

bool parseRecordingFile(const std::string& path, Recording& out, CsvError& err,
                        bool allowTruncatedTail) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
        err.line = 0;
        err.message = "cannot open file";
        return false;
    }
    std::string content;
    char buf[65536];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) {
        content.append(buf, n);
    }
    const bool readError = std::ferror(f) != 0;
    std::fclose(f);
    if (readError) {
        err.line = 0;
        err.message = "read error";
        return false;
    }
    return parseRecording(content, out, err, allowTruncatedTail);
}

} // namespace rwp::recording
