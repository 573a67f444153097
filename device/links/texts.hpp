#pragma once
/// Words for the protocol's result codes (shared by the links; internal to device/).

#include "core/protocol/faults.hpp"
#include "core/protocol/params.hpp"

#include <QString>

namespace rwp::links {

/// "ok", "refused: a fault is latched (clear it first)", ...
[[nodiscard]] QString commandResultText(protocol::CommandResult r);
/// "" for Ok, else e.g. "out of range [0.001, 1000] 1/s". info may be null.
[[nodiscard]] QString paramStatusText(protocol::ParamStatus s, const protocol::ParamInfo* info);
/// Where the boot parameters came from, in words ("parameters loaded from the board's memory").
[[nodiscard]] QString bootParamsText(protocol::BootParams b);
/// "pendulum_fallen, wheel_overspeed" ("none" for 0).
[[nodiscard]] QString faultNames(std::uint32_t faults);

} // namespace rwp::links
