#include "firmware/sil/pty_hal.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <ctime>

namespace rwp::fw::sil {

std::uint64_t monotonicNs() {
    timespec ts{};
    ::clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ULL +
           static_cast<std::uint64_t>(ts.tv_nsec);
}

PtyHal::~PtyHal() {
    if (m_master >= 0) {
        ::close(m_master);
    }
    if (m_storage >= 0) {
        ::close(m_storage);
    }
}

bool PtyHal::openStorage(const char* path) {
    m_storage = ::open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    return m_storage >= 0;
}

bool PtyHal::storageRead(std::size_t offset, void* dst, std::size_t n) {
    if (m_storage < 0 || offset > kStorageSize || n > kStorageSize - offset) {
        return false;
    }
    auto* d = static_cast<std::uint8_t*>(dst);
    std::size_t done = 0;
    while (done < n) {
        const ssize_t r = ::pread(m_storage, d + done, n - done, static_cast<off_t>(offset + done));
        if (r < 0) {
            if (errno == EINTR) {
                continue;
            }
            return false;
        }
        if (r == 0) { // beyond the end of the file: erased
            for (; done < n; ++done) {
                d[done] = 0xFF;
            }
            break;
        }
        done += static_cast<std::size_t>(r);
    }
    return true;
}

bool PtyHal::storageWrite(std::size_t offset, const void* src, std::size_t n) {
    if (m_storage < 0 || offset > kStorageSize || n > kStorageSize - offset) {
        return false;
    }
    const auto* s = static_cast<const std::uint8_t*>(src);
    std::size_t done = 0;
    while (done < n) {
        const ssize_t w = ::pwrite(m_storage, s + done, n - done, static_cast<off_t>(offset + done));
        if (w < 0) {
            if (errno == EINTR) {
                continue;
            }
            return false;
        }
        done += static_cast<std::size_t>(w);
    }
    return ::fsync(m_storage) == 0;
}

bool PtyHal::open() {
    m_master = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (m_master < 0 || ::grantpt(m_master) != 0 || ::unlockpt(m_master) != 0) {
        return false;
    }
    const char* name = ::ptsname(m_master);
    if (name == nullptr) {
        return false;
    }
    m_slavePath = name;
    // Raw mode on the slave (no echo, no line editing, no CR/LF mapping): the settings belong to
    // the terminal and stay while the master is open, whoever opens the slave later.
    const int slave = ::open(name, O_RDWR | O_NOCTTY);
    if (slave < 0) {
        return false;
    }
    termios tio{};
    if (::tcgetattr(slave, &tio) == 0) {
        ::cfmakeraw(&tio);
        tio.c_cc[VMIN] = 0;
        tio.c_cc[VTIME] = 0;
        static_cast<void>(::tcsetattr(slave, TCSANOW, &tio));
    }
    ::close(slave);
    const int flags = ::fcntl(m_master, F_GETFL);
    return ::fcntl(m_master, F_SETFL, flags | O_NONBLOCK) == 0;
}

void PtyHal::setClientPresent(bool present) {
    if (present && !m_clientPresent) {
        // A new client: drop whatever a previous one left unread in the terminal.
        static_cast<void>(::tcflush(m_master, TCIOFLUSH));
    }
    m_clientPresent = present;
}

std::size_t PtyHal::serialRead(std::uint8_t* buf, std::size_t max) {
    const ssize_t n = ::read(m_master, buf, max);
    if (n > 0) {
        setClientPresent(true);
        return static_cast<std::size_t>(n);
    }
    if (n < 0 && errno == EIO) {
        setClientPresent(false); // no process has the slave open
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        setClientPresent(true);
    }
    return 0;
}

void PtyHal::flushTx() {
    pollfd pfd{m_master, POLLOUT, 0};
    if (::poll(&pfd, 1, 0) >= 0) {
        setClientPresent((pfd.revents & POLLHUP) == 0); // POLLHUP: no process has the slave open
    }
    for (;;) {
        std::size_t len = 0;
        const std::uint8_t* p = m_tx.peekContiguous(len);
        if (len == 0U) {
            return;
        }
        if (!m_clientPresent) {
            m_tx.consume(len); // nobody listening: the bytes are lost, as on an open line
            continue;
        }
        const ssize_t n = ::write(m_master, p, len);
        if (n <= 0) {
            if (n < 0 && errno == EIO) {
                setClientPresent(false);
                continue;
            }
            return; // EAGAIN: the terminal buffer is full; frames back up and get dropped
        }
        m_tx.consume(static_cast<std::size_t>(n));
    }
}

} // namespace rwp::fw::sil
