#include "core/protocol/params.hpp"

#include "core/protocol/hash.hpp"
#include "core/protocol/wire.hpp"

namespace rwp::protocol {
namespace {

// Table invariants, checked at compile time: ids unique, defaults inside their ranges.
constexpr bool tableIsConsistent() {
    for (std::size_t i = 0; i < kParamTable.size(); ++i) {
        const ParamInfo& p = kParamTable[i];
        if (!(p.minValue <= p.defaultValue && p.defaultValue <= p.maxValue)) {
            return false;
        }
        for (std::size_t j = i + 1; j < kParamTable.size(); ++j) {
            if (kParamTable[j].id == p.id) {
                return false;
            }
        }
    }
    return true;
}
static_assert(tableIsConsistent(), "parameter ids must be unique and defaults within range");
static_assert(sizeof(kParamGroupNames) / sizeof(kParamGroupNames[0]) == 10, "one name per group");

bool sameString(const char* a, const char* b) {
    while (*a != '\0' && *a == *b) {
        ++a;
        ++b;
    }
    return *a == *b;
}

} // namespace

int paramIndex(std::uint16_t id) {
    for (std::size_t i = 0; i < kParamTable.size(); ++i) {
        if (static_cast<std::uint16_t>(kParamTable[i].id) == id) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

const ParamInfo* findParam(std::uint16_t id) {
    const int i = paramIndex(id);
    return i < 0 ? nullptr : &kParamTable[static_cast<std::size_t>(i)];
}

const ParamInfo* findParamByName(const char* name) {
    if (name == nullptr) {
        return nullptr;
    }
    for (const ParamInfo& p : kParamTable) {
        if (sameString(p.name, name)) {
            return &p;
        }
    }
    return nullptr;
}

ParamStatus validateValue(const ParamInfo& info, float value) {
    if (!isFiniteFloat(value)) {
        return ParamStatus::NonFinite;
    }
    if (value < info.minValue || value > info.maxValue) {
        return ParamStatus::OutOfRange;
    }
    if ((info.flags & param_flag::kInteger) != 0) {
        // In range [min, max] with |max| < 2^24, so the round trip through long is exact.
        const auto whole = static_cast<float>(static_cast<long>(value));
        if (whole != value) {
            return ParamStatus::NotIntegral;
        }
    }
    return ParamStatus::Ok;
}

ParamStatus validateParamWrite(std::uint16_t id, float value, SupervisorState state) {
    const ParamInfo* info = findParam(id);
    if (info == nullptr) {
        return ParamStatus::UnknownId;
    }
    const ParamStatus s = validateValue(*info, value);
    if (s != ParamStatus::Ok) {
        return s;
    }
    if ((info->flags & param_flag::kRequiresDisarmed) != 0 && state == SupervisorState::Armed) {
        return ParamStatus::NotAllowedInState;
    }
    return ParamStatus::Ok;
}

const char* paramStatusName(ParamStatus s) {
    switch (s) {
    case ParamStatus::Ok:
        return "ok";
    case ParamStatus::UnknownId:
        return "unknown_id";
    case ParamStatus::OutOfRange:
        return "out_of_range";
    case ParamStatus::NonFinite:
        return "non_finite";
    case ParamStatus::NotAllowedInState:
        return "not_allowed_in_state";
    case ParamStatus::NotIntegral:
        return "not_integral";
    case ParamStatus::Busy:
        return "busy";
    case ParamStatus::BadBatch:
        return "bad_batch";
    case ParamStatus::NoEstimatorGains:
        return "no_estimator_gains";
    case ParamStatus::InvalidCombination:
        return "invalid_combination";
    }
    return "?";
}

ParamSet::ParamSet() {
    for (std::size_t i = 0; i < kParamTable.size(); ++i) {
        m_values[i] = kParamTable[i].defaultValue;
    }
}

float ParamSet::get(ParamId id) const {
    const int i = paramIndex(static_cast<std::uint16_t>(id));
    return i < 0 ? 0.0f : m_values[static_cast<std::size_t>(i)];
}

ParamStatus ParamSet::set(std::uint16_t id, float value) {
    const int i = paramIndex(id);
    if (i < 0) {
        return ParamStatus::UnknownId;
    }
    const auto index = static_cast<std::size_t>(i);
    const ParamStatus s = validateValue(kParamTable[index], value);
    if (s == ParamStatus::Ok) {
        m_values[index] = value;
    }
    return s;
}

std::uint32_t ParamSet::hash() const {
    Fnv1a h;
    for (std::size_t i = 0; i < kParamTable.size(); ++i) {
        h.u16(static_cast<std::uint16_t>(kParamTable[i].id));
        h.u32(floatToBits(m_values[i]));
    }
    return h.value();
}

bool ParamSet::operator==(const ParamSet& other) const {
    for (std::size_t i = 0; i < kParamTable.size(); ++i) {
        if (floatToBits(m_values[i]) != floatToBits(other.m_values[i])) {
            return false;
        }
    }
    return true;
}

} // namespace rwp::protocol
