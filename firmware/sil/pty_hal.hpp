#pragma once
/// HAL of the Linux software-in-the-loop binary: the serial port is the master side of a
/// pseudo-terminal (the client opens /dev/pts/N like a Teensy's /dev/ttyACM0); the encoders, the
/// motor, the virtual clock and the control-period step are the simulated board RigHal
/// (firmware/rig/rig_hal.hpp), shared with the host's SimulatedLink. Single-threaded: the SIL
/// main loop calls step() and poll() itself, so the critical section is empty.

#include "firmware/hal/byte_ring.hpp"
#include "firmware/hal/hal.hpp"
#include "firmware/rig/rig_hal.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace rwp::fw::sil {

class PtyHal final : public RigHal {
public:
    static constexpr std::size_t kTxBufferSize = 8192; ///< fixed transmit buffer [bytes]

    explicit PtyHal(const RigOptions& options) : RigHal(options) {}
    ~PtyHal();
    PtyHal(const PtyHal&) = delete;
    PtyHal& operator=(const PtyHal&) = delete;

    /// Create the PTY (posix_openpt, grantpt, unlockpt, raw mode). @return false on failure
    [[nodiscard]] bool open();
    /// Path of the slave side (/dev/pts/N).
    [[nodiscard]] const std::string& slavePath() const { return m_slavePath; }
    [[nodiscard]] int masterFd() const { return m_master; }

    /// Write queued bytes to the PTY without blocking. While no client has the slave open, the
    /// bytes are discarded (a cable nobody listens to); when a client opens it, stale bytes of
    /// a previous client are flushed first.
    void flushTx();
    /// Whether a client currently has the slave side open (as of the last read attempt).
    [[nodiscard]] bool clientPresent() const { return m_clientPresent; }

    // Hal (serial side; the rest is RigHal)
    [[nodiscard]] std::size_t serialRead(std::uint8_t* buf, std::size_t max) override;
    [[nodiscard]] std::size_t serialTxSpace() const override { return m_tx.space(); }
    [[nodiscard]] bool serialWrite(const std::uint8_t* data, std::size_t n) override {
        return m_tx.pushAll(data, n);
    }
    /// `--storage FILE`: the parameter store is this file (created if missing; bytes beyond
    /// its end read as erased 0xFF). Without it the SIL has no store (no persistence).
    /// @return false if the file cannot be opened
    [[nodiscard]] bool openStorage(const char* path);
    static constexpr std::size_t kStorageSize = 1024; ///< [bytes]
    [[nodiscard]] std::size_t storageSize() const override {
        return m_storage >= 0 ? kStorageSize : 0;
    }
    [[nodiscard]] bool storageRead(std::size_t offset, void* dst, std::size_t n) override;
    [[nodiscard]] bool storageWrite(std::size_t offset, const void* src, std::size_t n) override;

private:
    void setClientPresent(bool present);

    int m_master = -1;
    int m_storage = -1; ///< parameter store file, -1 = none
    std::string m_slavePath;
    bool m_clientPresent = false;
    ByteRing<kTxBufferSize> m_tx;
};

/// Monotonic clock [ns].
[[nodiscard]] std::uint64_t monotonicNs();

} // namespace rwp::fw::sil
