/// rwpsim metrics: per-pulse and whole-run metrics (core/metrics) of any recording, bench or
/// simulated, as text tables, JSON or CSV.

#include "app/rwpsim/cli.hpp"
#include "app/rwpsim/commands.hpp"
#include "app/rwpsim/sim_common.hpp"
#include "device/recording/recording_metrics.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

namespace rwpsim {
namespace {

const char* const kHelp =
    R"(usage: rwpsim metrics FILE.csv [options]

Reads a recording (rwpbench --record, rwpctl record, rwpsim run --csv) and prints, for each
reference pulse and for the whole run: peak |alpha|, margin alpha_max - peak, overshoot relative
to the pulse amplitude, settling time into the band, minimum barrier, time outside the safe set,
peak |u|, time saturated, time the filter changed u (docs/metrics.md). alpha_max and the
saturation level come from the file's '# param_initial alpha_max' and 'u_max' lines.

options:
  --band RAD          settling band around the reference (default 0.005)
  --alpha-max RAD     override alpha_max
  --json              print exactly one JSON object
  --csv FILE          also write both tables as CSV
)";

void interval(JsonWriter& w, const rwp::metrics::IntervalMetrics& m) {
    w.key("t_start_s").value(m.tStart);
    w.key("t_end_s").value(m.tEnd);
    w.key("samples").value(static_cast<long long>(m.samples));
    w.key("gaps").value(static_cast<long long>(m.gaps));
    w.key("peak_abs_alpha").value(m.peakAbsAlpha);
    w.key("t_peak_abs_alpha_s").value(m.tPeakAbsAlpha);
    w.key("margin").value(m.margin);
    w.key("min_barrier").value(m.minBarrier);
    w.key("time_unsafe_s").value(m.timeUnsafe);
    w.key("peak_abs_u").value(m.peakAbsU);
    w.key("time_saturated_s").value(m.timeSaturated);
    w.key("time_filtered_s").value(m.timeFiltered);
    w.key("du_active_steps").value(static_cast<long long>(m.duActiveSteps));
    w.key("du_active_mean").value(m.duActiveMean);
    w.key("du_active_p99").value(m.duActiveP99);
    w.key("du_active_max").value(m.duActiveMax);
    w.key("du_active_over_0p5").value(static_cast<long long>(m.duActiveOver));
}

std::string pad(const std::string& s, std::size_t n) {
    return s.size() >= n ? s + " " : s + std::string(n - s.size(), ' ');
}

} // namespace

int cmdMetrics(const Args& args) {
    std::string file;
    std::string csv;
    bool json = false;
    rwp::metrics::Options base;
    double alphaMaxOverride = -1.0;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& o = args[i];
        if (o == "--help" || o == "-h") {
            std::fputs(kHelp, stdout);
            return 0;
        }
        if (o == "--band") {
            base.band = parseNumber(o, optionValue(args, i));
            if (!(base.band > 0.0)) {
                throw UsageError("option --band: must be positive");
            }
        } else if (o == "--alpha-max") {
            alphaMaxOverride = parseNumber(o, optionValue(args, i));
        } else if (o == "--json") {
            json = true;
        } else if (o == "--csv") {
            csv = optionValue(args, i);
        } else if (!o.empty() && o[0] == '-') {
            throw UsageError("unknown option '" + o + "' (see rwpsim metrics --help)");
        } else if (file.empty()) {
            file = o;
        } else {
            throw UsageError("one recording at a time (got '" + file + "' and '" + o + "')");
        }
    }
    if (file.empty()) {
        throw UsageError("rwpsim metrics needs a recording FILE.csv (see rwpsim metrics --help)");
    }
    rwp::recording::Recording rec;
    rwp::recording::CsvError err;
    if (!rwp::recording::parseRecordingFile(file, rec, err, true)) {
        std::cerr << "rwpsim metrics: " << err.toString(file) << "\n";
        return 1;
    }
    rwp::metrics::Options opt = rwp::recording::metricsOptionsFor(rec, base);
    if (alphaMaxOverride > 0.0) {
        opt.alphaMax = alphaMaxOverride;
    }
    const rwp::metrics::Report r = rwp::recording::analyzeRecording(rec, opt);
    const rwp::recording::RecordingSummary sum = rec.summary();
    if (!csv.empty()) {
        std::ofstream out(csv, std::ios::binary);
        out << rwp::metrics::reportToCsv(r);
        if (!out) {
            std::cerr << "rwpsim metrics: cannot write " << csv << "\n";
            return 1;
        }
    }
    if (json) {
        JsonWriter w;
        w.beginObject();
        w.key("file").value(file);
        w.key("scenario").value(rec.meta("scenario"));
        w.key("band").value(opt.band);
        w.key("alpha_max").value(opt.alphaMax);
        w.key("saturation").value(opt.saturation);
        w.key("pulse_count").value(static_cast<long long>(r.pulses.size()));
        w.key("pulses").beginArray();
        for (const auto& p : r.pulses) {
            w.beginObject();
            w.key("pulse").value(static_cast<long long>(p.index));
            w.key("t_on_s").value(p.tOn);
            w.key("t_off_s").value(p.tOff);
            w.key("amplitude").value(p.amplitude);
            w.key("peak_ratio").value(p.peakRatio);
            w.key("overshoot").value(p.overshoot);
            w.key("settled").value(p.settled);
            if (p.settled) {
                w.key("settling_time_s").value(p.settlingTime);
            }
            interval(w, p);
            w.endObject();
        }
        w.endArray();
        w.key("run").beginObject();
        interval(w, r.run);
        w.endObject();
        w.key("recording").beginObject();
        w.key("samples").value(static_cast<long long>(sum.samples));
        w.key("frames_lost").value(static_cast<long long>(sum.framesLost));
        w.key("frames_rejected").value(static_cast<long long>(sum.framesRejected));
        w.key("queue_dropped").value(static_cast<long long>(sum.queueDropped));
        w.key("coverage").value(sum.coverage());
        w.endObject();
        w.endObject();
        std::cout << w.str() << "\n";
        return 0;
    }
    std::ostringstream o;
    o << file << ": " << (rec.meta("scenario").empty() ? rec.meta("link_kind") : rec.meta("scenario"))
      << ", band " << fmt(opt.band * 1e3) << " mrad, alpha_max " << fmt(opt.alphaMax * 1e3)
      << " mrad, saturation " << fmt(opt.saturation) << "\n"
      << sum.toText() << "\n\n";
    o << pad("pulse", 7) << pad("t_on[s]", 9) << pad("ampl[mrad]", 11) << pad("peak[mrad]", 11)
      << pad("margin[mrad]", 13) << pad("overshoot[%]", 13) << pad("settle[ms]", 11)
      << pad("min_h", 12) << pad("unsafe[ms]", 11) << pad("peak|u|", 9) << pad("sat[ms]", 9)
      << pad("filter[ms]", 11) << "u steps while the filter acts: n / mean / p99 / max / >0.5\n";
    auto row = [&o](const std::string& name, const rwp::metrics::IntervalMetrics& m,
                    const std::string& tOn, const std::string& amp, const std::string& over,
                    const std::string& settle) {
        o << pad(name, 7) << pad(tOn, 9) << pad(amp, 11) << pad(fmt(m.peakAbsAlpha * 1e3, 5), 11)
          << pad(fmt(m.margin * 1e3, 5), 13) << pad(over, 13) << pad(settle, 11)
          << pad(fmt(m.minBarrier, 4), 12) << pad(fmt(m.timeUnsafe * 1e3, 5), 11)
          << pad(fmt(m.peakAbsU, 4), 9) << pad(fmt(m.timeSaturated * 1e3, 5), 9)
          << pad(fmt(m.timeFiltered * 1e3, 5), 11) << m.duActiveSteps << " / " << fmt(m.duActiveMean, 3)
          << " / " << fmt(m.duActiveP99, 3) << " / " << fmt(m.duActiveMax, 3) << " / "
          << m.duActiveOver << "\n";
    };
    for (const auto& p : r.pulses) {
        row(std::to_string(p.index), p, fmt(p.tOn, 5), fmt(p.amplitude * 1e3, 4),
            fmt(100.0 * p.overshoot, 4), p.settled ? fmt(p.settlingTime * 1e3, 5) : "-");
    }
    row("run", r.run, fmt(r.run.tStart, 5), "-", "-", "-");
    o << r.pulses.size() << " pulses\n";
    std::cout << o.str();
    return 0;
}

} // namespace rwpsim
