// docs/protocol.md carries the generated tables of this build (ids, layouts, parameter table,
// schema hash, example frames); regenerate with `rwp_protocol_doc --update docs/protocol.md`.
#include "doc_gen.hpp"

#include "core/protocol/protocol.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

TEST(Docs, ProtocolMdIsUpToDate) {
    std::ifstream in(RWP_SOURCE_DIR "/docs/protocol.md");
    ASSERT_TRUE(in) << "docs/protocol.md missing";
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string current = rwp::protocol::doc::extract(ss.str());
    ASSERT_FALSE(current.empty()) << "generated-section markers missing";
    EXPECT_EQ(current, rwp::protocol::doc::generate())
        << "docs/protocol.md is stale: run rwp_protocol_doc --update docs/protocol.md";
}

TEST(Docs, GeneratedSectionListsEveryMessageAndParameter) {
    const std::string g = rwp::protocol::doc::generate();
    for (const auto& m : rwp::protocol::kMessageTable) {
        EXPECT_NE(g.find(m.name), std::string::npos) << m.name;
    }
    for (const auto& p : rwp::protocol::kParamTable) {
        EXPECT_NE(g.find(std::string("| ") + p.name + " |"), std::string::npos) << p.name;
    }
}
