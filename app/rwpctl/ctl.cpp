#include "app/rwpctl/ctl.hpp"

#include "app/rwpctl/support.hpp"

#include "core/platform/platform.hpp"
#include "core/protocol/params.hpp"
#include "device/recording/csv_writer.hpp"
#include "device/links/link_recording.hpp"
#include "device/lab/experiment.hpp"
#include "device/lab/experiment_report.hpp"
#include "device/recording/recorder.hpp"
#include "device/links/serial_link.hpp"
#include "device/links/serial_transport.hpp"
#include "device/links/simulated_link.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSocketNotifier>
#include <QTimer>

#include <atomic>
#include <chrono>
#include <thread>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <utility>

namespace rwp::ctl {

int run(const QStringList& argv) {
    Options o;
    try {
        o = parseArgs(argv);
    } catch (const UsageError& e) {
        std::fprintf(stderr, "rwpctl: %s\n%s", e.message.toUtf8().constData(), kUsage);
        return kExitUsage;
    }
    if (o.command == QStringLiteral("help")) {
        std::fputs(kUsage, stdout);
        return kExitOk;
    }
    Output out(o.json);
    out.obj.insert(QStringLiteral("command"), o.command);

    // everything that can be refused without a board is checked before connecting
    lab::Experiment exp;
    QStringList locked;
    if (o.command == QStringLiteral("experiment")) {
        lab::ExperimentError err;
        if (!lab::loadExperimentFile(o.args.front(), exp, err)) {
            out.error(err.toString());
            return out.finish(kExitUsage);
        }
        int code = kExitOk;
        locked = lockedFromInstructor(o, out, code);
        if (code != kExitOk) {
            return out.finish(code);
        }
        QStringList all = exp.locked;
        all << locked;
        const QStringList v = lab::lockedViolations(exp, all);
        if (!v.isEmpty()) {
            out.error(QStringLiteral("refused, nothing sent: ") + v.join(QStringLiteral("; ")));
            return out.finish(kExitRefused);
        }
    }

    // the results file's directory exists and takes a file before anything is sent
    std::unique_ptr<ResultFile> resultFile;
    if (o.command == QStringLiteral("experiment")) {
        if (!QDir().mkpath(o.out)) {
            out.error(QStringLiteral("cannot create the output directory %1").arg(o.out));
            return out.finish(kExitIo);
        }
        resultFile = std::make_unique<ResultFile>(QDir(o.out).filePath(QStringLiteral("experiment.json")));
        QString why;
        if (!resultFile->open(&why)) {
            out.error(why);
            return out.finish(kExitIo);
        }
    }

    platform::installStopHandler();
    std::unique_ptr<QSocketNotifier> notifier;
    if (platform::stopWakeFd() >= 0) { // wakes the event loop at once (POSIX)
        notifier = std::make_unique<QSocketNotifier>(platform::stopWakeFd(), QSocketNotifier::Read);
        QObject::connect(notifier.get(), &QSocketNotifier::activated, [] { platform::drainStopWake(); });
    }

    // one client per port (docs/device.md "A second client"): refused at once, in words
    QString holder;
    if (!o.port.isEmpty() && links::serialPortInUse(o.port, &holder)) {
        out.error(QStringLiteral("cannot connect to %1: %2, by %3").arg(o.port, QString::fromLatin1(links::kPortInUse), holder));
        return out.finish(kExitLink);
    }
    std::unique_ptr<Link> link = makeLink(o);
    BoardWatch watch(*link);
    int code = connectLink(*link, watch, o, out);
    if (code == kExitOk) {
        if (o.command == QStringLiteral("info")) {
            code = cmdInfo(*link, watch, out);
        } else if (o.command == QStringLiteral("get")) {
            code = cmdGet(*link, o, out);
        } else if (o.command == QStringLiteral("set")) {
            code = cmdSet(*link, o, out);
        } else if (o.command == QStringLiteral("mode")) {
            code = cmdMode(*link, o, out);
        } else if (o.command == QStringLiteral("arm")) {
            code = cmdArm(*link, watch, o, out);
        } else if (o.command == QStringLiteral("disarm")) {
            code = cmdDisarm(*link, out);
        } else if (o.command == QStringLiteral("clear-fault")) {
            code = cmdClearFault(*link, watch, o, out);
        } else if (o.command == QStringLiteral("record")) {
            code = cmdRecord(*link, watch, o, out);
        } else if (o.command == QStringLiteral("experiment")) {
            code = cmdExperiment(*link, o, out, exp, locked, *resultFile);
        }
    }
    link->close();
    return out.finish(code);
}

} // namespace rwp::ctl
