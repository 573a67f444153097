#pragma once
/// Umbrella header of core/control (MCU-safe: no heap, no exceptions, no I/O).
#include "core/control/hildreth.hpp"
#include "core/control/kalman.hpp"
#include "core/control/paper_config.hpp"
#include "core/control/safety_filter.hpp"
#include "core/control/saturation.hpp"
#include "core/control/types.hpp"
