#pragma once
/// The saved parameter record (SAVE_PARAMS / RESTORE_DEFAULTS, boot), kept at offset 0 of the
/// HAL's parameter store (Hal::storageRead/storageWrite/storageSize). Little-endian:
///
///   offset  size        field
///   0       4           magic "RWPP" (0x50505752)
///   4       2           layout version of this record (1)
///   6       2           parameter count
///   8       4           parameter-schema hash (kParamSchemaHash: the parameter table only)
///   12      6 * count   per parameter in table order: id (u16), value (f32 bits)
///   12+6n   4           CRC-32 (core/protocol/crc32.hpp) over bytes 0 .. 11+6n
///
/// A record is used at boot only when the magic, the CRC, the layout version, the count, the
/// schema hash and every id check out and every value passes the validation of a host write
/// (validateParamWrite while Disarmed) and the set as a whole builds; otherwise the defaults.
/// Pure functions over a byte buffer: no HAL, no heap.

#include "core/protocol/faults.hpp"
#include "core/protocol/params.hpp"

#include <cstddef>
#include <cstdint>

namespace rwp::fw {

inline constexpr std::uint32_t kParamRecordMagic = 0x50505752u; // "RWPP" little-endian
inline constexpr std::uint16_t kParamRecordVersion = 1;
inline constexpr std::size_t kParamRecordSize = 12 + 6 * protocol::kParamCount + 4;

/// FNV-1a 32 over the parameter table rows (id, name, unit, group, flags, default/min/max bits:
/// the parameter part of the schema hash), so a firmware with another table refuses the record.
[[nodiscard]] std::uint32_t paramSchemaHash();

/// Write the record of a parameter set into out (kParamRecordSize bytes).
void encodeParamRecord(const protocol::ParamSet& params, std::uint8_t* out);

/// Check a record and, if it is usable, fill params.
/// @return Loaded, or NoRecord / BadCrc / SchemaMismatch / InvalidValue (params untouched)
[[nodiscard]] protocol::BootParams decodeParamRecord(const std::uint8_t* record,
                                                     protocol::ParamSet& params);

} // namespace rwp::fw
