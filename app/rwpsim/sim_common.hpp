#pragma once
/// Shared pieces of the simulation sub-commands (run, sweep, montecarlo): scenario lookup and
/// the common options, metrics output, a parallel-for over runs, and progress on stderr.

#include "core/sim/simulator.hpp"

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace rwpsim {

class JsonWriter;

/// Where NAME scenarios are looked up: $RWP_SCENARIO_DIR (colon-separated), then the data
/// folder's scenarios/ (rwp::platform::findData: <exe>/../share/rwp-bench/scenarios, installed,
/// in the build tree or unpacked anywhere; never the source tree or the working directory).
[[nodiscard]] std::vector<std::string> scenarioSearchDirs();

/// The options every simulation command shares.
struct ScenarioOptions {
    std::string scenario;                                   ///< --scenario NAME|FILE
    bool ideal = false;                                     ///< --ideal
    std::vector<std::pair<std::string, std::string>> sets;  ///< --set key=value (in order)
    bool haveSeed = false;                                  ///< --seed N
    unsigned long long seed = 0;

    /// Consume args[i] (and its value) if it is one of the shared options. @return true if used.
    bool parse(const std::vector<std::string>& args, std::size_t& i);
    /// Load the scenario, apply --ideal, then --set in order, then --seed; validate.
    /// Throws UsageError naming the option or key.
    [[nodiscard]] rwp::sim::Scenario load() const;
};

/// Help text of the shared options.
extern const char* const kScenarioOptionsHelp;

/// Value of an option that needs one, or UsageError("option X needs a value").
[[nodiscard]] const std::string& optionValue(const std::vector<std::string>& args, std::size_t& i);

/// Write the metrics as members of the current JSON object.
void writeMetrics(JsonWriter& w, const rwp::sim::Metrics& m);

/// Human-readable metrics block.
[[nodiscard]] std::string formatMetrics(const rwp::sim::Metrics& m);

/// Run body(i) for i in [0, n) on `threads` threads (0 = all cores); progress on stderr when
/// label is non-empty. Exceptions in body are rethrown (the first one) after all threads join.
void parallelFor(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& body,
                 const std::string& label);

/// Number of threads to use for --threads 0.
[[nodiscard]] unsigned defaultThreads();

/// Format a double with up to `digits` significant digits, locale-independent.
[[nodiscard]] std::string fmt(double v, int digits = 6);

} // namespace rwpsim
