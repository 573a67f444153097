#include "firmware/app/param_store.hpp"

#include "core/protocol/crc32.hpp"
#include "core/protocol/hash.hpp"
#include "core/protocol/wire.hpp"

namespace rwp::fw {

using protocol::BootParams;

std::uint32_t paramSchemaHash() {
    protocol::Fnv1a h;
    for (const protocol::ParamInfo& p : protocol::kParamTable) {
        h.u16(static_cast<std::uint16_t>(p.id));
        h.str(p.name);
        h.str(p.unit);
        h.byte(static_cast<std::uint8_t>(p.group));
        h.byte(p.flags);
        h.u32(protocol::floatToBits(p.defaultValue));
        h.u32(protocol::floatToBits(p.minValue));
        h.u32(protocol::floatToBits(p.maxValue));
    }
    return h.value();
}

void encodeParamRecord(const protocol::ParamSet& params, std::uint8_t* out) {
    protocol::ByteWriter w(out, kParamRecordSize);
    w.u32(kParamRecordMagic);
    w.u16(kParamRecordVersion);
    w.u16(static_cast<std::uint16_t>(protocol::kParamCount));
    w.u32(paramSchemaHash());
    for (std::size_t i = 0; i < protocol::kParamCount; ++i) {
        w.u16(static_cast<std::uint16_t>(protocol::kParamTable[i].id));
        w.f32(params.at(i));
    }
    w.u32(protocol::crc32(out, kParamRecordSize - 4));
}

BootParams decodeParamRecord(const std::uint8_t* record, protocol::ParamSet& params) {
    protocol::ByteReader r(record, kParamRecordSize);
    if (r.u32() != kParamRecordMagic) {
        return BootParams::NoRecord; // erased (0xFF), zeroed, or never written
    }
    const std::uint32_t crc = protocol::crc32(record, kParamRecordSize - 4);
    protocol::ByteReader tail(record + kParamRecordSize - 4, 4);
    if (tail.u32() != crc) {
        return BootParams::BadCrc;
    }
    const std::uint16_t version = r.u16();
    const std::uint16_t count = r.u16();
    const std::uint32_t schema = r.u32();
    if (version != kParamRecordVersion || count != protocol::kParamCount ||
        schema != paramSchemaHash()) {
        return BootParams::SchemaMismatch;
    }
    protocol::ParamSet loaded;
    for (std::size_t i = 0; i < protocol::kParamCount; ++i) {
        const std::uint16_t id = r.u16();
        const float value = r.f32();
        if (id != static_cast<std::uint16_t>(protocol::kParamTable[i].id)) {
            return BootParams::SchemaMismatch;
        }
        if (protocol::validateParamWrite(id, value, protocol::SupervisorState::Disarmed) !=
                protocol::ParamStatus::Ok ||
            loaded.set(id, value) != protocol::ParamStatus::Ok) {
            return BootParams::InvalidValue;
        }
    }
    params = loaded;
    return BootParams::Loaded;
}

} // namespace rwp::fw
