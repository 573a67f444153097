/// rwp-fw-sil: the firmware application on Linux (software in the loop). Serial port = a PTY,
/// pendulum = the core/sim virtual plant. Prints `serial: /dev/pts/N` as its first stdout line,
/// then runs the control loop paced to real time until killed (SIGTERM/SIGINT: clean exit 0).
///
/// Options: --ideal, --seed N, --alpha0 RAD, --no-hold, --speed F, --protocol-version V,
///          --exit-after S (virtual seconds), --storage FILE (parameter store; none without),
///          --save-param NAME=VALUE (repeatable, with --storage: before booting, the store gets
///          the record SAVE_PARAMS would write for the defaults with these values, so the
///          board boots on them, like a board saved from the GUI), --quiet

#include "firmware/app/firmware_app.hpp"
#include "firmware/app/param_store.hpp"
#include "firmware/rig/virtual_rig.hpp"
#include "firmware/sil/pty_hal.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int /*sig*/) { g_stop = 1; }

void usage() {
    std::fprintf(stderr, "usage: rwp-fw-sil [--ideal] [--seed N] [--alpha0 RAD] [--no-hold] "
                         "[--speed F] [--protocol-version V] [--exit-after S] [--storage FILE] "
                         "[--save-param NAME=VALUE]... [--quiet]\n");
}

} // namespace

int main(int argc, char** argv) {
    using namespace rwp::fw;
    RigOptions options;
    bool quiet = false;
    const char* storage = nullptr;
    rwp::protocol::ParamSet saved;
    bool save = false;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--save-param") == 0 && i + 1 < argc) {
            const std::string kv = argv[++i];
            const std::size_t eq = kv.find('=');
            const rwp::protocol::ParamInfo* info =
                eq == std::string::npos ? nullptr
                                        : rwp::protocol::findParamByName(kv.substr(0, eq).c_str());
            char* end = nullptr;
            const float v = info == nullptr ? 0.0f : std::strtof(kv.c_str() + eq + 1, &end);
            if (info == nullptr || end == kv.c_str() + eq + 1 || *end != '\0' ||
                rwp::protocol::validateParamWrite(static_cast<std::uint16_t>(info->id), v,
                                                  rwp::protocol::SupervisorState::Disarmed) !=
                    rwp::protocol::ParamStatus::Ok ||
                saved.set(info->id, v) != rwp::protocol::ParamStatus::Ok) {
                std::fprintf(stderr, "rwp-fw-sil: bad --save-param %s\n", kv.c_str());
                return 2;
            }
            save = true;
            continue;
        }
        if (std::strcmp(argv[i], "--quiet") == 0) {
            quiet = true;
            continue;
        }
        if (std::strcmp(argv[i], "--storage") == 0 && i + 1 < argc) {
            storage = argv[++i];
            continue;
        }
        if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) {
            usage();
            return 0;
        }
        const int used = applyRigOption(options, argv[i], i + 1 < argc ? argv[i + 1] : nullptr);
        if (used == 0) {
            std::fprintf(stderr, "rwp-fw-sil: bad option %s\n", argv[i]);
            usage();
            return 2;
        }
        i += used - 1;
    }

    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGTERM, &sa, nullptr);
    ::sigaction(SIGINT, &sa, nullptr);
    ::sigaction(SIGHUP, &sa, nullptr);
    std::signal(SIGPIPE, SIG_IGN);

    static sil::PtyHal hal(options);
    if (!hal.open()) {
        std::fprintf(stderr, "rwp-fw-sil: cannot create a PTY: %s\n", std::strerror(errno));
        return 2;
    }
    if (storage != nullptr && !hal.openStorage(storage)) {
        std::fprintf(stderr, "rwp-fw-sil: cannot open the storage file %s: %s\n", storage,
                     std::strerror(errno));
        return 2;
    }
    if (save) {
        std::uint8_t record[kParamRecordSize];
        encodeParamRecord(saved, record);
        if (storage == nullptr || !hal.storageWrite(0, record, sizeof record)) {
            std::fprintf(stderr, "rwp-fw-sil: --save-param needs a writable --storage FILE\n");
            return 2;
        }
    }
    FirmwareConfig fw;
    fw.name = "rwp-fw-sil";
    fw.target = rwp::protocol::FirmwareTarget::HostSil;
    fw.protocolVersion = options.protocolVersion;
    hal.configure(fw);
    static FirmwareApp app(hal, fw);
    app.begin();

    std::printf("serial: %s\n", hal.slavePath().c_str());
    std::fflush(stdout);
    if (!quiet) {
        std::fprintf(stderr, "rwp-fw-sil: %s plant, seed %llu, alpha0 %.4f rad, speed %.2f\n",
                     options.ideal ? "ideal" : "realistic",
                     static_cast<unsigned long long>(options.seed), options.alpha0, options.speed);
    }

    // Real-time pacing on CLOCK_MONOTONIC: tick k runs at start + k * period / speed.
    std::uint64_t deadlineNs = sil::monotonicNs();
    double virtualS = 0.0;
    std::uint64_t lateTicks = 0;
    while (g_stop == 0) {
        // tick, then the plant runs the period with the command held (ZOH), in virtual time
        const std::uint32_t periodUs = hal.step(app);
        hal.flushTx();
        virtualS += static_cast<double>(periodUs) * 1e-6;
        if (options.exitAfterS > 0.0 && virtualS >= options.exitAfterS) {
            break;
        }
        if (hal.sinceWatchdogKickUs() > 5000000U) { // emulated watchdog, see docs/firmware.md
            std::fprintf(stderr, "rwp-fw-sil: watchdog not kicked for 5 s, stopping\n");
            return 4;
        }

        deadlineNs += static_cast<std::uint64_t>(static_cast<double>(periodUs) * 1000.0 /
                                                 options.speed);
        const std::uint64_t now = sil::monotonicNs();
        if (now > deadlineNs + 50000000ULL) { // > 50 ms behind (host stalled): resynchronize
            deadlineNs = now;
            ++lateTicks;
        }
        // Serve the host until the next deadline: wake on input, else sleep.
        for (;;) {
            app.poll();
            hal.flushTx();
            const std::uint64_t t = sil::monotonicNs();
            if (t >= deadlineNs || g_stop != 0) {
                break;
            }
            const std::uint64_t waitNs = deadlineNs - t;
            timespec timeout{static_cast<time_t>(waitNs / 1000000000ULL),
                             static_cast<long>(waitNs % 1000000000ULL)};
            if (hal.clientPresent()) {
                pollfd pfd{hal.masterFd(), POLLIN, 0};
                const int r = ::ppoll(&pfd, 1, &timeout, nullptr);
                if (r > 0 && (pfd.revents & POLLHUP) != 0) {
                    // client went away: sleep instead of spinning on POLLHUP
                    ::nanosleep(&timeout, nullptr);
                }
            } else {
                ::nanosleep(&timeout, nullptr);
            }
        }
    }
    if (!quiet) {
        std::fprintf(stderr,
                     "rwp-fw-sil: stopped after %.3f s virtual, %u ticks, %u frames sent, "
                     "%u dropped, max loop %u us, %llu stalls\n",
                     virtualS, app.tickCount(), app.framesSent(), app.txDropped(),
                     app.loopTimeMaxUs(), static_cast<unsigned long long>(lateTicks));
    }
    return 0;
}
