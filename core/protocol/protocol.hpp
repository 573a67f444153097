#pragma once
/// Umbrella header of core/protocol plus the typed convenience layer:
///   encodeMessage(msg, seq, out, cap)  -> complete wire frame (COBS + delimiter) or 0
///   decodeMessage(frame, msg)          -> true if the frame is a valid msg of that type

#include "core/protocol/cobs.hpp"
#include "core/protocol/crc32.hpp"
#include "core/protocol/faults.hpp"
#include "core/protocol/frame.hpp"
#include "core/protocol/hash.hpp"
#include "core/protocol/messages.hpp"
#include "core/protocol/params.hpp"
#include "core/protocol/version.hpp"
#include "core/protocol/wire.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace rwp::protocol {

/// Encodes a message as one complete frame (payload, header, CRC, COBS, delimiter) into out.
/// @return bytes written, or 0 if it does not fit (send nothing then)
template <typename Msg>
[[nodiscard]] std::size_t encodeMessage(const Msg& msg, std::uint16_t seq, std::uint8_t* out,
                                        std::size_t capacity) {
    std::array<std::uint8_t, kMaxPayload> payload{};
    const std::size_t n = encodePayload(msg, payload.data(), payload.size());
    if (n == 0) {
        return 0;
    }
    return encodeFrame(Msg::kId, seq, payload.data(), n, out, capacity);
}

/// Decodes a validated frame into a message struct of the matching type.
template <typename Msg>
[[nodiscard]] bool decodeMessage(const FrameView& frame, Msg& out) {
    return frame.id == Msg::kId && decodePayload(frame.payload, frame.length, out);
}

} // namespace rwp::protocol
