/// rwpsim run: one closed-loop simulation of a scenario; metrics, CSV log, paper-style figure.

#include "app/rwpsim/cli.hpp"
#include "app/rwpsim/commands.hpp"
#include "app/rwpsim/plot.hpp"
#include "app/rwpsim/sim_common.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace rwpsim {
namespace {

const char* const kHelp =
    R"(usage: rwpsim run --scenario NAME|FILE [options]

Runs one scenario closed loop (nonlinear plant, RK4, ZOH input, encoder noise, backward-Euler
velocities, dead zone unless --ideal) with the real-time control law of core/control.

options:
  --csv FILE          write the sample log (one row per plant step; header = column names)
  --plot FILE         draw the paper's figure layout (.png or .pdf): alpha with +-alpha_max and
                      the reference, the barrier, u and u_nom
  --title TEXT        figure title (default: scenario name and description)
  --json              print exactly one JSON object with the metrics (see docs/scenarios.md)
)";

void appendNumber(std::string& line, double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v);
    line.append(buf, r.ptr);
}

void writeCsv(const std::string& path, const rwp::sim::RunResult& r) {
    std::ofstream out(path, std::ios::binary);
    if (!out) {
        throw UsageError("option --csv: cannot open " + path + " for writing");
    }
    out << rwp::sim::csvHeader() << "\n";
    std::string line;
    for (const rwp::sim::Sample& s : r.log) {
        line.clear();
        for (const double v : {s.t, s.alpha, s.alphaDot, s.theta, s.thetaDot, s.alphaHat,
                               s.alphaDotHat, s.thetaDotHat, s.alphaRef, s.u, s.uNom, s.uApplied,
                               s.barrier, s.barrierHat}) {
            appendNumber(line, v);
            line.push_back(',');
        }
        line += std::to_string(s.iterations);
        line.push_back(',');
        line += rwp::control::toString(s.status);
        line.push_back(',');
        line += rwp::control::toString(s.mode);
        line += s.cbfOn ? ",1" : ",0";
        line += s.active ? ",1" : ",0";
        line += s.fallback ? ",1\n" : ",0\n";
        out << line;
    }
    if (!out) {
        throw std::runtime_error("--csv: write error on " + path);
    }
}

} // namespace

int cmdRun(const Args& args) {
    ScenarioOptions so;
    std::string csv;
    std::string plotPath;
    std::string title;
    bool json = false;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& o = args[i];
        if (o == "--help" || o == "-h") {
            std::fputs(kHelp, stdout);
            std::fputs(kScenarioOptionsHelp, stdout);
            return 0;
        }
        if (so.parse(args, i)) {
            continue;
        }
        if (o == "--csv") {
            csv = optionValue(args, i);
        } else if (o == "--plot") {
            plotPath = optionValue(args, i);
            if (!isPlotPath(plotPath)) {
                throw UsageError("option --plot: file must end in .png or .pdf, got '" +
                                 plotPath + "'");
            }
        } else if (o == "--title") {
            title = optionValue(args, i);
        } else if (o == "--json") {
            json = true;
        } else {
            throw UsageError("unknown option '" + o + "' (see rwpsim run --help)");
        }
    }
    const rwp::sim::Scenario s = so.load();
    rwp::sim::RunOptions ro;
    ro.keepLog = !csv.empty() || !plotPath.empty();
    const rwp::sim::RunResult r = rwp::sim::simulate(s, ro);

    if (!csv.empty()) {
        writeCsv(csv, r);
    }
    if (json) {
        JsonWriter w;
        w.beginObject();
        w.key("scenario").value(s.name);
        w.key("mode").value(std::string(rwp::control::toString(s.mode)));
        w.key("gains").value(std::string(rwp::sim::toString(s.gains)));
        w.key("sensors").value(std::string(rwp::sim::toString(s.sensor)));
        w.key("velocity").value(std::string(rwp::sim::toString(s.velocity)));
        w.key("dead_zone").value(s.deadZone);
        w.key("controller_period_s").value(s.controllerPeriodS);
        w.key("seed").value(static_cast<long long>(s.seed));
        writeMetrics(w, r.metrics);
        w.endObject();
        std::cout << w.str() << "\n";
    } else {
        std::cout << "scenario " << s.name << " (" << rwp::control::toString(s.mode) << ", gains "
                  << rwp::sim::toString(s.gains) << ", sensors " << rwp::sim::toString(s.sensor)
                  << ", velocity " << rwp::sim::toString(s.velocity) << ", dead zone "
                  << fmt(s.deadZone) << ", Ts " << fmt(s.controllerPeriodS) << " s, seed "
                  << s.seed << ")\n"
                  << formatMetrics(r.metrics);
    }
    std::cout.flush();
    if (!plotPath.empty()) {
        const std::string t = !title.empty() ? title
                              : s.description.empty() ? s.name
                                                      : s.name + ": " + s.description;
        plotRun(s, r, plotPath, t);
    }
    return 0;
}

} // namespace rwpsim
