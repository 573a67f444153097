#pragma once
/// The scalar type of the build: double on the host, float in the float preset (and on the
/// Teensy 3.2, whose MK20DX256 has no FPU). Templated code takes it as its default argument.

#ifndef RWP_REAL_TYPE
#define RWP_REAL_TYPE double
#endif

namespace rwp {
using Real = RWP_REAL_TYPE;
} // namespace rwp
