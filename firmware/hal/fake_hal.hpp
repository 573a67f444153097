#pragma once
/// A scriptable HAL for tests and the benchmark: settable clock and encoder counts, a receive
/// queue the test fills with host frames, a transmit buffer with a configurable capacity that
/// the test drains, and a record of what reached the motor and the watchdog.
/// Header-only, fixed-size, no heap: the host googletest suite, the QEMU self-test image and
/// the QEMU benchmark image all use it.

#include "core/protocol/frame.hpp"
#include "firmware/hal/byte_ring.hpp"
#include "firmware/hal/hal.hpp"

#include <cstddef>
#include <cstdint>

namespace rwp::fw {

class FakeHal final : public Hal {
public:
    static constexpr std::size_t kRxSize = 4096;
    static constexpr std::size_t kTxSize = 8192;

    // --- scripted inputs ---------------------------------------------------------------------
    std::uint32_t nowUs = 0;    ///< value returned by micros() [us]
    EncoderSample encoders{};   ///< value returned by readEncoders()
    /// Transmit capacity [bytes] (<= kTxSize - 1): serialTxSpace() = capacity - queued.
    std::size_t txCapacity = kTxSize - 1;
    /// resetPlant() answers this (false: no virtual plant, like the Teensy).
    bool plantResettable = false;
    /// Parameter store: storageSize() bytes of `storage` (0 = none); it survives a new
    /// FirmwareApp on the same FakeHal (a reboot). Erased state 0xFF.
    static constexpr std::size_t kStorageCapacity = 512;
    std::size_t storageBytes = kStorageCapacity;
    std::uint8_t storage[kStorageCapacity] = {};
    bool storageFails = false; ///< every storage access fails
    std::uint32_t storageWrites = 0;

    FakeHal() {
        for (std::uint8_t& b : storage) {
            b = 0xFF;
        }
    }

    // --- observations --------------------------------------------------------------------------
    float lastDuty = -2.0f;       ///< last writeMotor() argument (-2: never written)
    std::uint32_t motorWrites = 0;
    std::uint32_t watchdogKicks = 0;
    int criticalDepth = 0;
    int maxCriticalDepth = 0;
    std::uint32_t plantResets = 0;       ///< successful resetPlant() calls
    int criticalDepthAtPlantReset = -1;  ///< criticalDepth seen by the last resetPlant()

    /// Queue a host frame (encoded with the next host sequence number) for serialRead().
    template <typename Msg> bool injectMessage(const Msg& m) {
        std::uint8_t payload[protocol::kMaxPayload];
        const std::size_t n = protocol::encodePayload(m, payload, sizeof payload);
        return n != 0U && injectPayload(Msg::kId, payload, n);
    }
    bool injectPayload(protocol::MsgId id, const std::uint8_t* payload, std::size_t n) {
        std::uint8_t frame[protocol::kMaxWireFrame];
        const std::size_t len =
            protocol::encodeFrame(id, m_hostSeq.peek(), payload, n, frame, sizeof frame);
        if (len == 0U) {
            return false;
        }
        m_hostSeq.advance();
        return injectBytes(frame, len);
    }
    bool injectBytes(const std::uint8_t* data, std::size_t n) { return m_rx.pushAll(data, n); }
    /// Host sequence number the next injected message gets (for hand-built frames).
    [[nodiscard]] std::uint16_t nextHostSeq() const { return m_hostSeq.peek(); }
    void consumeHostSeq() { m_hostSeq.advance(); }

    /// Decode everything transmitted so far, calling onFrame(const FrameView&) per frame.
    template <typename Callback> void drainTx(Callback&& onFrame) {
        std::uint8_t b = 0;
        while (m_tx.pop(b)) {
            if (m_txDecoder.pushByte(b)) {
                onFrame(m_txDecoder.frame());
            }
        }
    }
    /// Throw away everything transmitted so far.
    void discardTx() {
        std::uint8_t b = 0;
        while (m_tx.pop(b)) {
            if (m_txDecoder.pushByte(b)) {
                ++m_discardedFrames;
            }
        }
    }
    [[nodiscard]] std::size_t txQueued() const { return m_tx.size(); }
    [[nodiscard]] const protocol::DecoderStats& txDecoderStats() const {
        return m_txDecoder.stats();
    }

    // --- Hal -------------------------------------------------------------------------------------
    [[nodiscard]] EncoderSample readEncoders() override { return encoders; }
    void writeMotor(float duty) override {
        lastDuty = duty;
        ++motorWrites;
    }
    [[nodiscard]] std::size_t serialRead(std::uint8_t* buf, std::size_t max) override {
        return m_rx.popSome(buf, max);
    }
    [[nodiscard]] std::size_t serialTxSpace() const override {
        const std::size_t used = m_tx.size();
        return used >= txCapacity ? 0U : txCapacity - used;
    }
    [[nodiscard]] bool serialWrite(const std::uint8_t* data, std::size_t n) override {
        if (n > serialTxSpace()) {
            return false;
        }
        return m_tx.pushAll(data, n);
    }
    [[nodiscard]] std::uint32_t micros() const override { return nowUs; }
    void kickWatchdog() override { ++watchdogKicks; }
    [[nodiscard]] std::uint32_t enterCritical() override {
        ++criticalDepth;
        maxCriticalDepth = criticalDepth > maxCriticalDepth ? criticalDepth : maxCriticalDepth;
        return 0;
    }
    void exitCritical(std::uint32_t /*state*/) override { --criticalDepth; }
    [[nodiscard]] std::size_t storageSize() const override { return storageBytes; }
    [[nodiscard]] bool storageRead(std::size_t offset, void* dst, std::size_t n) override {
        if (storageFails || offset > storageBytes || n > storageBytes - offset) {
            return false;
        }
        auto* d = static_cast<std::uint8_t*>(dst);
        for (std::size_t i = 0; i < n; ++i) {
            d[i] = storage[offset + i];
        }
        return true;
    }
    [[nodiscard]] bool storageWrite(std::size_t offset, const void* src, std::size_t n) override {
        if (storageFails || offset > storageBytes || n > storageBytes - offset) {
            return false;
        }
        const auto* s = static_cast<const std::uint8_t*>(src);
        for (std::size_t i = 0; i < n; ++i) {
            storage[offset + i] = s[i];
        }
        ++storageWrites;
        return true;
    }
    [[nodiscard]] bool resetPlant() override {
        criticalDepthAtPlantReset = criticalDepth;
        if (plantResettable) {
            ++plantResets;
        }
        return plantResettable;
    }

private:
    ByteRing<kRxSize> m_rx;
    ByteRing<kTxSize> m_tx;
    protocol::SeqCounter m_hostSeq;
    protocol::FrameDecoder m_txDecoder;
    std::uint32_t m_discardedFrames = 0;
};

} // namespace rwp::fw
