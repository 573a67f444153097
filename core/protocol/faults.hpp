#pragma once
/// Fault flags, supervisor states, command and parameter result codes: the one list shared by the
/// firmware supervisor, the wire (TELEMETRY.fault_flags, COMMAND_ACK) and the host.

#include <cstdint>

namespace rwp::protocol {

/// Bits of the u32 fault word. A bit stays set (latched) until CLEAR_FAULT succeeds.
namespace fault {
inline constexpr std::uint32_t kLinkLost = 1u << 0;         ///< no valid host frame for link_timeout
inline constexpr std::uint32_t kPendulumFallen = 1u << 1;   ///< |alpha| > fallen_alpha
inline constexpr std::uint32_t kWheelOverspeed = 1u << 2;   ///< |theta_dot| > wheel_overspeed
inline constexpr std::uint32_t kNonFiniteState = 1u << 3;   ///< NaN/Inf in the measured state
inline constexpr std::uint32_t kNonFiniteCommand = 1u << 4; ///< NaN/Inf in u_nom or u
inline constexpr std::uint32_t kWatchdog = 1u << 5;         ///< reset by the hardware watchdog
inline constexpr std::uint32_t kLoopOverrun = 1u << 6;      ///< control step exceeded its period
/// All bits defined by this protocol version; others are reserved and sent as 0.
inline constexpr std::uint32_t kAllDefined = (1u << 7) - 1u;
/// Names for logs and the GUI, indexed by bit number.
inline constexpr const char* kNames[] = {"link_lost",     "pendulum_fallen",     "wheel_overspeed",
                                         "nonfinite_state", "nonfinite_command", "watchdog",
                                         "loop_overrun"};
inline constexpr unsigned kCount = sizeof(kNames) / sizeof(kNames[0]);
static_assert(kAllDefined == (1u << kCount) - 1u, "one name per fault bit");
} // namespace fault

/// Supervisor state (TELEMETRY.supervisor_state, COMMAND_ACK.state).
enum class SupervisorState : std::uint8_t {
    Disarmed = 0,     ///< output exactly 0; may arm when the link is healthy and no fault
    Armed = 1,        ///< controller output applied
    FaultLatched = 2, ///< output exactly 0 until CLEAR_FAULT succeeds (then Disarmed)
};
inline constexpr std::uint8_t kSupervisorStateCount = 3;

/// Control mode (parameter "mode", MODE_SET, TELEMETRY.mode). Mirrors rwp::control::Mode.
enum class ControlMode : std::uint8_t {
    LqrOnly = 0,
    LqrContinuousCbf = 1,
    LqrDiscreteCbf = 2,
};
inline constexpr std::uint8_t kControlModeCount = 3;

/// Status of the safety-filter QP (TELEMETRY.qp_status). Mirrors rwp::control::QpStatus.
enum class QpStatus : std::uint8_t {
    Solved = 0,
    IterationLimit = 1,
    Infeasible = 2,
    NonFinite = 3,
};
inline constexpr std::uint8_t kQpStatusCount = 4;

/// Result of ARM / DISARM / CLEAR_FAULT / MODE_SET / REFERENCE_PROGRAM (COMMAND_ACK.result).
enum class CommandResult : std::uint8_t {
    Ok = 0,
    LinkNotHealthy = 1,   ///< ARM refused: no valid link for >= 500 ms yet
    FaultLatched = 2,     ///< ARM refused: a fault is latched (send CLEAR_FAULT first)
    FaultActive = 3,      ///< CLEAR_FAULT refused: the fault condition is still present
    NotAllowedInState = 4,///< command not valid in the current supervisor state
    InvalidArgument = 5,  ///< e.g. mode out of range, malformed reference program
    Busy = 6,             ///< a previous change is still waiting for its tick
    Unsupported = 7,      ///< not implemented by this firmware / target (e.g. PLANT_RESET on
                          ///< the board, SAVE_PARAMS without a working parameter store)
    NoEstimatorGains = 8, ///< MODE_SET refused: the Kalman estimator has no gains for the
                          ///< period of the new mode (ParamStatus::NoEstimatorGains)
    InvalidCombination = 9, ///< MODE_SET refused: the new mode with the values in force is not
                            ///< a valid controller (ParamStatus::InvalidCombination)
};
inline constexpr std::uint8_t kCommandResultCount = 10;

/// Where the parameter values in force at boot came from (PARAM_HASH.boot_params): the saved
/// record, or the defaults and why.
enum class BootParams : std::uint8_t {
    NoStorage = 0,      ///< the target has no parameter store: defaults
    Loaded = 1,         ///< the saved record passed every check and is in force
    NoRecord = 2,       ///< nothing saved (or erased by RESTORE_DEFAULTS): defaults
    BadCrc = 3,         ///< a record is there but its CRC-32 fails: defaults
    SchemaMismatch = 4, ///< saved by another layout version or parameter table: defaults
    InvalidValue = 5,   ///< a saved value fails the validation of a host write: defaults
    StorageError = 6,   ///< the store could not be read: defaults
};
inline constexpr std::uint8_t kBootParamsCount = 7;

/// Outcome of a parameter write (PARAM_VALUE.status, PARAM_BATCH_ACK.status).
enum class ParamStatus : std::uint8_t {
    Ok = 0,
    UnknownId = 1,
    OutOfRange = 2,        ///< finite but outside [min, max]
    NonFinite = 3,         ///< NaN or +-Inf
    NotAllowedInState = 4, ///< kRequiresDisarmed parameter while Armed
    NotIntegral = 5,       ///< integer parameter with a fractional value
    Busy = 6,              ///< a previous change has not reached its tick yet
    BadBatch = 7,          ///< batch empty, too long, or the same id twice
    /// The estimator is the Kalman filter and no gain set exists for the period in force (the
    /// culprit is the period parameter: control_period, or Ts in the discrete mode)
    NoEstimatorGains = 8,
    /// Each value is in its range but together they are not a valid controller (the culprit is
    /// the first parameter the safety filter or the estimator refuses, e.g. gamma_d > 1)
    InvalidCombination = 9,
};
inline constexpr std::uint8_t kParamStatusCount = 10;

} // namespace rwp::protocol
