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

namespace {
/// A PARAM_SET with a wider id: the same names, another type.
struct WideParamSet {
    std::uint32_t id = 0;
    std::uint16_t token = 0;
    float value = 0.0f;
};

template <std::size_t N>
std::array<rwp::protocol::MessageInfo, rwp::protocol::kMessageTable.size()>
withLayout(rwp::protocol::MsgId id, const rwp::protocol::schema::FixedString<N>& layout) {
    auto table = rwp::protocol::kMessageTable;
    for (auto& row : table) {
        if (row.id == id) {
            row.layout = layout.data;
        }
    }
    return table;
}
} // namespace

TEST(Schema, LayoutStringsComeFromTheDescriptors) {
    using namespace rwp::protocol;
    EXPECT_STREQ(findMessage(MsgId::ParamSet)->layout, "u16 id;u16 token;f32 value");
    EXPECT_STREQ(findMessage(MsgId::ModeSet)->layout, "u16 token;u8 mode;u8 reserved");
    EXPECT_STREQ(findMessage(MsgId::ParamBatch)->element, "u16 id;f32 value");
    EXPECT_EQ(schemaHashOf(kMessageTable), kSchemaHash);
}

TEST(Schema, SwappingTwoFieldsOfTheSameTypeChangesTheHashAndTheBytes) {
    using namespace rwp::protocol;
    using schema::field;
    static constexpr auto kSwapped = schema::buildLayout<schema::Layout<ParamSetMsg>::kLength + 1>(
        std::make_tuple(field("token", &ParamSetMsg::token), field("id", &ParamSetMsg::id),
                        field("value", &ParamSetMsg::value)));
    EXPECT_STREQ(kSwapped.data, "u16 token;u16 id;f32 value");
    EXPECT_NE(schemaHashOf(withLayout(MsgId::ParamSet, kSwapped)), kSchemaHash);
    // and the codec follows the descriptor's order: id first
    ParamSetMsg m;
    m.id = 0x0102;
    m.token = 0x0304;
    m.value = 1.0f;
    std::uint8_t out[8] = {};
    ASSERT_EQ(encodePayload(m, out, sizeof out), 8U);
    EXPECT_EQ(out[0], 0x02);
    EXPECT_EQ(out[2], 0x04);
}

TEST(Schema, ChangingAFieldTypeChangesTheHash) {
    using namespace rwp::protocol;
    using schema::field;
    static constexpr auto kWide = schema::buildLayout<schema::layoutLength(std::make_tuple(
                                                          field("id", &WideParamSet::id),
                                                          field("token", &WideParamSet::token),
                                                          field("value", &WideParamSet::value))) +
                                                      1>(
        std::make_tuple(field("id", &WideParamSet::id), field("token", &WideParamSet::token),
                        field("value", &WideParamSet::value)));
    EXPECT_STREQ(kWide.data, "u32 id;u16 token;f32 value");
    EXPECT_NE(schemaHashOf(withLayout(MsgId::ParamSet, kWide)), kSchemaHash);
}

