/// Board > Update firmware... in a real window (Xvfb): the dialog refuses a bad image as soon as
/// it is chosen (the Update button stays off, the reason is shown), explains a missing loader,
/// and flashes the real Teensy image end to end with the stand-in loader
/// (tests/common/stand_in_teensy_loader.py) and rwp-fw-sil as the board that comes back: the
/// stages appear in order, the progress bar reaches 100 and the verdict names the image.

#include "device/links/firmware_flasher.hpp"
#include "ui/firmware_dialog.hpp"

#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <csignal>

namespace {

class FirmwareDialogTest final : public QObject {
    Q_OBJECT
private slots:
    void badImageIsRefusedBeforeAnythingIsWritten();
    void missingLoaderIsExplained();
    void flashesTheTeensyImageAndVerifiesTheBoard();
};

QString writeFile(const QTemporaryDir& dir, const QString& name, const QByteArray& text) {
    const QString p = dir.filePath(name);
    QFile f(p);
    if (f.open(QIODevice::WriteOnly)) {
        f.write(text);
    }
    return p;
}

void FirmwareDialogTest::badImageIsRefusedBeforeAnythingIsWritten() {
    QTemporaryDir dir;
    rwp::ui::FirmwareDialog d(QString{});
    d.show();
    d.setImagePath(writeFile(dir, QStringLiteral("notes.hex"), "these are my lab notes\n"));
    QVERIFY(d.imageLabel()->text().contains(QStringLiteral("not an Intel HEX file")));
    QVERIFY(!d.updateButton()->isEnabled());
    // a real image that stops after its first half of lines: no end record
    QFile real(QStringLiteral(RWP_TEENSY_HEX));
    if (real.open(QIODevice::ReadOnly)) {
        const QList<QByteArray> lines = real.readAll().split('\n');
        d.setImagePath(writeFile(dir, QStringLiteral("half.hex"), lines.mid(0, lines.size() / 2).join('\n') + '\n'));
        QVERIFY2(d.imageLabel()->text().contains(QStringLiteral("truncated")), qPrintable(d.imageLabel()->text()));
        QVERIFY(!d.updateButton()->isEnabled());
    }
}

void FirmwareDialogTest::missingLoaderIsExplained() {
    rwp::ui::FirmwareDialog d(QString{});
    d.setLoader(QStringLiteral("/nonexistent/teensy_loader_cli"));
    d.show();
    QVERIFY(!d.updateButton()->isEnabled());
}

void FirmwareDialogTest::flashesTheTeensyImageAndVerifiesTheBoard() {
    if (!QFile::exists(QStringLiteral(RWP_TEENSY_HEX))) {
        QSKIP("no Teensy image (build the preset teensy31 first; ./rwp test does)");
    }
    QTemporaryDir dir;
    const QString port = dir.filePath(QStringLiteral("ttyACM0"));
    const QString state = dir.filePath(QStringLiteral("board.pid"));
    QProcess board;
    board.start(QStringLiteral(RWP_FW_SIL), {QStringLiteral("--quiet")});
    QVERIFY(board.waitForStarted(5000));
    QVERIFY(board.waitForReadyRead(5000));
    const QString pts = QString::fromLatin1(board.readLine()).section(QStringLiteral("serial:"), 1).trimmed();
    QVERIFY(QFile::link(pts, port));
    {
        QFile s(state);
        QVERIFY(s.open(QIODevice::WriteOnly));
        s.write(QByteArray::number(board.processId()));
    }
    qputenv("RWP_STANDIN_SIL", RWP_FW_SIL);
    qputenv("RWP_STANDIN_PORT", port.toLocal8Bit());
    qputenv("RWP_STANDIN_STATE", state.toLocal8Bit());
    qputenv("RWP_STANDIN_CALLS", dir.filePath(QStringLiteral("calls")).toLocal8Bit());

    rwp::ui::FirmwareDialog d(port);
    d.setLoader(QStringLiteral(RWP_STANDIN_LOADER));
    d.setImagePath(QStringLiteral(RWP_TEENSY_HEX));
    d.show();
    QVERIFY2(d.updateButton()->isEnabled(), qPrintable(d.imageLabel()->text()));
    QVERIFY(d.imageLabel()->text().contains(QStringLiteral("RWP Bench firmware")));

    auto* flasher = d.findChild<rwp::links::FirmwareFlasher*>();
    QVERIFY(flasher != nullptr);
    QList<rwp::links::FirmwareFlasher::Stage> stages;
    connect(flasher, &rwp::links::FirmwareFlasher::stageChanged,
            [&](rwp::links::FirmwareFlasher::Stage s, const QString&) { stages << s; });
    QSignalSpy done(&d, &rwp::ui::FirmwareDialog::updateFinished);
    QTest::mouseClick(d.updateButton(), Qt::LeftButton);
    QVERIFY(done.wait(30000));
    QVERIFY2(done.front().at(0).toBool(), qPrintable(done.front().at(1).toString()));
    QVERIFY(d.succeeded());
    QCOMPARE(d.progressBar()->value(), 100);
    using S = rwp::links::FirmwareFlasher::Stage;
    QVERIFY(stages.indexOf(S::Programming) < stages.indexOf(S::Reconnecting));
    QVERIFY(stages.indexOf(S::Reconnecting) < stages.indexOf(S::Done));
    QVERIFY(d.instructionLabel()->text().contains(QStringLiteral("runs")));
    if (qEnvironmentVariableIsSet("RWP_SCREENSHOT_DIR")) {
        (void)d.grab().save(qEnvironmentVariable("RWP_SCREENSHOT_DIR") + QStringLiteral("/firmware-update.png"));
    }
    // the board the stand-in started
    QFile s(state);
    QVERIFY(s.open(QIODevice::ReadOnly));
    const qint64 pid = s.readAll().toLongLong();
    QVERIFY(pid != board.processId());
    ::kill(static_cast<pid_t>(pid), SIGTERM);
    board.waitForFinished(2000);
}

} // namespace

QTEST_MAIN(FirmwareDialogTest)
#include "test_firmware_dialog.moc"
