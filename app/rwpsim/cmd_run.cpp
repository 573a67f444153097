/// rwpsim run: one closed-loop simulation of a scenario; metrics, CSV log, paper-style figure.

#include "app/rwpsim/cli.hpp"
#include "app/rwpsim/commands.hpp"
#include "app/rwpsim/plot.hpp"
#include "app/rwpsim/sim_common.hpp"

#include "core/protocol/version.hpp"
#include "device/recording/csv_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace rwpsim {
namespace {

const char* const kHelp =
    R"(usage: rwpsim run --scenario NAME|FILE [options]

Runs one scenario closed loop (nonlinear plant, RK4, ZOH input, encoder noise, dead zone unless
--ideal) with the firmware's own per-tick control step (core/runtime, float, as on the Teensy),
configured from the board's parameter table: keys a scenario does not set take the firmware's
defaults (docs/scenarios.md, "Scenario key -> firmware parameter").

options:
  --csv FILE          write the sample log in the recording format of rwpbench (docs/device.md
                      "CSV recordings"; one row per plant step): '#' metadata with the scenario
                      and every parameter, the standard columns (the controller's view), then
                      the true state (alpha_true_rad, ..., barrier_true, u_applied_duty, ...).
                      rwpbench --replay and rwpsim metrics read it.
  --plot FILE         draw the paper's figure layout (.png or .pdf): alpha with +-alpha_max and
                      the reference, the barrier, u and u_nom
  --title TEXT        figure title (default: scenario name and description)
  --plot-window T0:T1 plot only the samples with T0 <= t <= T1 [s] (e.g. one pulse)
  --json              print exactly one JSON object with the metrics (see docs/scenarios.md)
)";

/// Extra columns after the standard recording columns (the true state next to the estimate).
constexpr const char* kExtraColumns =
    "alpha_true_rad,alpha_dot_true_rad_s,theta_true_rad,theta_dot_true_rad_s,barrier_true,"
    "u_applied_duty,cbf_on,fallback";
constexpr std::size_t kExtraCount = 8;

void paramLine(std::string& head, const char* name, double v) {
    head += "# param_initial ";
    head += name;
    head += '=';
    head += rwp::recording::formatCsvNumber(v);
    head += '\n';
}

void metaLine(std::string& head, const std::string& key, const std::string& value) {
    std::string clean = value;
    for (char& c : clean) {
        if (c == '\n' || c == '\r') {
            c = ' ';
        }
    }
    head += "# " + key + "=" + clean + "\n";
}

/// The recording format of device/recording/csv_writer (docs/device.md "CSV recordings"): the standard
/// columns hold what the controller saw (the estimate, like a bench recording), the extra
/// columns the simulated truth.
void writeCsv(const std::string& path, const rwp::sim::Scenario& sc, bool ideal,
              const rwp::sim::RunResult& r) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) {
        throw UsageError("option --csv: cannot open " + path + " for writing");
    }
    const rwp::control::FilterConfig<double> cfg = rwp::sim::buildFilterConfig(sc);
    std::string buf;
    buf += rwp::recording::kCsvMagic;
    buf += '\n';
    metaLine(buf, "app", "rwpsim");
    metaLine(buf, "app_version", RWP_VERSION_STRING);
    // the identity a replay shows: the simulator stands in for the firmware
    metaLine(buf, "firmware", "rwpsim " RWP_VERSION_STRING " (simulation, core/control)");
    metaLine(buf, "firmware_version", RWP_VERSION_STRING);
    metaLine(buf, "protocol_version", std::to_string(rwp::protocol::kProtocolVersion));
    {
        char hex[16];
        std::snprintf(hex, sizeof(hex), "0x%08x", static_cast<unsigned>(rwp::protocol::kSchemaHash));
        metaLine(buf, "schema_hash", hex);
    }
    metaLine(buf, "mode", rwp::control::toString(sc.mode));
    metaLine(buf, "link_kind", "simulation");
    metaLine(buf, "link", "rwpsim run --scenario " + sc.name + (ideal ? " --ideal" : ""));
    metaLine(buf, "scenario", sc.name);
    metaLine(buf, "scenario_description", sc.description);
    metaLine(buf, "ideal", ideal ? "true" : "false");
    metaLine(buf, "gains", rwp::sim::toString(sc.gains));
    metaLine(buf, "sensors", rwp::sim::toString(sc.sensor));
    metaLine(buf, "velocity", rwp::sim::toString(sc.velocity));
    metaLine(buf, "seed", std::to_string(sc.seed));
    metaLine(buf, "supply_voltage_V", rwp::recording::formatCsvNumber(sc.plant.V_supply));
    // firmware parameter names where the firmware has the parameter ...
    paramLine(buf, "mode", static_cast<double>(static_cast<int>(sc.mode)));
    paramLine(buf, "K1", cfg.K(0));
    paramLine(buf, "K2", cfg.K(1));
    paramLine(buf, "K3", cfg.K(2));
    paramLine(buf, "k1", cfg.k1);
    paramLine(buf, "Kd1", cfg.Kd(0));
    paramLine(buf, "Kd2", cfg.Kd(1));
    paramLine(buf, "Kd3", cfg.Kd(2));
    paramLine(buf, "kd1", cfg.kd1);
    paramLine(buf, "gamma", sc.gamma);
    paramLine(buf, "c1", sc.c1);
    paramLine(buf, "c2", sc.c2);
    paramLine(buf, "alpha_max", sc.alphaMax);
    paramLine(buf, "gamma_d", sc.gammaD);
    paramLine(buf, "cbf_start_delay", sc.cbfStartS);
    paramLine(buf, "u_max", sc.uMax);
    paramLine(buf, "control_period", sc.controllerPeriodS);
    paramLine(buf, "Ts", sc.controllerPeriodS);
    paramLine(buf, "qp_max_iterations", static_cast<double>(sc.maxIterations));
    paramLine(buf, "qp_tolerance", sc.tolerance);
    paramLine(buf, "cbf_form", static_cast<double>(static_cast<int>(sc.cbfForm)));
    paramLine(buf, "cbf_p1", sc.cbfP1);
    paramLine(buf, "model_error", sc.cbfModelError);
    // ... and the scenario keys of docs/scenarios.md for everything else
    paramLine(buf, "duration_s", sc.durationS);
    paramLine(buf, "max_plant_step_s", sc.maxPlantStepS);
    paramLine(buf, "cbf.robust", sc.cbfRobust ? 1.0 : 0.0);
    paramLine(buf, "cbf.robust_k", sc.robustSigmas);
    paramLine(buf, "kalman.input_noise_density", sc.kalmanInputNoiseDensity);
    paramLine(buf, "kalman.accel_noise", sc.kalmanAccelNoise);
    paramLine(buf, "kalman.dead_zone", sc.kalmanDeadZone ? 1.0 : 0.0);
    paramLine(buf, "initial_state.alpha", sc.x0(0));
    paramLine(buf, "initial_state.alpha_dot", sc.x0(1));
    paramLine(buf, "initial_state.theta", sc.x0(2));
    paramLine(buf, "initial_state.theta_dot", sc.x0(3));
    paramLine(buf, "sensors.pendulum_counts_per_rev", sc.pendulumCountsPerRev);
    paramLine(buf, "sensors.wheel_counts_per_rev", sc.wheelCountsPerRev);
    paramLine(buf, "sensors.noise_hold_s", sc.noiseHoldS);
    paramLine(buf, "actuator.dead_zone", sc.deadZone);
    for (const char* n : rwp::model::kPlantParamNames) {
        auto plant = sc.plant;
        auto model = sc.modelPlant;
        const double* pv = rwp::model::paramByName(plant, n);
        const double* mv = rwp::model::paramByName(model, n);
        if (pv != nullptr && mv != nullptr) {
            paramLine(buf, ("plant." + std::string(n)).c_str(), *pv);
            paramLine(buf, ("model." + std::string(n)).c_str(), *mv);
        }
    }
    for (std::size_t i = 0; i < sc.pulses.size(); ++i) {
        const std::string k = "reference.pulse" + std::to_string(i + 1);
        paramLine(buf, (k + ".start_s").c_str(), sc.pulses[i].startS);
        paramLine(buf, (k + ".width_s").c_str(), sc.pulses[i].widthS);
        paramLine(buf, (k + ".amplitude").c_str(), sc.pulses[i].amplitudeRad);
    }
    buf += rwp::recording::kCsvHeader;
    buf += ',';
    buf += kExtraColumns;
    buf += '\n';
    bool ok = true;
    auto flush = [&]() {
        ok = ok && std::fwrite(buf.data(), 1, buf.size(), f) == buf.size();
        buf.clear();
    };
    std::uint32_t tick = 0;
    for (const rwp::sim::Sample& x : r.log) {
        rwp::recording::Sample d;
        d.t_s = x.t;
        d.tick = tick++;
        d.alpha = static_cast<float>(x.alphaHat);
        d.alphaDot = static_cast<float>(x.alphaDotHat);
        d.theta = static_cast<float>(x.theta);
        d.thetaDot = static_cast<float>(x.thetaDotHat);
        d.alphaRef = static_cast<float>(x.alphaRef);
        d.u = static_cast<float>(x.u);
        d.uNom = static_cast<float>(x.uNom);
        d.barrier = static_cast<float>(x.barrierHat);
        d.mode = static_cast<rwp::protocol::ControlMode>(static_cast<std::uint8_t>(x.mode));
        d.cbfActive = x.active;
        d.qpIterations = static_cast<std::uint8_t>(std::clamp(x.iterations, 0, 255));
        d.qpStatus = static_cast<rwp::protocol::QpStatus>(static_cast<std::uint8_t>(x.status));
        const double extra[kExtraCount] = {x.alpha,   x.alphaDot,   x.theta,
                                           x.thetaDot, x.barrier,   x.uApplied,
                                           x.cbfOn ? 1.0 : 0.0, x.fallback ? 1.0 : 0.0};
        rwp::recording::appendCsvRow(buf, d, sc.plant.V_supply, extra, kExtraCount);
        if (buf.size() > (1u << 16)) {
            flush();
        }
    }
    flush();
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) {
        throw std::runtime_error("--csv: write error on " + path + ": " + std::strerror(errno));
    }
}

} // namespace

int cmdRun(const Args& args) {
    ScenarioOptions so;
    std::string csv;
    std::string plotPath;
    std::string title;
    bool json = false;
    bool haveWindow = false;
    double windowFrom = 0.0;
    double windowTo = 0.0;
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
        } else if (o == "--plot-window") {
            const std::string v = optionValue(args, i);
            const auto colon = v.find(':');
            if (colon == std::string::npos) {
                throw UsageError("option --plot-window: expected T0:T1, got '" + v + "'");
            }
            windowFrom = parseNumber(o, v.substr(0, colon));
            windowTo = parseNumber(o, v.substr(colon + 1));
            if (!(windowTo > windowFrom)) {
                throw UsageError("option --plot-window: T1 must be larger than T0");
            }
            haveWindow = true;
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
        writeCsv(csv, s, so.ideal, r);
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
        if (haveWindow) {
            rwp::sim::RunResult part;
            part.metrics = r.metrics;
            for (const auto& smp : r.log) {
                if (smp.t >= windowFrom && smp.t <= windowTo) {
                    part.log.push_back(smp);
                }
            }
            if (part.log.empty()) {
                throw UsageError("option --plot-window: no samples in the window");
            }
            plotRun(s, part, plotPath, t);
        } else {
            plotRun(s, r, plotPath, t);
        }
    }
    return 0;
}

} // namespace rwpsim
