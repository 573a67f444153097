#pragma once
/// Numbers as printed in the paper (Section V), for the "as printed" gain option and for tests,
/// and the paper rig's constants (encoder resolutions, dead zone, supply): named here once and
/// used by name everywhere, the Teensy pins file included.
/// See docs/model.md for which of them the software reproduces and which it does not.

namespace rwp::model::paper {

// eq. (29): continuous LQR weights
inline constexpr double kQ[3] = {4.5837, 3.2058, 0.0071};
inline constexpr double kR = 30.0;
// eq. (30) as printed; the third entry is not reproducible from (29) (designed: -0.0370)
inline constexpr double kK[3] = {-3.906, -0.599, -0.0569};
// eq. (31): k_1 = K_1
inline constexpr double kK1 = -3.906;

// Discrete design, Section V-B
inline constexpr double kTs = 0.02; ///< [s]
inline constexpr double kQd[3] = {0.0057, 0.0040, 0.0001}; // eq. (34)
inline constexpr double kRd = 0.28;
inline constexpr double kKd[3] = {-3.3908, -0.4475, -0.0351}; // eq. (35)
inline constexpr double kKd1 = -3.3908;                         // eq. (36)

// Safety filter settings of the simulations
inline constexpr double kGamma = 55.0;     ///< continuous CBF rate, simulations (Fig. 6)
inline constexpr double kGammaExp = 1.0;   ///< continuous CBF rate, experiments (Fig. 8)
inline constexpr double kC1 = 0.5;
inline constexpr double kC2 = 0.001;       ///< [s^2]
inline constexpr double kAlphaMax = 0.087; ///< [rad] (5 deg)
inline constexpr double kGammaD = 0.25;    ///< discrete CBF rate, simulations (Fig. 10)
inline constexpr double kGammaDExp = 0.1;  ///< discrete CBF rate, experiments (Fig. 12)

// Sensors and actuator
inline constexpr double kPendulumCountsPerRev = 2048.0;
inline constexpr double kWheelCountsPerRev = 237.6;
inline constexpr double kDeadZone = 0.13; ///< [duty]
inline constexpr double kSupplyVoltage = 12.0; ///< [V], V_m = 12 V * u (docs/model.md)

} // namespace rwp::model::paper
