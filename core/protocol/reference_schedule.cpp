#include "core/protocol/reference_schedule.hpp"

namespace rwp::protocol {

std::uint32_t ReferenceSchedule::toMicros(float seconds) {
    if (!(seconds > 0.0f)) {
        return 0;
    }
    const double us = static_cast<double>(seconds) * 1.0e6 + 0.5;
    return us >= 4294967295.0 ? 0xFFFFFFFFu : static_cast<std::uint32_t>(us);
}

CommandResult ReferenceSchedule::load(const ReferenceProgramMsg& m) {
    if (validateReferenceProgram(m) != CommandResult::Ok) {
        return CommandResult::InvalidArgument;
    }
    if ((m.flags & reference_flag::kPeriodic) != 0) {
        m_kind = Kind::Periodic;
        m_periodicStartUs = toMicros(m.periodicStart);
        m_periodUs = toMicros(m.periodicPeriod);
        m_widthUs = toMicros(m.periodicWidth);
        m_amplitude = m.periodicAmplitude;
        m_alternate = (m.flags & reference_flag::kAlternate) != 0;
        m_periodicCount = m.periodicCount;
        m_count = 0;
        m_endUs = m_periodicCount == 0U
                      ? kUnbounded
                      : std::uint64_t{m_periodicStartUs} +
                            std::uint64_t{m_periodUs} * (m_periodicCount - 1U) + m_widthUs;
    } else if (m.pulseCount != 0U) {
        m_kind = Kind::Train;
        m_count = m.pulseCount;
        m_endUs = 0;
        for (std::size_t i = 0; i < m.pulseCount; ++i) {
            Edge& e = m_pulses[i];
            e.startUs = toMicros(m.pulses[i].start);
            e.endUs = e.startUs + toMicros(m.pulses[i].width); // both <= 3.6e9: no overflow
            e.amplitude = m.pulses[i].amplitude;
            m_endUs = e.endUs > m_endUs ? e.endUs : m_endUs;
        }
    } else {
        m_kind = Kind::Zero;
        m_count = 0;
        m_endUs = 0;
    }
    return CommandResult::Ok;
}

float ReferenceSchedule::value(std::uint64_t elapsedUs) const {
    switch (m_kind) {
    case Kind::Train: {
        if (elapsedUs >= m_endUs) {
            return 0.0f;
        }
        const auto t = static_cast<std::uint32_t>(elapsedUs); // < m_endUs < 2^32
        float v = 0.0f;
        for (std::size_t i = 0; i < m_count; ++i) {
            const Edge& e = m_pulses[i];
            if (t >= e.startUs && t < e.endUs) {
                v += e.amplitude;
            }
        }
        return v;
    }
    case Kind::Periodic: {
        if (elapsedUs < m_periodicStartUs || elapsedUs >= m_endUs || m_periodUs == 0U) {
            return 0.0f;
        }
        const std::uint64_t since = elapsedUs - m_periodicStartUs;
        std::uint64_t n = 0;
        std::uint32_t phase = 0;
        if (since <= 0xFFFFFFFFu) { // 32-bit division on the MCU in the common case
            const auto s32 = static_cast<std::uint32_t>(since);
            n = s32 / m_periodUs;
            phase = s32 - static_cast<std::uint32_t>(n) * m_periodUs;
        } else {
            n = since / m_periodUs;
            phase = static_cast<std::uint32_t>(since - n * m_periodUs);
        }
        if (phase >= m_widthUs) {
            return 0.0f;
        }
        return (m_alternate && (n & 1U) != 0U) ? -m_amplitude : m_amplitude;
    }
    case Kind::Zero:
        break;
    }
    return 0.0f;
}

} // namespace rwp::protocol
