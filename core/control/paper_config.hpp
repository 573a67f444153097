#pragma once
/// Filter configurations with the numbers printed in the paper (Section V), MCU-safe (no design
/// library needed): A, B of eq. (28), G, H of eq. (33), K of eq. (30), K_d of eq. (35), and the
/// CBF settings of the simulations (gamma = 55, c1 = 0.5, c2 = 0.001, gamma_d = 0.25,
/// alpha_max = 0.087 rad, |u| <= 1). The host simulator can instead fill A, B, G, H, K, K_d from
/// the plant parameters with rwp::design (the "designed" gains).

#include "core/control/safety_filter.hpp"
#include "core/model/paper.hpp"

namespace rwp::control {

namespace paper {
// eq. (28), printed
inline constexpr double kA[3][3] = {{0.0, 1.0, 0.0}, {66.7479, 0.0, 1.0774}, {-66.7479, 0.0, -5.8606}};
inline constexpr double kB[3] = {0.0, -70.4050, 382.9616};
// eq. (33), printed (ZOH at Ts = 0.02 s)
inline constexpr double kG[3][3] = {
    {1.013, 0.02009, 0.0002078}, {1.327, 1.013, 0.02043}, {-1.265, -0.01287, 0.8893}};
inline constexpr double kH[3] = {-0.01358, -1.335, 7.233};
} // namespace paper

/// Configuration of the paper's simulations for the given mode. The nominal controller is the
/// continuous LQR for LqrContinuousCbf, the discrete LQR for LqrDiscreteCbf, and `nominal` for
/// LqrOnly.
template <typename S>
[[nodiscard]] inline FilterConfig<S> paperConfig(Mode mode, Nominal nominal = Nominal::Continuous) {
    namespace pp = rwp::model::paper;
    FilterConfig<S> c;
    c.mode = mode;
    c.nominal = mode == Mode::LqrContinuousCbf ? Nominal::Continuous
                : mode == Mode::LqrDiscreteCbf ? Nominal::Discrete
                                               : nominal;
    c.cbfEnabled = mode != Mode::LqrOnly;
    c.gamma = static_cast<S>(pp::kGamma);
    c.c1 = static_cast<S>(pp::kC1);
    c.c2 = static_cast<S>(pp::kC2);
    c.alphaMax = static_cast<S>(pp::kAlphaMax);
    c.gammaD = static_cast<S>(pp::kGammaD);
    c.uMax = S(1);
    for (int i = 0; i < 3; ++i) {
        const auto iu = static_cast<std::size_t>(i);
        c.K(i) = static_cast<S>(pp::kK[iu]);
        c.Kd(i) = static_cast<S>(pp::kKd[iu]);
        c.B(i) = static_cast<S>(paper::kB[iu]);
        c.H(i) = static_cast<S>(paper::kH[iu]);
        for (int j = 0; j < 3; ++j) {
            const auto ju = static_cast<std::size_t>(j);
            c.A(i, j) = static_cast<S>(paper::kA[iu][ju]);
            c.G(i, j) = static_cast<S>(paper::kG[iu][ju]);
        }
    }
    c.k1 = static_cast<S>(pp::kK1);
    c.kd1 = static_cast<S>(pp::kKd1);
    return c;
}

} // namespace rwp::control
