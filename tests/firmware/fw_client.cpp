#include "fw_client.hpp"

#include "core/protocol/version.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

namespace rwp::fwtest {

FirmwareProcess::~FirmwareProcess() { stop(); }

bool FirmwareProcess::start(const std::vector<std::string>& argv,
                            std::chrono::milliseconds timeout) {
    int out[2];
    if (::pipe(out) != 0) {
        m_error = "pipe failed";
        return false;
    }
    const pid_t parent = ::getpid();
    m_pid = ::fork();
    if (m_pid < 0) {
        m_error = "fork failed";
        return false;
    }
    if (m_pid == 0) {
        ::prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (::getppid() != parent) {
            ::_exit(1);
        }
        ::dup2(out[1], STDOUT_FILENO);
        ::close(out[0]);
        ::close(out[1]);
        std::vector<char*> args;
        std::vector<std::string> copy = argv;
        for (auto& s : copy) {
            args.push_back(s.data());
        }
        args.push_back(nullptr);
        ::execv(args[0], args.data());
        ::_exit(127);
    }
    ::close(out[1]);
    m_stdout = out[0];
    std::string line;
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
        pollfd pfd{m_stdout, POLLIN, 0};
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
        if (::poll(&pfd, 1, static_cast<int>(left.count()) + 1) <= 0) {
            continue;
        }
        char c = 0;
        const ssize_t n = ::read(m_stdout, &c, 1);
        if (n <= 0) {
            m_error = "process exited before printing its serial line";
            return false;
        }
        if (c != '\n') {
            line.push_back(c);
            continue;
        }
        const std::string prefix = "serial: ";
        if (line.compare(0, prefix.size(), prefix) == 0) {
            m_serial = line.substr(prefix.size());
            return true;
        }
        m_error = "first stdout line is not 'serial: ...': " + line;
        return false;
    }
    m_error = "timeout waiting for the serial line";
    return false;
}

int FirmwareProcess::stop() {
    if (m_pid <= 0) {
        return -1;
    }
    ::kill(m_pid, SIGTERM);
    int status = 0;
    for (int i = 0; i < 300; ++i) { // up to 3 s
        const pid_t r = ::waitpid(m_pid, &status, WNOHANG);
        if (r == m_pid) {
            m_pid = -1;
            if (m_stdout >= 0) {
                ::close(m_stdout);
                m_stdout = -1;
            }
            return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(m_pid, SIGKILL);
    ::waitpid(m_pid, &status, 0);
    m_pid = -1;
    if (m_stdout >= 0) {
        ::close(m_stdout);
        m_stdout = -1;
    }
    return -1;
}

FwClient::~FwClient() { close(); }

bool FwClient::open(const std::string& path) {
    m_fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (m_fd < 0) {
        return false;
    }
    termios tio{};
    if (::tcgetattr(m_fd, &tio) == 0) {
        ::cfmakeraw(&tio);
        ::tcsetattr(m_fd, TCSANOW, &tio);
    }
    ::tcflush(m_fd, TCIOFLUSH);
    return true;
}

void FwClient::close() {
    if (m_fd >= 0) {
        ::close(m_fd);
        m_fd = -1;
    }
}

bool FwClient::writeBytes(const std::uint8_t* data, std::size_t n) {
    std::size_t done = 0;
    const auto deadline = Clock::now() + std::chrono::seconds(2);
    while (done < n && Clock::now() < deadline) {
        const ssize_t w = ::write(m_fd, data + done, n - done);
        if (w > 0) {
            done += static_cast<std::size_t>(w);
        } else if (w < 0 && errno != EAGAIN && errno != EINTR) {
            return false;
        } else {
            pump(std::chrono::milliseconds(1));
        }
    }
    return done == n;
}

bool FwClient::sendRaw(protocol::MsgId id, const std::uint8_t* payload, std::size_t n) {
    std::uint8_t frame[protocol::kMaxWireFrame];
    const std::size_t len =
        protocol::encodeFrame(id, m_txSeq.peek(), payload, n, frame, sizeof frame);
    if (len == 0) {
        return false;
    }
    m_txSeq.advance();
    return writeBytes(frame, len);
}

void FwClient::pump(std::chrono::milliseconds forDuration) {
    const auto deadline = Clock::now() + forDuration;
    bool first = true;
    while (first || Clock::now() < deadline) {
        first = false;
        pollfd pfd{m_fd, POLLIN, 0};
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
        const int r = ::poll(&pfd, 1, left.count() > 0 ? static_cast<int>(left.count()) : 0);
        if (r <= 0) {
            continue;
        }
        std::uint8_t buf[4096];
        const ssize_t n = ::read(m_fd, buf, sizeof buf);
        if (n <= 0) {
            continue;
        }
        const auto now = Clock::now();
        m_decoder.feed(buf, static_cast<std::size_t>(n), [&](const protocol::FrameView& f) {
            if (f.id == protocol::MsgId::Telemetry) {
                protocol::TelemetryMsg t;
                if (protocol::decodePayload(f.payload, f.length, t)) {
                    if (!m_telemetry.empty() && t.tick != m_telemetry.back().tick + 1 &&
                        t.tick > m_telemetry.back().tick) {
                        ++m_seqTelemetryGaps;
                    }
                    m_telemetry.push_back(t);
                }
                return;
            }
            Frame fr;
            fr.id = f.id;
            fr.seq = f.seq;
            fr.payload.assign(f.payload, f.payload + f.length);
            fr.received = now;
            m_backlog.push_back(std::move(fr));
        });
        while (m_backlog.size() > 10000) {
            m_backlog.pop_front();
        }
    }
}

std::optional<protocol::IdentityMsg> FwClient::handshake(std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    const std::uint32_t nonce = ++m_nonce;
    while (Clock::now() < deadline) {
        protocol::HelloMsg hello;
        hello.protocolVersion = protocol::kProtocolVersion;
        hello.nonce = nonce;
        send(hello);
        // QEMU's PTY backend notices a new client only on its next poll; retry a few times.
        auto id = waitFor<protocol::IdentityMsg>(std::chrono::milliseconds(300),
                                                 [&](const protocol::IdentityMsg& m) {
                                                     return m.nonce == nonce;
                                                 });
        if (id) {
            return id;
        }
    }
    return std::nullopt;
}

std::optional<protocol::HeartbeatMsg> FwClient::heartbeatFor(std::chrono::milliseconds duration,
                                                             std::chrono::milliseconds period) {
    std::optional<protocol::HeartbeatMsg> last;
    const auto end = Clock::now() + duration;
    std::uint32_t lastSent = 0;
    while (Clock::now() < end) {
        protocol::HeartbeatMsg hb;
        hb.timeUs = ++m_lastHeartbeatUs;
        lastSent = hb.timeUs;
        send(hb);
        pump(period);
        while (auto r = waitFor<protocol::HeartbeatMsg>(std::chrono::milliseconds(0))) {
            last = r;
        }
    }
    // make sure the reply to the last heartbeat is in
    if (!last || last->echoUs != lastSent) {
        if (auto r = waitFor<protocol::HeartbeatMsg>(
                std::chrono::milliseconds(500),
                [&](const protocol::HeartbeatMsg& m) { return m.echoUs == lastSent; })) {
            last = r;
        }
    }
    return last;
}

} // namespace rwp::fwtest
