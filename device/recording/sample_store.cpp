#include "device/recording/sample_store.hpp"

#include <algorithm>

namespace rwp::recording {

SampleStore::SampleStore(std::size_t capacity) : m_buf(std::max<std::size_t>(capacity, 1)) {}

void SampleStore::clear() { m_end = 0; }

void SampleStore::append(const Sample& s) {
    m_buf[static_cast<std::size_t>(m_end % m_buf.size())] = s;
    ++m_end;
}

std::size_t SampleStore::size() const {
    return static_cast<std::size_t>(m_end - firstIndex());
}

std::uint64_t SampleStore::firstIndex() const {
    return m_end > m_buf.size() ? m_end - m_buf.size() : 0;
}

const Sample& SampleStore::at(std::uint64_t i) const {
    return m_buf[static_cast<std::size_t>(i % m_buf.size())];
}

std::uint64_t SampleStore::copySince(std::uint64_t from, std::vector<Sample>& out) const {
    for (std::uint64_t i = std::max(from, firstIndex()); i < m_end; ++i) {
        out.push_back(at(i));
    }
    return m_end;
}

std::uint64_t SampleStore::lowerBound(double t) const {
    std::uint64_t lo = firstIndex();
    std::uint64_t hi = m_end;
    while (lo < hi) {
        const std::uint64_t mid = lo + (hi - lo) / 2;
        if (at(mid).t_s < t) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    return lo;
}

} // namespace rwp::recording
