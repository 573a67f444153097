#include "core/json/json.hpp"

#include <charconv>
#include <cstdint>
#include <system_error>

namespace rwp::json {

const JsonValue* JsonValue::find(const std::string& key) const {
    for (const auto& kv : object) {
        if (kv.first == key) {
            return &kv.second;
        }
    }
    return nullptr;
}

const char* JsonValue::typeName() const {
    switch (type) {
    case Type::Null:
        return "null";
    case Type::Bool:
        return "boolean";
    case Type::Number:
        return "number";
    case Type::String:
        return "string";
    case Type::Array:
        return "array";
    case Type::Object:
        return "object";
    }
    return "?";
}

namespace {

constexpr int kMaxDepth = 64;

class Parser {
public:
    Parser(const std::string& text, const std::string& source) : m_s(text), m_source(source) {}

    JsonValue parseDocument() {
        skipSpace();
        JsonValue v = parseValue(0);
        skipSpace();
        if (m_pos != m_s.size()) {
            fail("unexpected text after the JSON value");
        }
        return v;
    }

private:
    [[noreturn]] void fail(const std::string& msg) const { failAt(m_line, m_col, msg); }
    [[noreturn]] void failAt(int line, int col, const std::string& msg) const {
        throw JsonError(m_source + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " +
                        msg);
    }

    [[nodiscard]] bool atEnd() const { return m_pos >= m_s.size(); }
    [[nodiscard]] char peek() const { return atEnd() ? '\0' : m_s[m_pos]; }
    char get() {
        const char c = m_s[m_pos++];
        if (c == '\n') {
            ++m_line;
            m_col = 1;
        } else {
            ++m_col;
        }
        return c;
    }

    void skipSpace() {
        while (!atEnd()) {
            const char c = peek();
            if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
                get();
            } else {
                break;
            }
        }
    }

    void expectWord(const char* word) {
        for (const char* p = word; *p != '\0'; ++p) {
            if (atEnd() || peek() != *p) {
                fail(std::string("invalid literal (expected '") + word + "')");
            }
            get();
        }
    }

    JsonValue parseValue(int depth) {
        if (depth > kMaxDepth) {
            fail("nesting deeper than 64 levels");
        }
        JsonValue v;
        v.line = m_line;
        v.column = m_col;
        if (atEnd()) {
            fail("unexpected end of input (expected a value)");
        }
        const char c = peek();
        if (c == '{') {
            parseObject(v, depth);
        } else if (c == '[') {
            parseArray(v, depth);
        } else if (c == '"') {
            v.type = JsonValue::Type::String;
            v.text = parseString();
        } else if (c == 't') {
            expectWord("true");
            v.type = JsonValue::Type::Bool;
            v.boolean = true;
        } else if (c == 'f') {
            expectWord("false");
            v.type = JsonValue::Type::Bool;
            v.boolean = false;
        } else if (c == 'n') {
            expectWord("null");
            v.type = JsonValue::Type::Null;
        } else if (c == '-' || (c >= '0' && c <= '9')) {
            parseNumber(v);
        } else {
            fail(std::string("unexpected character '") + c + "' (expected a value)");
        }
        return v;
    }

    void parseObject(JsonValue& v, int depth) {
        v.type = JsonValue::Type::Object;
        get(); // {
        skipSpace();
        if (peek() == '}') {
            get();
            return;
        }
        while (true) {
            skipSpace();
            if (peek() != '"') {
                fail("expected a string key");
            }
            const int keyLine = m_line;
            const int keyCol = m_col;
            std::string key = parseString();
            if (v.find(key) != nullptr) {
                failAt(keyLine, keyCol, "duplicate key \"" + key + "\"");
            }
            skipSpace();
            if (peek() != ':') {
                fail("expected ':' after key \"" + key + "\"");
            }
            get();
            skipSpace();
            JsonValue member = parseValue(depth + 1);
            v.object.emplace_back(std::move(key), std::move(member));
            skipSpace();
            const char c = peek();
            if (c == ',') {
                get();
                continue;
            }
            if (c == '}') {
                get();
                return;
            }
            fail(atEnd() ? "unexpected end of input in object" : "expected ',' or '}' in object");
        }
    }

    void parseArray(JsonValue& v, int depth) {
        v.type = JsonValue::Type::Array;
        get(); // [
        skipSpace();
        if (peek() == ']') {
            get();
            return;
        }
        while (true) {
            skipSpace();
            v.array.push_back(parseValue(depth + 1));
            skipSpace();
            const char c = peek();
            if (c == ',') {
                get();
                continue;
            }
            if (c == ']') {
                get();
                return;
            }
            fail(atEnd() ? "unexpected end of input in array" : "expected ',' or ']' in array");
        }
    }

    unsigned parseHex4() {
        unsigned cp = 0;
        for (int i = 0; i < 4; ++i) {
            if (atEnd()) {
                fail("unexpected end of input in \\u escape");
            }
            const char h = get();
            cp <<= 4U;
            if (h >= '0' && h <= '9') {
                cp |= static_cast<unsigned>(h - '0');
            } else if (h >= 'a' && h <= 'f') {
                cp |= static_cast<unsigned>(h - 'a' + 10);
            } else if (h >= 'A' && h <= 'F') {
                cp |= static_cast<unsigned>(h - 'A' + 10);
            } else {
                fail("invalid hex digit in \\u escape");
            }
        }
        return cp;
    }

    static void appendUtf8(std::string& out, unsigned cp) {
        if (cp < 0x80U) {
            out.push_back(static_cast<char>(cp));
        } else if (cp < 0x800U) {
            out.push_back(static_cast<char>(0xC0U | (cp >> 6U)));
            out.push_back(static_cast<char>(0x80U | (cp & 0x3FU)));
        } else if (cp < 0x10000U) {
            out.push_back(static_cast<char>(0xE0U | (cp >> 12U)));
            out.push_back(static_cast<char>(0x80U | ((cp >> 6U) & 0x3FU)));
            out.push_back(static_cast<char>(0x80U | (cp & 0x3FU)));
        } else {
            out.push_back(static_cast<char>(0xF0U | (cp >> 18U)));
            out.push_back(static_cast<char>(0x80U | ((cp >> 12U) & 0x3FU)));
            out.push_back(static_cast<char>(0x80U | ((cp >> 6U) & 0x3FU)));
            out.push_back(static_cast<char>(0x80U | (cp & 0x3FU)));
        }
    }

    std::string parseString() {
        get(); // opening quote
        std::string out;
        while (true) {
            if (atEnd()) {
                fail("unterminated string");
            }
            const char c = get();
            if (c == '"') {
                return out;
            }
            if (static_cast<unsigned char>(c) < 0x20U) {
                fail("control character in string (escape it)");
            }
            if (c != '\\') {
                out.push_back(c);
                continue;
            }
            if (atEnd()) {
                fail("unterminated escape");
            }
            const char e = get();
            switch (e) {
            case '"':
                out.push_back('"');
                break;
            case '\\':
                out.push_back('\\');
                break;
            case '/':
                out.push_back('/');
                break;
            case 'b':
                out.push_back('\b');
                break;
            case 'f':
                out.push_back('\f');
                break;
            case 'n':
                out.push_back('\n');
                break;
            case 'r':
                out.push_back('\r');
                break;
            case 't':
                out.push_back('\t');
                break;
            case 'u': {
                unsigned cp = parseHex4();
                if (cp >= 0xD800U && cp <= 0xDBFFU) {
                    if (peek() != '\\') {
                        fail("unpaired surrogate in \\u escape");
                    }
                    get();
                    if (peek() != 'u') {
                        fail("unpaired surrogate in \\u escape");
                    }
                    get();
                    const unsigned lo = parseHex4();
                    if (lo < 0xDC00U || lo > 0xDFFFU) {
                        fail("invalid low surrogate in \\u escape");
                    }
                    cp = 0x10000U + ((cp - 0xD800U) << 10U) + (lo - 0xDC00U);
                } else if (cp >= 0xDC00U && cp <= 0xDFFFU) {
                    fail("unpaired surrogate in \\u escape");
                }
                appendUtf8(out, cp);
                break;
            }
            default:
                fail(std::string("invalid escape '\\") + e + "'");
            }
        }
    }

    void parseNumber(JsonValue& v) {
        const std::size_t start = m_pos;
        auto digits = [this]() {
            std::size_t n = 0;
            while (!atEnd() && peek() >= '0' && peek() <= '9') {
                get();
                ++n;
            }
            return n;
        };
        if (peek() == '-') {
            get();
        }
        if (peek() == '0') {
            get();
            if (peek() >= '0' && peek() <= '9') {
                fail("leading zeros are not allowed in numbers");
            }
        } else if (digits() == 0) {
            fail("invalid number");
        }
        if (peek() == '.') {
            get();
            if (digits() == 0) {
                fail("expected digits after the decimal point");
            }
        }
        if (peek() == 'e' || peek() == 'E') {
            get();
            if (peek() == '+' || peek() == '-') {
                get();
            }
            if (digits() == 0) {
                fail("expected digits in the exponent");
            }
        }
        v.type = JsonValue::Type::Number;
        v.text = m_s.substr(start, m_pos - start);
        const char* first = m_s.data() + start;
        const char* last = m_s.data() + m_pos;
        const auto res = std::from_chars(first, last, v.number);
        if (res.ec != std::errc() || res.ptr != last) {
            failAt(v.line, v.column, "number out of range: " + v.text);
        }
    }

    const std::string& m_s;
    const std::string& m_source;
    std::size_t m_pos = 0;
    int m_line = 1;
    int m_col = 1;
};

} // namespace

JsonValue parseJson(const std::string& text, const std::string& sourceName) {
    Parser p(text, sourceName);
    return p.parseDocument();
}

} // namespace rwp::json
