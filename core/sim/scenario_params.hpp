#pragma once
/// The one path from a scenario to the firmware's parameter table (issue 18): everything a
/// scenario says about the controller becomes values of protocol::ParamSet, the form in which
/// controller settings travel to a board, into the simulator's control step and into the GUI's
/// presets. What only a simulation has (the plant, the sensors and their noise, the initial
/// state, the duration, the seed) stays in the Scenario.
///
/// The mapping (docs/scenarios.md "Scenario key -> firmware parameter"):
///  - mode -> mode; controller_period_s -> Ts in lqr+dcbf, else control_period;
///  - gains: "paper" -> the printed K, k1, K_d, k_d1 (eqs. 30, 31, 35, 36), "designed" -> the
///    LQRs designed for model.* at controller_period_s (core/design);
///  - a discrete nominal without the discrete CBF (Fig. 9): K_d and k_d1 run as the LQR gains
///    (K1..K3, k1) at control_period = controller_period_s;
///  - cbf.* -> gamma, c1, c2, alpha_max, gamma_d, cbf_start_delay, cbf_form, cbf_p1,
///    model_error, robust_cbf, robust_k; qp.* -> qp_max_iterations, qp_tolerance; u_max ->
///    u_max; sensors.velocity -> estimator (backward_euler 0, kalman 1; "exact" is a
///    simulation's truth and leaves the estimator at backward Euler).
///  - a Kalman filter designed for other inputs than the firmware's built-in one (another
///    period than 1 ms / 20 ms, other encoders or noise densities, kalman.dead_zone off, or
///    sensors that do not floor-quantize like the board's encoders: uniform_noise has no mean
///    error, so kf_bias* = 0; exact angles no error at all) travels as the host-designed gain
///    set kf_period, kf_L*, kf_cov*, kf_bias*, kf_step_noise_var.
/// Every other parameter keeps the firmware's default (the table's default column).

#include "core/protocol/messages.hpp"
#include "core/protocol/params.hpp"
#include "core/sim/scenario.hpp"

#include <utility>
#include <vector>

namespace rwp::sim {

struct BoardSettings {
    /// The table's defaults overlaid with the scenario's values (mode included).
    protocol::ParamSet params;
    /// Exactly the values the scenario decides, in the order above (mode not included: it is
    /// `mode`), each accepted by the table's validation.
    std::vector<std::pair<protocol::ParamId, float>> values;
    protocol::ControlMode mode = protocol::ControlMode::LqrOnly;
    /// The scenario's reference as a REFERENCE_PROGRAM (token 0); no pulses and no flags when
    /// the scenario has no reference.
    protocol::ReferenceProgramMsg reference{};
};

/// The scenario's reference as a REFERENCE_PROGRAM (BoardSettings::reference), without the
/// rest of the settings (no gain or Kalman design). Throws ScenarioError if the board would
/// refuse it.
[[nodiscard]] protocol::ReferenceProgramMsg referenceProgram(const Scenario& s);

/// The board settings of a (validated) scenario. Throws ScenarioError naming the scenario key
/// whose value the parameter table refuses (e.g. a period out of the table's range).
[[nodiscard]] BoardSettings scenarioToParams(const Scenario& s);

} // namespace rwp::sim
