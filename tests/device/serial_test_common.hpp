#pragma once
// Shared pieces of the link tests (SerialLink against real firmware processes over real PTYs,
// the SimulatedLink, the conformance suite).
#include "device/links/serial_link.hpp"
#include "device_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

namespace rwp::test {

/// Records what a link emits.
struct LinkProbe {
    explicit LinkProbe(links::Link& link) {
        QObject::connect(&link, &links::Link::samplesReady, [this](const recording::SampleBatch& b) {
            samples.insert(samples.end(), b.begin(), b.end());
            ++batches;
        });
        QObject::connect(&link, &links::Link::paramWriteFinished,
                         [this](std::uint32_t id, const links::ParamWriteResult& r) { writes[id] = r; });
        QObject::connect(&link, &links::Link::commandFinished,
                         [this](std::uint32_t id, const links::CommandOutcome& o) { commands[id] = o; });
        QObject::connect(&link, &links::Link::stateChanged, [this](links::LinkState s, const QString& why) {
            states.emplace_back(s, why);
            stateClock.emplace_back(clock.elapsed());
        });
        clock.start();
    }
    links::ParamWriteResult waitWrite(std::uint32_t id, int ms = 5000) {
        EXPECT_TRUE(waitUntil([&] { return writes.count(id) != 0; }, ms)) << "no result " << id;
        return writes.count(id) != 0 ? writes[id] : links::ParamWriteResult{};
    }
    links::CommandOutcome waitCommand(std::uint32_t id, int ms = 5000) {
        EXPECT_TRUE(waitUntil([&] { return commands.count(id) != 0; }, ms)) << "no ack " << id;
        return commands.count(id) != 0 ? commands[id] : links::CommandOutcome{};
    }
    /// ARM, repeated while the firmware says the link has not been healthy for 500 ms yet (its
    /// rule; a loaded host can delay heartbeats past the firmware's link timeout).
    links::CommandOutcome armWhenHealthy(links::Link& link, int ms = 5000) {
        QElapsedTimer t;
        t.start();
        links::CommandOutcome o;
        do {
            o = waitCommand(link.arm());
            if (o.result != protocol::CommandResult::LinkNotHealthy) {
                break;
            }
            spin(100);
        } while (t.elapsed() < ms);
        return o;
    }
    std::vector<recording::Sample> samples;
    int batches = 0;
    std::map<std::uint32_t, links::ParamWriteResult> writes;
    std::map<std::uint32_t, links::CommandOutcome> commands;
    std::vector<std::pair<links::LinkState, QString>> states;
    std::vector<qint64> stateClock;
    QElapsedTimer clock;
};

inline std::uint16_t pid(protocol::ParamId id) { return static_cast<std::uint16_t>(id); }

/// A valid value different from the default (inside the range, integral where required).
inline float otherValue(const protocol::ParamInfo& p) {
    if (p.id == protocol::ParamId::Mode) {
        return 1.0f;
    }
    if (p.id == protocol::ParamId::TelemetryDecimation) {
        return 2.0f;
    }
    float v = p.defaultValue + 0.25f * (p.maxValue - p.defaultValue);
    if (!(v > p.defaultValue)) {
        v = p.defaultValue - 0.25f * (p.defaultValue - p.minValue);
    }
    if ((p.flags & protocol::param_flag::kInteger) != 0) {
        v = std::round(v);
        if (v == p.defaultValue) {
            v = p.defaultValue + 1.0f <= p.maxValue ? p.defaultValue + 1.0f : p.defaultValue - 1.0f;
        }
    }
    return v;
}

#define RWP_REQUIRE_BINARY(fw)                                                                     \
    do {                                                                                           \
        if (!(fw).exists()) {                                                                      \
            GTEST_SKIP() << "firmware binary not built: " #fw " (build the firmware targets)";     \
        }                                                                                          \
    } while (0)

} // namespace rwp::test
