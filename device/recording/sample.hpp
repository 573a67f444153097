#pragma once
/// The telemetry record every link produces (one per firmware TELEMETRY frame, one per simulated
/// control tick, one per CSV row on replay). Plain C++ (no Qt), so the CSV format code and the
/// benchmarks can use it without a QObject.
///
/// "Source owns time": t_s is the firmware's (or the simulated plant's) clock at the sensor
/// sample. The host never re-stamps a sample.

#include "core/model/paper.hpp"
#include "core/protocol/faults.hpp"

#include <cstdint>
#include <limits>

namespace rwp::recording {

/// One control tick as seen by the host.
struct Sample {
    double t_s = 0.0;            ///< source time at the sensor sample [s] (TELEMETRY.time_us)
    std::uint32_t tick = 0;      ///< source control-tick counter
    float alpha = 0.0f;          ///< pendulum angle from upright [rad]
    float alphaDot = 0.0f;       ///< [rad/s]
    float theta = 0.0f;          ///< wheel angle relative to the pendulum [rad]
    float thetaDot = 0.0f;       ///< [rad/s]
    float alphaRef = 0.0f;       ///< reference [rad]
    float u = 0.0f;              ///< applied (filtered) command [duty, -1..1]
    float uNom = 0.0f;           ///< nominal LQR command [duty]
    float barrier = 0.0f;        ///< h(x) in mode 1, B_d in mode 2 (also reported in mode 0) [-]
    /// The pendulum encoder's angle and its backward-Euler difference (TELEMETRY
    /// alpha_measured / alpha_dot_measured); alpha and alphaDot above are the estimate the
    /// controller used. NaN when the source does not say (an older recording).
    float alphaMeasured = std::numeric_limits<float>::quiet_NaN();   ///< [rad]
    float alphaDotMeasured = std::numeric_limits<float>::quiet_NaN(); ///< [rad/s]
    std::uint32_t faults = 0;    ///< protocol::fault bits
    std::uint16_t loopTimeUs = 0;    ///< duration of this control step [us]
    std::uint16_t loopTimeMaxUs = 0; ///< maximum since boot / last clear [us]
    std::uint16_t paramEpoch = 0;    ///< count of applied parameter changes (wrapping)
    protocol::ControlMode mode = protocol::ControlMode::LqrOnly;
    protocol::QpStatus qpStatus = protocol::QpStatus::Solved;
    protocol::SupervisorState supervisor = protocol::SupervisorState::Disarmed;
    std::uint8_t qpIterations = 0;
    bool cbfActive = false;      ///< the barrier constraint was active (the filter changed u)
    bool cbfEnabled = false;     ///< a CBF mode, past its start delay
    bool referenceActive = false; ///< a reference program is running
    bool gap = false;            ///< marker: samples are missing just before this one
    /// Frames the link lost just before this sample (telemetry sequence gap; 0 if none). Set by
    /// the protocol session; the recorder writes a '# gap ... reason=link' line for it.
    std::uint32_t lostBefore = 0;
    /// Damaged frames (CRC, length, COBS) the host refused since the previous sample.
    std::uint32_t rejectedBefore = 0;
};

/// The safety filter can change u at this tick: armed, no fault latched, in a CBF mode. (Disarmed
/// or faulted, u is 0 whatever u_nom; in LQR only u is u_nom: the filter changed nothing.)
[[nodiscard]] inline bool filterCanAct(const Sample& s) {
    return s.supervisor == protocol::SupervisorState::Armed && s.faults == 0 &&
           s.mode != protocol::ControlMode::LqrOnly;
}

/// The filter changed u at this tick (the plots' "filter changed u" strip, the run summary).
[[nodiscard]] inline bool filterChangedU(const Sample& s) { return s.cbfActive && filterCanAct(s); }

/// Supply voltage used for the voltage_V column when nothing else is known [V].
inline constexpr double kDefaultSupplyVoltage = model::paper::kSupplyVoltage;

} // namespace rwp::recording
