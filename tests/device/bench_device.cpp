// Benchmarks of the host side (label bench; not part of normal runs):
//  1. decode + store throughput: COBS/CRC frame decoding, TELEMETRY decoding, Sample conversion
//     and the bounded SampleStore, on one core [frames/s];
//  2. end-to-end latency firmware tick -> sample available in the GUI (main) thread over the PTY
//     with rwp-fw-sil (median, p99);
//  3. the simulated link (the firmware on the simulated board, in-process): CPU of its worker
//     thread at speed factor 1 (1 kHz telemetry), and a 10 s scenario free-running.
#include "core/protocol/protocol.hpp"

#include "device/recording/sample_store.hpp"
#include "device/links/simulated_link.hpp"
#include "serial_test_common.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <sstream>

#include <QDir>

using namespace rwp::links;
using namespace rwp::recording;
using namespace rwp::test;
namespace proto = rwp::protocol;

TEST(Bench, DecodeAndStoreThroughput) {
    constexpr int kFrames = 200000;
    std::vector<std::uint8_t> wire;
    wire.reserve(static_cast<std::size_t>(kFrames) * 80);
    std::uint8_t buf[proto::kMaxWireFrame];
    for (int k = 0; k < kFrames; ++k) {
        proto::TelemetryMsg m;
        m.tick = static_cast<std::uint32_t>(k);
        m.timeUs = static_cast<std::uint64_t>(k) * 1000u;
        m.alpha = 0.01f * static_cast<float>(k % 100);
        m.u = -0.3f;
        m.barrier = 0.002f;
        m.mode = proto::ControlMode::LqrContinuousCbf;
        const std::size_t n = proto::encodeMessage(m, static_cast<std::uint16_t>(k), buf, sizeof buf);
        ASSERT_GT(n, 0u);
        wire.insert(wire.end(), buf, buf + n);
    }
    SampleStore store(600000);
    proto::FrameDecoder dec;
    proto::SeqTracker seq;
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t got = 0;
    // the same path as SerialWorker::onReadyRead: chunks as QSerialPort delivers them
    constexpr std::size_t kChunk = 4096;
    for (std::size_t off = 0; off < wire.size(); off += kChunk) {
        const std::size_t n = std::min(kChunk, wire.size() - off);
        dec.feed(wire.data() + off, n, [&](const proto::FrameView& f) {
            (void)seq.update(f.seq);
            proto::TelemetryMsg m;
            if (proto::decodeMessage(f, m)) {
                store.append(sampleFromTelemetry(m));
                ++got;
            }
        });
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(got, static_cast<std::size_t>(kFrames));
    EXPECT_EQ(seq.lost(), 0u);
    const double fps = kFrames / s;
    std::printf("decode + store: %d frames (%.1f MB) in %.3f s = %.0f frames/s = %.0fx the 1 kHz "
                "telemetry rate\n",
                kFrames, static_cast<double>(wire.size()) / 1e6, s, fps, fps / 1000.0);
    EXPECT_GE(fps, 50.0 * 1000.0) << "target: >= 50x 1 kHz on one core";
}

TEST(Bench, EndToEndLatencyOverPty) {
    FirmwareProcess fw(binaryPath("rwp-fw-sil"));
    RWP_REQUIRE_BINARY(fw);
    timespec ts{};
    ::clock_gettime(CLOCK_MONOTONIC, &ts);
    const double spawnMono = static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
    ASSERT_TRUE(fw.start({QStringLiteral("--quiet")})) << fw.error().toStdString();
    SerialLink link(fw.path());
    std::vector<double> offsets; // host arrival (CLOCK_MONOTONIC) - firmware t_s, per sample
    QObject::connect(&link, &Link::samplesReady, [&](const SampleBatch& b) {
        timespec now{};
        ::clock_gettime(CLOCK_MONOTONIC, &now);
        const double t = static_cast<double>(now.tv_sec) + static_cast<double>(now.tv_nsec) * 1e-9;
        for (const Sample& s : b) {
            offsets.push_back(t - s.t_s);
        }
    });
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 3000));
    spin(500);
    offsets.clear();
    spin(10000);
    link.close();
    ASSERT_GT(offsets.size(), 9000u);
    // The SIL's virtual clock runs locked to CLOCK_MONOTONIC since its start (it is paced to
    // real time): t_tick = start + t_s, so
    // latency = offset - start. start is unknown but lies after our spawn time (upper bound for
    // the latency) and the smallest offset is at least the minimum latency (>= 0): lower bound.
    const double minOffset = *std::min_element(offsets.begin(), offsets.end());
    std::vector<double> rel;
    rel.reserve(offsets.size());
    for (double o : offsets) {
        rel.push_back((o - minOffset) * 1e3);
    }
    std::sort(rel.begin(), rel.end());
    const double median = rel[rel.size() / 2];
    const double p99 = rel[rel.size() * 99 / 100];
    const double upperMin = (minOffset - spawnMono) * 1e3; // minimum latency <= this
    std::printf("latency firmware tick -> GUI thread over the PTY, %zu samples: median %.3f ms, "
                "p99 %.3f ms, max %.3f ms (above the minimum latency, which is <= %.3f ms)\n",
                rel.size(), median, p99, rel.back(), upperMin);
    EXPECT_LT(median, 5.0) << "target: median < 5 ms";
}

namespace {

/// CPU time [s] of this process's threads named `name` (/proc/self/task/*/stat utime + stime);
/// *found: how many such threads there are.
double threadCpuSeconds(const QString& name, int* found = nullptr) {
    double total = 0.0;
    if (found != nullptr) {
        *found = 0;
    }
    const QStringList tasks = QDir(QStringLiteral("/proc/self/task")).entryList(QDir::Dirs | QDir::NoDotAndDotDot);
    for (const QString& tid : tasks) {
        std::ifstream comm(("/proc/self/task/" + tid + "/comm").toStdString());
        std::string c;
        std::getline(comm, c);
        if (QString::fromStdString(c) != name) {
            continue;
        }
        if (found != nullptr) {
            ++*found;
        }
        std::ifstream stat(("/proc/self/task/" + tid + "/stat").toStdString());
        std::string line;
        std::getline(stat, line);
        std::istringstream rest(line.substr(line.rfind(')') + 2));
        std::string field;
        unsigned long long utime = 0;
        unsigned long long stime = 0;
        for (int i = 3; i <= 15 && rest >> field; ++i) {
            if (i == 14) {
                utime = std::stoull(field);
            } else if (i == 15) {
                stime = std::stoull(field);
            }
        }
        total += static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
    }
    return total;
}

} // namespace

TEST(Bench, SimulatedLinkCpuAtRealTime) {
    SimulatedLink link; // the demo: armed, continuous CBF, 1 kHz telemetry at speed 1
    std::size_t samples = 0;
    QObject::connect(&link, &Link::samplesReady, [&](const SampleBatch& b) { samples += static_cast<std::size_t>(b.size()); });
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 3000));
    spin(1000);
    int threads = 0;
    const double cpu0 = threadCpuSeconds(QStringLiteral("rwp-link"), &threads);
    ASSERT_EQ(threads, 1) << "the link's worker thread is measured";
    const std::size_t n0 = samples;
    QElapsedTimer wall;
    wall.start();
    spin(10000);
    const double cpu = threadCpuSeconds(QStringLiteral("rwp-link")) - cpu0;
    const double seconds = static_cast<double>(wall.elapsed()) * 1e-3;
    const double rate = static_cast<double>(samples - n0) / seconds;
    link.close();
    const double share = 100.0 * cpu / seconds;
    std::printf("simulated link at speed 1: %.0f samples/s, worker thread %.1f %% of one core "
                "(%.2f s CPU in %.2f s)\n", rate, share, cpu, seconds);
    EXPECT_GT(rate, 990.0) << "sustains the 1 kHz telemetry rate";
    EXPECT_LE(share, 25.0) << "target: <= 25 % of one core";
}

TEST(Bench, SimulatedLinkTenSecondScenarioFreeRunning) {
    SimulatedLinkOptions o;
    o.freeRun = true; // no pacing
    SimulatedLink link(o);
    double last = -1.0;
    std::size_t samples = 0;
    QObject::connect(&link, &Link::samplesReady, [&](const SampleBatch& b) {
        samples += static_cast<std::size_t>(b.size());
        last = b.back().t_s;
    });
    QElapsedTimer wall;
    wall.start();
    link.open();
    ASSERT_TRUE(waitUntil([&] { return last >= 10.0; }, 60000));
    const double seconds = static_cast<double>(wall.elapsed()) * 1e-3;
    link.close();
    std::printf("simulated link free-running: 10 s scenario (%zu samples) in %.3f s = %.1fx real time\n",
                samples, seconds, 10.0 / seconds);
    EXPECT_GE(10.0 / seconds, 20.0) << "target: >= 20x real time";
}
