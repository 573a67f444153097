#pragma once
/// FaultyPipe: the in-memory line between the simulated board's serial port and the host
/// session, with seeded faults so that the host's whole receive path (COBS, CRC, sequence
/// numbers, liveness) is exercised in-process. It cuts the byte stream into frames at the
/// 0x00 delimiter and, per frame: drops it (the host sees a sequence gap), corrupts one byte
/// (the host's decoder rejects it: a bad frame), delays it, or loses it during a stall (the
/// line is silent; longer than the liveness timeout, the host sees the link Lost). Time is the
/// caller's (the simulation's) [us].

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "core/sim/plant.hpp"

namespace rwp::links {

/// Seeded link faults (firmware -> host direction).
struct FaultInjection {
    double dropProbability = 0.0;    ///< per frame: lost (seen as a sequence gap)
    double corruptProbability = 0.0; ///< per frame: one byte changed (a CRC / COBS reject)
    int delayMs = 0;                 ///< extra latency of every frame [ms]
    double stallProbability = 0.0;   ///< per second: the line goes silent
    int stallMs = 0;                 ///< length of a stall [ms] (> 250 ms: the link is Lost)
    std::uint64_t seed = 1;
};

class FaultyPipe {
public:
    explicit FaultyPipe(const FaultInjection& f = {}) { setFaults(f); }

    void setFaults(const FaultInjection& f);
    /// Bytes written by the sender at time nowUs.
    void push(const std::uint8_t* data, std::size_t n, std::uint64_t nowUs);
    /// Frames due at nowUs, in order, appended to out (cleared first).
    void take(std::uint64_t nowUs, std::vector<std::uint8_t>& out);
    /// Forget everything in flight (the line was closed).
    void clear();
    [[nodiscard]] bool stalled(std::uint64_t nowUs) const { return nowUs < m_stallUntilUs; }

    /// Counters of what the pipe did (the host counts the same events on its own).
    std::uint64_t framesDropped = 0;
    std::uint64_t framesCorrupted = 0;
    std::uint64_t framesStalled = 0;

private:
    void frameDone(std::uint64_t nowUs);

    FaultInjection m_f;
    sim::Rng m_rng{1};
    std::vector<std::uint8_t> m_partial;
    std::deque<std::pair<std::uint64_t, std::vector<std::uint8_t>>> m_inFlight;
    std::uint64_t m_stallUntilUs = 0;
    std::uint64_t m_lastStallCheckUs = 0;
};

} // namespace rwp::links
