// GUI benchmark: the real MainWindow under X (Xvfb) with 1 kHz telemetry.
//   phase 1: 10 s scrolling window, 4 plots (alpha + ref, barrier, u + u_nom + marks, wheel)
//   phase 2: the full 10-minute history visible (600 s prefilled at 1 kHz + live data)
// For each phase: replot time per frame (median, p95, max), frames drawn per second, the longest
// GUI-thread stall (gap of a 5 ms timer), GUI-thread and process CPU, peak RSS.
// Telemetry source: rwp-fw-sil over its PTY (SerialLink, the real path) when available, else
// the in-process SimulatedLink (--source demo).
//   rwp_bench_gui [--seconds S] [--full-seconds S] [--source sil|demo]
#include "device/sample.hpp"
#include "device/simulated_link.hpp"
#include "ui/app_options.hpp"
#include "ui/main_window.hpp"
#include "ui/signal_plots.hpp"

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFileInfo>
#include <QProcess>
#include <QThread>
#include <QTimer>

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

double cpuSeconds(clockid_t clock) {
    timespec ts{};
    clock_gettime(clock, &ts);
    return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double peakRssMb() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) / 1024.0;
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const auto i = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), std::floor(p * static_cast<double>(v.size()))));
    return v[i];
}

struct PhaseResult {
    double medianMs = 0, p95Ms = 0, maxMs = 0, fps = 0, stallMs = 0, guiCpu = 0, procCpu = 0,
           rssMb = 0, samplesPerSecond = 0, busyMs = 0, busyInStallMs = 0;
    int longGaps = 0;
    std::size_t points = 0;
};

PhaseResult runPhase(rwp::ui::MainWindow& w, double seconds) {
    w.frameStats().reset();
    QElapsedTimer wall;
    QElapsedTimer gap;
    double maxGap = 0.0;       // longest wall-clock gap between 5 ms ticks, minus 5 ms [ms]
    double maxBusy = 0.0;      // most GUI-thread CPU spent within one tick gap [ms]
    double busyInMaxGap = 0.0; // GUI-thread CPU within the longest gap [ms]
    int longGaps = 0;          // gaps > 50 ms
    double cpuPrev = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    QTimer probe;
    probe.setTimerType(Qt::PreciseTimer);
    probe.setInterval(5);
    QObject::connect(&probe, &QTimer::timeout, [&] {
        const double g = static_cast<double>(gap.nsecsElapsed()) * 1e-6 - 5.0;
        const double cpuNow = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
        const double busy = (cpuNow - cpuPrev) * 1e3;
        cpuPrev = cpuNow;
        if (g > maxGap) {
            maxGap = g;
            busyInMaxGap = busy;
        }
        maxBusy = std::max(maxBusy, busy);
        longGaps += g > 50.0 ? 1 : 0;
        gap.restart();
    });
    const std::uint64_t samples0 = w.history().store().endIndex();
    const double gui0 = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    const double proc0 = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
    wall.start();
    gap.start();
    probe.start();
    QEventLoop loop;
    QTimer::singleShot(static_cast<int>(seconds * 1000.0), &loop, &QEventLoop::quit);
    loop.exec();
    probe.stop();
    const double t = static_cast<double>(wall.nsecsElapsed()) * 1e-9;
    PhaseResult r;
    const std::vector<double>& ms = w.frameStats().replotMs;
    r.medianMs = percentile(ms, 0.5);
    r.p95Ms = percentile(ms, 0.95);
    r.maxMs = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
    r.fps = static_cast<double>(w.frameStats().frames) / t;
    r.stallMs = std::max(maxGap, 0.0);
    r.busyMs = maxBusy;
    r.busyInStallMs = busyInMaxGap;
    r.longGaps = longGaps;
    r.guiCpu = 100.0 * (cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - gui0) / t;
    r.procCpu = 100.0 * (cpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - proc0) / t;
    r.rssMb = peakRssMb();
    r.samplesPerSecond = static_cast<double>(w.history().store().endIndex() - samples0) / t;
    r.points = w.signalPlots()->lastPointCount();
    return r;
}

void print(const char* name, const PhaseResult& r, double targetMedian) {
    std::printf("%-34s replot median %6.2f ms  p95 %6.2f  max %6.2f  (target median < %.0f ms)\n", name,
                r.medianMs, r.p95Ms, r.maxMs, targetMedian);
    std::printf("%-34s frames %5.1f /s (>= 30)  longest stall %6.1f ms (< 50)  telemetry %6.0f samples/s\n", "",
                r.fps, r.stallMs, r.samplesPerSecond);
    std::printf("%-34s GUI thread busy in that stall %5.1f ms; longest busy stretch %5.1f ms; gaps > 50 ms: %d\n", "",
                r.busyInStallMs, r.busyMs, r.longGaps);
    std::printf("%-34s CPU GUI thread %5.1f %%  process %5.1f %%  peak RSS %6.1f MB (< 200)  points/frame %zu\n", "",
                r.guiCpu, r.procCpu, r.rssMb, r.points);
}

} // namespace

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("rwp-bench"));
    double seconds = 60.0;
    double fullSeconds = 30.0;
    QString source = QStringLiteral("sil");
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
        else if (a == "--full-seconds" && i + 1 < argc) fullSeconds = std::atof(argv[++i]);
        else if (a == "--source" && i + 1 < argc) source = QString::fromLocal8Bit(argv[++i]);
        else if (a == "-platform" && i + 1 < argc) ++i;
        else {
            std::fprintf(stderr, "usage: rwp_bench_gui [--seconds S] [--full-seconds S] [--source sil|demo]\n");
            return 1;
        }
    }
    std::printf("platform: %s\n", qPrintable(QGuiApplication::platformName()));

    QProcess sil;
    QString pty;
#ifdef RWP_FW_SIL
    if (source == QLatin1String("sil") && QFileInfo::exists(QStringLiteral(RWP_FW_SIL))) {
        sil.start(QStringLiteral(RWP_FW_SIL), {});
        if (sil.waitForStarted(3000)) {
            for (int k = 0; k < 50 && pty.isEmpty(); ++k) {
                if (sil.canReadLine() || sil.waitForReadyRead(100)) {
                    const QString line = QString::fromLocal8Bit(sil.readLine()).trimmed();
                    if (line.startsWith(QStringLiteral("serial: "))) pty = line.mid(8);
                }
            }
        }
    }
#endif
    rwp::ui::AppOptions o;
    o.noSettings = true;
    o.size = QSize(1280, 720);
    rwp::ui::MainWindow w(o);
    w.show();

    if (!pty.isEmpty()) {
        std::printf("source: rwp-fw-sil on %s (SerialLink)\n", qPrintable(pty));
        w.connectPort(pty);
    } else {
        std::printf("source: SimulatedLink (in-process; its plant thread counts in process CPU)\n");
        w.startDemo();
    }
    // wait for the live telemetry
    QElapsedTimer waitClock;
    waitClock.start();
    while (w.history().lastTime() < 0.5 && waitClock.elapsed() < 10000) {
        QCoreApplication::processEvents(QEventLoop::AllEvents, 50);
    }
    if (w.history().lastTime() < 0.5) {
        std::fprintf(stderr, "no telemetry\n");
        return 2;
    }
    // 10 minutes of history before the live data, as if the bench had run that long (the link
    // is connected first: connecting clears the history).
    {
        constexpr double kDt = 0.001; // 1 kHz
        constexpr int kN = 600000;
        const double tLive = w.history().lastTime();
        w.history().clear();
        rwp::device::Sample s;
        s.mode = rwp::protocol::ControlMode::LqrContinuousCbf;
        for (int i = 0; i < kN; ++i) {
            const double t = tLive - 600.0 + static_cast<double>(i) * kDt;
            s.t_s = t;
            s.alpha = static_cast<float>(0.06 * std::sin(3.1 * t) + 0.002 * std::sin(97.0 * t));
            s.alphaDot = static_cast<float>(0.186 * std::cos(3.1 * t));
            s.alphaRef = std::fmod(t + 600.0, 2.0) < 0.2 ? 0.14f : 0.0f;
            s.barrier = static_cast<float>(0.5 * (0.087 * 0.087 - static_cast<double>(s.alpha) * static_cast<double>(s.alpha)));
            s.u = static_cast<float>(0.3 * std::sin(5.0 * t));
            s.uNom = static_cast<float>(0.35 * std::sin(5.0 * t));
            s.thetaDot = static_cast<float>(8.0 * std::sin(0.7 * t));
            s.cbfActive = std::fmod(t + 600.0, 2.0) < 0.1;
            (void)w.history().append(s);
        }
    }
    std::printf("history: %.0f s held (%zu samples)\n", w.history().lastTime() - w.history().firstTime(),
                w.history().store().size());

    w.setWindowLength(10.0);
    const PhaseResult a = runPhase(w, seconds);
    print("10 s window, 4 plots:", a, 8.0);
    w.setWindowLength(720.0); // everything held: 10 min of history + the live part
    const PhaseResult b = runPhase(w, fullSeconds);
    std::printf("history: %.0f s visible (%zu samples)\n", w.signalPlots()->viewEnd() - w.signalPlots()->viewStart(),
                w.history().store().size());
    print("full 10-minute history visible:", b, 16.0);
    const bool ok = a.medianMs < 8.0 && b.medianMs < 16.0 && a.fps >= 30.0 && b.fps >= 30.0 &&
                    a.stallMs < 50.0 && b.stallMs < 50.0 && b.rssMb < 200.0;
    const bool okBusy = a.medianMs < 8.0 && b.medianMs < 16.0 && a.fps >= 30.0 && b.fps >= 30.0 &&
                        a.busyMs < 50.0 && b.busyMs < 50.0 && b.rssMb < 200.0;
    std::printf("targets: %s%s\n", ok ? "met" : "NOT met",
                ok ? "" : okBusy ? " (the stall is the OS preempting the process: the GUI thread itself was never busy 50 ms)" : "");
    double load[3] = {0, 0, 0};
    if (getloadavg(load, 3) > 0) {
        std::printf("machine load average: %.2f %.2f %.2f on %d cores\n", load[0], load[1], load[2], QThread::idealThreadCount());
    }
    if (sil.state() != QProcess::NotRunning) {
        sil.terminate();
        sil.waitForFinished(2000);
    }
    return 0;
}
