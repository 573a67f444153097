#pragma once
/// Small command-line helpers shared by the rwpsim sub-commands: strict number parsing with
/// errors that name the option, and a JSON writer for --json outputs.

#include <Eigen/Core>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace rwpsim {

/// A user error: bad option, bad value. main() prints it and exits with status 2.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Parses a finite double or throws UsageError naming the option.
[[nodiscard]] double parseNumber(const std::string& option, const std::string& text);
/// Parses a comma- or space-separated list of finite doubles.
[[nodiscard]] std::vector<double> parseList(const std::string& option, const std::string& text);
/// Parses a non-negative integer.
[[nodiscard]] long long parseInteger(const std::string& option, const std::string& text);

/// Minimal streaming JSON writer (objects, arrays, numbers with round-trip precision).
class JsonWriter {
public:
    JsonWriter& beginObject();
    JsonWriter& endObject();
    JsonWriter& beginArray();
    JsonWriter& endArray();
    JsonWriter& key(const std::string& k);
    JsonWriter& value(double v);
    JsonWriter& value(long long v);
    JsonWriter& value(bool v);
    JsonWriter& value(const std::string& v);
    /// Matrix as row-major nested arrays; a vector (one column) as a flat array.
    JsonWriter& matrix(const Eigen::MatrixXd& m, bool flattenVector = false);
    [[nodiscard]] std::string str() const { return m_out.str(); }

private:
    void separate();
    std::ostringstream m_out;
    std::vector<bool> m_first; // per open container: no element written yet
    bool m_afterKey = false;
};

/// Quotes and escapes a string for JSON.
[[nodiscard]] std::string jsonQuote(const std::string& s);

} // namespace rwpsim
