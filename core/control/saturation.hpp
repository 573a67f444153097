#pragma once
/// Input saturation |u| <= u_max (the supply limit; |u| <= 1 in duty units).

#include "core/control/types.hpp"

namespace rwp::control {

/// Clamp u to [-uMax, uMax]. A NaN u yields 0 (never propagate NaN to the driver).
/// @param u command [duty]
/// @param uMax limit [duty], > 0
template <typename S> [[nodiscard]] inline S saturate(S u, S uMax) {
    if (!(u == u)) { // NaN
        return S(0);
    }
    if (u > uMax) {
        return uMax;
    }
    if (u < -uMax) {
        return -uMax;
    }
    return u;
}

/// Dead zone with the Simulink "Dead Zone" block convention, zone [-dz, dz]:
/// y = 0 for |u| <= dz, y = u - dz for u > dz, y = u + dz for u < -dz; dz <= 0 disables it.
template <typename S> [[nodiscard]] inline S deadZone(S u, S dz) {
    if (!(dz > S(0))) {
        return u;
    }
    if (u > dz) {
        return u - dz;
    }
    if (u < -dz) {
        return u + dz;
    }
    return S(0);
}

/// Sign with sign(0) = 0.
template <typename S> [[nodiscard]] constexpr S signum(S v) {
    return v > S(0) ? S(1) : (v < S(0) ? S(-1) : S(0));
}

} // namespace rwp::control
