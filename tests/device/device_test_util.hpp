#pragma once
/// Helpers of the device tests: event-loop waits and a firmware process (rwp-fw-sil /
/// rwp-fw-qemu) that prints "serial: /dev/pts/N" as its first line.

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QString>
#include <QStringList>
#include <QThread>

#include <functional>

namespace rwp::device::test {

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

/// A firmware process and the PTY it printed.
class FirmwareProcess {
public:
    explicit FirmwareProcess(QString binary) : m_binary(std::move(binary)) {}
    ~FirmwareProcess() { stop(); }
    FirmwareProcess(const FirmwareProcess&) = delete;
    FirmwareProcess& operator=(const FirmwareProcess&) = delete;

    [[nodiscard]] bool exists() const { return QFile::exists(m_binary); }

    /// Start and read the "serial: PATH" line. @return false (with error()) on failure
    bool start(const QStringList& args = {}, int timeoutMs = 10000) {
        m_proc.setProgram(m_binary);
        m_proc.setArguments(args);
        m_proc.setProcessChannelMode(QProcess::SeparateChannels);
        m_spawn.start();
        m_proc.start();
        if (!m_proc.waitForStarted(timeoutMs)) {
            m_error = QStringLiteral("cannot start %1").arg(m_binary);
            return false;
        }
        QElapsedTimer t;
        t.start();
        QByteArray line;
        while (!line.contains('\n')) {
            if (t.elapsed() > timeoutMs || m_proc.state() == QProcess::NotRunning) {
                m_error = QStringLiteral("%1 printed no serial line: %2 %3")
                              .arg(m_binary, QString::fromLocal8Bit(line),
                                   QString::fromLocal8Bit(m_proc.readAllStandardError()));
                return false;
            }
            (void)m_proc.waitForReadyRead(100);
            line += m_proc.readAllStandardOutput();
        }
        const QString first = QString::fromLocal8Bit(line.left(line.indexOf('\n'))).trimmed();
        if (!first.startsWith(QStringLiteral("serial: "))) {
            m_error = QStringLiteral("unexpected first line: %1").arg(first);
            return false;
        }
        m_path = first.mid(8).trimmed();
        return true;
    }

    /// SIGKILL and reap.
    void kill9() {
        if (m_proc.state() != QProcess::NotRunning) {
            m_proc.kill();
            (void)m_proc.waitForFinished(3000);
        }
    }
    void stop() {
        if (m_proc.state() != QProcess::NotRunning) {
            m_proc.terminate();
            if (!m_proc.waitForFinished(3000)) {
                kill9();
            }
        }
    }
    [[nodiscard]] const QString& path() const { return m_path; }
    [[nodiscard]] const QString& error() const { return m_error; }
    /// Wall time since start() was called [ms] (for latency bounds).
    [[nodiscard]] const QElapsedTimer& spawnClock() const { return m_spawn; }
    QProcess& process() { return m_proc; }

private:
    QString m_binary;
    QProcess m_proc;
    QString m_path;
    QString m_error;
    QElapsedTimer m_spawn;
};

} // namespace rwp::device::test
