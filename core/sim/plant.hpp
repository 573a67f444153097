#pragma once
/// Virtual plant: fixed-step RK4 of the nonlinear dynamics of eqs. (4)-(7) with a zero-order-hold
/// input, the encoder model, the actuator dead-zone, and a seeded random generator.
///
/// Header-only, allocation-free, no exceptions, no I/O: the host simulator, the in-process demo
/// plant and the QEMU firmware's virtual plant compile this same file. Plant arithmetic is double
/// (the plant is the "truth"; it is not the controller's scalar).

#include "core/model/paper.hpp"
#include "core/control/saturation.hpp"
#include "core/model/plant.hpp"

#include <cmath>
#include <cstdint>

namespace rwp::sim {

// ------------------------------------------------------------------------------------------
// Random numbers: SplitMix64 for seeding, xoshiro256** for the stream. Both are fully specified
// integer algorithms (unlike std::uniform_real_distribution, whose output is implementation-
// defined), so a run is reproducible bit for bit across compilers and standard libraries.
// ------------------------------------------------------------------------------------------

/// SplitMix64 step: advances state and returns the next 64-bit output.
[[nodiscard]] inline std::uint64_t splitMix64(std::uint64_t& state) {
    state += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

/// xoshiro256** generator seeded from one 64-bit seed through SplitMix64.
class Rng {
public:
    explicit Rng(std::uint64_t seed = 1) { reseed(seed); }

    void reseed(std::uint64_t seed) {
        std::uint64_t sm = seed;
        for (std::uint64_t& w : m_s) {
            w = splitMix64(sm);
        }
    }

    /// Next raw 64-bit output.
    [[nodiscard]] std::uint64_t next() {
        const std::uint64_t result = rotl(m_s[1] * 5U, 7) * 9U;
        const std::uint64_t t = m_s[1] << 17;
        m_s[2] ^= m_s[0];
        m_s[3] ^= m_s[1];
        m_s[1] ^= m_s[2];
        m_s[0] ^= m_s[3];
        m_s[2] ^= t;
        m_s[3] = rotl(m_s[3], 45);
        return result;
    }

    /// Uniform double in [0, 1) with 53 random bits.
    [[nodiscard]] double uniform01() {
        return static_cast<double>(next() >> 11) * 0x1.0p-53;
    }

    /// Uniform double in [lo, hi).
    [[nodiscard]] double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }

private:
    [[nodiscard]] static std::uint64_t rotl(std::uint64_t x, int k) {
        return (x << k) | (x >> (64 - k));
    }
    std::uint64_t m_s[4] = {0, 0, 0, 0};
};

// ------------------------------------------------------------------------------------------
// Actuator
// ------------------------------------------------------------------------------------------

/// Dead zone with the Simulink "Dead Zone" block convention, zone [-dz, dz]:
/// y = 0 for |u| <= dz, y = u - dz for u > dz, y = u + dz for u < -dz.
/// @param u commanded duty [-1..1]
/// @param dz dead-zone half-width [duty] (0.13 identified in Section V); dz <= 0 disables it
[[nodiscard]] inline double deadZone(double u, double dz) { return control::deadZone(u, dz); }

/// Actuator: the controller's command is saturated to |u| <= uMax and then passes the dead
/// zone. (The order does not matter when the controller already bounds |u| <= uMax, which the
/// safety filter does; applying the dead zone after the saturation, as here, keeps the largest
/// effective duty at uMax - dz.)
struct Actuator {
    double uMax = 1.0;      ///< [duty]
    double deadZone = model::paper::kDeadZone; ///< [duty], 0 = ideal actuator

    /// Effective duty seen by the motor for a command u [duty]. NaN commands give 0.
    [[nodiscard]] double apply(double u) const {
        if (!(u == u)) {
            return 0.0;
        }
        const double s = u > uMax ? uMax : (u < -uMax ? -uMax : u);
        return rwp::sim::deadZone(s, deadZone);
    }
};

// ------------------------------------------------------------------------------------------
// Encoders
// ------------------------------------------------------------------------------------------

/// How an encoder reading is produced from the true angle.
enum class SensorModel : std::uint8_t {
    Exact = 0,        ///< the true angle
    UniformNoise = 1, ///< true angle + U(-res/2, res/2), the paper's model (Section V)
    Quantize = 2,     ///< res * floor(angle / res), an incremental encoder zeroed at angle 0
};

/// One optical encoder with countsPerRev counts per revolution (2048 pendulum, 237.6 wheel).
struct Encoder {
    double countsPerRev = model::paper::kPendulumCountsPerRev;
    SensorModel model = SensorModel::UniformNoise;

    /// Resolution 2 pi / countsPerRev [rad].
    [[nodiscard]] double resolution() const { return 2.0 * 3.14159265358979323846 / countsPerRev; }

    /// One draw of the measurement noise U(-res/2, res/2) [rad].
    [[nodiscard]] double drawNoise(Rng& rng) const { return (rng.uniform01() - 0.5) * resolution(); }

    /// Reading for the true angle [rad]. Draws exactly one random number in UniformNoise mode.
    [[nodiscard]] double measure(double angle, Rng& rng) const {
        return model == SensorModel::UniformNoise ? angle + drawNoise(rng) : measureWith(angle, 0.0);
    }

    /// Reading with a given noise value (UniformNoise: angle + noise; other models ignore it).
    [[nodiscard]] double measureWith(double angle, double noise) const {
        switch (model) {
        case SensorModel::Exact:
            return angle;
        case SensorModel::UniformNoise:
            return angle + noise;
        case SensorModel::Quantize: {
            const double res = resolution();
            return res * std::floor(angle / res);
        }
        }
        return angle;
    }
};

// ------------------------------------------------------------------------------------------
// Plant integration
// ------------------------------------------------------------------------------------------

/// One classical RK4 step of eqs. (4)-(7) over h with the input held constant (ZOH).
/// @param x full state [alpha rad, alpha_dot rad/s, theta rad, theta_dot rad/s]
/// @param u effective duty applied to the motor over the step (after saturation and dead zone)
/// @param h step [s]
[[nodiscard]] inline model::FullState rk4Step(const model::PlantParams& p,
                                              const model::FullState& x, double u, double h) {
    const model::FullState k1 = model::dynamics(p, x, u);
    const model::FullState k2 = model::dynamics(p, x + (0.5 * h) * k1, u);
    const model::FullState k3 = model::dynamics(p, x + (0.5 * h) * k2, u);
    const model::FullState k4 = model::dynamics(p, x + h * k3, u);
    return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// The raw count an incremental encoder zeroed at angle 0 reports for a true angle [rad]:
/// floor(angle / resolution), wrapped modulo 2^32 like a hardware counter (a NaN angle reads 0).
/// What the virtual rig's encoders give the firmware and the simulator's "quantize" sensors
/// give the control step.
[[nodiscard]] inline std::int32_t encoderCounts(double angle, double countsPerRev) {
    const double c = std::floor(angle * countsPerRev / (2.0 * 3.14159265358979323846));
    if (!(c == c)) {
        return 0;
    }
    const double wrapped = c - 4294967296.0 * std::floor(c / 4294967296.0); // [0, 2^32)
    const auto u = static_cast<std::uint32_t>(wrapped);
    return static_cast<std::int32_t>(u);
}

/// Number of RK4 sub-steps per controller period so that the plant step is <= maxStep and
/// divides the period exactly: ceil(period / maxStep), at least 1.
[[nodiscard]] inline int substepsFor(double controllerPeriod, double maxStep = 1e-3) {
    if (!(controllerPeriod > 0.0) || !(maxStep > 0.0)) {
        return 1;
    }
    const double n = std::ceil(controllerPeriod / maxStep - 1e-9);
    return n < 1.0 ? 1 : static_cast<int>(n);
}

/// The simulated pendulum: true state, encoders, actuator and noise source together.
class VirtualPlant {
public:
    VirtualPlant() = default;
    VirtualPlant(const model::PlantParams& p, const model::FullState& x0, std::uint64_t seed)
        : m_params(p), m_x(x0), m_rng(seed) {}

    void setParams(const model::PlantParams& p) { m_params = p; }
    void setState(const model::FullState& x) { m_x = x; }
    void reseed(std::uint64_t seed) { m_rng.reseed(seed); }

    Encoder pendulumEncoder{model::paper::kPendulumCountsPerRev, SensorModel::UniformNoise};
    Encoder wheelEncoder{model::paper::kWheelCountsPerRev, SensorModel::UniformNoise};
    Actuator actuator{};

    [[nodiscard]] const model::FullState& state() const { return m_x; }
    [[nodiscard]] const model::PlantParams& params() const { return m_params; }

    /// Encoder readings [alpha, theta] [rad]; the pendulum is read before the wheel.
    /// @param redraw draw new noise values (one per encoder, pendulum first); false re-uses the
    ///        previous ones (noise held over several samples, see sensors.noise_hold_s)
    void measure(double& alpha, double& theta, bool redraw = true) {
        if (redraw || !m_haveNoise) {
            m_noise[0] = pendulumEncoder.model == SensorModel::UniformNoise
                             ? pendulumEncoder.drawNoise(m_rng) : 0.0;
            m_noise[1] = wheelEncoder.model == SensorModel::UniformNoise
                             ? wheelEncoder.drawNoise(m_rng) : 0.0;
            m_haveNoise = true;
        }
        alpha = pendulumEncoder.measureWith(m_x(0), m_noise[0]);
        theta = wheelEncoder.measureWith(m_x(2), m_noise[1]);
    }

    /// Advance by n RK4 steps of h with the command u held (ZOH). @return the effective duty.
    double advance(double u, double h, int n) {
        const double ueff = actuator.apply(u);
        for (int i = 0; i < n; ++i) {
            m_x = rk4Step(m_params, m_x, ueff, h);
        }
        return ueff;
    }

private:
    model::PlantParams m_params{};
    model::FullState m_x = model::FullState::Zero();
    Rng m_rng{1};
    double m_noise[2] = {0.0, 0.0};
    bool m_haveNoise = false;
};

} // namespace rwp::sim
