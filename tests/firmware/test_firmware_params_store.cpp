/// Parameter persistence (issue 9) over the FakeHal's store: SAVE_PARAMS, a reboot (a new
/// FirmwareApp on the same FakeHal) restores the values; a corrupted, foreign or invalid record
/// boots on the defaults with the matching PARAM_HASH.boot_params; refusals while Armed;
/// RESTORE_DEFAULTS puts the defaults in force and erases the record.

#include "firmware/app/firmware_app.hpp"
#include "firmware/app/param_store.hpp"
#include "firmware/hal/fake_hal.hpp"

#include "core/control/kalman_defaults.hpp"
#include "core/protocol/crc32.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>
#include <memory>
#include <optional>

namespace {

using namespace rwp::fw;
namespace proto = rwp::protocol;

class Store : public ::testing::Test {
protected:
    void SetUp() override { boot(); }

    void boot() {
        m_app.reset();
        m_app = std::make_unique<FirmwareApp>(m_hal, FirmwareConfig{});
        m_app->begin();
        m_hal.discardTx();
    }
    void step(int n = 1) {
        for (int i = 0; i < n; ++i) {
            m_now += m_app->tickPeriodUs();
            m_hal.nowUs = m_now;
            if (m_now - m_lastHb >= 20000U) {
                m_lastHb = m_now;
                proto::HeartbeatMsg hb;
                hb.timeUs = m_now;
                ASSERT_TRUE(m_hal.injectMessage(hb));
            }
            m_app->poll();
            m_app->tick();
            m_app->poll();
            m_hal.drainTx([&](const proto::FrameView& f) {
                if (f.id == proto::MsgId::CommandAck) {
                    proto::CommandAckMsg a;
                    ASSERT_TRUE(proto::decodePayload(f.payload, f.length, a));
                    m_acks.push_back(a);
                } else if (f.id == proto::MsgId::ParamHash) {
                    proto::ParamHashMsg h;
                    ASSERT_TRUE(proto::decodePayload(f.payload, f.length, h));
                    m_hash = h;
                } else if (f.id == proto::MsgId::ParamValue) {
                    proto::ParamValueMsg v;
                    ASSERT_TRUE(proto::decodePayload(f.payload, f.length, v));
                    m_values.push_back(v);
                }
            });
        }
    }
    template <typename Msg> proto::CommandAckMsg command(const Msg& m) {
        EXPECT_TRUE(m_hal.injectMessage(m));
        step(4);
        for (auto it = m_acks.rbegin(); it != m_acks.rend(); ++it) {
            if (it->token == m.token && it->command == Msg::kId) {
                return *it;
            }
        }
        ADD_FAILURE() << "no COMMAND_ACK for token " << m.token;
        return {};
    }
    proto::ParamHashMsg paramHash() {
        m_hash.reset();
        EXPECT_TRUE(m_hal.injectMessage(proto::ParamHashRequestMsg{999}));
        step();
        EXPECT_TRUE(m_hash.has_value());
        return m_hash.value_or(proto::ParamHashMsg{});
    }
    void setParam(proto::ParamId id, float value, std::uint16_t token) {
        proto::ParamSetMsg m;
        m.id = static_cast<std::uint16_t>(id);
        m.token = token;
        m.value = value;
        ASSERT_TRUE(m_hal.injectMessage(m));
        step(3);
        ASSERT_FALSE(m_values.empty());
        ASSERT_EQ(m_values.back().status, proto::ParamStatus::Ok);
    }
    /// Rewrite the stored record's CRC after a deliberate edit (a "valid" but foreign record).
    void resealRecord() {
        const std::uint32_t crc = proto::crc32(m_hal.storage, kParamRecordSize - 4);
        for (int i = 0; i < 4; ++i) {
            m_hal.storage[kParamRecordSize - 4 + static_cast<std::size_t>(i)] =
                static_cast<std::uint8_t>(crc >> (8 * i));
        }
    }
    void saveTunedSet() {
        setParam(proto::ParamId::Gamma, 12.5f, 1);
        setParam(proto::ParamId::AlphaMax, 0.07f, 2);
        setParam(proto::ParamId::Mode, 2.0f, 3);
        ASSERT_EQ(command(proto::SaveParamsMsg{4}).result, proto::CommandResult::Ok);
    }
    /// Offset of parameter `id`'s value in the record.
    static std::size_t valueOffset(proto::ParamId id) {
        for (std::size_t i = 0; i < proto::kParamCount; ++i) {
            if (proto::kParamTable[i].id == id) {
                return 12 + 6 * i + 2;
            }
        }
        return 0;
    }

    FakeHal m_hal;
    std::unique_ptr<FirmwareApp> m_app;
    std::uint32_t m_now = 0;
    std::uint32_t m_lastHb = 0;
    std::vector<proto::CommandAckMsg> m_acks;
    std::vector<proto::ParamValueMsg> m_values;
    std::optional<proto::ParamHashMsg> m_hash;
};

TEST_F(Store, FreshBoardBootsOnDefaultsWithNoRecord) {
    EXPECT_EQ(m_app->bootParams(), proto::BootParams::NoRecord);
    EXPECT_EQ(paramHash().bootParams, proto::BootParams::NoRecord);
    EXPECT_EQ(m_app->params().hash(), proto::ParamSet{}.hash());
}

TEST_F(Store, SavedValuesAreInForceAfterAReboot) {
    saveTunedSet();
    const std::uint32_t tuned = m_app->params().hash();
    ASSERT_NE(tuned, proto::ParamSet{}.hash());
    boot();
    EXPECT_EQ(m_app->bootParams(), proto::BootParams::Loaded);
    EXPECT_EQ(m_app->params().hash(), tuned);
    EXPECT_FLOAT_EQ(m_app->runtimeConfig().filter.gamma, 12.5f);
    EXPECT_EQ(m_app->runtimeConfig().mode, proto::ControlMode::LqrDiscreteCbf);
    EXPECT_EQ(m_app->tickPeriodUs(), 20000U);
    const auto h = paramHash();
    EXPECT_EQ(h.bootParams, proto::BootParams::Loaded);
    EXPECT_EQ(h.paramHash, tuned);
}

TEST_F(Store, OneFlippedByteBootsOnDefaultsWithBadCrc) {
    saveTunedSet();
    m_hal.storage[valueOffset(proto::ParamId::Gamma)] ^= 0x01;
    boot();
    EXPECT_EQ(m_app->bootParams(), proto::BootParams::BadCrc);
    EXPECT_EQ(m_app->params().hash(), proto::ParamSet{}.hash());
    EXPECT_EQ(paramHash().bootParams, proto::BootParams::BadCrc);
}

TEST_F(Store, ARecordOfAnotherParameterTableBootsOnDefaultsWithSchemaMismatch) {
    saveTunedSet();
    m_hal.storage[8] ^= 0x5A; // parameter-schema hash
    resealRecord();
    boot();
    EXPECT_EQ(m_app->bootParams(), proto::BootParams::SchemaMismatch);
    EXPECT_EQ(m_app->params().hash(), proto::ParamSet{}.hash());
}

TEST_F(Store, AnOutOfRangeValueBootsOnDefaultsWithInvalidValue) {
    saveTunedSet();
    const float bad = 9.0f; // alpha_max max is 0.5 rad
    std::uint32_t bits = 0;
    static_assert(sizeof bits == sizeof bad);
    std::memcpy(&bits, &bad, sizeof bits);
    const std::size_t at = valueOffset(proto::ParamId::AlphaMax);
    for (int i = 0; i < 4; ++i) {
        m_hal.storage[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(bits >> (8 * i));
    }
    resealRecord();
    boot();
    EXPECT_EQ(m_app->bootParams(), proto::BootParams::InvalidValue);
    EXPECT_EQ(m_app->params().hash(), proto::ParamSet{}.hash());
    EXPECT_FLOAT_EQ(m_app->runtimeConfig().filter.alphaMax, 0.087f);
}

TEST_F(Store, AFailingStoreBootsOnDefaultsWithStorageError) {
    saveTunedSet();
    m_hal.storageFails = true;
    boot();
    EXPECT_EQ(m_app->bootParams(), proto::BootParams::StorageError);
    EXPECT_EQ(m_app->params().hash(), proto::ParamSet{}.hash());
    EXPECT_EQ(command(proto::SaveParamsMsg{20}).result, proto::CommandResult::Unsupported);
}

TEST_F(Store, NoStoreMeansDefaultsAndSaveUnsupported) {
    m_hal.storageBytes = 0;
    boot();
    EXPECT_EQ(m_app->bootParams(), proto::BootParams::NoStorage);
    EXPECT_EQ(command(proto::SaveParamsMsg{21}).result, proto::CommandResult::Unsupported);
    EXPECT_EQ(m_hal.storageWrites, 0U);
}

TEST_F(Store, SaveAndRestoreAreRefusedWhileArmed) {
    step(600);
    ASSERT_EQ(command(proto::ArmMsg{30}).result, proto::CommandResult::Ok);
    EXPECT_EQ(command(proto::SaveParamsMsg{31}).result, proto::CommandResult::NotAllowedInState);
    EXPECT_EQ(command(proto::RestoreDefaultsMsg{32}).result, proto::CommandResult::NotAllowedInState);
    EXPECT_EQ(m_hal.storageWrites, 0U) << "nothing written while armed";
    EXPECT_EQ(m_app->supervisorState(), proto::SupervisorState::Armed);
}

TEST_F(Store, RestoreDefaultsAppliesThemAtOneTickAndErasesTheRecord) {
    saveTunedSet();
    const auto ack = command(proto::RestoreDefaultsMsg{40});
    ASSERT_EQ(ack.result, proto::CommandResult::Ok);
    EXPECT_EQ(m_app->params().hash(), proto::ParamSet{}.hash());
    EXPECT_EQ(m_app->runtimeConfig().mode, proto::ControlMode::LqrOnly);
    EXPECT_EQ(m_app->tickPeriodUs(), 1000U);
    boot();
    EXPECT_EQ(m_app->bootParams(), proto::BootParams::NoRecord);
    EXPECT_EQ(m_app->params().hash(), proto::ParamSet{}.hash());
}

TEST(ParamRecord, RoundTripAndSize) {
    proto::ParamSet p;
    ASSERT_EQ(p.set(proto::ParamId::Gamma, 3.0f), proto::ParamStatus::Ok);
    std::uint8_t rec[kParamRecordSize];
    encodeParamRecord(p, rec);
    proto::ParamSet q;
    EXPECT_EQ(decodeParamRecord(rec, q), proto::BootParams::Loaded);
    EXPECT_EQ(q.hash(), p.hash());
    EXPECT_EQ(kParamRecordSize, 12U + 6U * proto::kParamCount + 4U);
    rec[0] = 0xFF;
    EXPECT_EQ(decodeParamRecord(rec, q), proto::BootParams::NoRecord);
}

} // namespace

// ---- issue 11: estimator, robust barrier and the host's Kalman gain set ---------------------

namespace {
namespace kd = rwp::control::kalman_defaults;

/// The value of a PARAM_SET answer (status and the value in force).
proto::ParamValueMsg lastValue(const std::vector<proto::ParamValueMsg>& v) {
    return v.empty() ? proto::ParamValueMsg{} : v.back();
}
} // namespace

TEST_F(Store, EstimatorDefaultsToKalmanWithTheBuiltInGainsOfThePeriodInForce) {
    const rwp::runtime::RuntimeConfig& c = m_app->runtimeConfig();
    EXPECT_EQ(c.estimator, rwp::control::Estimator::Kalman);
    EXPECT_EQ(c.kalmanSource, 1U) << "built-in gains";
    EXPECT_FLOAT_EQ(c.kalman.period, 0.001f);
    EXPECT_FLOAT_EQ(c.kalman.L(0, 0), static_cast<float>(kd::kL1ms[0]));
    EXPECT_TRUE(c.filter.robust);
    EXPECT_GT(c.filter.estCov(0, 0), 0.0f) << "the 1 ms error model";
    setParam(proto::ParamId::Mode, 2.0f, 1); // discrete mode: Ts = 20 ms, the 20 ms gains
    EXPECT_FLOAT_EQ(m_app->runtimeConfig().kalman.period, 0.02f);
    EXPECT_FLOAT_EQ(m_app->runtimeConfig().kalman.L(2, 0), static_cast<float>(kd::kL20ms[4]));
    EXPECT_FLOAT_EQ(m_app->runtimeConfig().filter.estCov(1, 1),
                    static_cast<float>(kd::kErrorCov20ms[4]));
    // backward Euler: no robust margin (it is the Kalman filter's error model)
    setParam(proto::ParamId::Estimator, 0.0f, 2);
    EXPECT_EQ(m_app->runtimeConfig().estimator, rwp::control::Estimator::BackwardEuler);
    EXPECT_FALSE(m_app->runtimeConfig().filter.robust);
    setParam(proto::ParamId::RobustCbf, 0.0f, 3);
    setParam(proto::ParamId::Estimator, 1.0f, 4);
    EXPECT_FALSE(m_app->runtimeConfig().filter.robust) << "robust_cbf = 0";
}

TEST_F(Store, EstimatorParametersAreValidatedLikeEveryOther) {
    const auto refused = [&](proto::ParamId id, float v, proto::ParamStatus want) {
        proto::ParamSetMsg m;
        m.id = static_cast<std::uint16_t>(id);
        m.token = 50;
        m.value = v;
        ASSERT_TRUE(m_hal.injectMessage(m));
        step(3);
        const proto::ParamValueMsg r = lastValue(m_values);
        EXPECT_EQ(r.status, want) << proto::findParam(id)->name << " = " << v;
        EXPECT_EQ(r.value, proto::ParamSet{}.get(id)) << "the old value stays in force";
    };
    refused(proto::ParamId::Estimator, 2.0f, proto::ParamStatus::OutOfRange);
    refused(proto::ParamId::Estimator, 0.5f, proto::ParamStatus::NotIntegral);
    refused(proto::ParamId::RobustCbf, std::nanf(""), proto::ParamStatus::NonFinite);
    refused(proto::ParamId::RobustK, -1.0f, proto::ParamStatus::OutOfRange);
    refused(proto::ParamId::KfL11, std::numeric_limits<float>::infinity(),
            proto::ParamStatus::NonFinite);
    refused(proto::ParamId::KfCov11, -1.0f, proto::ParamStatus::OutOfRange);
    // a period without a gain set, with the Kalman estimator: refused (no gains designed for it)
    refused(proto::ParamId::ControlPeriod, 0.002f, proto::ParamStatus::NoEstimatorGains);
    EXPECT_EQ(m_app->tickPeriodUs(), 1000U);
    // with backward Euler any period is fine
    setParam(proto::ParamId::Estimator, 0.0f, 51);
    setParam(proto::ParamId::ControlPeriod, 0.002f, 52);
    EXPECT_EQ(m_app->tickPeriodUs(), 2000U);
}

TEST_F(Store, HostGainSetIsUsedAtItsPeriodWithTheFirmwaresOwnZohAndIsPersisted) {
    // The host's set for 1 ms, with the default L and error model: the firmware's own ZOH of
    // the plant must give the designed Phi and Gamma.
    proto::ParamBatchMsg b;
    b.token = 60;
    const proto::ParamId ls[8] = {proto::ParamId::KfL11, proto::ParamId::KfL12,
                                  proto::ParamId::KfL21, proto::ParamId::KfL22,
                                  proto::ParamId::KfL31, proto::ParamId::KfL32,
                                  proto::ParamId::KfL41, proto::ParamId::KfL42};
    std::uint8_t n = 0;
    b.entries[n++] = {static_cast<std::uint16_t>(proto::ParamId::KfPeriod), 0.001f};
    for (int i = 0; i < 8; ++i) {
        // 0.9 L: a set distinguishable from the built-in one
        b.entries[n++] = {static_cast<std::uint16_t>(ls[i]), static_cast<float>(0.9 * kd::kL1ms[i])};
    }
    const int covIdx[6] = {0, 1, 2, 4, 5, 8};
    const proto::ParamId covs[6] = {proto::ParamId::KfCov11, proto::ParamId::KfCov12,
                                    proto::ParamId::KfCov13, proto::ParamId::KfCov22,
                                    proto::ParamId::KfCov23, proto::ParamId::KfCov33};
    for (int i = 0; i < 6; ++i) {
        b.entries[n++] = {static_cast<std::uint16_t>(covs[i]),
                          static_cast<float>(kd::kErrorCov1ms[covIdx[i]])};
    }
    b.entries[n++] = {static_cast<std::uint16_t>(proto::ParamId::KfBias1),
                      static_cast<float>(kd::kErrorBias1ms[0])};
    b.count = n;
    ASSERT_TRUE(m_hal.injectMessage(b));
    step(4);
    const rwp::runtime::RuntimeConfig& c = m_app->runtimeConfig();
    ASSERT_EQ(c.kalmanSource, 2U) << "the host's set is in force";
    for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(c.kalman.Gamma(i), kd::kGamma1ms[i], 1e-6 * std::fabs(kd::kGamma1ms[i]) + 1e-9);
        for (int j = 0; j < 4; ++j) {
            EXPECT_NEAR(c.kalman.Phi(i, j), kd::kPhi1ms[4 * i + j], 2e-7) << i << "," << j;
        }
        for (int j = 0; j < 2; ++j) {
            EXPECT_FLOAT_EQ(c.kalman.L(i, j), static_cast<float>(0.9 * kd::kL1ms[2 * i + j]));
        }
    }
    EXPECT_FLOAT_EQ(c.filter.estCov(2, 1), static_cast<float>(kd::kErrorCov1ms[5])) << "symmetric";
    EXPECT_FLOAT_EQ(c.filter.estBias(0), static_cast<float>(kd::kErrorBias1ms[0]));
    // The discrete mode runs at 20 ms: the built-in 20 ms gains, not the 1 ms set.
    setParam(proto::ParamId::Mode, 2.0f, 61);
    EXPECT_EQ(m_app->runtimeConfig().kalmanSource, 1U);
    EXPECT_FLOAT_EQ(m_app->runtimeConfig().kalman.period, 0.02f);
    setParam(proto::ParamId::Mode, 0.0f, 62);
    EXPECT_EQ(m_app->runtimeConfig().kalmanSource, 2U);
    // Persisted: after SAVE_PARAMS and a reboot the same set is in force.
    ASSERT_EQ(command(proto::SaveParamsMsg{63}).result, proto::CommandResult::Ok);
    boot();
    EXPECT_EQ(m_app->bootParams(), proto::BootParams::Loaded);
    EXPECT_EQ(m_app->runtimeConfig().kalmanSource, 2U);
    EXPECT_FLOAT_EQ(m_app->runtimeConfig().kalman.L(3, 1), static_cast<float>(0.9 * kd::kL1ms[7]));
}

namespace {

// docs/protocol.md, section 6: RESTORE_DEFAULTS on a target without a store answers ok and puts
// the defaults in force (nothing to erase); boot_params keeps describing this boot.
TEST_F(Store, RestoreDefaultsWithoutAStoreAppliesTheDefaultsAndSaysOk) {
    m_hal.storageBytes = 0;
    boot();
    setParam(proto::ParamId::Gamma, 12.0f, 30);
    ASSERT_NE(m_app->params().hash(), proto::ParamSet{}.hash());
    const std::uint16_t epoch = paramHash().paramEpoch;
    EXPECT_EQ(command(proto::RestoreDefaultsMsg{31}).result, proto::CommandResult::Ok);
    EXPECT_EQ(m_app->params().hash(), proto::ParamSet{}.hash());
    const proto::ParamHashMsg h = paramHash();
    EXPECT_NE(h.paramEpoch, epoch) << "a new epoch, like a batch";
    EXPECT_EQ(h.bootParams, proto::BootParams::NoStorage);
    EXPECT_EQ(m_hal.storageWrites, 0U);
}

TEST_F(Store, BootParamsDescribeThisBootUntilTheNext) {
    saveTunedSet();
    boot();
    ASSERT_EQ(paramHash().bootParams, proto::BootParams::Loaded);
    EXPECT_EQ(command(proto::RestoreDefaultsMsg{40}).result, proto::CommandResult::Ok);
    EXPECT_EQ(paramHash().bootParams, proto::BootParams::Loaded) << "still what this boot loaded";
    boot();
    EXPECT_EQ(paramHash().bootParams, proto::BootParams::NoRecord) << "the next boot: erased";
    EXPECT_EQ(command(proto::SaveParamsMsg{41}).result, proto::CommandResult::Ok);
    EXPECT_EQ(paramHash().bootParams, proto::BootParams::NoRecord) << "a save changes the next boot";
}

TEST_F(Store, RecordSizeIsSixteenPlusSixBytesPerParameter) {
    saveTunedSet();
    // the record ends exactly where the documented size says: the bytes after it are untouched
    EXPECT_EQ(kParamRecordSize, 16U + 6U * proto::kParamCount);
    for (std::size_t i = kParamRecordSize; i < FakeHal::kStorageCapacity; ++i) {
        ASSERT_EQ(m_hal.storage[i], 0xFF) << "byte " << i << " past the record was written";
    }
    // ... and its last 4 bytes are the CRC-32 of everything before them
    std::uint32_t stored = 0;
    for (int i = 0; i < 4; ++i) {
        stored |= std::uint32_t{m_hal.storage[kParamRecordSize - 4 + static_cast<std::size_t>(i)]}
                  << (8 * i);
    }
    EXPECT_EQ(stored, proto::crc32(m_hal.storage, kParamRecordSize - 4));
}

} // namespace
