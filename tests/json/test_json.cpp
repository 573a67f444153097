#include "core/json/json.hpp"

#include <gtest/gtest.h>

#include <string>

using rwp::json::JsonError;
using rwp::json::JsonValue;
using rwp::json::parseJson;

TEST(Json, ParsesAllTypesWithPositions) {
    const std::string text = "{\n  \"a\": 1.5e2,\n  \"b\": [true, false, null],\n"
                             "  \"c\": {\"d\": \"x\\u00e9\\n\"},\n  \"e\": -0\n}";
    const JsonValue v = parseJson(text, "t.json");
    ASSERT_EQ(v.type, JsonValue::Type::Object);
    ASSERT_EQ(v.object.size(), 4U);
    const JsonValue* a = v.find("a");
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->number, 150.0);
    EXPECT_EQ(a->text, "1.5e2");
    EXPECT_EQ(a->line, 2);
    EXPECT_EQ(a->column, 8);
    const JsonValue* b = v.find("b");
    ASSERT_NE(b, nullptr);
    ASSERT_EQ(b->array.size(), 3U);
    EXPECT_TRUE(b->array[0].boolean);
    EXPECT_EQ(b->array[2].type, JsonValue::Type::Null);
    EXPECT_EQ(v.find("c")->find("d")->text, "x\xC3\xA9\n");
    EXPECT_EQ(v.find("e")->number, 0.0);
    EXPECT_EQ(v.find("zz"), nullptr);
}

namespace {
std::string errorOf(const std::string& text) {
    try {
        (void)parseJson(text, "f.json");
    } catch (const JsonError& e) {
        return e.what();
    }
    return "no error";
}
} // namespace

TEST(Json, ErrorsNameFileLineAndColumn) {
    EXPECT_EQ(errorOf("{\n  \"a\": 1,\n  \"a\": 2\n}"), "f.json:3:3: duplicate key \"a\"");
    EXPECT_EQ(errorOf("{\"a\": 01}"), "f.json:1:8: leading zeros are not allowed in numbers");
    EXPECT_EQ(errorOf("{\"a\": 1,}"), "f.json:1:9: expected a string key");
    EXPECT_EQ(errorOf("[1 2]"), "f.json:1:4: expected ',' or ']' in array");
    EXPECT_EQ(errorOf("{\"a\": tru}"), "f.json:1:10: invalid literal (expected 'true')");
    EXPECT_EQ(errorOf("\"abc"), "f.json:1:5: unterminated string");
    EXPECT_EQ(errorOf("{} x"), "f.json:1:4: unexpected text after the JSON value");
    EXPECT_EQ(errorOf(""), "f.json:1:1: unexpected end of input (expected a value)");
    EXPECT_EQ(errorOf("1e999"), "f.json:1:1: number out of range: 1e999");
    EXPECT_NE(errorOf("\"\\ud800\""), "no error");
    EXPECT_NE(errorOf("[1.]"), "no error");
    EXPECT_NE(errorOf(std::string(100, '[') + std::string(100, ']')), "no error"); // too deep
}
