#pragma once
/// Firmware version reported in IDENTITY (fw_major.fw_minor.fw_patch). Independent of the
/// protocol version (core/protocol/version.hpp), which is what decides compatibility.

#include <cstdint>

namespace rwp::fw {
inline constexpr std::uint8_t kFirmwareMajor = 0;
inline constexpr std::uint8_t kFirmwareMinor = 1;
inline constexpr std::uint8_t kFirmwarePatch = 0;
} // namespace rwp::fw
