#pragma once
// Shared checks of the fuzz targets: decode a payload as the message its id names and verify
// that a successful decode re-encodes to a payload that decodes to the same bytes again
// (encode . decode is idempotent), so decoders and encoders agree on every accepted input.

#include "core/protocol/protocol.hpp"

#include <cstdlib>
#include <cstring>

namespace rwp::protocol::fuzz {

inline void check(bool condition) {
    if (!condition) {
        std::abort(); // libFuzzer reports it as a crash with the input
    }
}

template <typename Msg> void roundTrip(const std::uint8_t* data, std::size_t n) {
    Msg m{};
    if (!decodePayload(data, n, m)) {
        return;
    }
    check(n >= findMessage(Msg::kId)->minPayload && n <= findMessage(Msg::kId)->maxPayload);
    std::uint8_t p1[kMaxPayload];
    const std::size_t n1 = encodePayload(m, p1, sizeof p1);
    check(n1 == n); // every accepted payload has a canonical encoding of the same length
    Msg m2{};
    check(decodePayload(p1, n1, m2));
    std::uint8_t p2[kMaxPayload];
    const std::size_t n2 = encodePayload(m2, p2, sizeof p2);
    check(n2 == n1 && std::memcmp(p1, p2, n1) == 0);
    // And it frames and deframes.
    std::uint8_t wire[kMaxWireFrame];
    const std::size_t w = encodeMessage(m, 0x1234, wire, sizeof wire);
    check(w > 0 && w <= kMaxWireFrame);
    FrameDecoder d;
    int frames = 0;
    d.feed(wire, w, [&](const FrameView& f) {
        ++frames;
        check(f.id == Msg::kId && f.seq == 0x1234 && f.length == n1 &&
              std::memcmp(f.payload, p1, n1) == 0);
    });
    check(frames == 1);
}

/// Decodes a payload as message `id` (unknown ids are ignored).
inline void decodeAs(MsgId id, const std::uint8_t* data, std::size_t n) {
    switch (id) {
    case MsgId::Hello: roundTrip<HelloMsg>(data, n); break;
    case MsgId::Identity: {
        roundTrip<IdentityMsg>(data, n);
        IdentityMsg m;
        if (decodePayload(data, n, m)) {
            char text[200];
            const std::size_t len = formatCompatibility(checkCompatible(m), text, sizeof text);
            check(len < sizeof text && text[len] == '\0');
        }
        break;
    }
    case MsgId::Heartbeat: roundTrip<HeartbeatMsg>(data, n); break;
    case MsgId::Log: roundTrip<LogMsg>(data, n); break;
    case MsgId::Telemetry: roundTrip<TelemetryMsg>(data, n); break;
    case MsgId::StatsRequest: roundTrip<StatsRequestMsg>(data, n); break;
    case MsgId::Stats: roundTrip<StatsMsg>(data, n); break;
    case MsgId::ParamGet: roundTrip<ParamGetMsg>(data, n); break;
    case MsgId::ParamSet: {
        roundTrip<ParamSetMsg>(data, n);
        ParamSetMsg m;
        if (decodePayload(data, n, m)) {
            const ParamStatus s = validateParamWrite(m.id, m.value, SupervisorState::Armed);
            ParamSet set;
            const float before = set.get(ParamId::Gamma);
            const ParamStatus s2 = set.set(m.id, m.value);
            check(static_cast<std::uint8_t>(s) < kParamStatusCount);
            check(s2 == ParamStatus::Ok || floatToBits(set.get(ParamId::Gamma)) ==
                                               floatToBits(before));
            if (s2 == ParamStatus::Ok) {
                check(isFiniteFloat(m.value));
            }
        }
        break;
    }
    case MsgId::ParamValue: roundTrip<ParamValueMsg>(data, n); break;
    case MsgId::ParamBatch: roundTrip<ParamBatchMsg>(data, n); break;
    case MsgId::ParamBatchAck: roundTrip<ParamBatchAckMsg>(data, n); break;
    case MsgId::ParamHashRequest: roundTrip<ParamHashRequestMsg>(data, n); break;
    case MsgId::ParamHash: roundTrip<ParamHashMsg>(data, n); break;
    case MsgId::ModeSet: roundTrip<ModeSetMsg>(data, n); break;
    case MsgId::ReferenceProgram: {
        roundTrip<ReferenceProgramMsg>(data, n);
        ReferenceProgramMsg m;
        if (decodePayload(data, n, m)) {
            const bool valid = validateReferenceProgram(m) == CommandResult::Ok;
            for (float t : {0.0f, 0.5f, 2.1f, 100.0f, 3599.0f}) {
                const float r = evaluateReference(m, t);
                check(isFiniteFloat(r));
                if (!valid) {
                    check(r == 0.0f);
                } else {
                    check(r <= 16.0f * kMaxReferenceAmplitude && r >= -16.0f * kMaxReferenceAmplitude);
                }
            }
        }
        break;
    }
    case MsgId::Arm: roundTrip<ArmMsg>(data, n); break;
    case MsgId::Disarm: roundTrip<DisarmMsg>(data, n); break;
    case MsgId::ClearFault: roundTrip<ClearFaultMsg>(data, n); break;
    case MsgId::CommandAck: roundTrip<CommandAckMsg>(data, n); break;
    case MsgId::PlantReset: roundTrip<PlantResetMsg>(data, n); break;
    case MsgId::SaveParams: roundTrip<SaveParamsMsg>(data, n); break;
    case MsgId::RestoreDefaults: roundTrip<RestoreDefaultsMsg>(data, n); break;
    case MsgId::Invalid: break;
    }
}

} // namespace rwp::protocol::fuzz
