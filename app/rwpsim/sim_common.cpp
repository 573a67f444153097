#include "app/rwpsim/sim_common.hpp"

#include "app/rwpsim/cli.hpp"
#include "core/design/design.hpp"
#include "core/platform/platform.hpp"
#include "core/json/json.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>

namespace rwpsim {

const char* const kScenarioOptionsHelp =
    R"(scenario options:
  --scenario NAME|FILE  a shipped scenario's name (share/rwp-bench/scenarios) or a JSON file (required)
  --ideal               exact full-state measurement, no dead zone (saturation stays)
  --set key=value       override one scenario key, e.g. cbf.gamma=30, plant.m_p=0.12,
                        mode=lqr+dcbf, controller_period_s=0.02 (repeatable; see docs/scenarios.md)
  --seed N              random seed of the sensor noise (default: the scenario's)
Order: the file, then --ideal, then each --set in order, then --seed.
)";

std::vector<std::string> scenarioSearchDirs() {
    std::vector<std::string> dirs;
    if (const char* env = std::getenv("RWP_SCENARIO_DIR")) {
        std::stringstream ss(env);
        std::string d;
        while (std::getline(ss, d, ':')) {
            if (!d.empty()) {
                dirs.push_back(d);
            }
        }
    }
    const std::string data = rwp::platform::findData("scenarios");
    if (!data.empty()) {
        dirs.push_back(data);
    }
    return dirs;
}

const std::string& optionValue(const std::vector<std::string>& args, std::size_t& i) {
    if (i + 1 >= args.size()) {
        throw UsageError("option " + args[i] + " needs a value");
    }
    return args[++i];
}

bool ScenarioOptions::parse(const std::vector<std::string>& args, std::size_t& i) {
    const std::string& o = args[i];
    if (o == "--scenario") {
        scenario = optionValue(args, i);
        return true;
    }
    if (o == "--ideal") {
        ideal = true;
        return true;
    }
    if (o == "--set") {
        const std::string& kv = optionValue(args, i);
        const std::size_t eq = kv.find('=');
        if (eq == std::string::npos || eq == 0) {
            throw UsageError("option --set: expected key=value, got '" + kv + "'");
        }
        sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
        return true;
    }
    if (o == "--seed") {
        seed = static_cast<unsigned long long>(parseInteger("--seed", optionValue(args, i)));
        haveSeed = true;
        return true;
    }
    return false;
}

rwp::sim::Scenario ScenarioOptions::load() const {
    if (scenario.empty()) {
        throw UsageError("option --scenario is required (one of: " + [] {
            std::string l;
            for (const std::string& n : rwp::sim::listScenarios(scenarioSearchDirs())) {
                l += (l.empty() ? "" : ", ") + n;
            }
            return l.empty() ? std::string("none found") : l;
        }() + ")");
    }
    rwp::sim::Scenario s;
    try {
        s = rwp::sim::loadScenario(scenario, scenarioSearchDirs());
    } catch (const rwp::sim::ScenarioError& e) {
        throw UsageError(std::string("option --scenario: ") + e.what());
    } catch (const rwp::json::JsonError& e) {
        throw UsageError(std::string("option --scenario: ") + e.what());
    }
    if (ideal) {
        rwp::sim::makeIdeal(s);
    }
    for (const auto& kv : sets) {
        try {
            rwp::sim::setOption(s, kv.first, kv.second);
        } catch (const rwp::sim::ScenarioError& e) {
            throw UsageError(std::string("option --set: ") + e.what());
        }
    }
    if (haveSeed) {
        s.seed = seed;
    }
    try {
        rwp::sim::validate(s);
    } catch (const rwp::sim::ScenarioError& e) {
        throw UsageError(std::string("scenario ") + s.name + ": " + e.what());
    }
    return s;
}

void writeMetrics(JsonWriter& w, const rwp::sim::Metrics& m) {
    w.key("max_abs_alpha").value(m.maxAbsAlpha);
    w.key("safety_violations").value(m.safetyViolations);
    w.key("min_barrier").value(m.minBarrier);
    w.key("max_abs_u").value(m.maxAbsU);
    w.key("mean_abs_du").value(m.meanAbsDu);
    w.key("du_active_steps").value(m.duActiveCount);
    w.key("du_active_mean").value(m.duActiveMean);
    w.key("du_active_p99").value(m.duActiveP99);
    w.key("du_active_max").value(m.duActiveMax);
    w.key("du_active_over_0p5").value(m.duActiveOver);
    w.key("final_alpha").value(m.finalAlpha);
    w.key("qp_active_fraction").value(m.qpActiveFraction);
    w.key("max_qp_iterations").value(static_cast<long long>(m.maxQpIterations));
    w.key("steps").value(m.steps);
    w.key("samples").value(m.samples);
    w.key("fallbacks").value(m.fallbacks);
    w.key("alpha_max").value(m.alphaMax);
    w.key("cbf_start_s").value(m.cbfStartS);
    w.key("safe").value(m.safe());
    w.key("margin").value(m.margin());
}

std::string fmt(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
    return buf;
}

std::string formatMetrics(const rwp::sim::Metrics& m) {
    std::ostringstream os;
    os << "  max |alpha| (t >= " << fmt(m.cbfStartS) << " s)   " << fmt(m.maxAbsAlpha)
       << " rad   (alpha_max " << fmt(m.alphaMax) << ", margin " << fmt(m.margin()) << ")\n"
       << "  safety violations           " << m.safetyViolations << " of " << m.samples
       << " samples\n"
       << "  min barrier                 " << fmt(m.minBarrier) << "\n"
       << "  max |u|                     " << fmt(m.maxAbsU) << "\n"
       << "  mean |u_k - u_k-1|          " << fmt(m.meanAbsDu) << "\n"
       << "  u steps while the filter acts " << m.duActiveCount << ": mean " << fmt(m.duActiveMean)
       << ", p99 " << fmt(m.duActiveP99) << ", max " << fmt(m.duActiveMax) << ", > 0.5: "
       << m.duActiveOver << "\n"
       << "  final alpha                 " << fmt(m.finalAlpha) << " rad\n"
       << "  QP active fraction          " << fmt(m.qpActiveFraction) << "\n"
       << "  max QP iterations           " << m.maxQpIterations << "\n"
       << "  fallbacks                   " << m.fallbacks << "\n"
       << "  controller steps            " << m.steps << "\n";
    return os.str();
}

unsigned defaultThreads() {
    const unsigned n = std::thread::hardware_concurrency();
    return n == 0 ? 1U : n;
}

void parallelFor(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& body,
                 const std::string& label) {
    if (threads == 0) {
        threads = defaultThreads();
    }
    if (threads > n) {
        threads = n == 0 ? 1U : static_cast<unsigned>(n);
    }
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> done{0};
    std::atomic<bool> failed{false};
    std::exception_ptr firstError;
    std::mutex errorMutex;
    const bool tty = rwp::platform::isTerminal(stderr);
    const auto t0 = std::chrono::steady_clock::now();

    auto worker = [&]() {
        while (!failed.load()) {
            const std::size_t i = next.fetch_add(1);
            if (i >= n) {
                return;
            }
            try {
                body(i);
            } catch (...) {
                const std::lock_guard<std::mutex> lock(errorMutex);
                if (!firstError) {
                    firstError = std::current_exception();
                }
                failed.store(true);
            }
            done.fetch_add(1);
        }
    };
    std::vector<std::thread> pool;
    // Without progress the calling thread is one of the workers; with progress it only reports.
    const unsigned spawned = label.empty() ? threads - 1 : threads;
    for (unsigned t = 0; t < spawned; ++t) {
        pool.emplace_back(worker);
    }
    if (label.empty()) {
        worker();
    } else {
        std::size_t lastPrinted = 0;
        auto lastTime = t0;
        while (true) {
            const std::size_t d = done.load();
            const auto now = std::chrono::steady_clock::now();
            const bool finished = d >= n || failed.load();
            const bool tenPercent = n >= 10 && d / (n / 10) != lastPrinted / (n / 10);
            const bool timeUp = now - lastTime > std::chrono::milliseconds(tty ? 200 : 2000);
            if (finished || (tty ? timeUp : (tenPercent || timeUp))) {
                const double el = std::chrono::duration<double>(now - t0).count();
                std::fprintf(stderr, tty ? "\r%s: %zu/%zu runs, %.1f s" : "%s: %zu/%zu runs, %.1f s\n",
                             label.c_str(), d, n, el);
                std::fflush(stderr);
                lastPrinted = d;
                lastTime = now;
            }
            if (finished) {
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        if (tty) {
            std::fputc('\n', stderr);
        }
    }
    for (std::thread& t : pool) {
        t.join();
    }
    if (firstError) {
        std::rethrow_exception(firstError);
    }
}

} // namespace rwpsim
