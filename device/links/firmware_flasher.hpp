#pragma once
/// Writes a firmware image to a Teensy 3.2 and checks that the board which comes back runs it
/// (rwpctl flash, Board > Update firmware...). Steps, each reported as it starts:
///   1. check the image (device/links/firmware_image: refused before anything is written);
///   2. find the loader: teensy_loader_cli (Debian package teensy-loader-cli), or the one given;
///   3. ask the running firmware to reboot into the bootloader (the Teensyduino USB serial
///      reboots into HalfKay when its port is set to 134 baud), then let the loader wait for it:
///      if the board does not come (no firmware running, another USB type, a crashed board), the
///      student is asked to press the button on the Teensy;
///   4. program: teensy_loader_cli --mcu=TEENSY32 -w -v FILE, its progress followed from its
///      output (one '.' per 1 KiB block);
///   5. reconnect to the port once it is back and compare the board's IDENTITY (firmware
///      version, protocol version, schema hash) with the image's identity record.
/// Runs in the caller's thread on its event loop (QProcess, timers); cancel() stops the loader.

#include "device/links/firmware_image.hpp"
#include "device/links/link.hpp"

#include <QObject>
#include <QPointer>
#include <QProcess>
#include <QString>

#include <memory>

class QTimer;

namespace rwp::links {

class SerialLink;

struct FlashOptions {
    QString image;            ///< the .hex to write
    QString port;             ///< the board's serial port before and after ("" = find the Teensy)
    QString loader;           ///< the loader program ("" = $RWP_TEENSY_LOADER, else PATH)
    int buttonWaitMs = 120000; ///< how long the loader may wait for the bootloader
    int reconnectMs = 20000;  ///< how long the board may take to come back after programming
};

/// The loader to use: explicit, else $RWP_TEENSY_LOADER, else teensy_loader_cli on PATH. "" and
/// *why (how to get it) if none is found.
[[nodiscard]] QString findTeensyLoader(const QString& explicitPath, QString* why);

/// The packaged Teensy image (the data folder's firmware/rwp-fw-teensy31.hex), "" if absent.
[[nodiscard]] QString packagedTeensyImage();

class FirmwareFlasher final : public QObject {
    Q_OBJECT
public:
    enum class Stage {
        Checking,
        FindingLoader,
        RebootingToBootloader,
        WaitingForButton, ///< the loader waits: the student presses the button
        Programming,
        Restarting,       ///< the loader rebooted the board into the new firmware
        Reconnecting,
        Verifying,
        Done,
        Failed,
    };
    Q_ENUM(Stage)

    explicit FirmwareFlasher(QObject* parent = nullptr);
    ~FirmwareFlasher() override;

    /// Starts; finished() follows (also when a check fails at once).
    void start(const FlashOptions& options);
    /// Stops the loader (the board stays in its bootloader; flashing again recovers it).
    void cancel();
    [[nodiscard]] bool running() const { return m_running; }
    [[nodiscard]] const FirmwareImage& image() const { return m_image; }
    /// The identity the board reported after flashing (valid once Verifying passed).
    [[nodiscard]] const FirmwareIdentity& boardIdentity() const { return m_board; }

signals:
    void stageChanged(rwp::links::FirmwareFlasher::Stage stage, const QString& text);
    /// 0..100 while programming.
    void progress(int percent);
    /// ok: the board runs the image. message: one line, the reason when !ok.
    void finished(bool ok, const QString& message);

private:
    void setStage(Stage s, const QString& text);
    void fail(const QString& why);
    void rebootToBootloader();
    void runLoader();
    void onLoaderOutput();
    void onLoaderFinished(int exitCode, QProcess::ExitStatus status);
    void reconnect();
    void pollReconnect();
    void verify();
    [[nodiscard]] QString resolvePort() const;

    FlashOptions m_o;
    FirmwareImage m_image;
    QString m_loader;
    QProcess* m_process = nullptr;
    QByteArray m_loaderOut;
    int m_dots = 0;
    int m_expectedBlocks = 1;
    bool m_running = false;
    bool m_sawWaiting = false;
    Stage m_stage = Stage::Checking;
    QTimer* m_poll = nullptr;
    qint64 m_reconnectStartMs = 0;
    std::unique_ptr<SerialLink> m_link;
    FirmwareIdentity m_board;
};

[[nodiscard]] const char* toString(FirmwareFlasher::Stage s);

} // namespace rwp::links
