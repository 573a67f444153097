#include "device/links/byte_pipe.hpp"

namespace rwp::links {

void FaultyPipe::setFaults(const FaultInjection& f) {
    m_f = f;
    m_rng.reseed(f.seed ^ 0x5A5A5A5AULL);
}

void FaultyPipe::clear() {
    m_partial.clear();
    m_inFlight.clear();
}

void FaultyPipe::push(const std::uint8_t* data, std::size_t n, std::uint64_t nowUs) {
    for (std::size_t i = 0; i < n; ++i) {
        m_partial.push_back(data[i]);
        if (data[i] == 0x00) {
            frameDone(nowUs);
        }
    }
}

void FaultyPipe::frameDone(std::uint64_t nowUs) {
    std::vector<std::uint8_t> frame;
    frame.swap(m_partial);
    if (m_f.stallProbability > 0.0 && nowUs >= m_stallUntilUs) {
        const double seconds = static_cast<double>(nowUs - m_lastStallCheckUs) * 1e-6;
        if (m_rng.uniform01() < m_f.stallProbability * seconds) {
            m_stallUntilUs = nowUs + static_cast<std::uint64_t>(m_f.stallMs) * 1000U;
        }
    }
    m_lastStallCheckUs = nowUs;
    if (nowUs < m_stallUntilUs) {
        ++framesStalled;
        return;
    }
    if (m_f.dropProbability > 0.0 && m_rng.uniform01() < m_f.dropProbability) {
        ++framesDropped;
        return;
    }
    if (m_f.corruptProbability > 0.0 && m_rng.uniform01() < m_f.corruptProbability &&
        frame.size() > 2) {
        // one byte of the encoded frame, never the delimiter, never turned into a delimiter
        const std::size_t at = 1 + static_cast<std::size_t>(m_rng.next() % (frame.size() - 2));
        auto mask = static_cast<std::uint8_t>(1U + m_rng.next() % 255U);
        if ((frame[at] ^ mask) == 0) {
            mask = static_cast<std::uint8_t>(mask ^ 0x01U);
        }
        frame[at] = static_cast<std::uint8_t>(frame[at] ^ mask);
        ++framesCorrupted;
    }
    const std::uint64_t due = nowUs + static_cast<std::uint64_t>(m_f.delayMs) * 1000U;
    m_inFlight.emplace_back(due, std::move(frame));
}

void FaultyPipe::take(std::uint64_t nowUs, std::vector<std::uint8_t>& out) {
    out.clear();
    while (!m_inFlight.empty() && m_inFlight.front().first <= nowUs) {
        const std::vector<std::uint8_t>& f = m_inFlight.front().second;
        out.insert(out.end(), f.begin(), f.end());
        m_inFlight.pop_front();
    }
}

} // namespace rwp::links
