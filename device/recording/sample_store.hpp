#pragma once
/// Bounded sample store for a GUI (conventions 8): the link's samplesReady slot appends, a
/// 30-60 Hz timer reads what is new and replots once. Fixed capacity ring; the oldest samples
/// are overwritten (and counted). Every sample gets a monotonically increasing index, so a
/// reader keeps "the last index I drew" and asks for everything after it. Single-threaded (use
/// it in the thread of the Link, normally the GUI thread). Plain C++.

#include "device/recording/sample.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace rwp::recording {

class SampleStore {
public:
    /// @param capacity samples kept (e.g. 600000 = 10 min at 1 kHz)
    explicit SampleStore(std::size_t capacity = 600000);

    void clear();
    void append(const Sample& s);
    template <typename Container> void appendAll(const Container& batch) {
        for (const Sample& s : batch) {
            append(s);
        }
    }

    [[nodiscard]] std::size_t capacity() const { return m_buf.size(); }
    /// Samples held now (<= capacity).
    [[nodiscard]] std::size_t size() const;
    /// Index of the oldest sample held, and one past the newest (total appended).
    [[nodiscard]] std::uint64_t firstIndex() const;
    [[nodiscard]] std::uint64_t endIndex() const { return m_end; }
    /// Samples overwritten because the store was full.
    [[nodiscard]] std::uint64_t overwritten() const { return firstIndex(); }
    /// Sample by absolute index, firstIndex() <= i < endIndex().
    [[nodiscard]] const Sample& at(std::uint64_t i) const;
    [[nodiscard]] const Sample& newest() const { return at(m_end - 1); }
    /// Copies samples with index >= from (clamped to firstIndex()) to out; @return endIndex()
    std::uint64_t copySince(std::uint64_t from, std::vector<Sample>& out) const;
    /// Index of the first sample with t_s >= t (binary search; samples are time-ordered).
    [[nodiscard]] std::uint64_t lowerBound(double t) const;

private:
    std::vector<Sample> m_buf;
    std::uint64_t m_end = 0;
};

} // namespace rwp::recording
