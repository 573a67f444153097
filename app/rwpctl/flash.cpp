#include "app/rwpctl/flash.hpp"

#include "app/rwpctl/ctl.hpp"
#include "device/links/firmware_flasher.hpp"

#include <QCoreApplication>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <cstdio>

namespace rwp::ctl {

namespace {

/// Options of every rwpctl command that take a value (to find the command word).
const QStringList kValueOptions = {QStringLiteral("--port"),       QStringLiteral("--speed"),
                                   QStringLiteral("--timeout"),    QStringLiteral("--instructor"),
                                   QStringLiteral("--student"),    QStringLiteral("--out"),
                                   QStringLiteral("--seconds"),    QStringLiteral("--loader")};

const char* kFlashUsage =
    "usage: rwpctl [--port P] [--loader PATH] [--json] flash [FILE.hex]\n"
    "  writes FILE.hex (default: the packaged Teensy 3.2 image) to the Teensy with\n"
    "  teensy_loader_cli, then reconnects on P (default: the Teensy's USB serial port) and\n"
    "  checks that the board runs the image (firmware version, protocol, schema hash)\n"
    "exit codes: 0 flashed and verified, 2 usage, 3 the board did not come back or runs\n"
    "  something else, 4 image unreadable or loader not found, 5 image refused (nothing\n"
    "  written), 6 the loader failed or was interrupted\n";

} // namespace

bool isFlashCommand(const QStringList& argv) {
    for (int i = 1; i < argv.size(); ++i) {
        const QString& a = argv[i];
        if (kValueOptions.contains(a)) {
            ++i;
        } else if (!a.startsWith(QStringLiteral("-"))) {
            return a == QStringLiteral("flash");
        }
    }
    return false;
}

int runFlash(const QStringList& argv) {
    links::FlashOptions o;
    bool json = false;
    QStringList files;
    bool seenCommand = false;
    for (int i = 1; i < argv.size(); ++i) {
        const QString& a = argv[i];
        auto value = [&]() -> QString {
            if (i + 1 >= argv.size()) {
                std::fprintf(stderr, "rwpctl: %s needs a value\n%s", qPrintable(a), kFlashUsage);
                return {};
            }
            return argv[++i];
        };
        if (a == QStringLiteral("--port")) {
            o.port = value();
        } else if (a == QStringLiteral("--loader")) {
            o.loader = value();
        } else if (a == QStringLiteral("--timeout")) {
            bool ok = false;
            const double s = value().toDouble(&ok);
            if (!ok || !(s > 0.0)) {
                std::fprintf(stderr, "rwpctl: --timeout takes a positive number of seconds\n");
                return kExitUsage;
            }
            o.reconnectMs = static_cast<int>(s * 1000.0);
        } else if (a == QStringLiteral("--json")) {
            json = true;
        } else if (a == QStringLiteral("-h") || a == QStringLiteral("--help")) {
            std::fputs(kFlashUsage, stdout);
            return kExitOk;
        } else if (a == QStringLiteral("--demo")) {
            std::fprintf(stderr, "rwpctl: flash writes a real board: give --port (or none to find the Teensy), not --demo\n");
            return kExitUsage;
        } else if (a.startsWith(QStringLiteral("-"))) {
            std::fprintf(stderr, "rwpctl: unknown option %s for flash\n%s", qPrintable(a), kFlashUsage);
            return kExitUsage;
        } else if (!seenCommand) {
            seenCommand = true; // "flash"
        } else {
            files << a;
        }
    }
    if (files.size() > 1) {
        std::fprintf(stderr, "rwpctl: flash takes one image, got %lld\n%s", static_cast<long long>(files.size()), kFlashUsage);
        return kExitUsage;
    }
    o.image = files.isEmpty() ? links::packagedTeensyImage() : files.front();
    if (o.image.isEmpty()) {
        std::fprintf(stderr, "rwpctl: no image given and the packaged one (firmware/rwp-fw-teensy31.hex in the data "
                             "folder) is not installed: give FILE.hex\n");
        return kExitIo;
    }
    if (!QFileInfo(o.image).isFile()) {
        std::fprintf(stderr, "rwpctl: %s: no such file\n", qPrintable(o.image));
        return kExitIo;
    }

    links::FirmwareFlasher flasher;
    QJsonArray stages;
    int lastPercent = -1;
    QObject::connect(&flasher, &links::FirmwareFlasher::stageChanged,
                     [&](links::FirmwareFlasher::Stage s, const QString& text) {
                         QJsonObject st;
                         st.insert(QStringLiteral("stage"), QString::fromLatin1(links::toString(s)));
                         st.insert(QStringLiteral("text"), text);
                         stages.append(st);
                         if (!json && s != links::FirmwareFlasher::Stage::Failed && s != links::FirmwareFlasher::Stage::Done) {
                             std::fprintf(stdout, "%s: %s\n", links::toString(s), qPrintable(text));
                             std::fflush(stdout);
                         }
                     });
    QObject::connect(&flasher, &links::FirmwareFlasher::progress, [&](int p) {
        if (!json && p / 10 != lastPercent / 10) {
            std::fprintf(stderr, "programming: %d %%\n", p);
        }
        lastPercent = p;
    });
    bool ok = false;
    QString message;
    links::FirmwareFlasher::Stage failedAt = links::FirmwareFlasher::Stage::Checking;
    links::FirmwareFlasher::Stage current = links::FirmwareFlasher::Stage::Checking;
    QObject::connect(&flasher, &links::FirmwareFlasher::stageChanged,
                     [&](links::FirmwareFlasher::Stage s, const QString&) {
                         if (s != links::FirmwareFlasher::Stage::Failed) {
                             current = s;
                         }
                     });
    QObject::connect(&flasher, &links::FirmwareFlasher::finished, [&](bool good, const QString& msg) {
        ok = good;
        message = msg;
        failedAt = current;
        QCoreApplication::exit(0);
    });
    flasher.start(o);
    if (flasher.running()) {
        QCoreApplication::exec();
    }

    using S = links::FirmwareFlasher::Stage;
    int code = kExitOk;
    if (!ok) {
        switch (failedAt) {
        case S::Checking: code = flasher.image().error.contains(QStringLiteral("cannot read")) ? kExitIo : kExitRefused; break;
        case S::FindingLoader: code = kExitIo; break;
        case S::Reconnecting:
        case S::Verifying: code = kExitLink; break;
        default: code = kExitAborted; break;
        }
    }
    if (json) {
        QJsonObject out;
        out.insert(QStringLiteral("command"), QStringLiteral("flash"));
        out.insert(QStringLiteral("ok"), ok);
        out.insert(QStringLiteral("image"), o.image);
        out.insert(QStringLiteral("message"), message);
        out.insert(QStringLiteral("stages"), stages);
        out.insert(QStringLiteral("exit_code"), code);
        if (flasher.image().ok) {
            out.insert(QStringLiteral("image_identity"), flasher.image().identity.summary());
        }
        if (ok) {
            out.insert(QStringLiteral("board"), flasher.boardIdentity().summary());
        }
        std::fputs(QJsonDocument(out).toJson(QJsonDocument::Compact).constData(), stdout);
        std::fputc('\n', stdout);
    } else if (ok) {
        std::fprintf(stdout, "%s\n", qPrintable(message));
    } else {
        std::fprintf(stderr, "rwpctl: flash: %s\n", qPrintable(message));
    }
    return code;
}

} // namespace rwp::ctl
