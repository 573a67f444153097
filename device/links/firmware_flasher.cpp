#include "device/links/firmware_flasher.hpp"

#include "core/platform/platform.hpp"
#include "device/links/port_diagnosis.hpp"
#include "device/links/serial_link.hpp"

#include <QDateTime>
#include <QFileInfo>
#include <QSerialPort>
#include <QStandardPaths>
#include <QTimer>

#include <algorithm>

namespace rwp::links {

namespace {
constexpr int kBlockBytes = 1024; ///< MK20DX256 HalfKay block: the loader prints one '.' per block
constexpr int kPollMs = 100;
constexpr int kProgramMarginMs = 60000; ///< on top of the button wait: programming itself
} // namespace

const char* toString(FirmwareFlasher::Stage s) {
    using S = FirmwareFlasher::Stage;
    switch (s) {
    case S::Checking: return "checking";
    case S::FindingLoader: return "finding-loader";
    case S::RebootingToBootloader: return "rebooting-to-bootloader";
    case S::WaitingForButton: return "waiting-for-button";
    case S::Programming: return "programming";
    case S::Restarting: return "restarting";
    case S::Reconnecting: return "reconnecting";
    case S::Verifying: return "verifying";
    case S::Done: return "done";
    case S::Failed: return "failed";
    }
    return "?";
}

QString findTeensyLoader(const QString& explicitPath, QString* why) {
    QString given = explicitPath;
    if (given.isEmpty()) {
        given = qEnvironmentVariable("RWP_TEENSY_LOADER");
    }
    if (!given.isEmpty()) {
        const QFileInfo fi(given);
        if (fi.isFile() && fi.isExecutable()) {
            return fi.absoluteFilePath();
        }
        const QString onPath = QStandardPaths::findExecutable(given);
        if (!onPath.isEmpty()) {
            return onPath;
        }
        if (why != nullptr) {
            *why = QStringLiteral("the loader %1 is not an executable program").arg(given);
        }
        return {};
    }
    const QString found = QStandardPaths::findExecutable(QStringLiteral("teensy_loader_cli"));
    if (found.isEmpty() && why != nullptr) {
        *why = QStringLiteral("teensy_loader_cli is not installed: sudo apt install teensy-loader-cli (Debian, Ubuntu), "
                              "or build it from PJRC's sources and put it on PATH (or give its path)");
    }
    return found;
}

QString packagedTeensyImage() {
    return QString::fromStdString(platform::findData("firmware/rwp-fw-teensy31.hex"));
}

FirmwareFlasher::FirmwareFlasher(QObject* parent) : QObject(parent) {
    m_poll = new QTimer(this);
    m_poll->setInterval(kPollMs);
    connect(m_poll, &QTimer::timeout, this, &FirmwareFlasher::pollReconnect);
}

FirmwareFlasher::~FirmwareFlasher() {
    if (m_process != nullptr && m_process->state() != QProcess::NotRunning) {
        m_process->kill();
        m_process->waitForFinished(1000);
    }
    if (m_link) {
        m_link->close();
    }
}

void FirmwareFlasher::setStage(Stage s, const QString& text) {
    m_stage = s;
    emit stageChanged(s, text);
}

void FirmwareFlasher::fail(const QString& why) {
    m_poll->stop();
    if (m_link) {
        m_link->close();
        m_link.reset();
    }
    m_running = false;
    setStage(Stage::Failed, why);
    emit finished(false, why);
}

void FirmwareFlasher::start(const FlashOptions& options) {
    m_o = options;
    m_running = true;
    m_dots = 0;
    m_sawWaiting = false;
    m_loaderOut.clear();
    m_board = FirmwareIdentity{};

    setStage(Stage::Checking, QStringLiteral("checking %1").arg(m_o.image));
    m_image = readTeensy32Image(m_o.image);
    if (!m_image.ok) {
        fail(QStringLiteral("refused, nothing written: %1").arg(m_image.error));
        return;
    }
    m_expectedBlocks = std::max(1, static_cast<int>(m_image.highestAddress / kBlockBytes) + 1);

    setStage(Stage::FindingLoader, QStringLiteral("image %1 (%2 bytes); looking for the loader")
                                       .arg(m_image.identity.summary()).arg(m_image.bytes));
    QString why;
    m_loader = findTeensyLoader(m_o.loader, &why);
    if (m_loader.isEmpty()) {
        fail(QStringLiteral("nothing written: %1").arg(why));
        return;
    }
    rebootToBootloader();
    runLoader();
}

void FirmwareFlasher::cancel() {
    if (!m_running) {
        return;
    }
    if (m_process != nullptr && m_process->state() != QProcess::NotRunning) {
        m_process->kill();
    }
    fail(QStringLiteral("cancelled (if the Teensy was in its bootloader, it waits there: flash again)"));
}

QString FirmwareFlasher::resolvePort() const {
    if (!m_o.port.isEmpty()) {
        return m_o.port;
    }
    for (const PortInfo& p : discoverPorts()) {
        if (p.vendorId == kTeensyVendorId && p.productId == kTeensySerialProductId) {
            return p.path;
        }
    }
    return {};
}

void FirmwareFlasher::rebootToBootloader() {
    const QString port = resolvePort();
    if (port.isEmpty() || !QFileInfo::exists(port)) {
        setStage(Stage::RebootingToBootloader,
                 QStringLiteral("no board port to restart from: the loader waits for the bootloader"));
        return;
    }
    setStage(Stage::RebootingToBootloader,
             QStringLiteral("asking the firmware on %1 to restart into its bootloader").arg(port));
    QString target = port;
    const QFileInfo fi(port);
    if (fi.isSymLink()) {
        target = fi.symLinkTarget();
    }
    QSerialPort sp;
    sp.setPortName(target);
    if (sp.open(QIODevice::ReadWrite)) {
        // Teensyduino's USB serial reboots into HalfKay when the host sets 134 baud.
        (void)sp.setBaudRate(134);
        sp.close();
    } else {
        setStage(Stage::RebootingToBootloader,
                 QStringLiteral("could not ask the board to restart (%1): press its button when asked")
                     .arg(describeOpenFailure(port, target, sp.error(), sp.errorString())));
    }
}

void FirmwareFlasher::runLoader() {
    m_process = new QProcess(this);
    m_process->setProcessChannelMode(QProcess::MergedChannels);
    connect(m_process, &QProcess::readyRead, this, &FirmwareFlasher::onLoaderOutput);
    connect(m_process, &QProcess::finished, this, &FirmwareFlasher::onLoaderFinished);
    connect(m_process, &QProcess::errorOccurred, this, [this](QProcess::ProcessError e) {
        if (e == QProcess::FailedToStart && m_running) {
            fail(QStringLiteral("nothing written: cannot start %1: %2").arg(m_loader, m_process->errorString()));
        }
    });
    QTimer::singleShot(m_o.buttonWaitMs + kProgramMarginMs, m_process, [this] {
        if (m_running && m_process != nullptr && m_process->state() != QProcess::NotRunning) {
            m_process->kill();
            fail(m_stage == Stage::Programming
                     ? QStringLiteral("programming did not finish: unplug the board, plug it in, press its button and flash again")
                     : QStringLiteral("nothing written: the Teensy did not show up in its bootloader within %1 s (press "
                                      "the button on the board, check the USB cable)")
                           .arg(m_o.buttonWaitMs / 1000));
        }
    });
    setStage(Stage::WaitingForButton,
             QStringLiteral("waiting for the Teensy's bootloader: if nothing happens within a few seconds, press the "
                            "button on the Teensy"));
    m_process->start(m_loader, {QStringLiteral("--mcu=TEENSY32"), QStringLiteral("-w"), QStringLiteral("-v"),
                                QFileInfo(m_o.image).absoluteFilePath()});
}

void FirmwareFlasher::onLoaderOutput() {
    const QByteArray chunk = m_process->readAll();
    m_loaderOut += chunk;
    if (m_stage != Stage::Programming && m_stage != Stage::Restarting &&
        (m_loaderOut.contains("Found HalfKay") || m_loaderOut.contains("Programming"))) {
        setStage(Stage::Programming, QStringLiteral("programming %1 blocks").arg(m_expectedBlocks));
        emit progress(0);
    }
    if (m_stage == Stage::Programming) {
        const qsizetype at = m_loaderOut.indexOf("Programming");
        if (at >= 0) {
            const int dots = static_cast<int>(m_loaderOut.mid(at).count('.'));
            if (dots != m_dots) {
                m_dots = dots;
                emit progress(std::min(99, m_dots * 100 / m_expectedBlocks));
            }
        }
        if (m_loaderOut.contains("Booting")) {
            emit progress(100);
            setStage(Stage::Restarting, QStringLiteral("programmed; the board restarts into the new firmware"));
        }
    }
}

void FirmwareFlasher::onLoaderFinished(int exitCode, QProcess::ExitStatus status) {
    if (!m_running) {
        return;
    }
    onLoaderOutput();
    if (status != QProcess::NormalExit || exitCode != 0) {
        QList<QByteArray> lines = m_loaderOut.trimmed().split('\n');
        const QString last = lines.isEmpty() ? QString() : QString::fromLocal8Bit(lines.back()).trimmed();
        fail(QStringLiteral("the loader failed (exit %1)%2%3")
                 .arg(exitCode)
                 .arg(last.isEmpty() ? QString() : QStringLiteral(": "), last));
        return;
    }
    if (m_stage != Stage::Restarting) {
        emit progress(100);
    }
    reconnect();
}

void FirmwareFlasher::reconnect() {
    setStage(Stage::Reconnecting, QStringLiteral("waiting for the board to come back%1")
                                      .arg(m_o.port.isEmpty() ? QString() : QStringLiteral(" on %1").arg(m_o.port)));
    m_reconnectStartMs = QDateTime::currentMSecsSinceEpoch();
    m_poll->start();
}

void FirmwareFlasher::pollReconnect() {
    const qint64 waited = QDateTime::currentMSecsSinceEpoch() - m_reconnectStartMs;
    if (!m_link) {
        const QString port = resolvePort();
        if (!port.isEmpty() && QFileInfo::exists(port)) {
            m_link = std::make_unique<SerialLink>(port);
            m_link->open();
        }
    } else {
        const LinkState s = m_link->state();
        if (s == LinkState::Connected && m_link->identity().valid) {
            m_poll->stop();
            verify();
            return;
        }
        if (s == LinkState::VersionMismatch) {
            const QString reason = m_link->stateReason();
            fail(QStringLiteral("the board came back but speaks another protocol: %1").arg(reason));
            return;
        }
    }
    if (waited > m_o.reconnectMs) {
        const QString reason = m_link ? m_link->stateReason() : QStringLiteral("its port did not appear");
        fail(QStringLiteral("programmed, but the board did not come back within %1 s (%2)")
                 .arg(m_o.reconnectMs / 1000)
                 .arg(reason));
    }
}

void FirmwareFlasher::verify() {
    m_board = m_link->identity();
    setStage(Stage::Verifying, QStringLiteral("the board answers: %1").arg(m_board.summary()));
    const ImageIdentityInfo& want = m_image.identity;
    QStringList diff;
    if (m_board.major != want.major || m_board.minor != want.minor || m_board.patch != want.patch) {
        diff << QStringLiteral("firmware %1 (image %2.%3.%4)").arg(m_board.versionString()).arg(want.major).arg(want.minor).arg(want.patch);
    }
    if (m_board.protocolVersion != want.protocolVersion) {
        diff << QStringLiteral("protocol v%1 (image v%2)").arg(m_board.protocolVersion).arg(want.protocolVersion);
    }
    if (m_board.schemaHash != want.schemaHash) {
        diff << QStringLiteral("schema 0x%1 (image 0x%2)")
                    .arg(m_board.schemaHash, 8, 16, QLatin1Char('0'))
                    .arg(want.schemaHash, 8, 16, QLatin1Char('0'));
    }
    m_link->close();
    m_link.reset();
    if (!diff.isEmpty()) {
        fail(QStringLiteral("the board that came back does not run the image: %1").arg(diff.join(QStringLiteral(", "))));
        return;
    }
    m_running = false;
    const QString msg = QStringLiteral("flashed and verified: the board runs %1 (%2)")
                            .arg(want.summary(), m_board.targetName());
    setStage(Stage::Done, msg);
    emit finished(true, msg);
}

} // namespace rwp::links
