#pragma once
/// The parameter service: the parameter values in force (committed), the set being proposed,
/// the builder that turns a set into a runtime configuration (runtime::ConfigBuilder), the two
/// configuration slots, and the parameter store (param_store.hpp over the HAL's storage).
///
/// Thread context only (poll and begin). A proposal validates every value like a host write,
/// builds the whole configuration into the slot it is given (the spare slot, see mailbox.hpp)
/// and leaves the committed set as it is; commit() makes the proposed set the committed one
/// once the tick has applied its configuration. A refused proposal leaves committed() and the
/// configuration in force unchanged.

#include "core/protocol/messages.hpp"
#include "core/protocol/params.hpp"
#include "core/runtime/runtime_config.hpp"
#include "firmware/app/param_store.hpp"
#include "firmware/hal/hal.hpp"

#include <cstdint>

namespace rwp::fw {

class ParamService {
public:
    explicit ParamService(Hal& hal) : m_hal(hal) {}

    /// Boot: the saved record if the HAL has a store and the record passes every check
    /// (param_store.hpp) and builds, else the defaults (bootParams() says which and why).
    /// Builds the configuration of that set into inForceSlot(); spareSlot() is the other one.
    void begin();

    [[nodiscard]] runtime::RuntimeConfig* inForceSlot() { return &m_slots[0]; }
    [[nodiscard]] runtime::RuntimeConfig* spareSlot() { return &m_slots[1]; }

    /// The values in force.
    [[nodiscard]] const protocol::ParamSet& committed() const { return m_committed; }
    [[nodiscard]] protocol::BootParams bootParams() const { return m_bootParams; }

    /// The value PARAM_VALUE reports for id: the committed one, 0 for an unknown id.
    [[nodiscard]] float reported(std::uint16_t id) const;

    // --- proposals: each builds into `out` on success; committed() is never touched ---------
    /// One value (PARAM_SET).
    [[nodiscard]] protocol::ParamStatus proposeValue(std::uint16_t id, float value,
                                                     protocol::SupervisorState state,
                                                     runtime::RuntimeConfig& out);
    /// MODE_SET: the mode parameter; the result as a COMMAND_ACK result.
    [[nodiscard]] protocol::CommandResult proposeMode(protocol::ControlMode mode,
                                                      protocol::SupervisorState state,
                                                      runtime::RuntimeConfig& out);
    /// PARAM_BATCH, all or nothing. On failure failedIndex is the entry in the batch (0xFF:
    /// none) and failedId the parameter that decides.
    struct BatchVerdict {
        protocol::ParamStatus status = protocol::ParamStatus::Ok;
        std::uint8_t failedIndex = 0xFF;
        std::uint16_t failedId = 0;
    };
    [[nodiscard]] BatchVerdict proposeBatch(const protocol::ParamBatchMsg& m,
                                            protocol::SupervisorState state,
                                            runtime::RuntimeConfig& out);
    /// RESTORE_DEFAULTS: the defaults of the parameter table, and the stored record erased
    /// first (no magic: the next boot finds none). Ok, InvalidArgument (the defaults do not
    /// build) or Unsupported (the erase failed; nothing changed).
    [[nodiscard]] protocol::CommandResult proposeDefaults(runtime::RuntimeConfig& out);

    /// The tick has applied the configuration of the proposed set: it is in force now.
    void commit() { m_committed = m_proposed; }

    /// SAVE_PARAMS: write the committed set, read it back and verify it. Ok, or Unsupported
    /// (no store, or the write or the check failed).
    [[nodiscard]] protocol::CommandResult save();

private:
    Hal& m_hal;
    runtime::ConfigBuilder m_builder{};
    protocol::ParamSet m_committed{};
    protocol::ParamSet m_proposed{};
    protocol::BootParams m_bootParams = protocol::BootParams::NoStorage;
    /// The configuration slots: one in force (the control loop points to it), one spare
    /// (the mailbox request points to it); they swap with every applied configuration.
    runtime::RuntimeConfig m_slots[2]{};
    std::uint8_t m_record[kParamRecordSize] = {}; ///< SAVE_PARAMS / boot record buffer
};

} // namespace rwp::fw
