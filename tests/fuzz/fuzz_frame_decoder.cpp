// libFuzzer target: the streaming frame decoder on arbitrary byte streams, fed in chunks whose
// sizes come from the input, with both the full-size and a small receive buffer. Every frame
// delivered must be valid (known id, length within limits, CRC correct) and is handed to the
// message decoders.
#include "fuzz_common.hpp"

using namespace rwp::protocol;
using rwp::protocol::fuzz::check;

namespace {
template <std::size_t Cap> void run(const std::uint8_t* data, std::size_t size) {
    BasicFrameDecoder<Cap> d;
    std::size_t delimiters = 0;
    std::size_t frames = 0;
    std::size_t pos = 0;
    std::size_t step = 1;
    while (pos < size) {
        const std::size_t n = step < size - pos ? step : size - pos;
        for (std::size_t i = 0; i < n; ++i) {
            delimiters += data[pos + i] == 0 ? 1 : 0;
        }
        d.feed(data + pos, n, [&](const FrameView& f) {
            ++frames;
            const MessageInfo* info = findMessage(f.id);
            check(info != nullptr);
            check(f.length >= info->minPayload && f.length <= info->maxPayload);
            check(f.length + kFrameOverhead <= Cap);
            rwp::protocol::fuzz::decodeAs(f.id, f.payload, f.length);
        });
        pos += n;
        step = step * 3 % 61 + 1; // deterministic varying chunk sizes
    }
    const DecoderStats& s = d.stats();
    check(s.framesOk == frames);
    check(s.bytes == size);
    // Verdicts are taken at a delimiter, except an overflow, counted when it happens (at most
    // once per frame, the last one possibly unterminated).
    check(frames + s.rejected() - s.overflows <= delimiters);
    check(s.overflows <= delimiters + 1);
    if (Cap == kMaxFrameBody) {
        check(s.overflows * (Cap + 1) <= size);
    }
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    run<kMaxFrameBody>(data, size);
    run<16>(data, size);
    return 0;
}
