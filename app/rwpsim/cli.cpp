#include "app/rwpsim/cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <limits>

namespace rwpsim {

double parseNumber(const std::string& option, const std::string& text) {
    const char* begin = text.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (text.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
        throw UsageError("option " + option + ": '" + text + "' is not a finite number");
    }
    return v;
}

std::vector<double> parseList(const std::string& option, const std::string& text) {
    std::vector<double> out;
    std::string token;
    for (std::size_t i = 0; i <= text.size(); ++i) {
        const char c = i < text.size() ? text[i] : ',';
        if (c == ',' || c == ' ' || c == ';') {
            if (!token.empty()) {
                out.push_back(parseNumber(option, token));
                token.clear();
            }
        } else {
            token.push_back(c);
        }
    }
    if (out.empty()) {
        throw UsageError("option " + option + ": expected a list of numbers, got '" + text + "'");
    }
    return out;
}

long long parseInteger(const std::string& option, const std::string& text) {
    const char* begin = text.c_str();
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(begin, &end, 10);
    if (text.empty() || end == begin || *end != '\0' || errno == ERANGE || v < 0) {
        throw UsageError("option " + option + ": '" + text + "' is not a non-negative integer");
    }
    return v;
}

std::string jsonQuote(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        case '\r': out += "\\r"; break;
        default:
            if (static_cast<unsigned char>(c) < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
                out += buf;
            } else {
                out += c;
            }
        }
    }
    return out + "\"";
}

void JsonWriter::separate() {
    if (m_afterKey) {
        m_afterKey = false;
        return;
    }
    if (!m_first.empty()) {
        if (!m_first.back()) {
            m_out << ',';
        }
        m_first.back() = false;
    }
}

JsonWriter& JsonWriter::beginObject() {
    separate();
    m_out << '{';
    m_first.push_back(true);
    return *this;
}
JsonWriter& JsonWriter::endObject() {
    m_out << '}';
    m_first.pop_back();
    return *this;
}
JsonWriter& JsonWriter::beginArray() {
    separate();
    m_out << '[';
    m_first.push_back(true);
    return *this;
}
JsonWriter& JsonWriter::endArray() {
    m_out << ']';
    m_first.pop_back();
    return *this;
}
JsonWriter& JsonWriter::key(const std::string& k) {
    separate();
    m_out << jsonQuote(k) << ':';
    m_afterKey = true;
    return *this;
}
JsonWriter& JsonWriter::value(double v) {
    separate();
    if (std::isfinite(v)) {
        m_out << std::setprecision(std::numeric_limits<double>::max_digits10) << v;
    } else {
        m_out << "null"; // JSON has no NaN/Inf
    }
    return *this;
}
JsonWriter& JsonWriter::value(long long v) {
    separate();
    m_out << v;
    return *this;
}
JsonWriter& JsonWriter::value(bool v) {
    separate();
    m_out << (v ? "true" : "false");
    return *this;
}
JsonWriter& JsonWriter::value(const std::string& v) {
    separate();
    m_out << jsonQuote(v);
    return *this;
}
JsonWriter& JsonWriter::matrix(const Eigen::MatrixXd& m, bool flattenVector) {
    if (flattenVector && (m.cols() == 1 || m.rows() == 1)) {
        beginArray();
        for (Eigen::Index i = 0; i < m.size(); ++i) {
            value(m(i));
        }
        return endArray();
    }
    beginArray();
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
        beginArray();
        for (Eigen::Index c = 0; c < m.cols(); ++c) {
            value(m(r, c));
        }
        endArray();
    }
    return endArray();
}

} // namespace rwpsim
