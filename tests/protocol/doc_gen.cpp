#include "doc_gen.hpp"

#include "core/protocol/protocol.hpp"
#include "firmware/app/param_store.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace rwp::protocol::doc {
namespace {

std::string fmt(const char* f, ...) __attribute__((format(gnu_printf, 1, 2)));
std::string fmt(const char* f, ...) {
    char buf[512];
    va_list ap;
    va_start(ap, f);
    std::vsnprintf(buf, sizeof buf, f, ap);
    va_end(ap);
    return buf;
}

// Shortest decimal that reads back as the same float.
std::string shortest(float v) {
    for (int prec = 1; prec <= 9; ++prec) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.*g", prec, static_cast<double>(v));
        if (std::strtof(buf, nullptr) == v) {
            return buf;
        }
    }
    return fmt("%.9g", static_cast<double>(v));
}

std::string hex(const std::uint8_t* p, std::size_t n) {
    std::string s;
    for (std::size_t i = 0; i < n; ++i) {
        s += fmt("%02x", p[i]);
        if (i + 1 < n) {
            s += ((i + 1) % 16 == 0) ? "\n" : " ";
        }
    }
    return s;
}

struct Field {
    std::string type;
    std::string name;
    std::size_t size;
};

std::vector<Field> parse(const char* layout) {
    std::vector<Field> out;
    std::string s(layout);
    std::size_t pos = 0;
    while (pos < s.size()) {
        std::size_t end = s.find(';', pos);
        if (end == std::string::npos) {
            end = s.size();
        }
        const std::string item = s.substr(pos, end - pos);
        const std::size_t sp = item.find(' ');
        Field f{item.substr(0, sp), item.substr(sp + 1), layoutSize(item.c_str())};
        out.push_back(f);
        pos = end + 1;
    }
    return out;
}

const char* directionName(Direction d) {
    switch (d) {
    case Direction::HostToFirmware:
        return "host → fw";
    case Direction::FirmwareToHost:
        return "fw → host";
    case Direction::Both:
        return "both";
    }
    return "?";
}

std::string typeName(const std::string& t) {
    if (t == "f32") {
        return "f32 (binary32 LE)";
    }
    if (t[0] == 'c') {
        return "char[" + t.substr(1) + "]";
    }
    return t + (t == "u8" ? "" : " LE");
}

template <typename Msg>
std::string example(const char* title, const Msg& m, std::uint16_t seq) {
    std::uint8_t payload[kMaxPayload];
    const std::size_t n = encodePayload(m, payload, sizeof payload);
    std::uint8_t body[kMaxFrameBody];
    body[0] = static_cast<std::uint8_t>(Msg::kId);
    body[1] = static_cast<std::uint8_t>(seq & 0xFF);
    body[2] = static_cast<std::uint8_t>(seq >> 8);
    for (std::size_t i = 0; i < n; ++i) {
        body[3 + i] = payload[i];
    }
    const std::uint32_t crc = crc32(body, 3 + n);
    for (int i = 0; i < 4; ++i) {
        body[3 + n + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
    }
    std::uint8_t wire[kMaxWireFrame];
    const std::size_t w = encodeMessage(m, seq, wire, sizeof wire);
    std::string s = fmt("**%s** (seq %u): CRC-32 = 0x%08x\n\n", title, seq, crc);
    s += "```\nbody (" + std::to_string(3 + n + 4) + " bytes):\n" + hex(body, 3 + n + 4) +
         "\nwire (" + std::to_string(w) + " bytes, COBS + 00):\n" + hex(wire, w) + "\n```\n\n";
    return s;
}

} // namespace

std::string generate() {
    std::string s;
    s += "### Constants\n\n";
    s += "| name | value |\n|---|---|\n";
    s += fmt("| protocol version | %u |\n", kProtocolVersion);
    s += fmt("| schema hash | 0x%08x |\n", kSchemaHash);
    s += fmt("| parameter count | %zu |\n", kParamCount);
    s += fmt("| default parameter values hash | 0x%08x |\n", ParamSet{}.hash());
    s += fmt("| largest payload | %zu bytes |\n", kMaxPayload);
    s += fmt("| largest frame body | %zu bytes |\n", kMaxFrameBody);
    s += fmt("| largest wire frame (COBS + delimiter) | %zu bytes |\n", kMaxWireFrame);
    s += fmt("| stored parameter record (section 6) | %zu bytes (16 + 6 per parameter) |\n",
             rwp::fw::kParamRecordSize);
    s += "\n### Message ids\n\n";
    s += "| id | name | direction | payload bytes |\n|---|---|---|---|\n";
    for (const MessageInfo& m : kMessageTable) {
        const std::string len = m.minPayload == m.maxPayload
                                    ? std::to_string(m.minPayload)
                                    : std::to_string(m.minPayload) + " .. " +
                                          std::to_string(m.maxPayload);
        s += fmt("| 0x%02x | %s | %s | %s |\n", static_cast<unsigned>(m.id), m.name,
                 directionName(m.direction), len.c_str());
    }
    s += "\n### Payload layouts\n\n";
    s += "Offsets are from the first payload byte (frame body offset 3). `reserved` fields are "
         "sent as 0 and ignored.\n\n";
    for (const MessageInfo& m : kMessageTable) {
        s += fmt("#### 0x%02x %s\n\n", static_cast<unsigned>(m.id), m.name);
        s += "| offset | type | field |\n|---|---|---|\n";
        std::size_t off = 0;
        for (const Field& f : parse(m.layout)) {
            s += fmt("| %zu | %s | %s |\n", off, typeName(f.type).c_str(), f.name.c_str());
            off += f.size;
        }
        if (m.maxElements != 0) {
            const std::size_t elem = layoutSize(m.element);
            std::size_t eoff = 0;
            for (const Field& f : parse(m.element)) {
                s += fmt("| %zu + %zu·i + %zu | %s | %s[i] |\n", off, elem, eoff,
                         typeName(f.type).c_str(), f.name.c_str());
                eoff += f.size;
            }
            s += fmt("\nRepeated element: %zu bytes, i = 0 .. n-1, n <= %u. Payload length = "
                     "%zu + %zu·n exactly.\n",
                     elem, m.maxElements, off, elem);
        }
        s += "\n";
    }
    s += "### Parameter table\n\n";
    s += "Flags: `I` integer (value must be integral), `D` refused while Armed.\n\n";
    s += "| id | name | unit | default | min | max | group | flags | meaning |\n"
         "|---|---|---|---|---|---|---|---|---|\n";
    for (const ParamInfo& p : kParamTable) {
        std::string flags;
        if ((p.flags & param_flag::kInteger) != 0) {
            flags += "I";
        }
        if ((p.flags & param_flag::kRequiresDisarmed) != 0) {
            flags += "D";
        }
        s += fmt("| %u | %s | %s | %s | %s | %s | %s | %s | %s |\n",
                 static_cast<unsigned>(p.id), p.name, p.unit, shortest(p.defaultValue).c_str(),
                 shortest(p.minValue).c_str(), shortest(p.maxValue).c_str(),
                 kParamGroupNames[static_cast<std::size_t>(p.group)],
                 flags.empty() ? "-" : flags.c_str(), p.description);
    }
    s += "\n### Schema hash input\n\n";
    s += "The exact byte string hashed for `schema_hash` (section 4), row by row: `\"...\"` is "
         "a string's ASCII bytes followed by one 00, other fields are hex, little-endian as "
         "transmitted (u8 one byte, u16 two, u32 four). FNV-1a 32 starts at 0x811c9dc5; the "
         "running value is given after the version and after each row, so a client can check its "
         "implementation step by step.\n\n```\n";
    {
        Fnv1a h;
        h.u16(kProtocolVersion);
        s += fmt("version  %02x %02x                                  -> 0x%08x\n",
                 kProtocolVersion & 0xFFu, kProtocolVersion >> 8, h.value());
        for (const MessageInfo& m : kMessageTable) {
            h.byte(static_cast<std::uint8_t>(m.id));
            h.str(m.name);
            h.byte(static_cast<std::uint8_t>(m.direction));
            h.str(m.layout);
            h.str(m.element);
            h.byte(m.maxElements);
            s += fmt("message  %02x \"%s\" %02x \"%s\" \"%s\" %02x -> 0x%08x\n",
                     static_cast<unsigned>(m.id), m.name, static_cast<unsigned>(m.direction),
                     m.layout, m.element, m.maxElements, h.value());
        }
        const auto le32 = [](std::uint32_t v) {
            return fmt("%02x %02x %02x %02x", v & 0xFFu, (v >> 8) & 0xFFu, (v >> 16) & 0xFFu,
                       v >> 24);
        };
        for (const ParamInfo& p : kParamTable) {
            const auto id = static_cast<unsigned>(p.id);
            h.u16(static_cast<std::uint16_t>(p.id));
            h.str(p.name);
            h.str(p.unit);
            h.byte(static_cast<std::uint8_t>(p.group));
            h.byte(p.flags);
            h.u32(constexprFloatBits(p.defaultValue));
            h.u32(constexprFloatBits(p.minValue));
            h.u32(constexprFloatBits(p.maxValue));
            s += fmt("param    %02x %02x \"%s\" \"%s\" %02x %02x %s %s %s -> 0x%08x\n", id & 0xFFu,
                     id >> 8, p.name, p.unit, static_cast<unsigned>(p.group), p.flags,
                     le32(constexprFloatBits(p.defaultValue)).c_str(),
                     le32(constexprFloatBits(p.minValue)).c_str(),
                     le32(constexprFloatBits(p.maxValue)).c_str(), h.value());
        }
        s += "```\n\n";
        s += fmt("Final value: 0x%08x = `schema_hash`. Direction codes: 1 host → fw, 2 fw → host, "
                 "3 both. Group codes: ",
                 h.value());
        for (std::size_t g = 0; g < sizeof kParamGroupNames / sizeof kParamGroupNames[0]; ++g) {
            s += fmt("%s%zu %s", g == 0 ? "" : ", ", g, kParamGroupNames[g]);
        }
        s += ". Flag bits: 0x01 `I` (integer), 0x02 `D` (refused while Armed). Type spellings in "
             "the layout strings: `u8 u16 u32 u64 f32` and `cN` (N chars), then one space and "
             "the field name; fields separated by `;`, no trailing `;`.\n";
    }
    s += "\n### Example frames\n\n";
    s += fmt("CRC-32 check: crc32(\"123456789\") = 0x%08x.\n\n", kCrc32Check);
    s += example("HELLO protocol_version=1 nonce=0x12345678", HelloMsg{1, 0x12345678u}, 0);
    s += example("ARM token=7", ArmMsg{7}, 42);
    s += example("PARAM_SET gamma (30) = 1.0 token=3", ParamSetMsg{30, 3, 1.0f}, 43);
    ParamBatchMsg batch;
    batch.token = 9;
    batch.count = 3;
    batch.entries[0] = {static_cast<std::uint16_t>(ParamId::Mode), 2.0f};
    batch.entries[1] = {static_cast<std::uint16_t>(ParamId::GammaD), 0.1f};
    batch.entries[2] = {static_cast<std::uint16_t>(ParamId::AlphaMax), 0.087f};
    s += example("PARAM_BATCH token=9 {mode=2, gamma_d=0.1, alpha_max=0.087}", batch, 44);
    TelemetryMsg t;
    t.tick = 1000;
    t.timeUs = 1000000;
    t.alpha = 0.01f;
    t.alphaDot = -0.2f;
    t.theta = 3.0f;
    t.thetaDot = 12.5f;
    t.u = 0.05f;
    t.uNom = 0.06f;
    t.barrier = 0.0037f;
    t.loopTimeUs = 85;
    t.loopTimeMaxUs = 120;
    t.mode = ControlMode::LqrContinuousCbf;
    t.flags = telemetry_flag::kCbfEnabled | telemetry_flag::kConstraintActive;
    t.qpIterations = 1;
    t.supervisorState = SupervisorState::Armed;
    s += example("TELEMETRY tick=1000 time_us=1000000 alpha=0.01 ... mode=1 armed", t, 1000);
    return s;
}

bool splice(std::string& document, const std::string& generated) {
    const std::size_t b = document.find(kBeginMarker);
    const std::size_t e = document.find(kEndMarker);
    if (b == std::string::npos || e == std::string::npos || e < b) {
        return false;
    }
    const std::size_t start = b + std::string(kBeginMarker).size();
    document.replace(start, e - start, "\n" + generated);
    return true;
}

std::string extract(const std::string& document) {
    const std::size_t b = document.find(kBeginMarker);
    const std::size_t e = document.find(kEndMarker);
    if (b == std::string::npos || e == std::string::npos || e < b) {
        return "";
    }
    std::size_t start = b + std::string(kBeginMarker).size();
    while (start < e && document[start] == '\n') {
        ++start;
    }
    return document.substr(start, e - start);
}

} // namespace rwp::protocol::doc
