#pragma once
/// The identity record of a firmware image: a fixed 32-byte block in the image's flash that says
/// what the image is before it is written to a board. The host's flasher (device/links/firmware_image)
/// finds it in the .hex by its magic and refuses an image that has none; after flashing it
/// compares the board's IDENTITY answer with it (firmware version, protocol, schema hash).
///
/// The record is made from the same constants the IDENTITY message reports (firmware/app/
/// version.hpp, core/protocol/version.hpp), so the two cannot disagree for one build. Each
/// image's entry point defines one (firmware/teensy/src/main.cpp) and keeps it through the
/// linker's garbage collection.

#include "core/protocol/messages.hpp"
#include "core/protocol/params.hpp"
#include "core/protocol/version.hpp"
#include "firmware/app/version.hpp"

#include <cstdint>

namespace rwp::fw {

/// "RWPBENCH-IMAGE\0\x01": the last byte is the record's layout version.
inline constexpr char kImageIdentityMagic[16] = {'R', 'W', 'P', 'B', 'E', 'N', 'C', 'H',
                                                 '-', 'I', 'M', 'A', 'G', 'E', '\0', '\x01'};

/// Little-endian, packed by construction (16 + 4 + 4 + 4 + 4 bytes, no padding).
struct ImageIdentity {
    char magic[16];
    std::uint8_t fwMajor;
    std::uint8_t fwMinor;
    std::uint8_t fwPatch;
    std::uint8_t target;        ///< protocol::FirmwareTarget of the image
    std::uint16_t protocolVersion;
    std::uint16_t paramCount;
    std::uint32_t schemaHash;   ///< protocol::kSchemaHash
    std::uint32_t reserved;
};
static_assert(sizeof(ImageIdentity) == 32, "the identity record is 32 bytes on every target");

/// Byte offsets inside the record (what a host reading raw image bytes uses).
namespace image_identity_offset {
inline constexpr int kFwMajor = 16;
inline constexpr int kFwMinor = 17;
inline constexpr int kFwPatch = 18;
inline constexpr int kTarget = 19;
inline constexpr int kProtocolVersion = 20;
inline constexpr int kParamCount = 22;
inline constexpr int kSchemaHash = 24;
} // namespace image_identity_offset

[[nodiscard]] constexpr ImageIdentity makeImageIdentity(protocol::FirmwareTarget target) {
    ImageIdentity id{};
    for (int i = 0; i < 16; ++i) {
        id.magic[i] = kImageIdentityMagic[i];
    }
    id.fwMajor = kFirmwareMajor;
    id.fwMinor = kFirmwareMinor;
    id.fwPatch = kFirmwarePatch;
    id.target = static_cast<std::uint8_t>(target);
    id.protocolVersion = protocol::kProtocolVersion;
    id.paramCount = static_cast<std::uint16_t>(protocol::kParamCount);
    id.schemaHash = protocol::kSchemaHash;
    id.reserved = 0;
    return id;
}

} // namespace rwp::fw
