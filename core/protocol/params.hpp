#pragma once
/// The parameter table: the one source of truth for every tunable (id, name, unit, default,
/// range, group, flags). Host validation, firmware validation, docs/protocol.md and the schema
/// hash all read this table. Defaults are the paper's numbers (core/model/paper.hpp).
/// Values travel as f32; integer parameters must carry an integral value.

#include "core/model/paper.hpp"
#include "core/protocol/faults.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace rwp::protocol {

/// Wire id of a parameter (PARAM_SET.id etc.). Ids are stable; new ones are appended.
enum class ParamId : std::uint16_t {
    Mode = 1,
    // continuous LQR, eqs. (30)-(31)
    K1 = 10,
    K2 = 11,
    K3 = 12,
    KRef = 13, ///< k_1 of eq. (31)
    // discrete LQR, eqs. (35)-(36)
    Kd1 = 20,
    Kd2 = 21,
    Kd3 = 22,
    KdRef = 23, ///< k_d1 of eq. (36)
    // continuous CBF, eq. (32) and alpha_cbf(h) = gamma h
    Gamma = 30,
    C1 = 31,
    C2 = 32,
    AlphaMax = 33,
    // discrete CBF, eqs. (37)-(40)
    GammaD = 34,
    CbfStartDelay = 35,
    // actuator
    UMax = 40,
    DeadZoneComp = 41,
    // timing
    ControlPeriod = 50,
    Ts = 51,
    TelemetryDecimation = 52,
    // supervisor limits
    FallenAlpha = 60,
    WheelOverspeed = 61,
    LinkTimeout = 62,
    // QP (Hildreth)
    QpMaxIterations = 70,
    QpTolerance = 71,
    // state estimator and measurement-robust barrier (beyond the paper, issue 11)
    Estimator = 80,     ///< 0 backward Euler, 1 steady-state Kalman filter
    RobustCbf = 81,     ///< 0 off, 1 measurement-robust barrier rows
    RobustK = 82,       ///< sigmas of the robust margin
    // one host-designed Kalman gain set (core/design designKalman) for the period KfPeriod;
    // KfPeriod = 0: none, the built-in 1 ms / 20 ms defaults only
    KfPeriod = 90,
    KfL11 = 91, KfL12 = 92, KfL21 = 93, KfL22 = 94, KfL31 = 95, KfL32 = 96, KfL41 = 97, KfL42 = 98,
    // its estimation-error model for the robust margin (reduced state [alpha, alpha_dot,
    // theta_dot]): covariance (upper triangle), bias bound, process noise on alpha per period
    KfCov11 = 100, KfCov12 = 101, KfCov13 = 102, KfCov22 = 103, KfCov23 = 104, KfCov33 = 105,
    KfBias1 = 106, KfBias2 = 107, KfBias3 = 108,
    KfStepNoiseVar = 109,
    // barrier form (issue 21): the paper's eqs. (32)/(37) or the exponential CBF
    CbfForm = 36,    ///< 0 paper, 1 exponential CBF (default)
    CbfP1 = 37,      ///< inner rate of the exponential CBF
    ModelError = 38, ///< relative plant-parameter error the exponential CBF covers
};

/// Functional group (GUI sections; parameters of one group are typically sent as one batch).
enum class ParamGroup : std::uint8_t {
    Mode = 0,
    Lqr = 1,
    LqrDiscrete = 2,
    Cbf = 3,
    CbfDiscrete = 4,
    Actuator = 5,
    Timing = 6,
    Supervisor = 7,
    Qp = 8,
    Estimator = 9,
};
inline constexpr const char* kParamGroupNames[] = {
    "mode",  "lqr",        "lqr_discrete", "cbf", "cbf_discrete",
    "actuator", "timing", "supervisor",   "qp",  "estimator"};

/// Parameter flags (bit mask).
namespace param_flag {
inline constexpr std::uint8_t kInteger = 1u << 0;          ///< value must be integral
inline constexpr std::uint8_t kRequiresDisarmed = 1u << 1; ///< refused unless Disarmed/FaultLatched
} // namespace param_flag

/// One row of the table.
struct ParamInfo {
    ParamId id;
    const char* name;        ///< stable snake_case key (CSV metadata, CLI, GUI)
    const char* unit;        ///< SI unit or "duty"; "-" when dimensionless
    float defaultValue;
    float minValue;          ///< inclusive
    float maxValue;          ///< inclusive
    ParamGroup group;
    std::uint8_t flags;      ///< param_flag bits
    const char* description;
};

namespace detail {
constexpr float f(double v) { return static_cast<float>(v); }
} // namespace detail

/// The parameter table, in wire order (the order of the values hash).
inline constexpr std::array<ParamInfo, 50> kParamTable = {{
    {ParamId::Mode, "mode", "-", 0.0f, 0.0f, 2.0f, ParamGroup::Mode, param_flag::kInteger,
     "0 LQR only, 1 LQR + continuous CBF, 2 LQR + discrete CBF"},
    {ParamId::K1, "K1", "duty/rad", detail::f(model::paper::kK[0]), -100.0f, 100.0f,
     ParamGroup::Lqr, 0, "continuous LQR gain on alpha, eq. (30)"},
    {ParamId::K2, "K2", "duty s/rad", detail::f(model::paper::kK[1]), -100.0f, 100.0f,
     ParamGroup::Lqr, 0, "continuous LQR gain on alpha_dot, eq. (30)"},
    {ParamId::K3, "K3", "duty s/rad", detail::f(model::paper::kK[2]), -100.0f, 100.0f,
     ParamGroup::Lqr, 0, "continuous LQR gain on theta_dot, eq. (30)"},
    {ParamId::KRef, "k1", "duty/rad", detail::f(model::paper::kK1), -100.0f, 100.0f,
     ParamGroup::Lqr, 0, "continuous reference gain, eq. (31)"},
    {ParamId::Kd1, "Kd1", "duty/rad", detail::f(model::paper::kKd[0]), -100.0f, 100.0f,
     ParamGroup::LqrDiscrete, 0, "discrete LQR gain on alpha, eq. (35)"},
    {ParamId::Kd2, "Kd2", "duty s/rad", detail::f(model::paper::kKd[1]), -100.0f, 100.0f,
     ParamGroup::LqrDiscrete, 0, "discrete LQR gain on alpha_dot, eq. (35)"},
    {ParamId::Kd3, "Kd3", "duty s/rad", detail::f(model::paper::kKd[2]), -100.0f, 100.0f,
     ParamGroup::LqrDiscrete, 0, "discrete LQR gain on theta_dot, eq. (35)"},
    {ParamId::KdRef, "kd1", "duty/rad", detail::f(model::paper::kKd1), -100.0f, 100.0f,
     ParamGroup::LqrDiscrete, 0, "discrete reference gain, eq. (36)"},
    {ParamId::Gamma, "gamma", "1/s", detail::f(model::paper::kGamma), 0.001f, 1000.0f,
     ParamGroup::Cbf, 0, "continuous CBF rate, alpha_cbf(h) = gamma h (paper: 55 sim, 1 exp)"},
    {ParamId::C1, "c1", "1/rad^2", detail::f(model::paper::kC1), 0.001f, 100.0f,
     ParamGroup::Cbf, 0, "CBF scale c_1 of eq. (32)"},
    {ParamId::C2, "c2", "s^2", detail::f(model::paper::kC2), 0.000001f, 1.0f, ParamGroup::Cbf,
     0, "CBF velocity weight c_2 of eq. (32); > 0 keeps relative degree 1"},
    {ParamId::AlphaMax, "alpha_max", "rad", detail::f(model::paper::kAlphaMax), 0.005f, 0.5f,
     ParamGroup::Cbf, 0, "barrier limit on |alpha|, eqs. (32) and (37)"},
    {ParamId::GammaD, "gamma_d", "-", detail::f(model::paper::kGammaD), 0.001f, 1.0f,
     ParamGroup::CbfDiscrete, 0, "discrete CBF rate, 0 < gamma_d <= 1 (paper: 0.25 sim, 0.1 exp)"},
    {ParamId::CbfStartDelay, "cbf_start_delay", "s", 0.0f, 0.0f, 60.0f, ParamGroup::Cbf, 0,
     "time after arming before the CBF acts (paper Fig. 8: after the initial transient)"},
    {ParamId::UMax, "u_max", "duty", 1.0f, 0.0f, 1.0f, ParamGroup::Actuator, 0,
     "output saturation |u| <= u_max"},
    {ParamId::DeadZoneComp, "deadzone_comp", "duty", 0.0f, 0.0f, 0.5f, ParamGroup::Actuator, 0,
     "dead-zone compensation added to |u| (paper dead zone: 0.13)"},
    {ParamId::ControlPeriod, "control_period", "s", 0.001f, 0.0005f, 0.02f, ParamGroup::Timing,
     param_flag::kRequiresDisarmed, "control period of the continuous modes (0, 1)"},
    {ParamId::Ts, "Ts", "s", detail::f(model::paper::kTs), 0.001f, 0.1f, ParamGroup::Timing,
     param_flag::kRequiresDisarmed, "sampling period of the discrete mode (2); Kd assume it"},
    {ParamId::TelemetryDecimation, "telemetry_decimation", "ticks", 1.0f, 1.0f, 1000.0f,
     ParamGroup::Timing, param_flag::kInteger, "one TELEMETRY frame every N control ticks"},
    {ParamId::FallenAlpha, "fallen_alpha", "rad", 0.5f, 0.05f, 1.5f, ParamGroup::Supervisor, 0,
     "|alpha| beyond this latches pendulum_fallen"},
    {ParamId::WheelOverspeed, "wheel_overspeed", "rad/s", 300.0f, 10.0f, 2000.0f,
     ParamGroup::Supervisor, 0, "|theta_dot| beyond this latches wheel_overspeed"},
    {ParamId::LinkTimeout, "link_timeout", "s", 0.2f, 0.05f, 2.0f, ParamGroup::Supervisor,
     param_flag::kRequiresDisarmed, "no valid host frame for this long latches link_lost"},
    {ParamId::QpMaxIterations, "qp_max_iterations", "-", 50.0f, 1.0f, 255.0f, ParamGroup::Qp,
     param_flag::kInteger, "Hildreth iteration limit"},
    {ParamId::QpTolerance, "qp_tolerance", "-", 1e-5f, 1e-9f, 0.1f, ParamGroup::Qp, 0,
     "Hildreth convergence tolerance on the multiplier update"},
    {ParamId::Estimator, "estimator", "-", 1.0f, 0.0f, 1.0f, ParamGroup::Estimator,
     param_flag::kInteger | param_flag::kRequiresDisarmed,
     "velocity estimator: 0 backward Euler (Section V), 1 steady-state Kalman filter"},
    {ParamId::RobustCbf, "robust_cbf", "-", 1.0f, 0.0f, 1.0f, ParamGroup::Cbf, param_flag::kInteger,
     "measurement-robust barrier (eqs. 32, 37 tightened by the estimation-error margin): 0 off, 1 on"},
    {ParamId::RobustK, "robust_k", "-", 3.0f, 0.0f, 10.0f, ParamGroup::Cbf, 0,
     "sigmas of the stochastic part of the robust margin"},
    {ParamId::KfPeriod, "kf_period", "s", 0.0f, 0.0f, 0.1f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed,
     "period the host-designed gain set kf_* is for; 0 = none (built-in 1 ms / 20 ms gains)"},
    {ParamId::KfL11, "kf_L11", "-", 0.0f, -10000.0f, 10000.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "Kalman gain L(1,1) of the kf_period set"},
    {ParamId::KfL12, "kf_L12", "-", 0.0f, -10000.0f, 10000.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "Kalman gain L(1,2) of the kf_period set"},
    {ParamId::KfL21, "kf_L21", "1/s", 0.0f, -10000.0f, 10000.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "Kalman gain L(2,1) of the kf_period set"},
    {ParamId::KfL22, "kf_L22", "1/s", 0.0f, -10000.0f, 10000.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "Kalman gain L(2,2) of the kf_period set"},
    {ParamId::KfL31, "kf_L31", "-", 0.0f, -10000.0f, 10000.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "Kalman gain L(3,1) of the kf_period set"},
    {ParamId::KfL32, "kf_L32", "-", 0.0f, -10000.0f, 10000.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "Kalman gain L(3,2) of the kf_period set"},
    {ParamId::KfL41, "kf_L41", "1/s", 0.0f, -10000.0f, 10000.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "Kalman gain L(4,1) of the kf_period set"},
    {ParamId::KfL42, "kf_L42", "1/s", 0.0f, -10000.0f, 10000.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "Kalman gain L(4,2) of the kf_period set"},
    {ParamId::KfCov11, "kf_cov11", "rad^2", 0.0f, 0.0f, 10000.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "estimation-error covariance (1,1) of the kf_period set"},
    {ParamId::KfCov12, "kf_cov12", "rad^2/s", 0.0f, -10000.0f, 10000.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "estimation-error covariance (1,2) of the kf_period set"},
    {ParamId::KfCov13, "kf_cov13", "rad^2/s", 0.0f, -10000.0f, 10000.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "estimation-error covariance (1,3) of the kf_period set"},
    {ParamId::KfCov22, "kf_cov22", "rad^2/s^2", 0.0f, 0.0f, 10000.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "estimation-error covariance (2,2) of the kf_period set"},
    {ParamId::KfCov23, "kf_cov23", "rad^2/s^2", 0.0f, -10000.0f, 10000.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "estimation-error covariance (2,3) of the kf_period set"},
    {ParamId::KfCov33, "kf_cov33", "rad^2/s^2", 0.0f, 0.0f, 10000.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "estimation-error covariance (3,3) of the kf_period set"},
    {ParamId::KfBias1, "kf_bias1", "rad", 0.0f, 0.0f, 100.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "estimation-error bias bound on alpha of the kf_period set"},
    {ParamId::KfBias2, "kf_bias2", "rad/s", 0.0f, 0.0f, 100.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "estimation-error bias bound on alpha_dot of the kf_period set"},
    {ParamId::KfBias3, "kf_bias3", "rad/s", 0.0f, 0.0f, 100.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "estimation-error bias bound on theta_dot of the kf_period set"},
    {ParamId::KfStepNoiseVar, "kf_step_noise_var", "rad^2", 0.0f, 0.0f, 1.0f, ParamGroup::Estimator,
     param_flag::kRequiresDisarmed, "process-noise variance on alpha over one kf_period"},
    {ParamId::CbfForm, "cbf_form", "-", 1.0f, 0.0f, 1.0f, ParamGroup::Cbf, param_flag::kInteger,
     "barrier: 0 the paper's eqs. (32) / (37), 1 exponential CBF on alpha_max -+ alpha (uniform "
     "relative degree, dead zone and model error covered; docs/model.md)"},
    {ParamId::CbfP1, "cbf_p1", "1/s", 24.0f, 0.5f, 500.0f, ParamGroup::Cbf, 0,
     "inner rate p1 of the exponential CBF, h1 = h0_dot + p1 h0 (cbf_form = 1; gamma / gamma_d the outer)"},
    {ParamId::ModelError, "model_error", "-", 0.1f, 0.0f, 0.5f, ParamGroup::Cbf, 0,
     "relative error of every plant parameter the exponential CBF covers (0.1 = +-10 %)"},
}};

/// Number of parameters (PARAM_HASH.count, IDENTITY.param_count).
inline constexpr std::size_t kParamCount = kParamTable.size();

/// Row of an id, or nullptr. O(n) over kParamCount entries.
[[nodiscard]] const ParamInfo* findParam(std::uint16_t id);
[[nodiscard]] inline const ParamInfo* findParam(ParamId id) {
    return findParam(static_cast<std::uint16_t>(id));
}
/// Row of a name (exact, case-sensitive), or nullptr.
[[nodiscard]] const ParamInfo* findParamByName(const char* name);
/// Position of an id in kParamTable, or -1.
[[nodiscard]] int paramIndex(std::uint16_t id);

/// Checks a value against one row: NonFinite, OutOfRange, NotIntegral or Ok.
/// (State-dependent rules are the caller's: see validateParamWrite.)
[[nodiscard]] ParamStatus validateValue(const ParamInfo& info, float value);

/// Full check of a write: unknown id, value, and kRequiresDisarmed against the state.
[[nodiscard]] ParamStatus validateParamWrite(std::uint16_t id, float value, SupervisorState state);

/// Human-readable status name ("ok", "unknown_id", ...).
[[nodiscard]] const char* paramStatusName(ParamStatus s);

/// A complete set of parameter values, indexed like kParamTable. Starts at the defaults.
class ParamSet {
public:
    ParamSet();
    /// Value of a parameter (default-constructed sets hold the defaults). Unknown id -> 0.
    [[nodiscard]] float get(ParamId id) const;
    /// Validates (validateValue) and stores. State rules are not checked here.
    [[nodiscard]] ParamStatus set(std::uint16_t id, float value);
    [[nodiscard]] ParamStatus set(ParamId id, float value) {
        return set(static_cast<std::uint16_t>(id), value);
    }
    /// Value by table index [0, kParamCount).
    [[nodiscard]] float at(std::size_t index) const { return m_values[index]; }
    /// Values hash (docs/protocol.md "Parameter hash"): FNV-1a 32 over, for each row in table
    /// order, id (u16 LE) then the value's binary32 bits (u32 LE).
    [[nodiscard]] std::uint32_t hash() const;
    [[nodiscard]] bool operator==(const ParamSet& other) const;
    [[nodiscard]] bool operator!=(const ParamSet& other) const { return !(*this == other); }

private:
    std::array<float, kParamCount> m_values{};
};

} // namespace rwp::protocol
