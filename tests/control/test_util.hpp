#pragma once
// Deterministic random numbers for the property tests: std::mt19937_64's raw output is fully
// specified by the standard; the mapping to [lo, hi) is ours (distributions are not portable).
#include <cstdint>
#include <random>

namespace rwptest {

class Random {
public:
    explicit Random(std::uint64_t seed) : m_gen(seed) {}
    double uniform(double lo, double hi) {
        const double u = static_cast<double>(m_gen() >> 11) * 0x1.0p-53;
        return lo + (hi - lo) * u;
    }

private:
    std::mt19937_64 m_gen;
};

} // namespace rwptest
