#pragma once
/// rwpsim sub-commands. Each returns the process exit code (0 ok, 2 usage error, 1 failure).

#include <string>
#include <vector>

namespace rwpsim {

using Args = std::vector<std::string>;

int cmdDesign(const Args& args);
int cmdRun(const Args& args);        // cmd_run.cpp
int cmdSweep(const Args& args);      // cmd_sweep.cpp
int cmdMontecarlo(const Args& args); // cmd_montecarlo.cpp
int cmdMetrics(const Args& args);    // cmd_metrics.cpp

} // namespace rwpsim
