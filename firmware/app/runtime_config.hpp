#pragma once
/// Everything the control tick needs, derived from one complete parameter set. Built in thread
/// context (it may discretize the model, which takes milliseconds in soft float) and handed to
/// the tick, which swaps it in as a whole at one tick boundary (atomic group apply).

#include "core/control/safety_filter.hpp"
#include "core/protocol/params.hpp"
#include "firmware/app/supervisor.hpp"

#include <cstdint>

namespace rwp::fw {

struct RuntimeConfig {
    control::FilterConfig<float> filter{};
    protocol::ControlMode mode = protocol::ControlMode::LqrOnly;
    std::uint32_t periodUs = 1000;           ///< control period of the mode [us]
    std::uint32_t telemetryDecimation = 1;   ///< one TELEMETRY every N ticks
    std::uint64_t cbfStartDelayUs = 0;       ///< CBF acts this long after ARM [us]
    float deadZoneComp = 0.0f;               ///< added to |u| when u != 0 [duty]
    SupervisorLimits limits{};
};

/// Turns a validated ParamSet into a RuntimeConfig. Holds the linear model of eq. (9) (from
/// core/model at the paper's plant parameters) and caches the ZOH model for the last Ts.
/// Thread context only.
class ConfigBuilder {
public:
    ConfigBuilder();

    /// @return Ok, or OutOfRange if the combination is invalid for the safety filter
    ///         (FilterConfig::firstInvalidField(), e.g. u_max = 0)
    [[nodiscard]] protocol::ParamStatus build(const protocol::ParamSet& params, RuntimeConfig& out);

    /// Convert a period [s] to whole microseconds (rounded, >= 1).
    [[nodiscard]] static std::uint32_t periodToUs(float seconds);

private:
    control::Mat3<float> m_A;
    control::Vec3<float> m_B;
    double m_A64[3][3];
    double m_B64[3];
    float m_cachedTs = -1.0f;
    control::Mat3<float> m_G;
    control::Vec3<float> m_H;
};

} // namespace rwp::fw
