// param_poke: a second client that does not follow the one-client-per-port policy (a terminal
// program, a script): it opens the port without its lock, write-only (so it takes none of the
// first client's bytes), and sends PARAM_SET frames, then exits. The test of issue 24 uses it to
// change parameters under a recording; the recording must show each change with its time.
//
//   param_poke PORT NAME=VALUE [--pause-ms N] [NAME=VALUE ...]
#include "core/protocol/protocol.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include <fcntl.h>
#include <unistd.h>

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: param_poke PORT NAME=VALUE [--pause-ms N] [NAME=VALUE ...]\n");
        return 2;
    }
    const int fd = ::open(argv[1], O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
        std::perror(argv[1]);
        return 3;
    }
    std::uint16_t seq = 40000;
    std::uint16_t token = 0xB000;
    for (int i = 2; i < argc; ++i) {
        if (std::strcmp(argv[i], "--pause-ms") == 0 && i + 1 < argc) {
            std::this_thread::sleep_for(std::chrono::milliseconds(std::atoi(argv[++i])));
            continue;
        }
        const std::string a = argv[i];
        const std::size_t eq = a.find('=');
        const rwp::protocol::ParamInfo* info =
            eq == std::string::npos ? nullptr : rwp::protocol::findParamByName(a.substr(0, eq).c_str());
        if (info == nullptr) {
            std::fprintf(stderr, "param_poke: expected NAME=VALUE with a known name, got '%s'\n", argv[i]);
            return 2;
        }
        rwp::protocol::ParamSetMsg m;
        m.id = static_cast<std::uint16_t>(info->id);
        m.token = token++;
        m.value = std::strtof(a.c_str() + eq + 1, nullptr);
        std::uint8_t frame[rwp::protocol::kMaxWireFrame];
        const std::size_t n = rwp::protocol::encodeMessage(m, seq++, frame, sizeof frame);
        if (n == 0 || ::write(fd, frame, n) != static_cast<ssize_t>(n)) {
            std::fprintf(stderr, "param_poke: cannot send %s\n", argv[i]);
            return 3;
        }
        std::printf("sent %s\n", argv[i]);
        std::fflush(stdout);
    }
    ::close(fd);
    return 0;
}
