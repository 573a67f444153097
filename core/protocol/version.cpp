#include "core/protocol/version.hpp"

namespace rwp::protocol {
namespace {

class TextWriter {
public:
    TextWriter(char* out, std::size_t capacity) : m_out(out), m_cap(capacity) {
        if (m_cap != 0) {
            m_out[0] = '\0';
        }
    }
    void str(const char* s) {
        while (*s != '\0') {
            ch(*s++);
        }
    }
    void dec(std::uint32_t v) {
        char digits[10];
        int n = 0;
        do {
            digits[n++] = static_cast<char>('0' + v % 10u);
            v /= 10u;
        } while (v != 0);
        while (n > 0) {
            ch(digits[--n]);
        }
    }
    void hex32(std::uint32_t v) {
        str("0x");
        for (int shift = 28; shift >= 0; shift -= 4) {
            ch("0123456789abcdef"[(v >> shift) & 0xFu]);
        }
    }
    [[nodiscard]] std::size_t size() const { return m_len; }

private:
    void ch(char c) {
        if (m_cap == 0 || m_len + 1 >= m_cap) {
            return;
        }
        m_out[m_len++] = c;
        m_out[m_len] = '\0';
    }
    char* m_out;
    std::size_t m_cap;
    std::size_t m_len = 0;
};

} // namespace

CompatibilityReport checkCompatible(const IdentityMsg& identity) {
    CompatibilityReport r;
    r.firmwareProtocol = identity.protocolVersion;
    r.firmwareSchema = identity.schemaHash;
    if (identity.protocolVersion != kProtocolVersion) {
        r.result = Compatibility::ProtocolMismatch;
    } else if (identity.schemaHash != kSchemaHash) {
        r.result = Compatibility::SchemaMismatch;
    } else if (identity.paramCount != kParamCount) {
        r.result = Compatibility::ParamCountMismatch;
    } else {
        r.result = Compatibility::Compatible;
    }
    return r;
}

std::size_t formatCompatibility(const CompatibilityReport& r, char* out, std::size_t capacity) {
    TextWriter w(out, capacity);
    switch (r.result) {
    case Compatibility::Compatible:
        w.str("compatible firmware: ");
        break;
    case Compatibility::ProtocolMismatch:
        w.str("incompatible firmware (protocol version differs): ");
        break;
    case Compatibility::SchemaMismatch:
        w.str("incompatible firmware (same protocol version, different schema): ");
        break;
    case Compatibility::ParamCountMismatch:
        w.str("incompatible firmware (parameter count differs): ");
        break;
    }
    w.str("firmware speaks protocol v");
    w.dec(r.firmwareProtocol);
    w.str(" (schema ");
    w.hex32(r.firmwareSchema);
    w.str("), host expects v");
    w.dec(r.hostProtocol);
    w.str(" (schema ");
    w.hex32(r.hostSchema);
    w.str(")");
    return w.size();
}

} // namespace rwp::protocol
