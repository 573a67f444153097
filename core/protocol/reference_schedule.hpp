#pragma once
/// A validated REFERENCE_PROGRAM turned into integer microseconds, evaluated at the time elapsed
/// since the program took effect. Edges are exact: a pulse with start s and width w is non-zero
/// at elapsed time t [us] exactly when round(s*1e6) <= t < round(s*1e6) + round(w*1e6), so at a
/// 1 ms tick a pulse at 0.2 s of 0.3 s is non-zero on ticks 200..499 after the program's tick,
/// whatever the float rounding of 0.2. No heap, no clock; load() in thread context (it converts
/// with double once), value()/finished() are cheap enough for the control tick.

#include "core/protocol/faults.hpp"
#include "core/protocol/messages.hpp"

#include <array>
#include <cstdint>

namespace rwp::protocol {

class ReferenceSchedule {
public:
    enum class Kind : std::uint8_t { Zero = 0, Train = 1, Periodic = 2 };
    /// endUs() of a program that never ends (unbounded periodic).
    static constexpr std::uint64_t kUnbounded = ~std::uint64_t{0};

    /// Load a program. @return InvalidArgument (schedule unchanged) if
    /// validateReferenceProgram() refuses it, else Ok.
    [[nodiscard]] CommandResult load(const ReferenceProgramMsg& m);
    void setZero() { m_kind = Kind::Zero; }

    [[nodiscard]] Kind kind() const { return m_kind; }
    /// alpha_ref at elapsedUs after the program took effect [rad].
    [[nodiscard]] float value(std::uint64_t elapsedUs) const;
    /// First elapsed time at which the program is over for good (0 for zero, kUnbounded for an
    /// unbounded periodic program) [us].
    [[nodiscard]] std::uint64_t endUs() const { return m_endUs; }
    /// The program has nothing left to do at elapsedUs (the "reference running" flag clears).
    [[nodiscard]] bool finished(std::uint64_t elapsedUs) const { return elapsedUs >= m_endUs; }

    /// Seconds -> whole microseconds, rounded to nearest (t >= 0, finite, <= 3600 s).
    [[nodiscard]] static std::uint32_t toMicros(float seconds);

private:
    struct Edge {
        std::uint32_t startUs = 0;
        std::uint32_t endUs = 0; ///< startUs + widthUs
        float amplitude = 0.0f;
    };
    Kind m_kind = Kind::Zero;
    std::uint8_t m_count = 0;
    bool m_alternate = false;
    std::uint16_t m_periodicCount = 0;
    std::uint32_t m_periodicStartUs = 0;
    std::uint32_t m_periodUs = 0;
    std::uint32_t m_widthUs = 0;
    float m_amplitude = 0.0f;
    std::uint64_t m_endUs = 0;
    std::array<Edge, kMaxPulses> m_pulses{};
};

} // namespace rwp::protocol
