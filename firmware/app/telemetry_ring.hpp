#pragma once
/// The telemetry hand-over, tick -> poll: a single-producer single-consumer ring of TELEMETRY
/// samples (the message struct, before encoding), so that encoding (payload, CRC-32, COBS,
/// ~3,500 instructions) runs in thread context, not in the interrupt.
///
/// Producer (the tick): claim() a slot (head relaxed, tail acquire), fill it, publish() it
/// (head + 1, release). A full ring (poll stalled for kSlots ticks) refuses the claim and
/// counts the dropped sample (STATS.tx_dropped).
/// Consumer (poll): head() (acquire), read at(i) for every i from tail() up to it, and
/// freeUpTo(i + 1) (release) after each, which frees the slot for the producer.

#include "core/protocol/messages.hpp"

#include <atomic>
#include <cstdint>

namespace rwp::fw {

class TelemetryRing {
public:
    static constexpr std::uint32_t kSlots = 32; // 32 ms of 1 kHz samples

    // --- producer (interrupt context) ----------------------------------------------------------
    /// A free slot for the sample, or nullptr (full: counted as dropped). head is what
    /// publish() needs.
    [[nodiscard]] [[gnu::always_inline]] protocol::TelemetryMsg* claim(std::uint32_t& head) {
        head = m_head.load(std::memory_order_relaxed);
        if (head - m_tail.load(std::memory_order_acquire) >= kSlots) {
            m_overruns.fetch_add(1U, std::memory_order_relaxed); // poll is behind: drop
            return nullptr;
        }
        return &m_slots[head % kSlots];
    }
    /// The slot claimed at head is complete.
    [[gnu::always_inline]] void publish(std::uint32_t head) {
        m_head.store(head + 1U, std::memory_order_release);
    }

    // --- consumer (thread context) -------------------------------------------------------------
    [[nodiscard]] std::uint32_t head() const { return m_head.load(std::memory_order_acquire); }
    [[nodiscard]] std::uint32_t tail() const { return m_tail.load(std::memory_order_relaxed); }
    [[nodiscard]] const protocol::TelemetryMsg& at(std::uint32_t index) const {
        return m_slots[index % kSlots];
    }
    /// Free every slot before newTail.
    void freeUpTo(std::uint32_t newTail) { m_tail.store(newTail, std::memory_order_release); }

    /// Samples dropped because the ring was full (any context).
    [[nodiscard]] std::uint32_t overruns() const { return m_overruns.load(std::memory_order_relaxed); }

private:
    protocol::TelemetryMsg m_slots[kSlots] = {};
    std::atomic<std::uint32_t> m_head{0};
    std::atomic<std::uint32_t> m_tail{0};
    std::atomic<std::uint32_t> m_overruns{0};
};

} // namespace rwp::fw
