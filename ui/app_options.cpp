#include "ui/app_options.hpp"

#include "ui/language.hpp"

#include <QCommandLineParser>
#include <QRegularExpression>

namespace rwp::ui {

std::optional<AppOptions> parseAppOptions(const QStringList& args, QString* error, bool* exitOk) {
    *exitOk = false;
    QCommandLineParser p;
    p.setApplicationDescription(QStringLiteral(
        "RWP Bench: lab bench for the reaction wheel pendulum (LQR + CBF safety filter).\n"
        "Without arguments it offers the serial ports it found and the offline demo."));
    const QCommandLineOption help = p.addHelpOption();
    const QCommandLineOption version = p.addVersionOption();
    const QCommandLineOption demo(QStringLiteral("demo"), QStringLiteral("Start on the simulated plant (offline demo)."));
    const QCommandLineOption port(QStringLiteral("port"), QStringLiteral("Connect to a serial port or PTY (e.g. /dev/ttyACM0, /dev/pts/3)."), QStringLiteral("PATH"));
    const QCommandLineOption replay(QStringLiteral("replay"), QStringLiteral("Open a recording."), QStringLiteral("FILE.csv"));
    const QCommandLineOption record(QStringLiteral("record"), QStringLiteral("Record to FILE.csv from the first sample on."), QStringLiteral("FILE.csv"));
    const QCommandLineOption quit(QStringLiteral("quit-after"), QStringLiteral("Stop the recording and quit after SECONDS."), QStringLiteral("SECONDS"));
    const QCommandLineOption window(QStringLiteral("window"), QStringLiteral("Plot window length."), QStringLiteral("SECONDS"));
    const QCommandLineOption units(QStringLiteral("units"), QStringLiteral("Angle unit: rad or deg."), QStringLiteral("rad|deg"));
    const QCommandLineOption mode(QStringLiteral("mode"), QStringLiteral("Switch to this mode once connected."), QStringLiteral("lqr|ccbf|dcbf"));
    const QCommandLineOption tab(QStringLiteral("tab"), QStringLiteral("Start on this view."), QStringLiteral("signals|phase"));
    const QCommandLineOption shot(QStringLiteral("screenshot"), QStringLiteral("Save a picture of the window after --screenshot-after seconds, then quit."), QStringLiteral("FILE.png"));
    const QCommandLineOption shotAfter(QStringLiteral("screenshot-after"), QStringLiteral("Delay of --screenshot (default 6)."), QStringLiteral("SECONDS"));
    const QCommandLineOption size(QStringLiteral("size"), QStringLiteral("Window size."), QStringLiteral("WxH"));
    const QCommandLineOption speed(QStringLiteral("speed"), QStringLiteral("Demo: simulated seconds per second (default 1)."), QStringLiteral("FACTOR"));
    const QCommandLineOption noSettings(QStringLiteral("no-settings"), QStringLiteral("Neither read nor write the saved settings."));
    const QCommandLineOption guide(QStringLiteral("guide"), QStringLiteral("Open the guide (F1) at start; with --screenshot, the guide is pictured."));
    const QCommandLineOption alpha0(QStringLiteral("demo-alpha0"), QStringLiteral("Demo: the pendulum's start angle (default 0.069; beyond fallen_alpha, 0.5, arming is refused)."), QStringLiteral("RAD"));
    const QCommandLineOption set(QStringLiteral("set"), QStringLiteral("Once connected, edit this parameter (table name, SI unit) and apply it, e.g. wheel_overspeed=10; repeatable."), QStringLiteral("NAME=VALUE"));
    const QCommandLineOption lang(QStringLiteral("lang"), QStringLiteral("Language of the window: en or pt_BR (default: Help > Language, else the system locale)."), QStringLiteral("en|pt_BR"));
    p.addOptions({demo, port, replay, record, quit, window, units, mode, tab, shot, shotAfter, size, speed, noSettings, guide, lang, alpha0, set});
    if (!p.parse(args)) {
        *error = p.errorText();
        return std::nullopt;
    }
    if (p.isSet(help)) {
        *error = p.helpText();
        // parsed before any QCoreApplication exists (no display needed): Qt cannot know the name
        error->replace(QStringLiteral("<executable_name>"), QStringLiteral("rwpbench"));
        *exitOk = true;
        return std::nullopt;
    }
    if (p.isSet(version)) {
        *error = QStringLiteral("rwpbench %1").arg(QStringLiteral(RWP_APP_VERSION));
        *exitOk = true;
        return std::nullopt;
    }
    if (!p.positionalArguments().isEmpty()) {
        *error = QStringLiteral("unexpected argument: %1").arg(p.positionalArguments().first());
        return std::nullopt;
    }
    AppOptions o;
    o.demo = p.isSet(demo);
    o.port = p.value(port);
    o.replay = p.value(replay);
    o.record = p.value(record);
    o.noSettings = p.isSet(noSettings);
    o.guide = p.isSet(guide);
    if (p.isSet(lang)) {
        o.lang = normalizeLanguage(p.value(lang));
        if (o.lang.isEmpty()) {
            *error = QStringLiteral("--lang: one of %1, got '%2'").arg(availableLanguages().join(QStringLiteral(", ")), p.value(lang));
            return std::nullopt;
        }
    }
    const int sources = (o.demo ? 1 : 0) + (o.port.isEmpty() ? 0 : 1) + (o.replay.isEmpty() ? 0 : 1);
    if (sources > 1) {
        *error = QStringLiteral("--demo, --port and --replay exclude each other");
        return std::nullopt;
    }
    if (!o.record.isEmpty() && !o.record.endsWith(QStringLiteral(".csv"))) {
        *error = QStringLiteral("--record: the file name must end in .csv");
        return std::nullopt;
    }
    auto number = [&](const QCommandLineOption& opt, double lo, double hi, double* out) {
        if (!p.isSet(opt)) {
            return true;
        }
        bool ok = false;
        const double v = p.value(opt).toDouble(&ok);
        if (!ok || !(v >= lo && v <= hi)) {
            *error = QStringLiteral("--%1: expected a number in [%2, %3], got '%4'")
                         .arg(opt.names().first()).arg(lo).arg(hi).arg(p.value(opt));
            return false;
        }
        *out = v;
        return true;
    };
    if (!number(quit, 0.0, 1e7, &o.quitAfter) || !number(window, 0.5, 720.0, &o.windowSeconds) ||
        !number(shotAfter, 0.0, 3600.0, &o.screenshotAfter) || !number(speed, 0.01, 100.0, &o.speed)) {
        return std::nullopt;
    }
    if (p.isSet(alpha0)) {
        double a = 0.0;
        if (!number(alpha0, -1.5, 1.5, &a)) {
            return std::nullopt;
        }
        o.demoAlpha0 = a;
    }
    for (const QString& nv : p.values(set)) {
        const qsizetype eq = nv.indexOf(QLatin1Char('='));
        const QByteArray name = nv.left(eq).toLatin1();
        const protocol::ParamInfo* info = eq > 0 ? protocol::findParamByName(name.constData()) : nullptr;
        bool ok = false;
        const float v = info != nullptr ? nv.mid(eq + 1).toFloat(&ok) : 0.0f;
        if (info == nullptr || !ok || protocol::validateValue(*info, v) != protocol::ParamStatus::Ok) {
            *error = info == nullptr ? QStringLiteral("--set %1: expected NAME=VALUE with a parameter name of the table").arg(nv)
                                     : QStringLiteral("--set %1: expected a number in [%2, %3] %4")
                                           .arg(nv).arg(static_cast<double>(info->minValue))
                                           .arg(static_cast<double>(info->maxValue)).arg(QString::fromLatin1(info->unit));
            return std::nullopt;
        }
        o.params.emplace_back(info->id, v);
    }
    if (p.isSet(units)) {
        const QString u = p.value(units);
        if (u != QLatin1String("rad") && u != QLatin1String("deg")) {
            *error = QStringLiteral("--units: rad or deg");
            return std::nullopt;
        }
        o.degrees = u == QLatin1String("deg");
    }
    if (p.isSet(mode)) {
        const QString m = p.value(mode);
        if (m == QLatin1String("lqr")) {
            o.mode = protocol::ControlMode::LqrOnly;
        } else if (m == QLatin1String("ccbf")) {
            o.mode = protocol::ControlMode::LqrContinuousCbf;
        } else if (m == QLatin1String("dcbf")) {
            o.mode = protocol::ControlMode::LqrDiscreteCbf;
        } else {
            *error = QStringLiteral("--mode: lqr, ccbf or dcbf");
            return std::nullopt;
        }
    }
    if (p.isSet(tab)) {
        o.tab = p.value(tab);
        if (o.tab != QLatin1String("signals") && o.tab != QLatin1String("phase")) {
            *error = QStringLiteral("--tab: signals or phase");
            return std::nullopt;
        }
    }
    o.screenshot = p.value(shot);
    if (p.isSet(size)) {
        const QRegularExpression re(QStringLiteral("^(\\d+)x(\\d+)$"));
        const QRegularExpressionMatch m = re.match(p.value(size));
        if (!m.hasMatch()) {
            *error = QStringLiteral("--size: WxH, e.g. 1280x720");
            return std::nullopt;
        }
        o.size = QSize(m.captured(1).toInt(), m.captured(2).toInt());
    }
    return o;
}

} // namespace rwp::ui
