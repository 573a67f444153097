/// rwpsim montecarlo: N seeded runs with randomized initial state, sensor noise and plant
/// parameter error; fraction of safe runs and the worst margin.

#include "app/rwpsim/cli.hpp"
#include "app/rwpsim/commands.hpp"
#include "app/rwpsim/sim_common.hpp"

#include "core/sim/plant.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <iostream>
#include <mutex>

namespace rwpsim {
namespace {

const char* const kHelp =
    R"(usage: rwpsim montecarlo --scenario NAME|FILE [options]

Runs the scenario N times. Run i draws, from its own seed (derived from --seed and i):
  - the initial state: alpha0 ~ U(-A, A), alpha_dot0 ~ U(-D, D), theta_dot0 ~ U(-W, W);
  - every plant parameter except g and V_supply scaled by U(1 - e, 1 + e) (the simulated plant
    only: the controller keeps its nominal model and gains);
  - the sensor noise stream.
Reports the fraction of runs with no sample |alpha| > alpha_max after cbf.start_s, and the worst
margin alpha_max - max |alpha|. The result does not depend on --threads.

options:
  --runs N            number of runs (default 1000)
  --threads N         worker threads (default: all cores)
  --param-error e     relative plant parameter error, 0 <= e < 1 (default 0.1)
  --alpha0 A          initial angle range [rad] (default: |alpha0| of the scenario)
  --alpha-dot0 D      initial pendulum rate range [rad/s] (default 0.1)
  --theta-dot0 W      initial wheel rate range [rad/s] (default 5)
  --json              print one JSON object with the summary
  --quiet             no progress on stderr
)";

struct RunSummary {
    rwp::sim::Metrics metrics;
    std::uint64_t seed = 0;
    double alpha0 = 0.0;
};

} // namespace

int cmdMontecarlo(const Args& args) {
    ScenarioOptions so;
    long long runs = 1000;
    unsigned threads = 0;
    double paramError = 0.1;
    double alpha0Range = -1.0;
    double alphaDot0Range = 0.1;
    double thetaDot0Range = 5.0;
    bool json = false;
    bool quiet = false;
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
        auto nonNegative = [&](const std::string& opt) {
            const double v = parseNumber(opt, optionValue(args, i));
            if (v < 0.0) {
                throw UsageError("option " + opt + ": must be >= 0");
            }
            return v;
        };
        if (o == "--runs") {
            runs = parseInteger(o, optionValue(args, i));
            if (runs < 1 || runs > 100000000) {
                throw UsageError("option --runs: must be in 1..100000000");
            }
        } else if (o == "--threads") {
            threads = static_cast<unsigned>(parseInteger(o, optionValue(args, i)));
        } else if (o == "--param-error") {
            paramError = nonNegative(o);
            if (!(paramError < 1.0)) {
                throw UsageError("option --param-error: must be in [0, 1)");
            }
        } else if (o == "--alpha0") {
            alpha0Range = nonNegative(o);
        } else if (o == "--alpha-dot0") {
            alphaDot0Range = nonNegative(o);
        } else if (o == "--theta-dot0") {
            thetaDot0Range = nonNegative(o);
        } else if (o == "--json") {
            json = true;
        } else if (o == "--quiet") {
            quiet = true;
        } else {
            throw UsageError("unknown option '" + o + "' (see rwpsim montecarlo --help)");
        }
    }
    const rwp::sim::Scenario base = so.load();
    if (alpha0Range < 0.0) {
        alpha0Range = std::fabs(base.x0(0));
    }
    // The controller's design depends only on the nominal model: build it once.
    const rwp::runtime::RuntimeConfig cfg = rwp::sim::buildRuntimeConfig(base);

    const auto n = static_cast<std::size_t>(runs);
    std::vector<RunSummary> results(n);
    rwp::sim::RunOptions ro;
    ro.keepLog = false;
    // Pooled u-step statistics while the filter acts: a histogram of 0.0005-duty bins merged
    // under a lock (exact mean, max and count > 0.5; the 99th percentile to one bin).
    constexpr double kBin = 0.0005;
    constexpr std::size_t kBins = 4402; // steps up to 2 u_max + a margin; the last bin catches the rest
    std::vector<long long> hist(kBins, 0);
    double duSum = 0.0;
    long long duCount = 0;
    double duMax = 0.0;
    long long duOver = 0;
    double duP99WorstRun = 0.0;
    std::mutex histMutex;
    const auto t0 = std::chrono::steady_clock::now();
    parallelFor(
        n, threads,
        [&](std::size_t i) {
            std::uint64_t st = base.seed ^ (0xA0761D6478BD642FULL * (static_cast<std::uint64_t>(i) + 1U));
            const std::uint64_t runSeed = rwp::sim::splitMix64(st);
            rwp::sim::Rng rng(runSeed);
            rwp::sim::Scenario s = base;
            s.x0(0) = rng.uniform(-alpha0Range, alpha0Range);
            s.x0(1) = rng.uniform(-alphaDot0Range, alphaDot0Range);
            s.x0(3) = rng.uniform(-thetaDot0Range, thetaDot0Range);
            for (const char* name : rwp::model::kPlantParamNames) {
                const std::string k = name;
                if (k == "g" || k == "V_supply") {
                    continue;
                }
                const double scale = rng.uniform(1.0 - paramError, 1.0 + paramError);
                if (double* p = rwp::model::paramByName(s.plant, name)) {
                    *p *= scale;
                }
            }
            s.seed = rng.next();
            rwp::sim::RunOptions roi = ro;
            roi.keepDuSteps = true;
            rwp::sim::Metrics mi = rwp::sim::simulate(s, cfg, roi).metrics;
            std::vector<long long> local(kBins, 0);
            double sum = 0.0;
            for (const double d : mi.duActiveSteps) {
                auto b = static_cast<std::size_t>(d / kBin);
                local[b < kBins ? b : kBins - 1] += 1;
                sum += d;
            }
            {
                const std::lock_guard<std::mutex> lock(histMutex);
                for (std::size_t b = 0; b < kBins; ++b) {
                    hist[b] += local[b];
                }
                duSum += sum;
                duCount += static_cast<long long>(mi.duActiveSteps.size());
                duMax = mi.duActiveMax > duMax ? mi.duActiveMax : duMax;
                duOver += mi.duActiveOver;
                duP99WorstRun = mi.duActiveP99 > duP99WorstRun ? mi.duActiveP99 : duP99WorstRun;
            }
            mi.duActiveSteps.clear();
            mi.duActiveSteps.shrink_to_fit();
            results[i].metrics = std::move(mi);
            results[i].seed = runSeed;
            results[i].alpha0 = s.x0(0);
        },
        quiet ? "" : "montecarlo");
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    std::size_t safe = 0;
    std::size_t worst = 0;
    long long fallbacks = 0;
    std::vector<double> maxAlpha(n);
    std::vector<double> meanDu(n);
    for (std::size_t i = 0; i < n; ++i) {
        const rwp::sim::Metrics& m = results[i].metrics;
        safe += m.safe() ? 1U : 0U;
        fallbacks += m.fallbacks;
        maxAlpha[i] = m.maxAbsAlpha;
        meanDu[i] = m.meanAbsDu;
        if (m.margin() < results[worst].metrics.margin()) {
            worst = i;
        }
    }
    std::sort(maxAlpha.begin(), maxAlpha.end());
    std::sort(meanDu.begin(), meanDu.end());
    auto quantileOf = [&](const std::vector<double>& v, double q) {
        const auto idx = static_cast<std::size_t>(q * static_cast<double>(n - 1) + 0.5);
        return v[std::min(idx, n - 1)];
    };
    auto quantile = [&](double q) { return quantileOf(maxAlpha, q); };
    const double safeFraction = static_cast<double>(safe) / static_cast<double>(n);
    const rwp::sim::Metrics& wm = results[worst].metrics;
    // pooled 99th percentile (nearest rank), as the upper edge of its bin
    double duP99 = 0.0;
    if (duCount > 0) {
        auto rank = static_cast<long long>(std::ceil(0.99 * static_cast<double>(duCount)));
        long long acc = 0;
        for (std::size_t b = 0; b < kBins; ++b) {
            acc += hist[b];
            if (acc >= rank) {
                duP99 = std::min(static_cast<double>(b + 1) * kBin, duMax);
                break;
            }
        }
    }
    const double duMean = duCount > 0 ? duSum / static_cast<double>(duCount) : 0.0;

    if (json) {
        JsonWriter w;
        w.beginObject();
        w.key("scenario").value(base.name);
        w.key("runs").value(static_cast<long long>(n));
        w.key("seed").value(static_cast<long long>(base.seed));
        w.key("param_error").value(paramError);
        w.key("safe_runs").value(static_cast<long long>(safe));
        w.key("safe_fraction").value(safeFraction);
        w.key("worst_margin").value(wm.margin());
        w.key("worst_run").value(static_cast<long long>(worst));
        w.key("worst_max_abs_alpha").value(wm.maxAbsAlpha);
        w.key("max_abs_alpha_p50").value(quantile(0.5));
        w.key("max_abs_alpha_p95").value(quantile(0.95));
        w.key("max_abs_alpha_max").value(maxAlpha.back());
        w.key("mean_abs_du_p50").value(quantileOf(meanDu, 0.5));
        w.key("mean_abs_du_p95").value(quantileOf(meanDu, 0.95));
        w.key("du_active_steps").value(duCount);
        w.key("du_active_mean").value(duMean);
        w.key("du_active_p99").value(duP99);
        w.key("du_active_p99_worst_run").value(duP99WorstRun);
        w.key("du_active_max").value(duMax);
        w.key("du_active_over_0p5").value(duOver);
        w.key("fallbacks").value(fallbacks);
        w.key("wall_s").value(wall);
        w.endObject();
        std::cout << w.str() << "\n";
    } else {
        std::printf("montecarlo on %s (%s): %zu runs, plant error +-%g%%, alpha0 in +-%g rad, "
                    "%.2f s wall\n",
                    base.name.c_str(), rwp::control::toString(base.mode), n, paramError * 100.0,
                    alpha0Range, wall);
        std::printf("  safe runs            %zu / %zu (%.1f %%)\n", safe, n, safeFraction * 100.0);
        std::printf("  worst margin         %.6g rad (run %zu: max |alpha| %.6g, alpha0 %.4g)\n",
                    wm.margin(), worst, wm.maxAbsAlpha, results[worst].alpha0);
        std::printf("  max |alpha| p50/p95  %.6g / %.6g rad\n", quantile(0.5), quantile(0.95));
        std::printf("  mean |du| p50/p95    %.6g / %.6g duty\n", quantileOf(meanDu, 0.5),
                    quantileOf(meanDu, 0.95));
        std::printf("  u steps while the filter acts: %lld, mean %.4g, p99 %.4g (worst run %.4g), "
                    "max %.4g, > 0.5: %lld\n",
                    duCount, duMean, duP99, duP99WorstRun, duMax, duOver);
        std::printf("  QP fallbacks         %lld\n", fallbacks);
    }
    return 0;
}

} // namespace rwpsim
