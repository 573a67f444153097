#pragma once
/// The virtual test rig that stands in for the pendulum in the SIL binary and the QEMU image:
/// the core/sim plant (RK4 of eqs. (4)-(7)), turned into raw encoder counts and driven by the
/// duty the firmware writes. Header-only, allocation-free, double arithmetic (the plant is the
/// "truth", not the controller's scalar).
///
///  - realistic (default): actuator dead zone 0.13 duty, encoders quantized to their real
///    resolution (2048 and 237.6 counts/rev, Section V);
///  - ideal (--ideal): no dead zone, high-resolution encoders (2^20 and 2^16 counts/rev);
///    the firmware must then be built with the same counts per revolution (countsPerRev()).
///
/// The experimenter's hand: like on the real rig, the pendulum is held at alpha0 until the
/// firmware first drives the motor (the first non-zero duty), so that it can be armed. With
/// hold = false it falls from boot.

#include "core/model/paper.hpp"
#include "core/sim/plant.hpp"
#include "firmware/hal/hal.hpp"

#include <cmath>
#include <cstdint>

namespace rwp::fw {

struct RigOptions {
    bool ideal = false;
    std::uint64_t seed = 1;
    double alpha0 = 0.069; ///< initial pendulum angle [rad] (paper: 4 deg)
    bool hold = true;      ///< hold the pendulum at alpha0 until the first non-zero duty
    double speed = 1.0;    ///< SIL only: virtual time per real time
    double exitAfterS = 0.0;          ///< stop after this much virtual time (0 = never) [s]
    std::uint16_t protocolVersion = 0; ///< IDENTITY override (0 = the build's version)
};

class VirtualRig {
public:
    static constexpr double kIdealPendulumCpr = 1048576.0; // 2^20
    static constexpr double kIdealWheelCpr = 65536.0;      // 2^16

    explicit VirtualRig(const RigOptions& o)
        : m_options(o),
          m_plant(model::PlantParams{}, initialState(o.alpha0), o.seed) {
        m_plant.actuator.deadZone = o.ideal ? 0.0 : model::paper::kDeadZone;
        // Counts are produced here from the exact angle; the plant's own encoder noise is off.
        m_plant.pendulumEncoder.model = sim::SensorModel::Exact;
        m_plant.wheelEncoder.model = sim::SensorModel::Exact;
        m_held = o.hold;
    }

    [[nodiscard]] double pendulumCountsPerRev() const {
        return m_options.ideal ? kIdealPendulumCpr : model::paper::kPendulumCountsPerRev;
    }
    [[nodiscard]] double wheelCountsPerRev() const {
        return m_options.ideal ? kIdealWheelCpr : model::paper::kWheelCountsPerRev;
    }

    /// Apply a duty from the firmware (NaN -> 0; the driver clamps to [-1, 1]).
    void setDuty(float duty) {
        double d = duty == duty ? static_cast<double>(duty) : 0.0;
        d = d > 1.0 ? 1.0 : (d < -1.0 ? -1.0 : d);
        m_duty = d;
        if (d != 0.0) {
            m_held = false;
        }
    }
    [[nodiscard]] double duty() const { return m_duty; }

    /// Advance the plant by dt [s] with the present duty held (ZOH), RK4 steps <= 1 ms.
    void advance(double dt) {
        if (m_held || !(dt > 0.0)) {
            return;
        }
        const int n = sim::substepsFor(dt, 1e-3);
        static_cast<void>(m_plant.advance(m_duty, dt / n, n));
    }

    /// Encoder counts of the present state (quantized like an incremental encoder zeroed at 0).
    [[nodiscard]] EncoderSample sample() const {
        EncoderSample s;
        s.pendulum = sim::encoderCounts(m_plant.state()(0), pendulumCountsPerRev());
        s.wheel = sim::encoderCounts(m_plant.state()(2), wheelCountsPerRev());
        s.valid = true;
        return s;
    }

    [[nodiscard]] const model::FullState& state() const { return m_plant.state(); }
    [[nodiscard]] bool held() const { return m_held; }
    /// The options the rig was built with (a reset rebuilds it from them: Hal::resetPlant()).
    [[nodiscard]] const RigOptions& options() const { return m_options; }

    /// Stand the pendulum up again, as a student does by hand: back at alpha0, at rest (wheel
    /// stopped), held there until the firmware next drives the motor (Hal::resetPlant()).
    void standUp() {
        m_plant.setState(initialState(m_options.alpha0));
        m_duty = 0.0;
        m_held = true;
    }

private:
    static model::FullState initialState(double alpha0) {
        model::FullState x = model::FullState::Zero();
        x(0) = alpha0;
        return x;
    }
    RigOptions m_options;
    sim::VirtualPlant m_plant;
    double m_duty = 0.0;
    bool m_held = true;
};

/// Parse a decimal number ("-0.069", "1e-3", "42"). No strtod (newlib's may allocate).
/// @return false on malformed input
[[nodiscard]] inline bool parseNumber(const char* s, double& out) {
    if (s == nullptr || *s == '\0') {
        return false;
    }
    double sign = 1.0;
    if (*s == '-' || *s == '+') {
        sign = *s == '-' ? -1.0 : 1.0;
        ++s;
    }
    double v = 0.0;
    bool digits = false;
    while (*s >= '0' && *s <= '9') {
        v = v * 10.0 + (*s - '0');
        ++s;
        digits = true;
    }
    if (*s == '.') {
        ++s;
        double scale = 0.1;
        while (*s >= '0' && *s <= '9') {
            v += (*s - '0') * scale;
            scale *= 0.1;
            ++s;
            digits = true;
        }
    }
    if (!digits) {
        return false;
    }
    if (*s == 'e' || *s == 'E') {
        ++s;
        int esign = 1;
        if (*s == '-' || *s == '+') {
            esign = *s == '-' ? -1 : 1;
            ++s;
        }
        int e = 0;
        bool edigits = false;
        while (*s >= '0' && *s <= '9' && e < 400) {
            e = e * 10 + (*s - '0');
            ++s;
            edigits = true;
        }
        if (!edigits) {
            return false;
        }
        for (int i = 0; i < e; ++i) {
            v = esign > 0 ? v * 10.0 : v / 10.0;
        }
    }
    if (*s != '\0') {
        return false;
    }
    out = sign * v;
    return true;
}

/// Apply one command-line option. key includes the leading "--"; value may be nullptr for
/// flags. @return number of tokens consumed (1 or 2), or 0 if the option is unknown/invalid
[[nodiscard]] inline int applyRigOption(RigOptions& o, const char* key, const char* value) {
    auto eq = [](const char* a, const char* b) {
        while (*a != '\0' && *a == *b) {
            ++a;
            ++b;
        }
        return *a == *b;
    };
    double v = 0.0;
    if (eq(key, "--ideal")) {
        o.ideal = true;
        return 1;
    }
    if (eq(key, "--no-hold")) {
        o.hold = false;
        return 1;
    }
    if (!parseNumber(value, v)) {
        return 0;
    }
    if (eq(key, "--seed") && v >= 0.0) {
        o.seed = static_cast<std::uint64_t>(v);
    } else if (eq(key, "--alpha0") && v > -3.2 && v < 3.2) {
        o.alpha0 = v;
    } else if (eq(key, "--speed") && v > 0.0 && v <= 100.0) {
        o.speed = v;
    } else if (eq(key, "--exit-after") && v >= 0.0) {
        o.exitAfterS = v;
    } else if (eq(key, "--protocol-version") && v >= 0.0 && v <= 65535.0) {
        o.protocolVersion = static_cast<std::uint16_t>(v);
    } else {
        return 0;
    }
    return 2;
}

} // namespace rwp::fw
