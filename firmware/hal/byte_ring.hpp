#pragma once
/// Fixed-size single-producer / single-consumer byte ring, lock-free (one writer index, one
/// reader index, each written by one side only). Used between an interrupt handler and thread
/// code (UART RX interrupt -> control tick; control tick -> USB/UART drain loop). Static
/// storage, no heap; N must be a power of two. One slot is never used so that full and
/// empty differ, hence capacity() == N - 1.

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace rwp::fw {

template <std::size_t N>
class ByteRing {
    static_assert(N >= 2 && (N & (N - 1)) == 0, "ByteRing size must be a power of two");

public:
    /// Bytes that can be stored at most.
    [[nodiscard]] static constexpr std::size_t capacity() { return N - 1; }

    /// Bytes currently stored (consumer's view is exact, producer's view is a lower bound).
    [[nodiscard]] std::size_t size() const {
        const std::uint32_t head = m_head.load(std::memory_order_acquire);
        const std::uint32_t tail = m_tail.load(std::memory_order_acquire);
        return static_cast<std::size_t>((head - tail) & kMask);
    }

    /// Free bytes (producer's view is exact).
    [[nodiscard]] std::size_t space() const { return capacity() - size(); }

    /// Append one byte. Producer side. @return false (byte dropped) if the ring is full.
    [[nodiscard]] bool push(std::uint8_t byte) {
        const std::uint32_t head = m_head.load(std::memory_order_relaxed);
        const std::uint32_t next = (head + 1U) & kMask;
        if (next == m_tail.load(std::memory_order_acquire)) {
            return false;
        }
        m_data[head] = byte;
        m_head.store(next, std::memory_order_release);
        return true;
    }

    /// Append all n bytes or none. Producer side.
    /// @return false (nothing written) if fewer than n bytes are free.
    [[nodiscard]] bool pushAll(const std::uint8_t* data, std::size_t n) {
        if (n > space()) {
            return false;
        }
        std::uint32_t head = m_head.load(std::memory_order_relaxed);
        for (std::size_t i = 0; i < n; ++i) {
            m_data[head] = data[i];
            head = (head + 1U) & kMask;
        }
        m_head.store(head, std::memory_order_release);
        return true;
    }

    /// Remove one byte. Consumer side. @return false if the ring is empty.
    [[nodiscard]] bool pop(std::uint8_t& byte) {
        const std::uint32_t tail = m_tail.load(std::memory_order_relaxed);
        if (tail == m_head.load(std::memory_order_acquire)) {
            return false;
        }
        byte = m_data[tail];
        m_tail.store((tail + 1U) & kMask, std::memory_order_release);
        return true;
    }

    /// Remove up to max bytes into out. Consumer side. @return bytes copied
    [[nodiscard]] std::size_t popSome(std::uint8_t* out, std::size_t max) {
        std::size_t n = 0;
        while (n < max && pop(out[n])) {
            ++n;
        }
        return n;
    }

    /// Contiguous readable bytes starting at the tail (for a write() without a copy).
    /// Consumer side; follow with consume(). @return pointer and count via len
    [[nodiscard]] const std::uint8_t* peekContiguous(std::size_t& len) const {
        const std::uint32_t tail = m_tail.load(std::memory_order_relaxed);
        const std::uint32_t head = m_head.load(std::memory_order_acquire);
        len = head >= tail ? head - tail : N - tail;
        return &m_data[tail];
    }

    /// Drop n bytes that peekContiguous() returned. Consumer side.
    void consume(std::size_t n) {
        const std::uint32_t tail = m_tail.load(std::memory_order_relaxed);
        m_tail.store(static_cast<std::uint32_t>((tail + n) & kMask), std::memory_order_release);
    }

    /// Empty the ring. Only when neither side is active (start-up, tests).
    void clear() {
        m_head.store(0, std::memory_order_relaxed);
        m_tail.store(0, std::memory_order_relaxed);
    }

private:
    static constexpr std::uint32_t kMask = static_cast<std::uint32_t>(N - 1);
    std::uint8_t m_data[N] = {};
    std::atomic<std::uint32_t> m_head{0}; ///< next write position, written by the producer only
    std::atomic<std::uint32_t> m_tail{0}; ///< next read position, written by the consumer only
};

} // namespace rwp::fw
