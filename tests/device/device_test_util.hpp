#pragma once
/// Helpers of the device tests: event-loop waits and a firmware process (rwp-fw-sil /
/// rwp-fw-qemu) that prints "serial: /dev/pts/N" as its first line.

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QString>
#include <QStringList>
#include <QThread>

#include <functional>
#include <string>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace rwp::test {

/// Runs the event loop until pred() or timeoutMs. @return pred() at the end
inline bool waitUntil(const std::function<bool()>& pred, int timeoutMs) {
    QElapsedTimer t;
    t.start();
    while (!pred()) {
        if (t.elapsed() > timeoutMs) {
            return pred();
        }
        QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
        QThread::usleep(500);
    }
    return true;
}

/// Runs the event loop for ms.
inline void spin(int ms) {
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < ms) {
        QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
        QThread::usleep(500);
    }
}

inline QString binaryPath(const char* name) {
    return QStringLiteral(RWP_BINARY_DIR "/bin/") + QString::fromLatin1(name);
}

/// A child process started with posix_spawn, its stdout on a pipe. (Not QProcess: Qt forks with
/// a raw clone(), which ThreadSanitizer cannot see, and its state is corrupted afterwards.)
class ChildProcess {
public:
    ChildProcess() = default;
    ~ChildProcess() { stop(); }
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;

    bool start(const QString& program, const QStringList& args) {
        int fds[2];
        if (::pipe(fds) != 0) {
            return false;
        }
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
        posix_spawn_file_actions_addclose(&fa, fds[0]);
        posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
        std::vector<std::string> storage;
        storage.push_back(program.toStdString());
        for (const QString& a : args) {
            storage.push_back(a.toStdString());
        }
        std::vector<char*> argv;
        for (std::string& x : storage) {
            argv.push_back(x.data());
        }
        argv.push_back(nullptr);
        const int rc = ::posix_spawn(&m_pid, storage[0].c_str(), &fa, nullptr, argv.data(), environ);
        posix_spawn_file_actions_destroy(&fa);
        ::close(fds[1]);
        if (rc != 0) {
            ::close(fds[0]);
            m_pid = -1;
            return false;
        }
        m_out = fds[0];
        ::fcntl(m_out, F_SETFL, ::fcntl(m_out, F_GETFL) | O_NONBLOCK);
        return true;
    }
    /// Reads a line from stdout within timeoutMs (without the newline); false on timeout/EOF.
    bool readLine(std::string& line, int timeoutMs) {
        QElapsedTimer t;
        t.start();
        for (;;) {
            const std::size_t nl = m_buf.find('\n');
            if (nl != std::string::npos) {
                line = m_buf.substr(0, nl);
                m_buf.erase(0, nl + 1);
                return true;
            }
            if (t.elapsed() > timeoutMs) {
                return false;
            }
            pollfd p{m_out, POLLIN, 0};
            if (::poll(&p, 1, 50) > 0) {
                char b[256];
                const ssize_t n = ::read(m_out, b, sizeof b);
                if (n > 0) {
                    m_buf.append(b, static_cast<std::size_t>(n));
                } else if (n == 0) {
                    return false;
                }
            }
        }
    }
    void signal(int sig) {
        if (m_pid > 0) {
            ::kill(m_pid, sig);
        }
    }
    /// Waits for the exit (bounded). @return exit code, or -1
    int wait(int timeoutMs) {
        QElapsedTimer t;
        t.start();
        while (m_pid > 0) {
            int st = 0;
            const pid_t r = ::waitpid(m_pid, &st, WNOHANG);
            if (r == m_pid) {
                m_pid = -1;
                return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
            }
            if (t.elapsed() > timeoutMs) {
                return -1;
            }
            QThread::msleep(5);
        }
        return -1;
    }
    void stop() {
        if (m_pid > 0) {
            signal(SIGTERM);
            if (wait(3000) == -1 && m_pid > 0) {
                signal(SIGKILL);
                (void)wait(3000);
            }
        }
        if (m_out >= 0) {
            ::close(m_out);
            m_out = -1;
        }
    }
    [[nodiscard]] bool running() const { return m_pid > 0; }

private:
    pid_t m_pid = -1;
    int m_out = -1;
    std::string m_buf;
};

/// A firmware process and the PTY it printed.
class FirmwareProcess {
public:
    explicit FirmwareProcess(QString binary) : m_binary(std::move(binary)) {}

    [[nodiscard]] bool exists() const { return QFile::exists(m_binary); }

    /// Start and read the "serial: PATH" line. @return false (with error()) on failure
    bool start(const QStringList& args = {}, int timeoutMs = 10000) {
        m_spawn.start();
        if (!m_proc.start(m_binary, args)) {
            m_error = QStringLiteral("cannot start %1").arg(m_binary);
            return false;
        }
        std::string line;
        if (!m_proc.readLine(line, timeoutMs)) {
            m_error = QStringLiteral("%1 printed no serial line").arg(m_binary);
            return false;
        }
        const QString first = QString::fromStdString(line).trimmed();
        if (!first.startsWith(QStringLiteral("serial: "))) {
            m_error = QStringLiteral("unexpected first line: %1").arg(first);
            return false;
        }
        m_path = first.mid(8).trimmed();
        return true;
    }

    /// SIGKILL and reap.
    void kill9() {
        m_proc.signal(SIGKILL);
        (void)m_proc.wait(3000);
    }
    void stop() { m_proc.stop(); }
    [[nodiscard]] const QString& path() const { return m_path; }
    [[nodiscard]] const QString& error() const { return m_error; }
    [[nodiscard]] const QElapsedTimer& spawnClock() const { return m_spawn; }
    ChildProcess& process() { return m_proc; }

private:
    QString m_binary;
    ChildProcess m_proc;
    QString m_path;
    QString m_error;
    QElapsedTimer m_spawn;
};

} // namespace rwp::test
