#pragma once
/// Reference generator for alpha_ref (Section V: "short-time pulses"): an explicit pulse train
/// (fixed capacity, no heap) or a periodic form with optionally alternating sign.
/// value(t) is pure: it reads no clock; the caller passes the time since the start of the run.

#include "core/control/types.hpp"

#include <array>
#include <cmath>

namespace rwp::control {

/// One rectangular pulse: amplitude on [start, start + width).
template <typename S> struct Pulse {
    S start = S(0);     ///< [s]
    S width = S(0);     ///< [s], > 0
    S amplitude = S(0); ///< [rad]
};

/// Explicit list of pulses; overlapping pulses add up.
template <typename S, int Capacity = 16> class PulseTrain {
public:
    static constexpr int kCapacity = Capacity;

    /// Append a pulse. @return false (and nothing changes) when full or the pulse is invalid.
    bool add(S start, S width, S amplitude) {
        if (m_count >= Capacity || !isFinite(start) || !isFinite(width) || !isFinite(amplitude) ||
            !(width > S(0))) {
            return false;
        }
        m_pulses[static_cast<std::size_t>(m_count)] = Pulse<S>{start, width, amplitude};
        ++m_count;
        return true;
    }
    void clear() { m_count = 0; }
    [[nodiscard]] int count() const { return m_count; }
    [[nodiscard]] const Pulse<S>& pulse(int i) const { return m_pulses[static_cast<std::size_t>(i)]; }

    /// Reference at time t [s] -> [rad].
    [[nodiscard]] S value(S t) const {
        S v = S(0);
        for (int i = 0; i < m_count; ++i) {
            const Pulse<S>& p = m_pulses[static_cast<std::size_t>(i)];
            if (t >= p.start && t < p.start + p.width) {
                v += p.amplitude;
            }
        }
        return v;
    }

private:
    std::array<Pulse<S>, static_cast<std::size_t>(Capacity)> m_pulses{};
    int m_count = 0;
};

/// Periodic pulses: the n-th pulse (n = 0, 1, ...) starts at start + n period, lasts width, and
/// has amplitude * (alternate && n odd ? -1 : 1). count = 0 means unbounded.
template <typename S> struct PeriodicPulses {
    S period = S(2);        ///< [s], > width
    S width = S(0.2);       ///< [s], > 0
    S amplitude = S(0.14);  ///< [rad]
    S start = S(2);         ///< first pulse [s]
    bool alternate = true;  ///< alternate the sign of successive pulses
    int count = 0;          ///< number of pulses, 0 = unbounded

    /// Reference at time t [s] -> [rad].
    [[nodiscard]] S value(S t) const {
        if (!(period > S(0)) || !(width > S(0)) || !(t >= start)) {
            return S(0);
        }
        const S since = t - start;
        const S nf = std::floor(since / period);
        if (count > 0 && nf >= static_cast<S>(count)) {
            return S(0);
        }
        const S phase = since - nf * period;
        if (!(phase < width)) {
            return S(0);
        }
        const bool odd = std::fmod(nf, S(2)) != S(0);
        return (alternate && odd) ? -amplitude : amplitude;
    }
};

/// The reference of a run: zero, an explicit train, or periodic pulses.
template <typename S, int Capacity = 16> class Reference {
public:
    enum class Kind : std::uint8_t { Zero = 0, Train = 1, Periodic = 2 };

    void setZero() { m_kind = Kind::Zero; }
    void setTrain(const PulseTrain<S, Capacity>& t) {
        m_train = t;
        m_kind = Kind::Train;
    }
    void setPeriodic(const PeriodicPulses<S>& p) {
        m_periodic = p;
        m_kind = Kind::Periodic;
    }
    [[nodiscard]] Kind kind() const { return m_kind; }
    [[nodiscard]] const PulseTrain<S, Capacity>& train() const { return m_train; }
    [[nodiscard]] const PeriodicPulses<S>& periodic() const { return m_periodic; }

    /// alpha_ref at time t [s] -> [rad].
    [[nodiscard]] S value(S t) const {
        switch (m_kind) {
        case Kind::Train:
            return m_train.value(t);
        case Kind::Periodic:
            return m_periodic.value(t);
        case Kind::Zero:
            break;
        }
        return S(0);
    }

private:
    Kind m_kind = Kind::Zero;
    PulseTrain<S, Capacity> m_train{};
    PeriodicPulses<S> m_periodic{};
};

/// The pulse train of the paper's simulations (Section V): width 0.2 s, +-0.14 rad at 2, 4, 6, 8 s.
template <typename S> [[nodiscard]] inline PulseTrain<S> paperPulseTrain() {
    PulseTrain<S> t;
    const S w = static_cast<S>(0.2);
    const S a = static_cast<S>(0.14);
    (void)t.add(S(2), w, a);
    (void)t.add(S(4), w, -a);
    (void)t.add(S(6), w, a);
    (void)t.add(S(8), w, -a);
    return t;
}

} // namespace rwp::control
