// CRC-32 parameters and COBS edge cases.
#include "core/protocol/cobs.hpp"
#include "core/protocol/crc32.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

using namespace rwp::protocol;

namespace {

std::vector<std::uint8_t> bytes(const char* s) {
    return std::vector<std::uint8_t>(s, s + std::strlen(s));
}

// Bitwise CRC-32 straight from the definition (reflected, poly 0xEDB88320), independent of the
// nibble-table implementation under test.
std::uint32_t crcBitwise(const std::vector<std::uint8_t>& d) {
    std::uint32_t c = 0xFFFFFFFFu;
    for (std::uint8_t b : d) {
        c ^= b;
        for (int k = 0; k < 8; ++k) {
            c = (c & 1u) != 0 ? (c >> 1) ^ 0xEDB88320u : c >> 1;
        }
    }
    return ~c;
}

std::vector<std::uint8_t> encode(const std::vector<std::uint8_t>& in) {
    std::vector<std::uint8_t> out(cobsMaxEncodedSize(in.size()));
    const std::size_t n = cobsEncode(in.data(), in.size(), out.data(), out.size());
    out.resize(n);
    return out;
}

std::vector<std::uint8_t> decode(const std::vector<std::uint8_t>& in) {
    std::vector<std::uint8_t> out(in.size() + 1);
    out.resize(cobsDecode(in.data(), in.size(), out.data(), out.size()));
    return out;
}

std::vector<std::uint8_t> run(std::size_t n, std::uint8_t first = 1) {
    std::vector<std::uint8_t> v(n);
    for (std::size_t i = 0; i < n; ++i) {
        v[i] = static_cast<std::uint8_t>(1 + (first - 1 + i) % 255); // never 0
    }
    return v;
}

} // namespace

TEST(Crc32, CheckValueOf123456789) {
    const auto d = bytes("123456789");
    EXPECT_EQ(crc32(d.data(), d.size()), 0xCBF43926u);
    EXPECT_EQ(kCrc32Check, 0xCBF43926u);
}

TEST(Crc32, EmptyInputIsZero) { EXPECT_EQ(crc32(nullptr, 0), 0u); }

TEST(Crc32, MatchesBitwiseDefinitionOnRandomData) {
    std::mt19937 rng(1234);
    for (int len = 0; len < 300; ++len) {
        std::vector<std::uint8_t> d(static_cast<std::size_t>(len));
        for (auto& b : d) {
            b = static_cast<std::uint8_t>(rng());
        }
        ASSERT_EQ(crc32(d.data(), d.size()), crcBitwise(d)) << "len " << len;
    }
}

TEST(Crc32, IncrementalEqualsOneShot) {
    const auto d = bytes("The quick brown fox jumps over the lazy dog");
    for (std::size_t split = 0; split <= d.size(); ++split) {
        std::uint32_t reg = crc32Update(kCrc32Init, d.data(), split);
        reg = crc32Update(reg, d.data() + split, d.size() - split);
        EXPECT_EQ(reg ^ kCrc32XorOut, crc32(d.data(), d.size()));
    }
    EXPECT_EQ(crc32(d.data(), d.size()), 0x414FA339u); // published zlib value of this pangram
}

TEST(Cobs, PublishedExamples) {
    // The canonical examples of Cheshire & Baker's encoding.
    using V = std::vector<std::uint8_t>;
    EXPECT_EQ(encode(V{0x00}), (V{0x01, 0x01}));
    EXPECT_EQ(encode(V{0x00, 0x00}), (V{0x01, 0x01, 0x01}));
    EXPECT_EQ(encode(V{0x00, 0x11, 0x00}), (V{0x01, 0x02, 0x11, 0x01}));
    EXPECT_EQ(encode(V{0x11, 0x22, 0x00, 0x33}), (V{0x03, 0x11, 0x22, 0x02, 0x33}));
    EXPECT_EQ(encode(V{0x11, 0x22, 0x33, 0x44}), (V{0x05, 0x11, 0x22, 0x33, 0x44}));
    EXPECT_EQ(encode(V{0x11, 0x00, 0x00, 0x00}), (V{0x02, 0x11, 0x01, 0x01, 0x01}));
}

TEST(Cobs, Run254NonZeroHasNoTrailingBlock) {
    const auto in = run(254);
    const auto enc = encode(in);
    ASSERT_EQ(enc.size(), 255u);
    EXPECT_EQ(enc[0], 0xFF);
    EXPECT_EQ(decode(enc), in);
    // A decoder must also accept the variant with an empty trailing block.
    auto withTrailer = enc;
    withTrailer.push_back(0x01);
    EXPECT_EQ(decode(withTrailer), in);
}

TEST(Cobs, Run255NonZeroSplitsIntoTwoBlocks) {
    const auto in = run(255);
    const auto enc = encode(in);
    ASSERT_EQ(enc.size(), 257u);
    EXPECT_EQ(enc[0], 0xFF);
    EXPECT_EQ(enc[255], 0x02);
    EXPECT_EQ(decode(enc), in);
}

TEST(Cobs, ZeroThen254NonZero) {
    auto in = run(254);
    in.insert(in.begin(), 0x00);
    const auto enc = encode(in);
    ASSERT_EQ(enc.size(), 256u);
    EXPECT_EQ(enc[0], 0x01);
    EXPECT_EQ(enc[1], 0xFF);
    EXPECT_EQ(decode(enc), in);
}

TEST(Cobs, Run254ThenZero) {
    auto in = run(254);
    in.push_back(0x00);
    const auto enc = encode(in);
    EXPECT_EQ(enc.size(), 257u);
    EXPECT_EQ(decode(enc), in);
}

TEST(Cobs, RoundTripOfBoundaryLengthsAndZeroPatterns) {
    std::mt19937 rng(99);
    for (std::size_t n : {1u, 2u, 253u, 254u, 255u, 256u, 507u, 508u, 509u, 762u, 1000u}) {
        for (int pattern = 0; pattern < 4; ++pattern) {
            std::vector<std::uint8_t> in(n);
            for (std::size_t i = 0; i < n; ++i) {
                switch (pattern) {
                case 0: in[i] = 0; break;                                         // all zeros
                case 1: in[i] = static_cast<std::uint8_t>(1 + i % 255); break;    // no zeros
                case 2: in[i] = static_cast<std::uint8_t>(i % 2 ? 0 : 0xFF); break;
                default: in[i] = static_cast<std::uint8_t>(rng() % 4 == 0 ? 0 : rng()); break;
                }
            }
            const auto enc = encode(in);
            ASSERT_FALSE(enc.empty());
            EXPECT_LE(enc.size(), cobsMaxEncodedSize(n));
            for (std::uint8_t b : enc) {
                ASSERT_NE(b, 0x00) << "encoded data must never contain the delimiter";
            }
            ASSERT_EQ(decode(enc), in) << "n=" << n << " pattern=" << pattern;
        }
    }
}

TEST(Cobs, EncoderRefusesTooSmallOutput) {
    const auto in = run(300);
    std::vector<std::uint8_t> out(cobsMaxEncodedSize(in.size()));
    const std::size_t need = cobsEncode(in.data(), in.size(), out.data(), out.size());
    ASSERT_GT(need, 0u);
    for (std::size_t cap = 0; cap < need; ++cap) {
        EXPECT_EQ(cobsEncode(in.data(), in.size(), out.data(), cap), 0u) << cap;
    }
    EXPECT_EQ(cobsEncode(in.data(), in.size(), out.data(), need), need);
}

TEST(Cobs, DecoderRejectsMalformedInput) {
    using V = std::vector<std::uint8_t>;
    std::uint8_t out[16];
    const V truncated{0x05, 0x11, 0x22}; // block claims 4 data bytes, has 2
    EXPECT_EQ(cobsDecode(truncated.data(), truncated.size(), out, sizeof out), 0u);
    const V embeddedZero{0x03, 0x11, 0x00};
    EXPECT_EQ(cobsDecode(embeddedZero.data(), embeddedZero.size(), out, sizeof out), 0u);
    const V ok{0x03, 0x11, 0x22};
    EXPECT_EQ(cobsDecode(ok.data(), ok.size(), out, 1), 0u) << "output capacity is enforced";
    EXPECT_EQ(cobsDecode(ok.data(), ok.size(), out, 2), 2u);
}
