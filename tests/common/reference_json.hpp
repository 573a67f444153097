#pragma once
/// Reads the numeric matrices of the JSON files in tests/reference/ (objects whose values are
/// numbers or nested arrays of numbers). Test-only; fails the test loudly on malformed input.

#include <Eigen/Core>

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace rwp::testing {

class ReferenceJson {
public:
    explicit ReferenceJson(const std::string& path) {
        std::ifstream in(path);
        if (!in) {
            throw std::runtime_error("cannot open " + path);
        }
        std::stringstream ss;
        ss << in.rdbuf();
        m_text = ss.str();
        parseObject();
    }

    /// Matrix stored under key (a flat array is a row vector; a number is 1x1).
    [[nodiscard]] Eigen::MatrixXd matrix(const std::string& key) const {
        const auto it = m_values.find(key);
        if (it == m_values.end()) {
            throw std::runtime_error("reference key missing: " + key);
        }
        return it->second;
    }
    [[nodiscard]] double number(const std::string& key) const { return matrix(key)(0, 0); }

private:
    void skipWs() {
        while (m_pos < m_text.size() && std::isspace(static_cast<unsigned char>(m_text[m_pos]))) {
            ++m_pos;
        }
    }
    void expect(char c) {
        skipWs();
        if (m_pos >= m_text.size() || m_text[m_pos] != c) {
            throw std::runtime_error(std::string("reference JSON: expected '") + c + "' at " +
                                     std::to_string(m_pos));
        }
        ++m_pos;
    }
    std::string parseString() {
        expect('"');
        const std::size_t end = m_text.find('"', m_pos);
        std::string s = m_text.substr(m_pos, end - m_pos);
        m_pos = end + 1;
        return s;
    }
    double parseNumber() {
        skipWs();
        const char* begin = m_text.c_str() + m_pos;
        char* end = nullptr;
        const double v = std::strtod(begin, &end);
        if (end == begin) {
            throw std::runtime_error("reference JSON: number expected at " + std::to_string(m_pos));
        }
        m_pos += static_cast<std::size_t>(end - begin);
        return v;
    }
    // Returns rows; a flat array is one row.
    std::vector<std::vector<double>> parseArray() {
        expect('[');
        std::vector<std::vector<double>> rows;
        std::vector<double> flat;
        skipWs();
        while (m_text[m_pos] != ']') {
            skipWs();
            if (m_text[m_pos] == '[') {
                auto inner = parseArray();
                rows.push_back(inner.empty() ? std::vector<double>{} : inner.front());
            } else {
                flat.push_back(parseNumber());
            }
            skipWs();
            if (m_text[m_pos] == ',') {
                ++m_pos;
                skipWs();
            }
        }
        ++m_pos;
        if (!flat.empty()) {
            rows.push_back(flat);
        }
        return rows;
    }
    void parseObject() {
        expect('{');
        skipWs();
        while (m_text[m_pos] != '}') {
            const std::string key = parseString();
            expect(':');
            skipWs();
            const char c = m_text[m_pos];
            if (c == '[') {
                const auto rows = parseArray();
                Eigen::MatrixXd M(static_cast<Eigen::Index>(rows.size()),
                                  rows.empty() ? 0 : static_cast<Eigen::Index>(rows[0].size()));
                for (std::size_t r = 0; r < rows.size(); ++r) {
                    for (std::size_t k = 0; k < rows[r].size(); ++k) {
                        M(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k)) = rows[r][k];
                    }
                }
                m_values[key] = M;
            } else if (c == '"') {
                (void)parseString();
            } else {
                m_values[key] = Eigen::MatrixXd::Constant(1, 1, parseNumber());
            }
            skipWs();
            if (m_text[m_pos] == ',') {
                ++m_pos;
                skipWs();
            }
        }
    }

    std::string m_text;
    std::size_t m_pos = 0;
    std::map<std::string, Eigen::MatrixXd> m_values;
};

} // namespace rwp::testing
