/// rwpsim: the command-line side of RWP Bench (design, simulation, sweeps, Monte Carlo).

#include "app/rwpsim/cli.hpp"
#include "app/rwpsim/commands.hpp"
#include "core/design/design.hpp"

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

namespace {

struct Command {
    const char* name;
    int (*run)(const rwpsim::Args&);
    const char* summary;
};

// Sub-command table: add an entry per cmd_*.cpp.
const Command kCommands[] = {
    {"design", rwpsim::cmdDesign, "print A, B, K, G, H, K_d of the paper's design (--json)"},
    {"run", rwpsim::cmdRun, "simulate one scenario: metrics, --csv log, --plot figure, --json"},
    {"sweep", rwpsim::cmdSweep, "one scenario parameter over a range (e.g. gamma): safety table"},
    {"montecarlo", rwpsim::cmdMontecarlo, "N randomized runs on all cores: fraction safe, worst margin"},
    {"metrics", rwpsim::cmdMetrics, "per-pulse metrics of a recording (bench or rwpsim run --csv)"},
};

void printUsage(std::FILE* out) {
    std::fprintf(out, "usage: rwpsim <command> [options]\n\ncommands:\n");
    for (const Command& c : kCommands) {
        std::fprintf(out, "  %-12s %s\n", c.name, c.summary);
    }
    std::fprintf(out, "\nrwpsim <command> --help shows the options of one command.\n");
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
        printUsage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    if (std::strcmp(argv[1], "--version") == 0) {
        std::printf("rwpsim %s\n", RWP_VERSION_STRING);
        return 0;
    }
    const rwpsim::Args args(argv + 2, argv + argc);
    for (const Command& c : kCommands) {
        if (std::strcmp(argv[1], c.name) != 0) {
            continue;
        }
        try {
            return c.run(args);
        } catch (const rwpsim::UsageError& e) {
            std::fprintf(stderr, "rwpsim %s: %s\n", c.name, e.what());
            return 2;
        } catch (const rwp::design::DesignError& e) {
            std::fprintf(stderr, "rwpsim %s: design failed: %s\n", c.name, e.what());
            return 1;
        } catch (const std::exception& e) {
            std::fprintf(stderr, "rwpsim %s: error: %s\n", c.name, e.what());
            return 1;
        }
    }
    std::fprintf(stderr, "rwpsim: unknown command '%s'\n\n", argv[1]);
    printUsage(stderr);
    return 2;
}
