// GUI benchmark: the real MainWindow under X (Xvfb) with 1 kHz telemetry (issue 25).
//   1. 10 s scrolling window, 4 plots (alpha + ref, barrier, u + u_nom + marks, wheel)
//   2. the full 10-minute history visible (600 s prefilled at 1 kHz + the live data)
//      (1 and 2 alternate --rounds times, so a busy machine weighs on both alike)
//   3. the phase portrait tab (live)
//   4. the view paused while the telemetry goes on (nothing may be drawn)
//   5. replay of a 10-minute recording (the prefilled history written as a file) at 1x, the
//      whole file in view; its phase portrait (the recorded pendulum swings, with measured
//      dots); then the replay paused (at rest: nothing may be drawn)
// For each: replot time per frame (median, p95, max), frames drawn per second, GUI-thread CPU,
// the longest busy stretch of the GUI thread and the longest gap of a 5 ms timer in it, gaps
// > 50 ms and > 100 ms, frames lost on the link. It prints the ratio of the replot medians
// full history / 10 s window; --check-ratio R makes the exit status 3 when it exceeds R (CI
// checks that ratio, never an absolute time).
// Telemetry source: rwp-fw-sil over its PTY (SerialLink, the real path) when available, else
// the in-process SimulatedLink (--source demo).
#include "device/links/link.hpp"
#include "device/links/playback.hpp"
#include "device/recording/sample.hpp"
#include "device/links/simulated_link.hpp"
#include "ui/ab_cursors.hpp"
#include "ui/app_options.hpp"
#include "ui/lab_tools.hpp"
#include "ui/main_window.hpp"
#include "ui/phase_portrait.hpp"
#include "ui/signal_plots.hpp"

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFileInfo>
#include <QProcess>
#include <QTemporaryDir>
#include <QThread>
#include <QTimer>

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

std::uint64_t linkLoss(const rwp::links::Link* link) {
    if (link == nullptr) return 0;
    const rwp::links::LinkStats s = link->stats();
    return s.badFrames + s.lostBySeqGap + s.readOverflows + s.firmwareTxDropped;
}

/// What one view measured, summed over its rounds.
struct Measure {
    std::vector<double> replotMs;
    std::uint64_t frames = 0;
    double seconds = 0, guiCpuS = 0, procCpuS = 0;
    double stallMs = 0;      ///< longest wall-clock gap between 5 ms ticks, minus 5 ms
    double busyMs = 0;       ///< most GUI-thread CPU within one tick gap
    double busyInStallMs = 0; ///< GUI-thread CPU within the longest gap
    int gaps50 = 0, gaps100 = 0;
    std::uint64_t samples = 0, lost = 0, reconnects = 0;
    bool linkDropped = false; ///< the link left Connected during the measure
    double notConnectedMs = 0; ///< time seen in another state than Connected
    std::size_t points = 0;

    [[nodiscard]] double median() const { return percentile(replotMs, 0.5); }
    [[nodiscard]] double fps() const { return seconds > 0 ? static_cast<double>(frames) / seconds : 0.0; }
    [[nodiscard]] double guiCpu() const { return seconds > 0 ? 100.0 * guiCpuS / seconds : 0.0; }
};

/// Runs the event loop for `seconds` and adds what the window did to m.
void measure(rwp::ui::MainWindow& w, double seconds, Measure& m, bool phase) {
    w.frameStats().reset();
    QElapsedTimer wall;
    QElapsedTimer gap;
    double cpuPrev = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    QTimer probe;
    probe.setTimerType(Qt::PreciseTimer);
    probe.setInterval(5);
    bool dropped = false;
    QObject::connect(&probe, &QTimer::timeout, [&] {
        const double g = static_cast<double>(gap.nsecsElapsed()) * 1e-6 - 5.0;
        const double cpuNow = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
        const double busy = (cpuNow - cpuPrev) * 1e3;
        cpuPrev = cpuNow;
        if (g > m.stallMs) {
            m.stallMs = g;
            m.busyInStallMs = busy;
        }
        m.busyMs = std::max(m.busyMs, busy);
        m.gaps50 += g > 50.0 ? 1 : 0;
        m.gaps100 += g > 100.0 ? 1 : 0;
        const rwp::links::Link* l = w.link();
        const bool off = l == nullptr || l->state() != rwp::links::LinkState::Connected;
        dropped = dropped || off;
        m.notConnectedMs += off ? g + 5.0 : 0.0;
        gap.restart();
    });
    const std::uint64_t samples0 = w.history().store().endIndex();
    const std::uint64_t lost0 = linkLoss(w.link());
    const std::uint64_t reconnects0 = w.link() != nullptr ? w.link()->stats().reconnects : 0;
    const double gui0 = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    const double proc0 = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
    wall.start();
    gap.start();
    probe.start();
    QEventLoop loop;
    QTimer::singleShot(static_cast<int>(seconds * 1000.0), &loop, &QEventLoop::quit);
    loop.exec();
    probe.stop();
    m.seconds += static_cast<double>(wall.nsecsElapsed()) * 1e-9;
    m.guiCpuS += cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - gui0;
    m.procCpuS += cpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - proc0;
    const std::vector<double>& ms = w.frameStats().replotMs;
    m.replotMs.insert(m.replotMs.end(), ms.begin(), ms.end());
    m.frames += w.frameStats().frames;
    m.samples += w.history().store().endIndex() - samples0;
    m.lost += linkLoss(w.link()) - lost0;
    m.reconnects += (w.link() != nullptr ? w.link()->stats().reconnects : 0) - reconnects0;
    m.linkDropped = m.linkDropped || dropped;
    m.points = phase ? static_cast<std::size_t>(w.phasePortrait()->trajectoryDrawnPoints() +
                                                w.phasePortrait()->measuredDotCount())
                     : w.signalPlots()->lastPointCount();
}

void print(const char* name, const Measure& r) {
    const double maxMs = r.replotMs.empty() ? 0.0 : *std::max_element(r.replotMs.begin(), r.replotMs.end());
    std::printf("%-32s replot median %6.2f ms  p95 %6.2f  max %6.2f  (%llu frames in %.0f s)\n", name, r.median(),
                percentile(r.replotMs, 0.95), maxMs, static_cast<unsigned long long>(r.frames), r.seconds);
    std::printf("%-32s frames %5.1f /s  GUI thread CPU %5.1f %%  process %5.1f %%  points/frame %zu\n", "", r.fps(),
                r.guiCpu(), r.seconds > 0 ? 100.0 * r.procCpuS / r.seconds : 0.0, r.points);
    std::printf("%-32s longest busy stretch %5.1f ms; longest 5 ms-timer gap %6.1f ms (busy %4.1f ms of it); "
                "gaps > 50 ms: %d, > 100 ms: %d\n",
                "", r.busyMs, r.stallMs, r.busyInStallMs, r.gaps50, r.gaps100);
    std::printf("%-32s telemetry %6.0f samples/s, frames lost on the link %llu", "",
                r.seconds > 0 ? static_cast<double>(r.samples) / r.seconds : 0.0, static_cast<unsigned long long>(r.lost));
    if (r.linkDropped) {
        std::printf(", the link not Connected for %.0f ms (%llu reconnects)", r.notConnectedMs,
                    static_cast<unsigned long long>(r.reconnects));
    }
    std::printf("\n");
}

void screenshot(rwp::ui::MainWindow& w, const QString& dir, const char* name) {
    if (dir.isEmpty()) return;
    QDir().mkpath(dir);
    const QString path = QDir(dir).filePath(QString::fromLatin1(name));
    if (w.grab().save(path)) std::printf("screenshot: %s\n", qPrintable(path));
}

/// Waits (running the event loop) until pred() or timeoutMs.
template <typename Pred> bool waitFor(Pred pred, int timeoutMs) {
    QElapsedTimer t;
    t.start();
    while (!pred() && t.elapsed() < timeoutMs) {
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    }
    return pred();
}

struct Check {
    int failed = 0;
    void operator()(bool ok, const char* what) {
        std::printf("  [%s] %s\n", ok ? "met" : "NOT met", what);
        failed += ok ? 0 : 1;
    }
};

} // namespace

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("rwp-bench"));
    double seconds = 60.0;
    double fullSeconds = -1.0;
    double phaseSeconds = -1.0;
    double replaySeconds = -1.0;
    double restSeconds = 5.0;
    int rounds = 1;
    double checkRatio = 0.0;
    bool ratioOnly = false;
    QString source = QStringLiteral("sil");
    QString shots;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool more = i + 1 < argc;
        if (a == "--seconds" && more) seconds = std::atof(argv[++i]);
        else if (a == "--full-seconds" && more) fullSeconds = std::atof(argv[++i]);
        else if (a == "--phase-seconds" && more) phaseSeconds = std::atof(argv[++i]);
        else if (a == "--replay-seconds" && more) replaySeconds = std::atof(argv[++i]);
        else if (a == "--rest-seconds" && more) restSeconds = std::atof(argv[++i]);
        else if (a == "--rounds" && more) rounds = std::max(1, std::atoi(argv[++i]));
        else if (a == "--check-ratio" && more) checkRatio = std::atof(argv[++i]);
        else if (a == "--ratio-only") ratioOnly = true;
        else if (a == "--source" && more) source = QString::fromLocal8Bit(argv[++i]);
        else if (a == "--screenshots" && more) shots = QString::fromLocal8Bit(argv[++i]);
        else if (a == "-platform" && more) ++i;
        else {
            std::fprintf(stderr,
                         "usage: rwp_bench_gui [--seconds S] [--full-seconds S] [--phase-seconds S] [--replay-seconds S]\n"
                         "                     [--rest-seconds S] [--rounds N] [--ratio-only] [--check-ratio R]\n"
                         "                     [--source sil|demo] [--screenshots DIR]\n");
            return 1;
        }
    }
    fullSeconds = fullSeconds >= 0.0 ? fullSeconds : seconds;
    phaseSeconds = phaseSeconds >= 0.0 ? phaseSeconds : seconds;
    replaySeconds = replaySeconds >= 0.0 ? replaySeconds : seconds;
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
    w.setSummaryDialogs(false);
    w.show();
    auto stopSil = [&sil] {
        if (sil.state() != QProcess::NotRunning) {
            sil.terminate();
            sil.waitForFinished(2000);
        }
    };

    if (!pty.isEmpty()) {
        std::printf("source: rwp-fw-sil on %s (SerialLink)\n", qPrintable(pty));
        w.connectPort(pty);
    } else {
        std::printf("source: SimulatedLink (in-process; its plant thread counts in process CPU)\n");
        w.startDemo();
    }
    if (!waitFor([&] { return w.history().lastTime() >= 0.5; }, 10000)) {
        std::fprintf(stderr, "no telemetry\n");
        stopSil();
        return 2;
    }
    // 10 minutes of history before the live data, as if the bench had run that long (the link
    // is connected first: connecting clears the history).
    {
        constexpr double kDt = 0.001; // 1 kHz
        constexpr int kN = 600000;
        const double tLive = w.history().lastTime();
        w.history().clear();
        rwp::recording::Sample s;
        s.mode = rwp::protocol::ControlMode::LqrContinuousCbf;
        s.supervisor = rwp::protocol::SupervisorState::Armed;
        for (int i = 0; i < kN; ++i) {
            const double t = tLive - 600.0 + static_cast<double>(i) * kDt;
            s.t_s = t;
            s.tick = static_cast<std::uint32_t>(i);
            s.alpha = static_cast<float>(0.06 * std::sin(3.1 * t) + 0.002 * std::sin(97.0 * t));
            s.alphaDot = static_cast<float>(0.186 * std::cos(3.1 * t));
            // the encoder's view: 4096 counts per turn, its backward-Euler rate
            const double counts = 4096.0 / (2.0 * 3.14159265358979323846);
            const double q = std::round(static_cast<double>(s.alpha) * counts) / counts;
            const double qPrev = std::round((0.06 * std::sin(3.1 * (t - kDt)) + 0.002 * std::sin(97.0 * (t - kDt))) * counts) / counts;
            s.alphaMeasured = static_cast<float>(q);
            s.alphaDotMeasured = static_cast<float>((q - qPrev) / kDt);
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
    // those 10 minutes as a recording, for the replay (written now: the live data to come
    // pushes the oldest samples out of the history)
    QTemporaryDir dir;
    const QString file = dir.filePath(QStringLiteral("ten-minutes.csv"));
    if (!ratioOnly) {
        w.signalPlots()->showRange(w.history().firstTime(), w.history().firstTime() + 600.0 - 0.0005);
        QString why;
        if (!w.exportCsv(file, true, &why)) {
            std::fprintf(stderr, "export failed: %s\n", qPrintable(why));
            stopSil();
            return 2;
        }
        w.signalPlots()->setLive(true);
    }

    // 1 + 2: the 10 s window and the whole history, alternating
    Measure win;
    Measure full;
    for (int r = 0; r < rounds; ++r) {
        w.setWindowLength(10.0);
        measure(w, seconds / rounds, win, false);
        if (r == 0) screenshot(w, shots, "bench-10s-window.png");
        w.setWindowLength(720.0); // everything held: 10 min of history + the live part
        measure(w, fullSeconds / rounds, full, false);
        if (r == 0) screenshot(w, shots, "bench-full-history.png");
    }
    print("10 s window, 4 plots:", win);
    std::printf("history: %.0f s visible (%zu samples)\n", w.signalPlots()->viewEnd() - w.signalPlots()->viewStart(),
                w.history().store().size());
    print("full 10-minute history:", full);
    const double ratio = win.median() > 0.0 ? full.median() / win.median() : 0.0;
    std::printf("replot median ratio full history / 10 s window: %.2f\n", ratio);

    Measure phase;
    Measure paused;
    Measure replay;
    Measure phaseReplay;
    Measure rest;
    if (!ratioOnly) {
        // 3: the phase portrait
        w.setWindowLength(10.0);
        w.showPhasePortrait(true);
        measure(w, phaseSeconds, phase, true);
        screenshot(w, shots, "bench-phase-portrait.png");
        print("phase portrait (live):", phase);
        w.showPhasePortrait(false);
        // 4: the view paused while the telemetry goes on
        w.setWindowLength(720.0);
        waitFor([] { return false; }, 200);
        w.signalPlots()->setLive(false);
        waitFor([] { return false; }, 200); // the one frame that shows "paused"
        measure(w, restSeconds, paused, false);
        print("view paused, telemetry on:", paused);
        w.signalPlots()->setLive(true);

        // 5: replay of the 10-minute history written as a recording
        QString why;
        stopSil();
        if (!w.openReplay(file, &why)) {
            std::fprintf(stderr, "replay failed: %s\n", qPrintable(why));
            return 2;
        }
        rwp::links::PlaybackControl* play = w.link() != nullptr ? w.link()->playback() : nullptr;
        if (play == nullptr || !waitFor([&] { return !w.history().empty(); }, 10000)) {
            std::fprintf(stderr, "replay did not start\n");
            return 2;
        }
        w.setWindowLength(720.0);
        // fast forward to the last replaySeconds + 2 s of the file, then 1x with all of it in view
        const double fileEnd = play->seekEnd();
        play->setSpeed(200.0);
        const double left = replaySeconds + phaseSeconds + 3.0; // [s] of the file played at 1x
        waitFor([&] { return w.history().lastTime() >= fileEnd - left - 60.0; }, 60000);
        play->setSpeed(10.0); // slower near the end: a busy machine must not overshoot it
        waitFor([&] { return w.history().lastTime() >= fileEnd - left; }, 60000);
        play->setSpeed(1.0);
        waitFor([] { return false; }, 500);
        measure(w, replaySeconds, replay, false);
        screenshot(w, shots, "bench-replay.png");
        std::printf("replay: %.0f s of the file in the plot history\n", w.history().lastTime() - w.history().firstTime());
        print("replay 1x, whole file in view:", replay);
        // the phase portrait of the replay: the recorded pendulum swings, with its measurements
        w.showPhasePortrait(true);
        measure(w, phaseSeconds, phaseReplay, true);
        screenshot(w, shots, "bench-phase-portrait-replay.png");
        print("phase portrait (replay 1x):", phaseReplay);
        w.showPhasePortrait(false);
        play->pause();
        waitFor([] { return false; }, 200);
        measure(w, restSeconds, rest, false);
        print("replay paused (at rest):", rest);
        if (!shots.isEmpty()) { // the A/B cursors on the whole file, for the eye
            if (auto* lab = w.findChild<rwp::ui::LabTools*>(); lab != nullptr) {
                lab->cursors()->setCursor(0, w.history().firstTime() + 200.0);
                lab->cursors()->setCursor(1, w.history().firstTime() + 400.0);
                waitFor([] { return false; }, 300);
                w.refreshNow();
                screenshot(w, shots, "bench-cursors.png");
            }
        }
    }

    double load[3] = {0, 0, 0};
    if (getloadavg(load, 3) > 0) {
        std::printf("machine load average: %.2f %.2f %.2f on %d cores; peak RSS %.1f MB\n", load[0], load[1], load[2],
                    QThread::idealThreadCount(), peakRssMb());
    }
    std::printf("targets (issue 25; on a quiet machine):\n");
    Check check;
    check(full.median() <= 4.0, "full history: replot median <= 4 ms");
    check(ratio <= 1.5, "full history within 1.5x of the 10 s window (replot median)");
    check(win.fps() >= 57.0 && full.fps() >= 57.0, "60 frames/s in both (>= 57 measured)");
    check(win.guiCpu() <= 25.0 && full.guiCpu() <= 25.0, "GUI thread <= 25 % of a core at 1 kHz telemetry");
    check(win.gaps50 == 0 && full.gaps50 == 0, "no gap > 50 ms");
    check(win.lost == 0 && full.lost == 0 && !win.linkDropped && !full.linkDropped, "no link loss");
    if (!ratioOnly) {
        check(phase.median() <= 4.0 && phase.fps() >= 57.0 && phase.guiCpu() <= 25.0 && phase.gaps50 == 0,
              "phase portrait: median <= 4 ms, 60 frames/s, GUI <= 25 %, no gap > 50 ms");
        check(phaseReplay.median() <= 4.0 && phaseReplay.fps() >= 57.0 && phaseReplay.guiCpu() <= 25.0 &&
                  phaseReplay.gaps50 == 0,
              "phase portrait of the replay: median <= 4 ms, 60 frames/s, GUI <= 25 %, no gap > 50 ms");
        check(replay.median() <= 4.0 && replay.fps() >= 57.0 && replay.guiCpu() <= 25.0 && replay.gaps50 == 0,
              "replay: median <= 4 ms, 60 frames/s, GUI <= 25 %, no gap > 50 ms");
        check(win.gaps100 == 0 && full.gaps100 == 0 && phase.gaps100 == 0 && replay.gaps100 == 0,
              "under load: no gap > 100 ms");
        check(paused.frames == 0 && rest.frames == 0, "nothing drawn while paused or at rest");
    }
    if (checkRatio > 0.0) {
        const bool ok = ratio <= checkRatio;
        std::printf("check: replot median ratio %.2f %s %.2f\n", ratio, ok ? "<=" : ">", checkRatio);
        stopSil();
        return ok ? 0 : 3;
    }
    stopSil();
    return 0;
}
