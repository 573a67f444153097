/// rwp-fw-qemu: runs the firmware image on an emulated Cortex-M4 (QEMU mps2-an386) with UART0
/// on a host PTY, and prints `serial: /dev/pts/N` as the first line on stdout, so a client can
/// connect to it exactly as to a Teensy on /dev/ttyACM0. Stays in the foreground; SIGTERM /
/// SIGINT / SIGHUP stop QEMU, and QEMU also dies with this process (PR_SET_PDEATHSIG).
///
/// Usage: rwp-fw-qemu [--elf PATH] [--qemu PATH] [--icount] [firmware options...]
///
/// Clock: by default QEMU's virtual clock follows the host clock, so the 1 kHz SysTick and the
/// link timeouts run in real time, as the desktop app expects. --icount adds
/// `-icount shift=0` (1 instruction = 1 ns of virtual time, deterministic): measured here, the
/// image with its soft-double virtual plant and byte-wise UART then reaches only ~0.6x real
/// time, so link timeouts would stretch accordingly; the benchmark image uses icount, the
/// interactive image does not.
/// Firmware options (--ideal, --seed N, --alpha0 RAD, --protocol-version V, --exit-after S)
/// are passed to the image as its semihosting command line (-append).
/// Everything QEMU prints after the PTY line (semihosting console) goes to stderr.

#include "core/platform/platform.hpp"

#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#ifndef RWP_FW_QEMU_ELF
#define RWP_FW_QEMU_ELF "rwp-fw-qemu.elf"
#endif

namespace {

volatile std::sig_atomic_t g_stop = 0;
pid_t g_child = -1;

void onSignal(int /*sig*/) {
    g_stop = 1;
    if (g_child > 0) {
        ::kill(g_child, SIGTERM);
    }
}

/// The firmware image: next to this executable (build tree) or in ../lib/rwp-bench (installed,
/// or a package unpacked anywhere). The first that is readable; else the first candidate, for
/// the error message.
std::string defaultElf() {
    const std::vector<std::string> dirs = rwp::platform::libexecCandidates();
    for (const std::string& d : dirs) {
        const std::string p = d + "/" + RWP_FW_QEMU_ELF;
        if (rwp::platform::isReadableFile(p)) {
            return p;
        }
    }
    return dirs.empty() ? std::string(RWP_FW_QEMU_ELF) : dirs.front() + "/" + RWP_FW_QEMU_ELF;
}

void usage() {
    std::fprintf(stderr,
                 "usage: rwp-fw-qemu [--elf PATH] [--qemu PATH] [--icount]\n"
                 "                   [--ideal] [--seed N] [--alpha0 RAD] [--protocol-version V]\n"
                 "                   [--exit-after S]\n");
}

} // namespace

int main(int argc, char** argv) {
    std::string elf = defaultElf();
    std::string qemu = "qemu-system-arm";
    bool icount = false;
    std::string append;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--elf" && i + 1 < argc) {
            elf = argv[++i];
        } else if (a == "--qemu" && i + 1 < argc) {
            qemu = argv[++i];
        } else if (a == "--icount") {
            icount = true;
        } else if (a == "--no-icount") {
            icount = false;
        } else if (a == "-h" || a == "--help") {
            usage();
            return 0;
        } else {
            if (!append.empty()) {
                append += ' ';
            }
            append += a;
        }
    }
    if (::access(elf.c_str(), R_OK) != 0) {
        std::fprintf(stderr, "rwp-fw-qemu: cannot read firmware image %s\n", elf.c_str());
        return 2;
    }

    std::vector<std::string> args = {qemu, "-M", "mps2-an386", "-nographic", "-monitor", "none",
                                     "-serial", "pty", "-semihosting-config",
                                     "enable=on,target=native", "-kernel", elf};
    if (icount) {
        // One instruction = 1 ns of virtual time (deterministic, slower than real time here).
        args.insert(args.end(), {"-icount", "shift=0"});
    }
    if (!append.empty()) {
        args.insert(args.end(), {"-append", append});
    }

    int pipeFd[2];
    if (::pipe(pipeFd) != 0) {
        std::perror("rwp-fw-qemu: pipe");
        return 2;
    }
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGTERM, &sa, nullptr);
    ::sigaction(SIGINT, &sa, nullptr);
    ::sigaction(SIGHUP, &sa, nullptr);
    std::signal(SIGPIPE, SIG_IGN);

    const pid_t parent = ::getpid();
    g_child = ::fork();
    if (g_child < 0) {
        std::perror("rwp-fw-qemu: fork");
        return 2;
    }
    if (g_child == 0) {
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (::getppid() != parent) {
            ::_exit(1); // parent already gone
        }
        ::dup2(pipeFd[1], STDOUT_FILENO);
        ::dup2(pipeFd[1], STDERR_FILENO);
        ::close(pipeFd[0]);
        ::close(pipeFd[1]);
        std::vector<char*> cargv;
        cargv.reserve(args.size() + 1);
        for (auto& s : args) {
            cargv.push_back(s.data());
        }
        cargv.push_back(nullptr);
        ::execvp(cargv[0], cargv.data());
        std::fprintf(stderr, "rwp-fw-qemu: cannot start %s: %s\n", cargv[0], std::strerror(errno));
        ::_exit(127);
    }
    ::close(pipeFd[1]);

    // Read QEMU's output line by line: the PTY line goes to stdout first, the rest to stderr.
    bool announced = false;
    std::string line;
    char buf[512];
    for (;;) {
        const ssize_t n = ::read(pipeFd[0], buf, sizeof buf);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            break;
        }
        for (ssize_t i = 0; i < n; ++i) {
            line.push_back(buf[i]);
            if (buf[i] != '\n') {
                continue;
            }
            const auto pos = line.find("/dev/pts/");
            if (!announced && line.find("char device redirected to") != std::string::npos &&
                pos != std::string::npos) {
                const auto end = line.find_first_of(" \n", pos);
                std::printf("serial: %s\n", line.substr(pos, end - pos).c_str());
                std::fflush(stdout);
                announced = true;
            } else {
                std::fputs(line.c_str(), stderr);
            }
            line.clear();
        }
    }
    if (!line.empty()) {
        std::fputs(line.c_str(), stderr);
    }
    int status = 0;
    while (::waitpid(g_child, &status, 0) < 0 && errno == EINTR) {
    }
    if (!announced) {
        std::fprintf(stderr, "rwp-fw-qemu: QEMU did not report a PTY\n");
        return 2;
    }
    if (g_stop != 0) {
        return 0;
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}
