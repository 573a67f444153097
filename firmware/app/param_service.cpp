#include "firmware/app/param_service.hpp"

namespace rwp::fw {

using protocol::CommandResult;
using protocol::ParamId;
using protocol::ParamStatus;

void ParamService::begin() {
    m_committed = protocol::ParamSet{};
    m_bootParams = protocol::BootParams::NoStorage;
    if (m_hal.storageSize() >= kParamRecordSize) {
        if (!m_hal.storageRead(0, m_record, kParamRecordSize)) {
            m_bootParams = protocol::BootParams::StorageError;
        } else {
            protocol::ParamSet saved;
            m_bootParams = decodeParamRecord(m_record, saved);
            runtime::RuntimeConfig check;
            if (m_bootParams == protocol::BootParams::Loaded) {
                // every value passed the host-write validation; the set must also build
                if (m_builder.build(saved, check) == ParamStatus::Ok) {
                    m_committed = saved;
                } else {
                    m_bootParams = protocol::BootParams::InvalidValue;
                }
            }
        }
    }
    m_proposed = m_committed;
    // The defaults of the parameter table always build; if they did not, the filter stays at
    // its (all-zero gains) default and the supervisor still holds the output at 0.
    runtime::RuntimeConfig& cfg = *spareSlot();
    if (m_builder.build(m_committed, cfg) == ParamStatus::Ok) {
        *inForceSlot() = cfg;
    }
}

float ParamService::reported(std::uint16_t id) const {
    return protocol::findParam(id) != nullptr ? m_committed.get(static_cast<ParamId>(id)) : 0.0f;
}

ParamStatus ParamService::proposeValue(std::uint16_t id, float value,
                                       protocol::SupervisorState state,
                                       runtime::RuntimeConfig& out) {
    const ParamStatus v = protocol::validateParamWrite(id, value, state);
    if (v != ParamStatus::Ok) {
        return v;
    }
    m_proposed = m_committed;
    static_cast<void>(m_proposed.set(id, value));
    return m_builder.build(m_proposed, out);
}

CommandResult ParamService::proposeMode(protocol::ControlMode mode, protocol::SupervisorState state,
                                        runtime::RuntimeConfig& out) {
    const auto id = static_cast<std::uint16_t>(ParamId::Mode);
    const float value = static_cast<float>(static_cast<std::uint8_t>(mode));
    const ParamStatus v = protocol::validateParamWrite(id, value, state);
    m_proposed = m_committed;
    static_cast<void>(m_proposed.set(id, value));
    const ParamStatus b = v == ParamStatus::Ok ? m_builder.build(m_proposed, out) : v;
    // the reasons a parameter write names, as a command result (docs/protocol.md, 7)
    return b == ParamStatus::Ok                   ? CommandResult::Ok
           : b == ParamStatus::NoEstimatorGains   ? CommandResult::NoEstimatorGains
           : b == ParamStatus::InvalidCombination ? CommandResult::InvalidCombination
           : b == ParamStatus::NotAllowedInState  ? CommandResult::NotAllowedInState
                                                  : CommandResult::InvalidArgument;
}

ParamService::BatchVerdict ParamService::proposeBatch(const protocol::ParamBatchMsg& m,
                                                      protocol::SupervisorState state,
                                                      runtime::RuntimeConfig& out) {
    m_proposed = m_committed;
    ParamStatus status = ParamStatus::Ok;
    std::uint8_t failed = 0xFF;
    if (m.count == 0U || m.count > protocol::kMaxBatchEntries) {
        status = ParamStatus::BadBatch;
    }
    for (std::uint8_t i = 0; status == ParamStatus::Ok && i < m.count; ++i) {
        const protocol::ParamBatchEntry& e = m.entries[i];
        for (std::uint8_t j = 0; j < i; ++j) {
            if (m.entries[j].id == e.id) {
                status = ParamStatus::BadBatch;
            }
        }
        if (status == ParamStatus::Ok) {
            status = protocol::validateParamWrite(e.id, e.value, state);
        }
        if (status == ParamStatus::Ok) {
            static_cast<void>(m_proposed.set(e.id, e.value));
        } else {
            failed = i;
        }
    }
    std::uint16_t culprit = 0;
    if (status == ParamStatus::Ok) {
        status = m_builder.build(m_proposed, out, &culprit);
        // the parameter that decides, and where it is in the batch (0xFF: a value in force)
        for (std::uint8_t i = 0; status != ParamStatus::Ok && i < m.count; ++i) {
            if (m.entries[i].id == culprit) {
                failed = i;
            }
        }
    }
    BatchVerdict verdict;
    verdict.status = status;
    if (status != ParamStatus::Ok) {
        verdict.failedIndex = failed;
        verdict.failedId = failed < m.count ? m.entries[failed].id : culprit;
    }
    return verdict;
}

CommandResult ParamService::proposeDefaults(runtime::RuntimeConfig& out) {
    m_proposed = protocol::ParamSet{};
    if (m_builder.build(m_proposed, out) != ParamStatus::Ok) {
        return CommandResult::InvalidArgument;
    }
    if (m_hal.storageSize() >= kParamRecordSize) {
        const std::uint8_t erased[4] = {0, 0, 0, 0}; // no magic: the next boot finds no record
        if (!m_hal.storageWrite(0, erased, sizeof erased)) {
            m_proposed = m_committed;
            return CommandResult::Unsupported;
        }
    }
    return CommandResult::Ok;
}

CommandResult ParamService::save() {
    if (m_hal.storageSize() < kParamRecordSize) {
        return CommandResult::Unsupported;
    }
    encodeParamRecord(m_committed, m_record);
    bool ok = m_hal.storageWrite(0, m_record, kParamRecordSize);
    if (ok) { // read back and verify: what the next boot will see
        std::uint8_t back[kParamRecordSize];
        protocol::ParamSet check;
        ok = m_hal.storageRead(0, back, kParamRecordSize) &&
             decodeParamRecord(back, check) == protocol::BootParams::Loaded &&
             check.hash() == m_committed.hash();
    }
    return ok ? CommandResult::Ok : CommandResult::Unsupported;
}

} // namespace rwp::fw
