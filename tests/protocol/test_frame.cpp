// Frame layer: encoding, streaming decoder, rejection counters, resynchronisation, sequence.
#include "sample_messages.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace rwp::protocol;
using namespace rwp::protocol::test;

namespace {

struct Received {
    MsgId id;
    std::uint16_t seq;
    std::vector<std::uint8_t> payload;
};

template <std::size_t Cap = kMaxFrameBody>
std::vector<Received> feedAll(BasicFrameDecoder<Cap>& d, const std::vector<std::uint8_t>& bytes,
                              std::size_t chunk = 1) {
    std::vector<Received> out;
    for (std::size_t i = 0; i < bytes.size(); i += chunk) {
        const std::size_t n = std::min(chunk, bytes.size() - i);
        d.feed(bytes.data() + i, n, [&](const FrameView& f) {
            out.push_back({f.id, f.seq, std::vector<std::uint8_t>(f.payload, f.payload + f.length)});
        });
    }
    return out;
}

void append(std::vector<std::uint8_t>& s, const std::vector<std::uint8_t>& w) {
    s.insert(s.end(), w.begin(), w.end());
}

// Raw frame with an arbitrary body (id, seq, payload, crc), optionally with a wrong CRC.
std::vector<std::uint8_t> rawFrame(std::uint8_t id, std::uint16_t seq,
                                   const std::vector<std::uint8_t>& payload, bool corruptCrc) {
    std::vector<std::uint8_t> body{id, static_cast<std::uint8_t>(seq & 0xFF),
                                   static_cast<std::uint8_t>(seq >> 8)};
    body.insert(body.end(), payload.begin(), payload.end());
    std::uint32_t crc = crc32(body.data(), body.size());
    if (corruptCrc) {
        crc ^= 0x00010000u;
    }
    for (int i = 0; i < 4; ++i) {
        body.push_back(static_cast<std::uint8_t>(crc >> (8 * i)));
    }
    std::vector<std::uint8_t> wire(cobsMaxEncodedSize(body.size()) + 1);
    wire.resize(cobsEncode(body.data(), body.size(), wire.data(), wire.size()));
    wire.push_back(0);
    return wire;
}

} // namespace

TEST(Frame, LayoutIsIdSeqPayloadCrcLittleEndian) {
    const std::uint8_t payload[2] = {0x34, 0x12}; // ARM token 0x1234
    std::uint8_t wire[32];
    const std::size_t n = encodeFrame(MsgId::Arm, 0xBEEF, payload, 2, wire, sizeof wire);
    ASSERT_GT(n, 0u);
    EXPECT_EQ(wire[n - 1], 0x00) << "frame ends with the delimiter";
    std::uint8_t body[16];
    const std::size_t len = cobsDecode(wire, n - 1, body, sizeof body);
    ASSERT_EQ(len, 3u + 2u + 4u);
    EXPECT_EQ(body[0], 0x32);
    EXPECT_EQ(body[1], 0xEF);
    EXPECT_EQ(body[2], 0xBE);
    EXPECT_EQ(body[3], 0x34);
    EXPECT_EQ(body[4], 0x12);
    const std::uint32_t crc = crc32(body, 5);
    EXPECT_EQ(body[5], crc & 0xFF);
    EXPECT_EQ(body[8], crc >> 24);
}

TEST(Frame, EncoderRefusesUnknownIdBadLengthAndSmallBuffer) {
    std::uint8_t payload[kMaxPayload] = {};
    std::uint8_t wire[kMaxWireFrame];
    EXPECT_EQ(encodeFrame(MsgId::Invalid, 0, payload, 2, wire, sizeof wire), 0u);
    EXPECT_EQ(encodeFrame(static_cast<MsgId>(0x7F), 0, payload, 2, wire, sizeof wire), 0u);
    EXPECT_EQ(encodeFrame(MsgId::Arm, 0, payload, 3, wire, sizeof wire), 0u);
    EXPECT_EQ(encodeFrame(MsgId::Telemetry, 0, payload, 67, wire, sizeof wire), 0u);
    const std::size_t full = encodeFrame(MsgId::Telemetry, 0, payload, 68, wire, sizeof wire);
    ASSERT_GT(full, 0u);
    for (std::size_t cap = 0; cap < full; ++cap) {
        EXPECT_EQ(encodeFrame(MsgId::Telemetry, 0, payload, 68, wire, cap), 0u) << cap;
    }
}

TEST(Frame, LargestFrameFitsKMaxWireFrame) {
    // Worst case for COBS: no zero bytes at all in the body.
    std::vector<std::uint8_t> payload(kMaxPayload, 0xAA);
    std::uint8_t wire[kMaxWireFrame];
    const std::size_t n = encodeFrame(MsgId::ReferenceProgram, 0xFFFF, payload.data(),
                                      payload.size(), wire, sizeof wire);
    EXPECT_GT(n, 0u);
    EXPECT_LE(n, kMaxWireFrame);
}

TEST(FrameDecoder, DecodesEveryMessageAtAnyChunking) {
    Rng rng(7);
    std::vector<SentFrame> sent;
    std::vector<std::uint8_t> stream;
    for (int i = 0; i < 400; ++i) {
        sent.push_back(randomFrame(rng, static_cast<std::uint16_t>(i)));
        ASSERT_FALSE(sent.back().wire.empty());
        append(stream, sent.back().wire);
    }
    for (std::size_t chunk : {1u, 3u, 64u, 100000u}) {
        FrameDecoder d;
        const auto got = feedAll(d, stream, chunk);
        ASSERT_EQ(got.size(), sent.size());
        for (std::size_t i = 0; i < got.size(); ++i) {
            EXPECT_EQ(got[i].id, sent[i].id);
            EXPECT_EQ(got[i].seq, sent[i].seq);
            EXPECT_EQ(got[i].payload, sent[i].payload);
        }
        EXPECT_EQ(d.stats().rejected(), 0u);
        EXPECT_EQ(d.stats().framesOk, sent.size());
    }
}

TEST(FrameDecoder, PushByteApiMatchesFeed) {
    Rng rng(8);
    const SentFrame f = randomFrame(rng, 42);
    FrameDecoder d;
    int completed = 0;
    for (std::size_t i = 0; i < f.wire.size(); ++i) {
        if (d.pushByte(f.wire[i])) {
            ++completed;
            EXPECT_EQ(i, f.wire.size() - 1) << "completes exactly at the delimiter";
            EXPECT_EQ(d.frame().seq, 42);
            EXPECT_EQ(std::vector<std::uint8_t>(d.frame().payload,
                                                d.frame().payload + d.frame().length),
                      f.payload);
        }
    }
    EXPECT_EQ(completed, 1);
}

TEST(FrameDecoder, ResyncsAfterGarbageAndCountsIt) {
    Rng rng(9);
    const SentFrame a = randomFrame(rng, 1);
    const SentFrame b = randomFrame(rng, 2);
    std::vector<std::uint8_t> stream;
    // Start mid-frame (as when opening a port during traffic): the tail of a frame.
    stream.insert(stream.end(), a.wire.begin() + static_cast<long>(a.wire.size() / 2), a.wire.end());
    append(stream, a.wire);
    for (int i = 0; i < 500; ++i) { // line noise without zeros, then a delimiter
        stream.push_back(static_cast<std::uint8_t>(1 + rng() % 255));
    }
    stream.push_back(0);
    stream.push_back(0); // an empty frame is ignored, not counted
    append(stream, b.wire);
    FrameDecoder d;
    const auto got = feedAll(d, stream, 7);
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[0].seq, 1);
    EXPECT_EQ(got[1].seq, 2);
    EXPECT_EQ(d.stats().rejected(), 2u) << "half frame + noise burst";
    EXPECT_EQ(d.stats().overflows, 1u) << "500 noise bytes exceed the receive buffer";
}

TEST(FrameDecoder, BadCrcIsDroppedAndCounted) {
    FrameDecoder d;
    std::vector<std::uint8_t> s;
    append(s, rawFrame(0x32, 5, {1, 2}, true));
    append(s, rawFrame(0x32, 6, {1, 2}, false));
    const auto got = feedAll(d, s);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].seq, 6);
    EXPECT_EQ(d.stats().badCrc, 1u);
    EXPECT_EQ(d.stats().rejected(), 1u);
}

TEST(FrameDecoder, UnknownIdIsDroppedAndCountedEvenWithGoodCrc) {
    FrameDecoder d;
    std::vector<std::uint8_t> s;
    append(s, rawFrame(0x7E, 5, {1, 2}, false));
    append(s, rawFrame(0x00, 5, {1, 2}, false));
    append(s, rawFrame(0x32, 6, {1, 2}, false));
    const auto got = feedAll(d, s);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(d.stats().unknownId, 2u);
}

TEST(FrameDecoder, BadLengthForTheIdIsDroppedBeforeCrc) {
    FrameDecoder d;
    std::vector<std::uint8_t> s;
    append(s, rawFrame(0x32, 1, {1}, false));                         // ARM needs 2
    append(s, rawFrame(0x32, 2, {1, 2, 3}, false));                   // ARM needs 2
    append(s, rawFrame(0x10, 3, std::vector<std::uint8_t>(61), false)); // TELEMETRY is 60
    append(s, rawFrame(0x23, 4, std::vector<std::uint8_t>(3), false));  // batch >= 4
    append(s, rawFrame(0x32, 5, {1, 2}, false));
    const auto got = feedAll(d, s);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].seq, 5);
    EXPECT_EQ(d.stats().badLength, 4u);
    EXPECT_EQ(d.stats().badCrc, 0u);
}

TEST(FrameDecoder, RuntsAndTruncatedBlocksAreCounted) {
    FrameDecoder d;
    const std::vector<std::uint8_t> s{0x03, 0x32, 0x01, 0x00,  // 2-byte body: runt
                                      0x09, 0x32, 0x01, 0x00}; // block cut by the delimiter
    const auto got = feedAll(d, s);
    EXPECT_TRUE(got.empty());
    EXPECT_EQ(d.stats().runts, 1u);
    EXPECT_EQ(d.stats().cobsErrors, 1u);
}

TEST(FrameDecoder, OverflowingFrameIsDiscardedNotDecoded) {
    // A decoder whose buffer holds only small frames (as the firmware may use for host
    // traffic); a telemetry-sized frame overflows it.
    BasicFrameDecoder<16> small;
    Rng rng(10);
    std::vector<std::uint8_t> s;
    append(s, makeFrame(randomTelemetry(rng), 1).wire);
    append(s, makeFrame(ArmMsg{7}, 2).wire);
    const auto got = feedAll(small, s);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].id, MsgId::Arm);
    EXPECT_EQ(small.stats().overflows, 1u);
    EXPECT_EQ(small.stats().badCrc + small.stats().badLength, 0u) << "never decoded";
}

TEST(FrameDecoder, LostDelimiterCostsTwoFramesOnly) {
    Rng rng(11);
    std::vector<SentFrame> f;
    for (int i = 0; i < 4; ++i) {
        f.push_back(randomFrame(rng, static_cast<std::uint16_t>(i)));
    }
    std::vector<std::uint8_t> s;
    append(s, f[0].wire);
    append(s, f[1].wire);
    s.pop_back(); // frame 1 loses its delimiter and runs into frame 2
    append(s, f[2].wire);
    append(s, f[3].wire);
    FrameDecoder d;
    const auto got = feedAll(d, s);
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[0].seq, 0);
    EXPECT_EQ(got[1].seq, 3);
}

// Every single-byte substitution, deletion and insertion inside frame i (its COBS code bytes,
// the "length" bytes of the encoding, included) costs at most frame i: the frames before and
// after it always arrive. Exhaustive over positions and values for one frame of each message.
TEST(FrameDecoder, SingleByteCorruptionNeverSwallowsNeighbours) {
    Rng rng(12);
    std::size_t cases = 0;
    for (const MessageInfo& info : kMessageTable) {
        SentFrame mid;
        do {
            mid = randomFrame(rng, 100);
        } while (mid.id != info.id);
        const SentFrame before = makeFrame(HeartbeatMsg{1, 2}, 99);
        const SentFrame after = makeFrame(HeartbeatMsg{3, 4}, 101);
        auto check = [&](const std::vector<std::uint8_t>& corrupted) {
            std::vector<std::uint8_t> s = before.wire;
            append(s, corrupted);
            append(s, after.wire);
            FrameDecoder d;
            const auto got = feedAll(d, s, 5);
            ASSERT_GE(got.size(), 2u);
            EXPECT_EQ(got.front().seq, 99);
            EXPECT_EQ(got.back().seq, 101);
            for (const auto& g : got) {
                if (g.seq == 100) {
                    EXPECT_EQ(g.payload, mid.payload) << "a corrupted frame was accepted";
                }
            }
            ++cases;
        };
        const std::size_t body = mid.wire.size() - 1; // all bytes but the delimiter
        for (std::size_t pos = 0; pos < body; ++pos) {
            for (int v = 0; v < 256; ++v) {
                if (v == mid.wire[pos]) {
                    continue;
                }
                auto c = mid.wire;
                c[pos] = static_cast<std::uint8_t>(v);
                check(c);
            }
            auto del = mid.wire;
            del.erase(del.begin() + static_cast<long>(pos));
            check(del);
            for (int v = 0; v < 256; v += 17) {
                auto ins = mid.wire;
                ins.insert(ins.begin() + static_cast<long>(pos), static_cast<std::uint8_t>(v));
                check(ins);
            }
        }
    }
    std::printf("[ single-byte corruption cases checked: %zu ]\n", cases);
}

TEST(Sequence, GapArithmeticWraps) {
    EXPECT_EQ(seqGap(5, 6), 0);
    EXPECT_EQ(seqGap(5, 9), 3);
    EXPECT_EQ(seqGap(65535, 0), 0);
    EXPECT_EQ(seqGap(65534, 1), 2);
}

TEST(Sequence, TrackerCountsLostAndStale) {
    SeqTracker t;
    EXPECT_EQ(t.update(65530), 0u);
    EXPECT_EQ(t.update(65531), 0u);
    EXPECT_EQ(t.update(2), 6u); // 65532..65535, 0, 1 lost
    EXPECT_EQ(t.update(2), 0u); // duplicate
    EXPECT_EQ(t.update(1), 0u); // late
    EXPECT_EQ(t.update(3), 0u);
    EXPECT_EQ(t.lost(), 6u);
    EXPECT_EQ(t.stale(), 2u);
    EXPECT_EQ(t.received(), 6u);
    t.resync();
    EXPECT_EQ(t.update(40000), 0u) << "a new connection starts anywhere";
}

TEST(Sequence, CounterAdvancesOnlyWhenTold) {
    SeqCounter c;
    EXPECT_EQ(c.peek(), 0);
    c.advance();
    EXPECT_EQ(c.peek(), 1);
    for (int i = 0; i < 65535; ++i) {
        c.advance();
    }
    EXPECT_EQ(c.peek(), 0) << "wraps";
}
