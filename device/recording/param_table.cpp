#include "device/recording/param_table.hpp"

#include <algorithm>

namespace rwp::recording {

std::optional<float> ParamTable::value(std::uint16_t id) const {
    const int i = protocol::paramIndex(id);
    if (i < 0 || !known[static_cast<std::size_t>(i)]) {
        return std::nullopt;
    }
    return values[static_cast<std::size_t>(i)];
}

bool ParamTable::complete() const {
    return std::all_of(known.begin(), known.end(), [](bool k) { return k; });
}

std::uint32_t ParamTable::hash() const {
    protocol::ParamSet set;
    for (std::size_t i = 0; i < protocol::kParamCount; ++i) {
        if (known[i]) {
            (void)set.set(protocol::kParamTable[i].id, values[i]);
        }
    }
    return set.hash();
}

} // namespace rwp::recording
