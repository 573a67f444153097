// libFuzzer target: COBS. Arbitrary data must survive encode -> decode unchanged, the encoding
// must contain no 0x00 and stay within cobsMaxEncodedSize(); decoding arbitrary data must not
// crash and, when it succeeds, re-encode to an equivalent encoding.
#include "core/protocol/cobs.hpp"

#include <cstdlib>
#include <cstring>
#include <vector>

using namespace rwp::protocol;

namespace {
void check(bool c) {
    if (!c) {
        std::abort();
    }
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::uint8_t> enc(cobsMaxEncodedSize(size));
    const std::size_t n = cobsEncode(data, size, enc.data(), enc.size());
    check(n > 0 && n <= cobsMaxEncodedSize(size));
    for (std::size_t i = 0; i < n; ++i) {
        check(enc[i] != 0);
    }
    std::vector<std::uint8_t> dec(size + 1);
    const std::size_t m = cobsDecode(enc.data(), n, dec.data(), dec.size());
    check(m == size && (size == 0 || std::memcmp(dec.data(), data, size) == 0));

    std::vector<std::uint8_t> raw(size + 1);
    const std::size_t r = cobsDecode(data, size, raw.data(), raw.size());
    if (r > 0) {
        std::vector<std::uint8_t> again(cobsMaxEncodedSize(r));
        const std::size_t a = cobsEncode(raw.data(), r, again.data(), again.size());
        std::vector<std::uint8_t> back(r + 1);
        check(cobsDecode(again.data(), a, back.data(), back.size()) == r);
        check(std::memcmp(back.data(), raw.data(), r) == 0);
    }
    return 0;
}
