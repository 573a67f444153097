// Seeded fault injection on the byte stream: bit flips, insertions and deletions at a fixed
// probability per byte, over >= 60,000 frames of mixed messages.
//  - zero accepted frames that differ from a sent frame (id, seq and payload must match);
//  - an intact frame (no byte of it touched) is lost only if the delimiter of the frame before
//    it was destroyed, i.e. corrupting any other byte (COBS code / "length" bytes included)
//    never swallows the following frame;
//  - intact frames lost as collateral <= 0.5 % at 0.1 %/byte and <= 2 % at 1 %/byte.
#include "sample_messages.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

using namespace rwp::protocol;
using namespace rwp::protocol::test;

namespace {

constexpr std::size_t kFrames = 65000; // < 65536: seq identifies a frame uniquely
constexpr std::uint64_t kSeed = 0x5EED2020u;

struct Result {
    std::size_t sent = 0;
    std::size_t intact = 0;
    std::size_t intactLost = 0;
    std::size_t isolatedLost = 0; // intact, previous delimiter intact, and still lost: must be 0
    std::size_t accepted = 0;
    std::size_t acceptedWrong = 0;
    std::size_t corruptedAccepted = 0; // corrupted frames accepted (only if bit-identical)
    std::size_t injected = 0;
    DecoderStats stats;
};

Result runInjection(double perByte, std::uint64_t seed) {
    Rng rng(seed);
    std::vector<SentFrame> frames;
    frames.reserve(kFrames);
    for (std::size_t i = 0; i < kFrames; ++i) {
        frames.push_back(randomFrame(rng, static_cast<std::uint16_t>(i)));
    }

    // Corrupt. Each operation is charged to the frame owning the byte it hits; an insertion is
    // placed before the current byte. hitDelimiter[i]: the delimiter of frame i was flipped or
    // deleted (an insertion before it is charged to frame i's body).
    std::vector<std::uint8_t> stream;
    std::vector<bool> touched(kFrames, false);
    std::vector<bool> hitDelimiter(kFrames, false);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    std::size_t injected = 0;
    for (std::size_t i = 0; i < kFrames; ++i) {
        const auto& w = frames[i].wire;
        for (std::size_t k = 0; k < w.size(); ++k) {
            const bool isDelimiter = k + 1 == w.size();
            std::uint8_t b = w[k];
            if (u01(rng) < perByte) {
                ++injected;
                touched[i] = true;
                switch (rng() % 3) {
                case 0: // flip one bit
                    b = static_cast<std::uint8_t>(b ^ (1u << (rng() % 8)));
                    hitDelimiter[i] = hitDelimiter[i] || isDelimiter;
                    break;
                case 1: // insert a random byte before this one
                    stream.push_back(static_cast<std::uint8_t>(rng()));
                    break;
                default: // delete this byte
                    hitDelimiter[i] = hitDelimiter[i] || isDelimiter;
                    continue;
                }
            }
            stream.push_back(b);
        }
    }

    // Decode in random-size chunks, as from a serial port.
    Result r;
    r.sent = kFrames;
    r.injected = injected;
    std::vector<bool> received(kFrames, false);
    FrameDecoder d;
    std::size_t pos = 0;
    while (pos < stream.size()) {
        const std::size_t n = std::min<std::size_t>(1 + rng() % 512, stream.size() - pos);
        d.feed(stream.data() + pos, n, [&](const FrameView& f) {
            ++r.accepted;
            const SentFrame& s = frames[f.seq];
            const bool same = f.id == s.id && f.length == s.payload.size() &&
                              std::equal(s.payload.begin(), s.payload.end(), f.payload);
            if (!same || received[f.seq]) {
                ++r.acceptedWrong;
                return;
            }
            received[f.seq] = true;
            if (touched[f.seq]) {
                ++r.corruptedAccepted;
            }
        });
        pos += n;
    }
    for (std::size_t i = 0; i < kFrames; ++i) {
        if (touched[i]) {
            continue;
        }
        ++r.intact;
        if (!received[i]) {
            ++r.intactLost;
            if (i == 0 || !hitDelimiter[i - 1]) {
                ++r.isolatedLost;
            }
        }
    }
    r.stats = d.stats();
    return r;
}

void report(const char* label, double perByte, const Result& r) {
    const double collateral = static_cast<double>(r.intactLost) / static_cast<double>(r.intact);
    std::printf("[ fault injection %s: rate %.3f%%/byte, seed 0x%llx, %zu frames, %zu faults "
                "injected ]\n",
                label, perByte * 100.0, static_cast<unsigned long long>(kSeed), r.sent,
                r.injected);
    std::printf("[   accepted %zu, accepted-but-different %zu, corrupted-yet-accepted %zu ]\n",
                r.accepted, r.acceptedWrong, r.corruptedAccepted);
    std::printf("[   intact %zu, intact lost %zu (collateral %.4f%%), lost without a hit "
                "delimiter %zu ]\n",
                r.intact, r.intactLost, collateral * 100.0, r.isolatedLost);
    std::printf("[   decoder: ok %u runts %u cobs %u unknown-id %u bad-length %u bad-crc %u "
                "overflow %u ]\n",
                r.stats.framesOk, r.stats.runts, r.stats.cobsErrors, r.stats.unknownId,
                r.stats.badLength, r.stats.badCrc, r.stats.overflows);
}

void checkInjection(const char* label, double perByte, double maxCollateral) {
    const Result r = runInjection(perByte, kSeed);
    report(label, perByte, r);
    EXPECT_GE(r.sent, 60000u);
    EXPECT_GT(r.injected, 0u);
    EXPECT_EQ(r.acceptedWrong, 0u) << "an accepted frame differs from every sent frame";
    EXPECT_EQ(r.isolatedLost, 0u) << "a corrupted byte swallowed the following frame";
    const double collateral = static_cast<double>(r.intactLost) / static_cast<double>(r.intact);
    EXPECT_LE(collateral, maxCollateral);
    EXPECT_EQ(r.stats.framesOk, r.accepted);
    // Corrupted frames were seen and counted as rejected, not silently lost.
    EXPECT_GT(r.stats.rejected(), 0u);
}

} // namespace

TEST(FaultInjection, PointOnePercentPerByte) { checkInjection("0.1%", 0.001, 0.005); }

TEST(FaultInjection, OnePercentPerByte) { checkInjection("1%", 0.01, 0.02); }

TEST(FaultInjection, CleanStreamLosesNothing) {
    const Result r = runInjection(0.0, kSeed);
    EXPECT_EQ(r.accepted, kFrames);
    EXPECT_EQ(r.intactLost, 0u);
    EXPECT_EQ(r.stats.rejected(), 0u);
}
