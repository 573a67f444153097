#pragma once
/// Everything the control tick needs, derived from one complete parameter set. Built in thread
/// context (it may discretize the model, which takes milliseconds in soft float) and handed to
/// the tick, which swaps it in as a whole at one tick boundary (atomic group apply).

#include "core/control/kalman.hpp"
#include "core/control/model_error.hpp"
#include "core/control/safety_filter.hpp"
#include "core/model/plant.hpp"
#include "core/protocol/params.hpp"

#include <cstdint>

namespace rwp::runtime {

/// Limits in force (from the parameter table).
struct SupervisorLimits {
    float fallenAlpha = 0.5f;           ///< [rad]
    float wheelOverspeed = 300.0f;      ///< [rad/s]
    std::uint32_t linkTimeoutUs = 200000;   ///< [us]
    std::uint32_t linkHealthyUs = 500000;   ///< link age needed to arm [us]
};


struct RuntimeConfig {
    control::FilterConfig<float> filter{};
    protocol::ControlMode mode = protocol::ControlMode::LqrOnly;
    std::uint32_t periodUs = 1000;           ///< control period of the mode [us]
    std::uint32_t telemetryDecimation = 1;   ///< one TELEMETRY every N ticks
    std::uint64_t cbfStartDelayUs = 0;       ///< CBF acts this long after ARM [us]
    float deadZoneComp = 0.0f;               ///< added to |u| when u != 0 [duty]
    SupervisorLimits limits{};
    /// Velocity estimator of the tick (parameter `estimator`).
    control::Estimator estimator = control::Estimator::Kalman;
    /// Kalman gain set for periodUs (built-in default or the host's kf_* set; see build()).
    control::KalmanGains<float> kalman{};
    /// Which gain set `kalman` is: 0 none (backward Euler at a period without gains), 1 the
    /// built-in default, 2 the host's kf_period set. A change of it or of periodUs resets the
    /// filter.
    std::uint8_t kalmanSource = 0;
    /// The control law configured with `filter`: its parameter-only terms (quadratic form of
    /// the barrier row, robust margins) are computed here, in thread context, so the tick that
    /// applies this configuration only copies it.
    control::SafetyController<float> controller{};
};

/// Turns a validated ParamSet into a RuntimeConfig. Holds the linear model of eq. (9) of the
/// controller's plant (the board: the paper's, Section V; a simulation: its model.* keys) and
/// caches the ZOH model for the last Ts. Thread context only.
class ConfigBuilder {
public:
    explicit ConfigBuilder(const model::PlantParams& plant = model::PlantParams{});

    /// Kalman gains for the period in force (the mode's control_period or Ts), in order:
    /// the host's set (kf_L*, error model kf_cov*, kf_bias*, kf_step_noise_var) when kf_period
    /// rounds to the same microsecond, else the built-in default when the period is 1 ms or
    /// 20 ms (core/control/kalman_defaults.hpp), else none. Phi and Gamma of the host set are
    /// the firmware's own ZOH (zoh.hpp, double) of the plant at kf_period. With the Kalman
    /// estimator and no gain set for the period, the set is refused (OutOfRange): a gain set
    /// is designed for one period and used at no other. robust_cbf acts with the Kalman
    /// estimator only (the margin is that filter's error model; with backward Euler it is off).
    /// @return Ok, InvalidCombination if the combination is invalid for the safety filter
    ///         (FilterConfig::firstInvalidField(), e.g. u_max = 0) or the estimator, or
    ///         NoEstimatorGains if the Kalman estimator has no gains for the period
    /// @param culprit (optional) the parameter that decides a refusal: the period in force for
    ///        NoEstimatorGains, the first one the safety filter / estimator refuses for
    ///        InvalidCombination (0 when Ok)
    [[nodiscard]] protocol::ParamStatus build(const protocol::ParamSet& params, RuntimeConfig& out,
                                              std::uint16_t* culprit = nullptr);

    /// Convert a period [s] to whole microseconds (rounded, >= 1).
    [[nodiscard]] static std::uint32_t periodToUs(float seconds);

private:
    model::PlantParams m_plant;
    control::Mat3<float> m_A;
    control::Vec3<float> m_B;
    control::Mat3<double> m_A64; ///< the same model in double, for the discretizations
    control::Vec3<double> m_B64;
    float m_cachedTs = -1.0f;
    control::Mat3<float> m_G;
    control::Vec3<float> m_H;
    float m_cachedModelError = -1.0f;          ///< model_error of m_modelErrorRange
    control::ModelErrorRange m_modelErrorRange; ///< corner scan, 512 plants (thread context)
    float m_cachedKfPeriod = -1.0f;
    control::Mat4<float> m_kfPhi;
    control::Vec4<float> m_kfGamma;
};

} // namespace rwp::runtime
