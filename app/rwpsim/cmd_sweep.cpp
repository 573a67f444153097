/// rwpsim sweep: one scenario parameter over a range; max |alpha|, violations, intervention.

#include "app/rwpsim/cli.hpp"
#include "app/rwpsim/commands.hpp"
#include "app/rwpsim/plot.hpp"
#include "app/rwpsim/sim_common.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace rwpsim {
namespace {

const char* const kHelp =
    R"(usage: rwpsim sweep --scenario NAME|FILE --param KEY --from A --to B --steps N [options]

Runs the scenario once per value of one key (any --set key; the short names gamma, gamma_d, c1,
c2, alpha_max and start_s mean cbf.<name>) and prints max |alpha| after cbf.start_s, the number
of violating samples and the fraction of controller steps with the barrier active. Every run uses
the same seed, so only the swept parameter changes.

options:
  --param KEY         key to sweep (required)
  --from A --to B     range (required)
  --steps N           number of values, >= 2 (default 11)
  --log               logarithmic spacing (A, B > 0)
  --threads N         worker threads (default: all cores)
  --plot FILE         figure (.png or .pdf) of max |alpha| and intervention against the parameter
  --json              print one JSON object {param, values: [...], runs: [{metrics}...]}
)";

std::string resolveKey(const std::string& k) {
    for (const char* shortName : {"gamma", "gamma_d", "c1", "c2", "alpha_max", "start_s"}) {
        if (k == shortName) {
            return "cbf." + k;
        }
    }
    return k;
}

} // namespace

int cmdSweep(const Args& args) {
    ScenarioOptions so;
    std::string param;
    double from = 0.0;
    double to = 0.0;
    bool haveFrom = false;
    bool haveTo = false;
    long long steps = 11;
    bool logSpacing = false;
    unsigned threads = 0;
    std::string plotPath;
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
        if (o == "--param") {
            param = resolveKey(optionValue(args, i));
        } else if (o == "--from") {
            from = parseNumber(o, optionValue(args, i));
            haveFrom = true;
        } else if (o == "--to") {
            to = parseNumber(o, optionValue(args, i));
            haveTo = true;
        } else if (o == "--steps") {
            steps = parseInteger(o, optionValue(args, i));
            if (steps < 2 || steps > 100000) {
                throw UsageError("option --steps: must be in 2..100000");
            }
        } else if (o == "--log") {
            logSpacing = true;
        } else if (o == "--threads") {
            threads = static_cast<unsigned>(parseInteger(o, optionValue(args, i)));
        } else if (o == "--plot") {
            plotPath = optionValue(args, i);
            if (!isPlotPath(plotPath)) {
                throw UsageError("option --plot: file must end in .png or .pdf, got '" +
                                 plotPath + "'");
            }
        } else if (o == "--json") {
            json = true;
        } else {
            throw UsageError("unknown option '" + o + "' (see rwpsim sweep --help)");
        }
    }
    if (param.empty()) {
        throw UsageError("option --param is required");
    }
    if (!haveFrom || !haveTo) {
        throw UsageError(std::string("option ") + (haveFrom ? "--to" : "--from") + " is required");
    }
    if (logSpacing && !(from > 0.0 && to > 0.0)) {
        throw UsageError("option --log: --from and --to must be > 0");
    }
    const rwp::sim::Scenario base = so.load();

    const auto n = static_cast<std::size_t>(steps);
    std::vector<double> values(n);
    std::vector<rwp::sim::Scenario> scenarios(n, base);
    for (std::size_t i = 0; i < n; ++i) {
        const double f = static_cast<double>(i) / static_cast<double>(n - 1);
        values[i] = logSpacing ? std::exp(std::log(from) + f * (std::log(to) - std::log(from)))
                               : from + f * (to - from);
        std::ostringstream os;
        os.precision(17);
        os << values[i];
        try {
            rwp::sim::setOption(scenarios[i], param, os.str());
            rwp::sim::validate(scenarios[i]);
        } catch (const rwp::sim::ScenarioError& e) {
            throw UsageError(std::string("option --param: ") + e.what());
        }
    }
    std::vector<rwp::sim::Metrics> metrics(n);
    rwp::sim::RunOptions ro;
    ro.keepLog = false;
    parallelFor(
        n, threads,
        [&](std::size_t i) { metrics[i] = rwp::sim::simulate(scenarios[i], ro).metrics; },
        n >= 20 ? "sweep" : "");

    if (json) {
        JsonWriter w;
        w.beginObject();
        w.key("scenario").value(base.name);
        w.key("param").value(param);
        w.key("values").beginArray();
        for (const double v : values) {
            w.value(v);
        }
        w.endArray();
        w.key("runs").beginArray();
        for (const rwp::sim::Metrics& m : metrics) {
            w.beginObject();
            writeMetrics(w, m);
            w.endObject();
        }
        w.endArray();
        w.endObject();
        std::cout << w.str() << "\n";
    } else {
        std::printf("sweep of %s on scenario %s (%s, seed %llu)\n", param.c_str(),
                    base.name.c_str(), rwp::control::toString(base.mode),
                    static_cast<unsigned long long>(base.seed));
        std::printf("%14s %14s %11s %13s %12s %9s %11s %9s\n", param.c_str(), "max|alpha|",
                    "violations", "qp_active", "min_barrier", "max|u|", "mean|du|", "safe");
        for (std::size_t i = 0; i < n; ++i) {
            const rwp::sim::Metrics& m = metrics[i];
            std::printf("%14.6g %14.6g %11lld %13.4f %12.4g %9.4f %11.4g %9s\n", values[i],
                        m.maxAbsAlpha, m.safetyViolations, m.qpActiveFraction, m.minBarrier,
                        m.maxAbsU, m.meanAbsDu, m.safe() ? "yes" : "NO");
        }
    }
    std::fflush(stdout);
    if (!plotPath.empty()) {
        plotSweep(param, values, metrics, plotPath,
                  "sweep of " + param + " on " + base.name, logSpacing);
    }
    return 0;
}

} // namespace rwpsim
