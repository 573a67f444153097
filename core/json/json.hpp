#pragma once
/// Minimal JSON reader for the project's files: scenarios (core/sim), experiments and lab
/// settings (device/lab), rwpsim's inputs. Host only; allocates and throws.
/// RFC 8259 grammar: objects, arrays, strings (with \uXXXX escapes, UTF-8 output), numbers,
/// true/false/null. Every value remembers the line and column where it starts, so that scenario
/// errors can name the key and its line. Duplicate keys in one object are rejected.
/// Number parsing uses std::from_chars (locale-independent).

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace rwp::json {

/// Syntax error; what() is "<source>:<line>:<column>: <message>".
class JsonError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// One parsed JSON value.
struct JsonValue {
    enum class Type { Null, Bool, Number, String, Array, Object };
    Type type = Type::Null;
    bool boolean = false;
    double number = 0.0;
    std::string text; ///< the string's value, or the number's literal text
    std::vector<JsonValue> array;
    std::vector<std::pair<std::string, JsonValue>> object; ///< in file order
    int line = 0;   ///< 1-based line of the first character
    int column = 0; ///< 1-based column of the first character

    /// Member by key or nullptr (objects only).
    [[nodiscard]] const JsonValue* find(const std::string& key) const;
    /// "null", "boolean", "number", "string", "array" or "object".
    [[nodiscard]] const char* typeName() const;
};

/// Parse a complete JSON text (one value plus optional whitespace).
/// @param sourceName used as the prefix of error messages (a file name)
[[nodiscard]] JsonValue parseJson(const std::string& text, const std::string& sourceName);

} // namespace rwp::json
