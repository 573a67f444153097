#pragma once
// Random but valid instances of every message, for round-trip and fault-injection tests.

#include "core/protocol/protocol.hpp"

#include <cstdint>
#include <random>
#include <vector>

namespace rwp::protocol::test {

using Rng = std::mt19937_64;

inline float randomFloat(Rng& rng) {
    // Any finite bit pattern (including subnormals and -0), so the codecs are tested bit-exactly.
    std::uniform_int_distribution<std::uint32_t> d;
    for (;;) {
        const float f = bitsToFloat(d(rng));
        if (isFiniteFloat(f)) {
            return f;
        }
    }
}
template <typename T> T randomInt(Rng& rng, T lo, T hi) {
    std::uniform_int_distribution<std::uint64_t> d(static_cast<std::uint64_t>(lo),
                                                   static_cast<std::uint64_t>(hi));
    return static_cast<T>(d(rng));
}
template <typename T> T randomAll(Rng& rng) {
    return randomInt<T>(rng, T(0), static_cast<T>(~T(0)));
}

inline HelloMsg randomHello(Rng& r) { return {randomAll<std::uint16_t>(r), randomAll<std::uint32_t>(r)}; }
inline IdentityMsg randomIdentity(Rng& r) {
    IdentityMsg m;
    for (char& c : m.name) {
        c = static_cast<char>(randomInt<int>(r, 0, 127));
    }
    m.fwMajor = randomAll<std::uint8_t>(r);
    m.fwMinor = randomAll<std::uint8_t>(r);
    m.fwPatch = randomAll<std::uint8_t>(r);
    m.target = static_cast<FirmwareTarget>(randomInt<int>(r, 0, kFirmwareTargetCount - 1));
    m.protocolVersion = randomAll<std::uint16_t>(r);
    m.paramCount = randomAll<std::uint16_t>(r);
    m.schemaHash = randomAll<std::uint32_t>(r);
    m.nonce = randomAll<std::uint32_t>(r);
    m.paramHash = randomAll<std::uint32_t>(r);
    return m;
}
inline HeartbeatMsg randomHeartbeat(Rng& r) { return {randomAll<std::uint32_t>(r), randomAll<std::uint32_t>(r)}; }
inline LogMsg randomLog(Rng& r) {
    LogMsg m;
    m.level = static_cast<LogLevel>(randomInt<int>(r, 0, kLogLevelCount - 1));
    m.code = randomAll<std::uint16_t>(r);
    m.tick = randomAll<std::uint32_t>(r);
    m.textLength = randomInt<std::uint8_t>(r, 0, kMaxLogText);
    for (std::size_t i = 0; i < m.textLength; ++i) {
        m.text[i] = static_cast<char>(randomInt<int>(r, 0, 255));
    }
    return m;
}
inline TelemetryMsg randomTelemetry(Rng& r) {
    TelemetryMsg m;
    m.tick = randomAll<std::uint32_t>(r);
    m.timeUs = randomAll<std::uint64_t>(r);
    m.alpha = randomFloat(r);
    m.alphaDot = randomFloat(r);
    m.theta = randomFloat(r);
    m.thetaDot = randomFloat(r);
    m.alphaRef = randomFloat(r);
    m.u = randomFloat(r);
    m.uNom = randomFloat(r);
    m.barrier = randomFloat(r);
    m.faultFlags = randomAll<std::uint32_t>(r);
    m.loopTimeUs = randomAll<std::uint16_t>(r);
    m.loopTimeMaxUs = randomAll<std::uint16_t>(r);
    m.paramEpoch = randomAll<std::uint16_t>(r);
    m.mode = static_cast<ControlMode>(randomInt<int>(r, 0, kControlModeCount - 1));
    m.flags = randomAll<std::uint8_t>(r);
    m.qpIterations = randomAll<std::uint8_t>(r);
    m.qpStatus = static_cast<QpStatus>(randomInt<int>(r, 0, kQpStatusCount - 1));
    m.supervisorState =
        static_cast<SupervisorState>(randomInt<int>(r, 0, kSupervisorStateCount - 1));
    m.alphaMeasured = randomFloat(r);
    m.alphaDotMeasured = randomFloat(r);
    return m;
}
inline StatsRequestMsg randomStatsRequest(Rng& r) { return {randomAll<std::uint16_t>(r)}; }
inline StatsMsg randomStats(Rng& r) {
    StatsMsg m;
    m.framesSent = randomAll<std::uint32_t>(r);
    m.txDropped = randomAll<std::uint32_t>(r);
    m.rxOk = randomAll<std::uint32_t>(r);
    m.rxBadCrc = randomAll<std::uint32_t>(r);
    m.rxBadLength = randomAll<std::uint32_t>(r);
    m.rxUnknownId = randomAll<std::uint32_t>(r);
    m.rxOverflow = randomAll<std::uint32_t>(r);
    m.rxCobsError = randomAll<std::uint32_t>(r);
    m.rxSeqLost = randomAll<std::uint32_t>(r);
    m.loopOverruns = randomAll<std::uint32_t>(r);
    m.tick = randomAll<std::uint32_t>(r);
    m.telemetryDecimation = randomAll<std::uint16_t>(r);
    m.token = randomAll<std::uint16_t>(r);
    m.rxRunts = randomAll<std::uint32_t>(r);
    m.rxSeqRepeated = randomAll<std::uint32_t>(r);
    m.rxNotHost = randomAll<std::uint32_t>(r);
    m.rxBadPayload = randomAll<std::uint32_t>(r);
    return m;
}
inline ParamGetMsg randomParamGet(Rng& r) { return {randomAll<std::uint16_t>(r), randomAll<std::uint16_t>(r)}; }
inline ParamSetMsg randomParamSet(Rng& r) {
    return {randomAll<std::uint16_t>(r), randomAll<std::uint16_t>(r), randomFloat(r)};
}
inline ParamValueMsg randomParamValue(Rng& r) {
    ParamValueMsg m;
    m.id = randomAll<std::uint16_t>(r);
    m.token = randomAll<std::uint16_t>(r);
    m.value = randomFloat(r);
    m.status = static_cast<ParamStatus>(randomInt<int>(r, 0, kParamStatusCount - 1));
    m.paramEpoch = randomAll<std::uint16_t>(r);
    m.tick = randomAll<std::uint32_t>(r);
    return m;
}
inline ParamBatchMsg randomParamBatch(Rng& r) {
    ParamBatchMsg m;
    m.token = randomAll<std::uint16_t>(r);
    m.count = randomInt<std::uint8_t>(r, 1, kMaxBatchEntries);
    for (std::size_t i = 0; i < m.count; ++i) {
        m.entries[i] = {randomAll<std::uint16_t>(r), randomFloat(r)};
    }
    return m;
}
inline ParamBatchAckMsg randomParamBatchAck(Rng& r) {
    ParamBatchAckMsg m;
    m.token = randomAll<std::uint16_t>(r);
    m.status = static_cast<ParamStatus>(randomInt<int>(r, 0, kParamStatusCount - 1));
    m.failedIndex = randomAll<std::uint8_t>(r);
    m.failedId = randomAll<std::uint16_t>(r);
    m.paramEpoch = randomAll<std::uint16_t>(r);
    m.tick = randomAll<std::uint32_t>(r);
    m.paramHash = randomAll<std::uint32_t>(r);
    return m;
}
inline ParamHashRequestMsg randomParamHashRequest(Rng& r) { return {randomAll<std::uint16_t>(r)}; }
inline ParamHashMsg randomParamHash(Rng& r) {
    ParamHashMsg m;
    m.token = randomAll<std::uint16_t>(r);
    m.paramCount = randomAll<std::uint16_t>(r);
    m.paramEpoch = randomAll<std::uint16_t>(r);
    m.bootParams = static_cast<BootParams>(randomInt<int>(r, 0, kBootParamsCount - 1));
    m.paramHash = randomAll<std::uint32_t>(r);
    m.schemaHash = randomAll<std::uint32_t>(r);
    return m;
}
inline ModeSetMsg randomModeSet(Rng& r) {
    return {randomAll<std::uint16_t>(r),
            static_cast<ControlMode>(randomInt<int>(r, 0, kControlModeCount - 1))};
}
inline ReferenceProgramMsg randomReferenceProgram(Rng& r) {
    ReferenceProgramMsg m;
    m.token = randomAll<std::uint16_t>(r);
    m.pulseCount = randomInt<std::uint8_t>(r, 0, kMaxPulses);
    m.flags = randomAll<std::uint8_t>(r);
    m.periodicCount = randomAll<std::uint16_t>(r);
    m.periodicStart = randomFloat(r);
    m.periodicPeriod = randomFloat(r);
    m.periodicWidth = randomFloat(r);
    m.periodicAmplitude = randomFloat(r);
    for (std::size_t i = 0; i < m.pulseCount; ++i) {
        m.pulses[i] = {randomFloat(r), randomFloat(r), randomFloat(r)};
    }
    return m;
}
inline ArmMsg randomArm(Rng& r) { return {randomAll<std::uint16_t>(r)}; }
inline DisarmMsg randomDisarm(Rng& r) { return {randomAll<std::uint16_t>(r)}; }
inline PlantResetMsg randomPlantReset(Rng& r) { return {randomAll<std::uint16_t>(r)}; }
inline SaveParamsMsg randomSaveParams(Rng& r) { return {randomAll<std::uint16_t>(r)}; }
inline RestoreDefaultsMsg randomRestoreDefaults(Rng& r) { return {randomAll<std::uint16_t>(r)}; }
inline ClearFaultMsg randomClearFault(Rng& r) {
    return {randomAll<std::uint16_t>(r), randomAll<std::uint32_t>(r)};
}
inline CommandAckMsg randomCommandAck(Rng& r) {
    CommandAckMsg m;
    m.token = randomAll<std::uint16_t>(r);
    m.command = kMessageTable[randomInt<std::size_t>(r, 0, kMessageTable.size() - 1)].id;
    m.result = static_cast<CommandResult>(randomInt<int>(r, 0, kCommandResultCount - 1));
    m.faultFlags = randomAll<std::uint32_t>(r);
    m.tick = randomAll<std::uint32_t>(r);
    m.state = static_cast<SupervisorState>(randomInt<int>(r, 0, kSupervisorStateCount - 1));
    m.mode = static_cast<ControlMode>(randomInt<int>(r, 0, kControlModeCount - 1));
    return m;
}

/// A sent frame: what the receiver must reproduce exactly.
struct SentFrame {
    MsgId id;
    std::uint16_t seq;
    std::vector<std::uint8_t> payload;
    std::vector<std::uint8_t> wire; ///< COBS + delimiter
};

template <typename Msg> SentFrame makeFrame(const Msg& m, std::uint16_t seq) {
    SentFrame f{Msg::kId, seq, std::vector<std::uint8_t>(kMaxPayload), std::vector<std::uint8_t>(kMaxWireFrame)};
    f.payload.resize(encodePayload(m, f.payload.data(), f.payload.size()));
    f.wire.resize(encodeMessage(m, seq, f.wire.data(), f.wire.size()));
    return f;
}

/// A random valid frame of any message; telemetry is half of the traffic, as on a live link.
inline SentFrame randomFrame(Rng& r, std::uint16_t seq) {
    const int pick = randomInt<int>(r, 0, 2 * static_cast<int>(kMessageTable.size()) - 1);
    if (pick >= static_cast<int>(kMessageTable.size())) {
        return makeFrame(randomTelemetry(r), seq);
    }
    switch (kMessageTable[static_cast<std::size_t>(pick)].id) {
    case MsgId::Hello: return makeFrame(randomHello(r), seq);
    case MsgId::Identity: return makeFrame(randomIdentity(r), seq);
    case MsgId::Heartbeat: return makeFrame(randomHeartbeat(r), seq);
    case MsgId::Log: return makeFrame(randomLog(r), seq);
    case MsgId::Telemetry: return makeFrame(randomTelemetry(r), seq);
    case MsgId::StatsRequest: return makeFrame(randomStatsRequest(r), seq);
    case MsgId::Stats: return makeFrame(randomStats(r), seq);
    case MsgId::ParamGet: return makeFrame(randomParamGet(r), seq);
    case MsgId::ParamSet: return makeFrame(randomParamSet(r), seq);
    case MsgId::ParamValue: return makeFrame(randomParamValue(r), seq);
    case MsgId::ParamBatch: return makeFrame(randomParamBatch(r), seq);
    case MsgId::ParamBatchAck: return makeFrame(randomParamBatchAck(r), seq);
    case MsgId::ParamHashRequest: return makeFrame(randomParamHashRequest(r), seq);
    case MsgId::ParamHash: return makeFrame(randomParamHash(r), seq);
    case MsgId::ModeSet: return makeFrame(randomModeSet(r), seq);
    case MsgId::ReferenceProgram: return makeFrame(randomReferenceProgram(r), seq);
    case MsgId::Arm: return makeFrame(randomArm(r), seq);
    case MsgId::Disarm: return makeFrame(randomDisarm(r), seq);
    case MsgId::ClearFault: return makeFrame(randomClearFault(r), seq);
    case MsgId::CommandAck: return makeFrame(randomCommandAck(r), seq);
    case MsgId::PlantReset: return makeFrame(randomPlantReset(r), seq);
    case MsgId::SaveParams: return makeFrame(randomSaveParams(r), seq);
    case MsgId::RestoreDefaults: return makeFrame(randomRestoreDefaults(r), seq);
    case MsgId::Invalid: break;
    }
    return makeFrame(randomTelemetry(r), seq);
}

} // namespace rwp::protocol::test
