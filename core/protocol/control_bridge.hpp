#pragma once
/// Conversions between the wire enums / REFERENCE_PROGRAM and core/control, so the firmware and
/// the in-process SimulatedLink map messages onto the controller the same way. The wire enums
/// keep their own definitions (the wire must not change when core/control does); the
/// static_asserts below fail the build if the two ever disagree.
///
/// The one header of core/protocol that sees core/control: rwp_core_protocol itself does not
/// depend on core/control (the wire layer needs no control law; the firmware evaluates
/// REFERENCE_PROGRAM with reference_schedule.hpp). Include it only from code that links
/// rwp_core_control as well (the GUI's reference editor, tests).

#include "core/control/reference.hpp"
#include "core/control/types.hpp"
#include "core/protocol/faults.hpp"
#include "core/protocol/messages.hpp"

namespace rwp::protocol {

static_assert(static_cast<std::uint8_t>(control::Mode::LqrOnly) ==
              static_cast<std::uint8_t>(ControlMode::LqrOnly));
static_assert(static_cast<std::uint8_t>(control::Mode::LqrContinuousCbf) ==
              static_cast<std::uint8_t>(ControlMode::LqrContinuousCbf));
static_assert(static_cast<std::uint8_t>(control::Mode::LqrDiscreteCbf) ==
              static_cast<std::uint8_t>(ControlMode::LqrDiscreteCbf));
static_assert(static_cast<std::uint8_t>(control::QpStatus::Solved) ==
              static_cast<std::uint8_t>(QpStatus::Solved));
static_assert(static_cast<std::uint8_t>(control::QpStatus::IterationLimit) ==
              static_cast<std::uint8_t>(QpStatus::IterationLimit));
static_assert(static_cast<std::uint8_t>(control::QpStatus::Infeasible) ==
              static_cast<std::uint8_t>(QpStatus::Infeasible));
static_assert(static_cast<std::uint8_t>(control::QpStatus::NonFinite) ==
              static_cast<std::uint8_t>(QpStatus::NonFinite));

[[nodiscard]] constexpr control::Mode toControl(ControlMode m) {
    return static_cast<control::Mode>(static_cast<std::uint8_t>(m));
}
[[nodiscard]] constexpr ControlMode toWire(control::Mode m) {
    return static_cast<ControlMode>(static_cast<std::uint8_t>(m));
}
[[nodiscard]] constexpr QpStatus toWire(control::QpStatus s) {
    return static_cast<QpStatus>(static_cast<std::uint8_t>(s));
}

/// Loads a REFERENCE_PROGRAM into a control::Reference (zero, train or periodic).
/// @return InvalidArgument (out unchanged) if validateReferenceProgram() refuses it, else Ok
template <typename S, int Capacity>
[[nodiscard]] CommandResult toReference(const ReferenceProgramMsg& m,
                                        control::Reference<S, Capacity>& out) {
    static_assert(Capacity >= kMaxPulses, "reference must hold every wire pulse");
    if (validateReferenceProgram(m) != CommandResult::Ok) {
        return CommandResult::InvalidArgument;
    }
    if ((m.flags & reference_flag::kPeriodic) != 0) {
        control::PeriodicPulses<S> p;
        p.period = static_cast<S>(m.periodicPeriod);
        p.width = static_cast<S>(m.periodicWidth);
        p.amplitude = static_cast<S>(m.periodicAmplitude);
        p.start = static_cast<S>(m.periodicStart);
        p.alternate = (m.flags & reference_flag::kAlternate) != 0;
        p.count = static_cast<int>(m.periodicCount);
        out.setPeriodic(p);
    } else if (m.pulseCount != 0) {
        control::PulseTrain<S, Capacity> t;
        for (std::size_t i = 0; i < m.pulseCount; ++i) {
            const Pulse& q = m.pulses[i];
            if (!t.add(static_cast<S>(q.start), static_cast<S>(q.width),
                       static_cast<S>(q.amplitude))) {
                return CommandResult::InvalidArgument;
            }
        }
        out.setTrain(t);
    } else {
        out.setZero();
    }
    return CommandResult::Ok;
}

} // namespace rwp::protocol
