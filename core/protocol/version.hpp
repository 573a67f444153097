#pragma once
/// Protocol version, schema hash and the handshake compatibility rule (docs/protocol.md,
/// "Handshake"). The host talks to a firmware only if both the protocol version and the schema
/// hash match; otherwise it reports both sides' values and refuses.

#include "core/protocol/hash.hpp"
#include "core/protocol/messages.hpp"
#include "core/protocol/params.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace rwp::protocol {

/// Bump on any change of framing, layouts, ids, meaning of a field, or the parameter table.
inline constexpr std::uint16_t kProtocolVersion = 4;

/// FNV-1a 32 over the canonical description of the schema: the protocol version, then for
/// every message row id, name, direction, layout, element, max elements, then for every
/// parameter row id, name, unit, group, flags and the binary32 bits of default, min and max
/// (docs/protocol.md gives the exact byte sequence). Computed at compile time.
/// The schema hash of a message table (with this build's version and parameter table); the
/// tests use it to show that a changed descriptor changes the hash.
template <std::size_t N>
[[nodiscard]] constexpr std::uint32_t schemaHashOf(const std::array<MessageInfo, N>& messages) {
    Fnv1a h;
    h.u16(kProtocolVersion);
    for (const MessageInfo& m : messages) {
        h.byte(static_cast<std::uint8_t>(m.id));
        h.str(m.name);
        h.byte(static_cast<std::uint8_t>(m.direction));
        h.str(m.layout);
        h.str(m.element);
        h.byte(m.maxElements);
    }
    for (const ParamInfo& p : kParamTable) {
        h.u16(static_cast<std::uint16_t>(p.id));
        h.str(p.name);
        h.str(p.unit);
        h.byte(static_cast<std::uint8_t>(p.group));
        h.byte(p.flags);
        h.u32(constexprFloatBits(p.defaultValue));
        h.u32(constexprFloatBits(p.minValue));
        h.u32(constexprFloatBits(p.maxValue));
    }
    return h.value();
}
[[nodiscard]] constexpr std::uint32_t computeSchemaHash() { return schemaHashOf(kMessageTable); }
inline constexpr std::uint32_t kSchemaHash = computeSchemaHash();

/// Outcome of the handshake check.
enum class Compatibility : std::uint8_t {
    Compatible = 0,
    ProtocolMismatch = 1, ///< different kProtocolVersion: refuse
    SchemaMismatch = 2,   ///< same version, different tables (a build mix-up): refuse
    ParamCountMismatch = 3, ///< same hash but another parameter count: corrupt IDENTITY, refuse
};

/// Result with both sides' values, for the "which versions it saw" message.
struct CompatibilityReport {
    Compatibility result = Compatibility::Compatible;
    std::uint16_t hostProtocol = kProtocolVersion;
    std::uint16_t firmwareProtocol = 0;
    std::uint32_t hostSchema = kSchemaHash;
    std::uint32_t firmwareSchema = 0;
    [[nodiscard]] bool ok() const { return result == Compatibility::Compatible; }
};

/// Compares a firmware's IDENTITY with this build.
[[nodiscard]] CompatibilityReport checkCompatible(const IdentityMsg& identity);

/// Writes a one-line NUL-terminated explanation, e.g. "incompatible firmware: protocol v2
/// (schema 0x1234abcd), host expects v1 (schema 0x89abcdef)". No printf (MCU-friendly).
/// @return characters written without the NUL (truncated to capacity - 1)
std::size_t formatCompatibility(const CompatibilityReport& r, char* out, std::size_t capacity);

} // namespace rwp::protocol
