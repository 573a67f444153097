// Every message: round trip through payload and frame, exact lengths, refusal of bad input.
#include "sample_messages.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

using namespace rwp::protocol;
using namespace rwp::protocol::test;

namespace {

// Field-wise equality on the wire representation: encode both and compare the bytes; plus a
// direct comparison of selected fields in the typed tests below (so an encoder that drops a
// field cannot hide behind a decoder that drops it too).
template <typename Msg> std::vector<std::uint8_t> payloadOf(const Msg& m) {
    std::vector<std::uint8_t> b(kMaxPayload);
    b.resize(encodePayload(m, b.data(), b.size()));
    return b;
}

template <typename Msg, typename Gen> void roundTrip(Gen gen, int iterations = 300) {
    Rng rng(static_cast<std::uint64_t>(Msg::kId) * 1000003u);
    const MessageInfo* info = findMessage(Msg::kId);
    ASSERT_NE(info, nullptr);
    for (int i = 0; i < iterations; ++i) {
        const Msg m = gen(rng);
        const auto bytes = payloadOf(m);
        ASSERT_GE(bytes.size(), info->minPayload) << info->name;
        ASSERT_LE(bytes.size(), info->maxPayload) << info->name;

        // Through the frame layer and the typed helpers.
        std::uint8_t wire[kMaxWireFrame];
        const auto seq = static_cast<std::uint16_t>(i * 7919);
        const std::size_t n = encodeMessage(m, seq, wire, sizeof wire);
        ASSERT_GT(n, 0u);
        FrameDecoder d;
        int frames = 0;
        d.feed(wire, n, [&](const FrameView& f) {
            ++frames;
            EXPECT_EQ(f.id, Msg::kId);
            EXPECT_EQ(f.seq, seq);
            Msg back{};
            ASSERT_TRUE(decodeMessage(f, back)) << info->name;
            EXPECT_EQ(payloadOf(back), bytes) << info->name;
            HeartbeatMsg other{};
            if constexpr (!std::is_same_v<Msg, HeartbeatMsg>) {
                EXPECT_FALSE(decodeMessage(f, other)) << "typed decode checks the id";
            }
        });
        EXPECT_EQ(frames, 1);

        // Every other length is refused (prefixes, and one byte too many).
        std::vector<std::uint8_t> longer = bytes;
        longer.push_back(0);
        Msg sink{};
        if (Msg::kId != MsgId::Log || bytes.size() == info->maxPayload) {
            // (LOG alone may grow: a longer text is still a valid LOG)
            EXPECT_FALSE(decodePayload(longer.data(), longer.size(), sink)) << info->name;
        }
        for (std::size_t len = 0; len < bytes.size(); ++len) {
            Msg s{};
            if (decodePayload(bytes.data(), len, s)) {
                // Only variable-length messages may accept a prefix, and then it must itself be
                // a consistent encoding (LOG with a shorter text).
                EXPECT_EQ(Msg::kId, MsgId::Log) << info->name << " accepted length " << len;
                EXPECT_EQ(payloadOf(s).size(), len);
            }
        }
    }
}

} // namespace

TEST(Messages, RoundTripHello) { roundTrip<HelloMsg>(randomHello); }
TEST(Messages, RoundTripIdentity) { roundTrip<IdentityMsg>(randomIdentity); }
TEST(Messages, RoundTripHeartbeat) { roundTrip<HeartbeatMsg>(randomHeartbeat); }
TEST(Messages, RoundTripLog) { roundTrip<LogMsg>(randomLog); }
TEST(Messages, RoundTripTelemetry) { roundTrip<TelemetryMsg>(randomTelemetry); }
TEST(Messages, RoundTripStatsRequest) { roundTrip<StatsRequestMsg>(randomStatsRequest); }
TEST(Messages, RoundTripStats) { roundTrip<StatsMsg>(randomStats); }
TEST(Messages, RoundTripParamGet) { roundTrip<ParamGetMsg>(randomParamGet); }
TEST(Messages, RoundTripParamSet) { roundTrip<ParamSetMsg>(randomParamSet); }
TEST(Messages, RoundTripParamValue) { roundTrip<ParamValueMsg>(randomParamValue); }
TEST(Messages, RoundTripParamBatch) { roundTrip<ParamBatchMsg>(randomParamBatch); }
TEST(Messages, RoundTripParamBatchAck) { roundTrip<ParamBatchAckMsg>(randomParamBatchAck); }
TEST(Messages, RoundTripParamHashRequest) { roundTrip<ParamHashRequestMsg>(randomParamHashRequest); }
TEST(Messages, RoundTripParamHash) { roundTrip<ParamHashMsg>(randomParamHash); }
TEST(Messages, RoundTripModeSet) { roundTrip<ModeSetMsg>(randomModeSet); }
TEST(Messages, RoundTripReferenceProgram) { roundTrip<ReferenceProgramMsg>(randomReferenceProgram); }
TEST(Messages, RoundTripArm) { roundTrip<ArmMsg>(randomArm); }
TEST(Messages, RoundTripDisarm) { roundTrip<DisarmMsg>(randomDisarm); }
TEST(Messages, RoundTripClearFault) { roundTrip<ClearFaultMsg>(randomClearFault); }
TEST(Messages, RoundTripCommandAck) { roundTrip<CommandAckMsg>(randomCommandAck); }

TEST(Messages, TelemetryFieldsSitAtTheirDocumentedOffsets) {
    TelemetryMsg m;
    m.tick = 0x11223344u;
    m.timeUs = 0x0102030405060708ull;
    m.alpha = 1.0f;        // 0x3F800000
    m.barrier = -2.0f;     // 0xC0000000
    m.faultFlags = fault::kPendulumFallen | fault::kLoopOverrun;
    m.loopTimeMaxUs = 0xABCD;
    m.mode = ControlMode::LqrDiscreteCbf;
    m.flags = telemetry_flag::kConstraintActive;
    m.qpIterations = 9;
    m.qpStatus = QpStatus::Infeasible;
    m.supervisorState = SupervisorState::FaultLatched;
    m.alphaMeasured = -1.0f;     // 0xBF800000
    m.alphaDotMeasured = 2.0f;   // 0x40000000
    const auto b = payloadOf(m);
    ASSERT_EQ(b.size(), 68u);
    EXPECT_EQ(b[0], 0x44);
    EXPECT_EQ(b[3], 0x11);
    EXPECT_EQ(b[4], 0x08);
    EXPECT_EQ(b[11], 0x01);
    EXPECT_EQ(b[15], 0x3F);
    EXPECT_EQ(b[14], 0x80);
    EXPECT_EQ(b[43], 0xC0);
    EXPECT_EQ(b[44], 0x42);
    EXPECT_EQ(b[50], 0xCD);
    EXPECT_EQ(b[51], 0xAB);
    EXPECT_EQ(b[54], 2);
    EXPECT_EQ(b[55], 1);
    EXPECT_EQ(b[56], 9);
    EXPECT_EQ(b[57], 2);
    EXPECT_EQ(b[58], 2);
    EXPECT_EQ(b[59], 0) << "reserved is sent as 0";
    EXPECT_EQ(b[60], 0x00) << "alpha_measured at 60";
    EXPECT_EQ(b[62], 0x80);
    EXPECT_EQ(b[63], 0xBF);
    EXPECT_EQ(b[66], 0x00) << "alpha_dot_measured at 64";
    EXPECT_EQ(b[67], 0x40);
}

TEST(Messages, DecodersRefuseOutOfRangeEnums) {
    Rng rng(5);
    auto t = payloadOf(randomTelemetry(rng));
    for (std::size_t off : {54u, 57u, 58u}) { // mode, qp_status, supervisor_state
        auto bad = t;
        bad[off] = 0xFF;
        TelemetryMsg m;
        EXPECT_FALSE(decodePayload(bad.data(), bad.size(), m)) << off;
    }
    auto ms = payloadOf(ModeSetMsg{1, ControlMode::LqrOnly});
    ms[2] = kControlModeCount;
    ModeSetMsg mm;
    EXPECT_FALSE(decodePayload(ms.data(), ms.size(), mm));
    auto pv = payloadOf(randomParamValue(rng));
    pv[8] = kParamStatusCount;
    ParamValueMsg v;
    EXPECT_FALSE(decodePayload(pv.data(), pv.size(), v));
    auto ack = payloadOf(randomCommandAck(rng));
    ack[2] = 0x7F; // not a message id
    CommandAckMsg a;
    EXPECT_FALSE(decodePayload(ack.data(), ack.size(), a));
}

TEST(Messages, CountFieldsMustMatchTheLength) {
    ParamBatchMsg b;
    b.count = 3;
    auto bytes = payloadOf(b);
    ASSERT_EQ(bytes.size(), 4u + 3u * 6u);
    ParamBatchMsg out;
    bytes[2] = 4; // claims 4 entries, carries 3
    EXPECT_FALSE(decodePayload(bytes.data(), bytes.size(), out));
    bytes[2] = 0;
    EXPECT_FALSE(decodePayload(bytes.data(), bytes.size(), out));
    b.count = 0;
    EXPECT_TRUE(payloadOf(b).empty()) << "an empty batch is not encodable";
    b.count = kMaxBatchEntries + 1;
    EXPECT_TRUE(payloadOf(b).empty());

    ReferenceProgramMsg r;
    r.pulseCount = 2;
    auto rb = payloadOf(r);
    ASSERT_EQ(rb.size(), 24u + 2u * 12u);
    rb[2] = 1;
    ReferenceProgramMsg ro;
    EXPECT_FALSE(decodePayload(rb.data(), rb.size(), ro));
    r.pulseCount = kMaxPulses + 1;
    EXPECT_TRUE(payloadOf(r).empty());
}

TEST(Messages, NonFiniteValuesTravelBitExactly) {
    // The wire carries NaN/Inf unchanged so that the receiver can refuse them explicitly.
    ParamSetMsg m{10, 3, std::numeric_limits<float>::quiet_NaN()};
    const auto bytes = payloadOf(m);
    ParamSetMsg back;
    ASSERT_TRUE(decodePayload(bytes.data(), bytes.size(), back));
    EXPECT_EQ(floatToBits(back.value), floatToBits(m.value));
}

TEST(Messages, EncodersRefuseSmallBuffers) {
    Rng rng(6);
    const TelemetryMsg t = randomTelemetry(rng);
    std::uint8_t buf[kMaxPayload];
    for (std::size_t cap = 0; cap < 68; ++cap) {
        EXPECT_EQ(encodePayload(t, buf, cap), 0u);
    }
    EXPECT_EQ(encodePayload(t, buf, 68), 68u);
    std::uint8_t wire[kMaxWireFrame];
    EXPECT_EQ(encodeMessage(t, 0, wire, 10), 0u);
}

TEST(Messages, NameAndTextHelpers) {
    IdentityMsg id;
    id.setName("rwp-fw-sil-with-a-long-name");
    EXPECT_EQ(std::string(id.name.data(), id.name.size()), "rwp-fw-sil-with-");
    id.setName("ab");
    EXPECT_EQ(id.name[1], 'b');
    EXPECT_EQ(id.name[2], '\0');
    LogMsg log;
    log.setText("hello");
    EXPECT_EQ(log.textLength, 5);
    EXPECT_EQ(messageName(MsgId::Telemetry), std::string("TELEMETRY"));
    EXPECT_EQ(messageName(static_cast<MsgId>(0x99)), std::string("?"));
}

TEST(Messages, ReferenceProgramValidation) {
    ReferenceProgramMsg r;
    EXPECT_EQ(validateReferenceProgram(r), CommandResult::Ok) << "empty program = zero reference";
    r.pulseCount = 2;
    r.pulses[0] = {2.0f, 0.2f, 0.14f};
    r.pulses[1] = {4.0f, 0.2f, -0.14f};
    EXPECT_EQ(validateReferenceProgram(r), CommandResult::Ok);
    r.pulses[1].width = 0.0f;
    EXPECT_EQ(validateReferenceProgram(r), CommandResult::InvalidArgument);
    r.pulses[1].width = 0.2f;
    r.pulses[1].amplitude = std::numeric_limits<float>::infinity();
    EXPECT_EQ(validateReferenceProgram(r), CommandResult::InvalidArgument);
    r.pulses[1].amplitude = 0.6f;
    EXPECT_EQ(validateReferenceProgram(r), CommandResult::InvalidArgument);
    r.pulses[1].amplitude = -0.14f;
    r.flags = reference_flag::kPeriodic;
    EXPECT_EQ(validateReferenceProgram(r), CommandResult::InvalidArgument) << "train xor periodic";
    r.pulseCount = 0;
    r.periodicStart = 2.0f;
    r.periodicPeriod = 2.0f;
    r.periodicWidth = 0.2f;
    r.periodicAmplitude = 0.14f;
    EXPECT_EQ(validateReferenceProgram(r), CommandResult::Ok);
    r.periodicWidth = 2.0f;
    EXPECT_EQ(validateReferenceProgram(r), CommandResult::InvalidArgument) << "period > width";
    r.periodicWidth = 0.2f;
    r.flags = 0x80;
    EXPECT_EQ(validateReferenceProgram(r), CommandResult::InvalidArgument) << "reserved flag";
}

TEST(Messages, ReferenceProgramIsExactlyOneOfTheThreeDocumentedForms) {
    // zero: nothing set
    ReferenceProgramMsg zero;
    EXPECT_EQ(validateReferenceProgram(zero), CommandResult::Ok);
    // alternate without periodic, or any periodic field outside the periodic form: refused
    ReferenceProgramMsg altOnly;
    altOnly.flags = reference_flag::kAlternate;
    EXPECT_EQ(validateReferenceProgram(altOnly), CommandResult::InvalidArgument);
    ReferenceProgramMsg train;
    train.pulseCount = 1;
    train.pulses[0] = {1.0f, 0.2f, 0.1f};
    EXPECT_EQ(validateReferenceProgram(train), CommandResult::Ok);
    for (int field = 0; field < 6; ++field) {
        for (const ReferenceProgramMsg* base : {&zero, &train}) {
            ReferenceProgramMsg m = *base;
            switch (field) {
            case 0: m.periodicCount = 3; break;
            case 1: m.periodicStart = 1.0f; break;
            case 2: m.periodicPeriod = 2.0f; break;
            case 3: m.periodicWidth = 0.5f; break;
            case 4: m.periodicAmplitude = 0.1f; break;
            default: m.flags = reference_flag::kAlternate; break;
            }
            EXPECT_EQ(validateReferenceProgram(m), CommandResult::InvalidArgument)
                << "field " << field << " of the periodic form in a " << (base == &zero ? "zero" : "train")
                << " program";
        }
    }
    // periodic with pulses: refused
    ReferenceProgramMsg both = train;
    both.flags = reference_flag::kPeriodic;
    both.periodicPeriod = 2.0f;
    both.periodicWidth = 0.5f;
    EXPECT_EQ(validateReferenceProgram(both), CommandResult::InvalidArgument);
}

TEST(Messages, ReferenceAmplitudeLimitHoldsForTheSumOfOverlappingPulses) {
    ReferenceProgramMsg m;
    m.pulseCount = 2;
    m.pulses[0] = {1.0f, 0.5f, 0.3f};
    m.pulses[1] = {1.2f, 0.5f, 0.3f}; // overlaps [1.2, 1.5): alpha_ref = 0.6 there
    EXPECT_EQ(validateReferenceProgram(m), CommandResult::InvalidArgument);
    m.pulses[1].start = 1.5f; // back to back: never more than 0.3 at once
    EXPECT_EQ(validateReferenceProgram(m), CommandResult::Ok);
    EXPECT_FLOAT_EQ(evaluateReference(m, 1.49f), 0.3f);
    EXPECT_FLOAT_EQ(evaluateReference(m, 1.5f), 0.3f);
    m.pulses[1] = {1.2f, 0.5f, -0.3f}; // overlapping, opposite signs: 0 there, fine
    EXPECT_EQ(validateReferenceProgram(m), CommandResult::Ok);
    // the sum limit holds at every pulse start, with three pulses piling up
    m.pulseCount = 3;
    m.pulses[0] = {1.0f, 1.0f, 0.2f};
    m.pulses[1] = {1.1f, 1.0f, 0.2f};
    m.pulses[2] = {1.2f, 0.1f, 0.2f};
    EXPECT_EQ(validateReferenceProgram(m), CommandResult::InvalidArgument);
    m.pulses[2].amplitude = 0.1f;
    EXPECT_EQ(validateReferenceProgram(m), CommandResult::Ok);
    EXPECT_FLOAT_EQ(evaluateReference(m, 1.25f), 0.5f);
}

TEST(Messages, ReferenceProgramMapsOntoControlReference) {
    ReferenceProgramMsg train;
    train.pulseCount = 2;
    train.pulses[0] = {2.0f, 0.2f, 0.14f};
    train.pulses[1] = {4.0f, 0.2f, -0.14f};
    EXPECT_EQ(evaluateReference(train, 1.9f), 0.0f);
    EXPECT_FLOAT_EQ(evaluateReference(train, 2.1f), 0.14f);
    EXPECT_EQ(evaluateReference(train, 2.25f), 0.0f);
    EXPECT_FLOAT_EQ(evaluateReference(train, 4.1f), -0.14f);

    ReferenceProgramMsg periodic;
    periodic.flags = reference_flag::kPeriodic | reference_flag::kAlternate;
    periodic.periodicStart = 1.0f;
    periodic.periodicPeriod = 2.0f;
    periodic.periodicWidth = 0.5f;
    periodic.periodicAmplitude = 0.1f;
    periodic.periodicCount = 2;
    EXPECT_EQ(evaluateReference(periodic, 0.5f), 0.0f);
    EXPECT_FLOAT_EQ(evaluateReference(periodic, 1.25f), 0.1f);
    EXPECT_EQ(evaluateReference(periodic, 2.0f), 0.0f);
    EXPECT_FLOAT_EQ(evaluateReference(periodic, 3.25f), -0.1f) << "alternating sign";
    EXPECT_EQ(evaluateReference(periodic, 5.25f), 0.0f) << "only periodic_count pulses";

    ReferenceProgramMsg invalid = train;
    invalid.pulses[0].width = -1.0f;
    EXPECT_EQ(evaluateReference(invalid, 2.1f), 0.0f) << "an invalid program means no reference";
}
