// Handshake compatibility and schema hash.
#include "core/protocol/protocol.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace rwp::protocol;

namespace {
IdentityMsg matchingIdentity() {
    IdentityMsg id;
    id.setName("rwp-fw-sil");
    id.protocolVersion = kProtocolVersion;
    id.schemaHash = kSchemaHash;
    id.paramCount = static_cast<std::uint16_t>(kParamCount);
    return id;
}
std::string text(const CompatibilityReport& r) {
    char buf[160];
    const std::size_t n = formatCompatibility(r, buf, sizeof buf);
    EXPECT_EQ(n, std::string(buf).size());
    return buf;
}
} // namespace

TEST(Version, MatchingFirmwareIsCompatible) {
    const auto r = checkCompatible(matchingIdentity());
    EXPECT_TRUE(r.ok());
    EXPECT_EQ(r.firmwareProtocol, kProtocolVersion);
    EXPECT_EQ(r.hostProtocol, kProtocolVersion);
}

TEST(Version, OtherProtocolIsRefusedWithBothVersionsInTheMessage) {
    IdentityMsg id = matchingIdentity();
    id.protocolVersion = static_cast<std::uint16_t>(kProtocolVersion + 1);
    id.schemaHash = 0x12345678u;
    const auto r = checkCompatible(id);
    EXPECT_EQ(r.result, Compatibility::ProtocolMismatch);
    EXPECT_EQ(r.firmwareProtocol, kProtocolVersion + 1);
    const std::string s = text(r);
    EXPECT_NE(s.find("protocol v" + std::to_string(kProtocolVersion + 1)), std::string::npos) << s;
    EXPECT_NE(s.find("host expects v" + std::to_string(kProtocolVersion)), std::string::npos) << s;
    EXPECT_NE(s.find("0x12345678"), std::string::npos) << s;
}

TEST(Version, SameVersionOtherSchemaIsRefused) {
    IdentityMsg id = matchingIdentity();
    id.schemaHash ^= 1u;
    EXPECT_EQ(checkCompatible(id).result, Compatibility::SchemaMismatch);
    id = matchingIdentity();
    id.paramCount = 3;
    EXPECT_EQ(checkCompatible(id).result, Compatibility::ParamCountMismatch);
}

TEST(Version, FormatTruncatesSafely) {
    IdentityMsg id = matchingIdentity();
    id.protocolVersion = 9;
    const auto r = checkCompatible(id);
    char buf[8];
    EXPECT_EQ(formatCompatibility(r, buf, sizeof buf), 7u);
    EXPECT_EQ(buf[7], '\0');
    EXPECT_EQ(formatCompatibility(r, buf, 0), 0u);
}

TEST(Version, SchemaHashIsACompileTimeConstantOverTheTables) {
    static_assert(kSchemaHash == computeSchemaHash());
    static_assert(kSchemaHash != kFnvOffsetBasis);
    // HELLO and IDENTITY are frozen across versions: their ids and layouts must never change.
    EXPECT_EQ(static_cast<int>(MsgId::Hello), 0x01);
    EXPECT_EQ(static_cast<int>(MsgId::Identity), 0x02);
    EXPECT_EQ(std::string(findMessage(MsgId::Hello)->layout), "u16 protocol_version;u32 nonce");
    EXPECT_EQ(findMessage(MsgId::Identity)->minPayload, 36);
}
