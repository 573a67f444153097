// Parameter table: paper defaults, lookup, validation, ParamSet and its hash.
#include "core/model/paper.hpp"
#include "core/protocol/protocol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <string>

using namespace rwp::protocol;
namespace paper = rwp::model::paper;

TEST(Params, DefaultsAreThePapersNumbers) {
    const ParamSet p;
    EXPECT_FLOAT_EQ(p.get(ParamId::K1), static_cast<float>(paper::kK[0]));
    EXPECT_FLOAT_EQ(p.get(ParamId::K2), static_cast<float>(paper::kK[1]));
    EXPECT_FLOAT_EQ(p.get(ParamId::K3), static_cast<float>(paper::kK[2]));
    EXPECT_FLOAT_EQ(p.get(ParamId::KRef), static_cast<float>(paper::kK1));
    EXPECT_FLOAT_EQ(p.get(ParamId::Kd1), static_cast<float>(paper::kKd[0]));
    EXPECT_FLOAT_EQ(p.get(ParamId::Kd2), static_cast<float>(paper::kKd[1]));
    EXPECT_FLOAT_EQ(p.get(ParamId::Kd3), static_cast<float>(paper::kKd[2]));
    EXPECT_FLOAT_EQ(p.get(ParamId::KdRef), static_cast<float>(paper::kKd1));
    EXPECT_FLOAT_EQ(p.get(ParamId::Gamma), static_cast<float>(paper::kGamma));
    EXPECT_FLOAT_EQ(p.get(ParamId::C1), static_cast<float>(paper::kC1));
    EXPECT_FLOAT_EQ(p.get(ParamId::C2), static_cast<float>(paper::kC2));
    EXPECT_FLOAT_EQ(p.get(ParamId::AlphaMax), static_cast<float>(paper::kAlphaMax));
    EXPECT_FLOAT_EQ(p.get(ParamId::GammaD), static_cast<float>(paper::kGammaD));
    EXPECT_FLOAT_EQ(p.get(ParamId::Ts), static_cast<float>(paper::kTs));
    EXPECT_FLOAT_EQ(p.get(ParamId::FallenAlpha), 0.5f);
    EXPECT_FLOAT_EQ(p.get(ParamId::ControlPeriod), 0.001f);
    EXPECT_FLOAT_EQ(p.get(ParamId::DeadZoneComp), 0.0f);
    EXPECT_EQ(p.get(ParamId::Mode), 0.0f);
}

TEST(Params, TableRowsAreWellFormed) {
    std::set<std::uint16_t> ids;
    std::set<std::string> names;
    for (const ParamInfo& p : kParamTable) {
        EXPECT_TRUE(ids.insert(static_cast<std::uint16_t>(p.id)).second) << p.name;
        EXPECT_TRUE(names.insert(p.name).second) << p.name;
        EXPECT_LT(p.minValue, p.maxValue) << p.name;
        EXPECT_EQ(validateValue(p, p.defaultValue), ParamStatus::Ok) << p.name;
        EXPECT_EQ(validateValue(p, p.minValue), ParamStatus::Ok) << p.name;
        EXPECT_EQ(validateValue(p, p.maxValue), ParamStatus::Ok) << p.name;
        EXPECT_NE(std::string(p.unit), "") << p.name;
        EXPECT_LT(static_cast<std::size_t>(p.group),
                  sizeof(kParamGroupNames) / sizeof(kParamGroupNames[0]));
        EXPECT_EQ(findParam(p.id), &p);
        EXPECT_EQ(findParamByName(p.name), &p);
    }
    EXPECT_EQ(kParamCount, 50u);
}

TEST(Params, EveryTunableOfTheIssueIsPresent) {
    for (const char* name :
         {"gamma", "c1", "c2", "alpha_max", "gamma_d", "K1", "K2", "K3", "k1", "Kd1", "Kd2", "Kd3",
          "kd1", "u_max", "control_period", "Ts", "telemetry_decimation", "fallen_alpha",
          "wheel_overspeed", "cbf_start_delay", "qp_max_iterations", "qp_tolerance",
          "deadzone_comp", "mode", "link_timeout", "estimator", "robust_cbf", "robust_k",
          "kf_period", "kf_L11", "kf_L42", "kf_cov11", "kf_cov33", "kf_bias1", "kf_bias3",
          "kf_step_noise_var", "cbf_form", "cbf_p1", "model_error"}) {
        EXPECT_NE(findParamByName(name), nullptr) << name;
    }
    EXPECT_EQ(findParamByName("GAMMA"), nullptr) << "names are case-sensitive";
    EXPECT_EQ(findParamByName(""), nullptr);
    EXPECT_EQ(findParamByName(nullptr), nullptr);
    EXPECT_EQ(findParam(std::uint16_t{999}), nullptr);
    EXPECT_EQ(paramIndex(999), -1);
}

TEST(Params, ValidationStatuses) {
    const ParamInfo& gamma = *findParam(ParamId::Gamma);
    EXPECT_EQ(validateValue(gamma, std::numeric_limits<float>::quiet_NaN()), ParamStatus::NonFinite);
    EXPECT_EQ(validateValue(gamma, std::numeric_limits<float>::infinity()), ParamStatus::NonFinite);
    EXPECT_EQ(validateValue(gamma, -std::numeric_limits<float>::infinity()), ParamStatus::NonFinite);
    EXPECT_EQ(validateValue(gamma, 0.0f), ParamStatus::OutOfRange);
    EXPECT_EQ(validateValue(gamma, std::nextafter(gamma.maxValue, 1e9f)), ParamStatus::OutOfRange);
    EXPECT_EQ(validateValue(gamma, 1.0f), ParamStatus::Ok);

    const ParamInfo& dec = *findParam(ParamId::TelemetryDecimation);
    EXPECT_EQ(validateValue(dec, 10.0f), ParamStatus::Ok);
    EXPECT_EQ(validateValue(dec, 10.5f), ParamStatus::NotIntegral);
    EXPECT_EQ(validateValue(dec, 0.0f), ParamStatus::OutOfRange);

    const auto ts = static_cast<std::uint16_t>(ParamId::Ts);
    EXPECT_EQ(validateParamWrite(ts, 0.01f, SupervisorState::Disarmed), ParamStatus::Ok);
    EXPECT_EQ(validateParamWrite(ts, 0.01f, SupervisorState::FaultLatched), ParamStatus::Ok);
    EXPECT_EQ(validateParamWrite(ts, 0.01f, SupervisorState::Armed),
              ParamStatus::NotAllowedInState);
    EXPECT_EQ(validateParamWrite(ts, 5.0f, SupervisorState::Armed), ParamStatus::OutOfRange)
        << "value errors are reported before state errors";
    const auto mode = static_cast<std::uint16_t>(ParamId::Mode);
    EXPECT_EQ(validateParamWrite(mode, 2.0f, SupervisorState::Armed), ParamStatus::Ok)
        << "a mode switch is allowed while armed";
    EXPECT_EQ(validateParamWrite(4242, 1.0f, SupervisorState::Disarmed), ParamStatus::UnknownId);
    EXPECT_EQ(std::string(paramStatusName(ParamStatus::NotAllowedInState)), "not_allowed_in_state");
}

TEST(Params, EstimatorAndRobustBarrierRowsDefaultToTheRealisticRigChoice) {
    const ParamSet p;
    EXPECT_EQ(p.get(ParamId::Estimator), 1.0f) << "Kalman by default (issue 11)";
    EXPECT_EQ(p.get(ParamId::RobustCbf), 1.0f);
    EXPECT_EQ(p.get(ParamId::KfPeriod), 0.0f) << "no host gain set: built-in gains";
    const ParamInfo& est = *findParam(ParamId::Estimator);
    EXPECT_EQ(validateValue(est, 2.0f), ParamStatus::OutOfRange);
    EXPECT_EQ(validateValue(est, 0.5f), ParamStatus::NotIntegral);
    EXPECT_EQ(validateValue(*findParam(ParamId::RobustCbf), -1.0f), ParamStatus::OutOfRange);
    EXPECT_EQ(validateValue(*findParam(ParamId::RobustK), -0.1f), ParamStatus::OutOfRange);
    EXPECT_EQ(validateValue(*findParam(ParamId::KfL21), std::numeric_limits<float>::quiet_NaN()),
              ParamStatus::NonFinite);
    EXPECT_EQ(validateValue(*findParam(ParamId::KfCov22), -1e-6f), ParamStatus::OutOfRange)
        << "a variance is not negative";
    EXPECT_EQ(validateValue(*findParam(ParamId::KfCov23), -1e-3f), ParamStatus::Ok)
        << "a covariance may be";
    // gains and the estimator are period-dependent: not changed while armed; robust_cbf may be
    for (ParamId id : {ParamId::Estimator, ParamId::KfPeriod, ParamId::KfL11, ParamId::KfCov11}) {
        EXPECT_EQ(validateParamWrite(static_cast<std::uint16_t>(id), 0.0f, SupervisorState::Armed),
                  ParamStatus::NotAllowedInState);
    }
    EXPECT_EQ(validateParamWrite(static_cast<std::uint16_t>(ParamId::RobustCbf), 0.0f,
                                 SupervisorState::Armed),
              ParamStatus::Ok);
}

TEST(Params, TheExponentialBarrierIsTheDefaultAndThePaperFormOneValueAway) {
    const ParamSet p;
    EXPECT_EQ(p.get(ParamId::CbfForm), 1.0f) << "exponential CBF by default (issue 21)";
    EXPECT_EQ(p.get(ParamId::ModelError), 0.1f) << "covers the +-10 % of the Monte Carlo";
    const ParamInfo& form = *findParam(ParamId::CbfForm);
    EXPECT_EQ(validateValue(form, 0.0f), ParamStatus::Ok) << "the paper's barrier";
    EXPECT_EQ(validateValue(form, 0.5f), ParamStatus::NotIntegral);
    EXPECT_EQ(validateValue(form, 2.0f), ParamStatus::OutOfRange);
    EXPECT_EQ(validateValue(*findParam(ParamId::CbfP1), 0.0f), ParamStatus::OutOfRange);
    EXPECT_EQ(validateValue(*findParam(ParamId::ModelError), -0.01f), ParamStatus::OutOfRange);
    for (ParamId id : {ParamId::CbfForm, ParamId::CbfP1, ParamId::ModelError}) {
        EXPECT_EQ(validateParamWrite(static_cast<std::uint16_t>(id), findParam(id)->defaultValue,
                                     SupervisorState::Armed),
                  ParamStatus::Ok)
            << "barrier settings may change while armed, like gamma";
    }
}

TEST(Params, SetKeepsOldValueOnRefusal) {
    ParamSet p;
    const float old = p.get(ParamId::AlphaMax);
    EXPECT_EQ(p.set(ParamId::AlphaMax, std::numeric_limits<float>::quiet_NaN()),
              ParamStatus::NonFinite);
    EXPECT_EQ(p.set(ParamId::AlphaMax, 3.0f), ParamStatus::OutOfRange);
    EXPECT_EQ(p.set(std::uint16_t{999}, 1.0f), ParamStatus::UnknownId);
    EXPECT_EQ(p.get(ParamId::AlphaMax), old);
    EXPECT_EQ(p.set(ParamId::AlphaMax, 0.1f), ParamStatus::Ok);
    EXPECT_EQ(p.get(ParamId::AlphaMax), 0.1f);
}

TEST(Params, HashCoversEveryValueAndMatchesTheDocumentedDefinition) {
    const ParamSet defaults;
    // Definition from docs/protocol.md, written out independently.
    std::uint32_t h = 0x811C9DC5u;
    auto byte = [&](std::uint8_t b) { h = (h ^ b) * 0x01000193u; };
    for (std::size_t i = 0; i < kParamCount; ++i) {
        const auto id = static_cast<std::uint16_t>(kParamTable[i].id);
        byte(static_cast<std::uint8_t>(id));
        byte(static_cast<std::uint8_t>(id >> 8));
        std::uint32_t bits;
        const float v = defaults.at(i);
        std::memcpy(&bits, &v, 4);
        for (int k = 0; k < 4; ++k) {
            byte(static_cast<std::uint8_t>(bits >> (8 * k)));
        }
    }
    EXPECT_EQ(defaults.hash(), h);

    std::set<std::uint32_t> hashes{defaults.hash()};
    for (const ParamInfo& info : kParamTable) {
        ParamSet p;
        const float other = info.defaultValue == info.maxValue ? info.minValue : info.maxValue;
        ASSERT_EQ(p.set(info.id, other), ParamStatus::Ok);
        EXPECT_NE(p, defaults);
        EXPECT_TRUE(hashes.insert(p.hash()).second) << "hash must change with " << info.name;
    }
}

TEST(Params, ConstexprFloatBitsMatchesMemcpy) {
    for (const ParamInfo& p : kParamTable) {
        for (float v : {p.defaultValue, p.minValue, p.maxValue}) {
            EXPECT_EQ(constexprFloatBits(v), floatToBits(v)) << p.name << " " << v;
        }
    }
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> d(-1e6f, 1e6f);
    for (int i = 0; i < 10000; ++i) {
        const float v = d(rng) * (i % 2 ? 1e-20f : 1.0f);
        ASSERT_EQ(constexprFloatBits(v), floatToBits(v)) << v;
    }
}
