#pragma once
/// A snapshot of the board's parameter table: the values in force as last read back, and which
/// of them were read back at all. A link keeps one (Link::paramValues()); a recording's
/// metadata starts from one (the '# param_initial' lines). Plain C++.

#include "core/protocol/params.hpp"

#include <array>
#include <cstdint>
#include <optional>

namespace rwp::recording {

/// Values in force as last read back from the source, indexed like protocol::kParamTable.
struct ParamTable {
    std::array<float, protocol::kParamCount> values{};
    std::array<bool, protocol::kParamCount> known{}; ///< a readback has been seen
    std::uint16_t epoch = 0;  ///< param epoch of the last readback
    /// Value of an id if known.
    [[nodiscard]] std::optional<float> value(std::uint16_t id) const;
    [[nodiscard]] std::optional<float> value(protocol::ParamId id) const {
        return value(static_cast<std::uint16_t>(id));
    }
    /// True when every parameter is known.
    [[nodiscard]] bool complete() const;
    /// protocol::ParamSet::hash() of the known values (unknown ones at their defaults).
    [[nodiscard]] std::uint32_t hash() const;
};

} // namespace rwp::recording
