#include "core/protocol/frame.hpp"

namespace rwp::protocol {

std::size_t encodeFrame(MsgId id, std::uint16_t seq, const std::uint8_t* payload,
                        std::size_t len, std::uint8_t* out, std::size_t capacity) {
    const MessageInfo* info = findMessage(id);
    if (info == nullptr || len < info->minPayload || len > info->maxPayload ||
        (len != 0 && payload == nullptr)) {
        return 0;
    }
    const std::uint8_t header[kFrameHeaderSize] = {static_cast<std::uint8_t>(id),
                                                   static_cast<std::uint8_t>(seq & 0xFFu),
                                                   static_cast<std::uint8_t>(seq >> 8)};
    std::uint32_t reg = crc32Update(kCrc32Init, header, sizeof header);
    reg = crc32Update(reg, payload, len);
    const std::uint32_t crc = reg ^ kCrc32XorOut;
    const std::uint8_t trailer[kFrameCrcSize] = {
        static_cast<std::uint8_t>(crc & 0xFFu), static_cast<std::uint8_t>((crc >> 8) & 0xFFu),
        static_cast<std::uint8_t>((crc >> 16) & 0xFFu), static_cast<std::uint8_t>(crc >> 24)};

    CobsWriter w(out, capacity);
    w.put(header, sizeof header);
    w.put(payload, len);
    w.put(trailer, sizeof trailer);
    return w.finish(true);
}

} // namespace rwp::protocol
