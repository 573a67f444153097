// scenarioToParams: the one path from a scenario to the firmware's parameter table.
#include "core/protocol/params.hpp"
#include "core/sim/scenario.hpp"
#include "core/sim/scenario_params.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using rwp::protocol::ParamId;
using rwp::protocol::ParamSet;
using rwp::sim::BoardSettings;
using rwp::sim::Scenario;

const std::vector<std::string> kDirs = {std::string(RWP_SOURCE_DIR) + "/resources/scenarios"};

float valueOf(const BoardSettings& b, ParamId id) {
    for (const auto& kv : b.values) {
        if (kv.first == id) {
            return kv.second;
        }
    }
    ADD_FAILURE() << "parameter " << static_cast<int>(id) << " not decided by the scenario";
    return 0.0f;
}

TEST(ScenarioToParams, EveryShippedScenarioMapsToValuesTheTableAccepts) {
    for (const std::string& name : rwp::sim::listScenarios(kDirs)) {
        SCOPED_TRACE(name);
        const Scenario s = rwp::sim::loadScenario(name, kDirs);
        const BoardSettings b = scenarioToParams(s);
        ASSERT_FALSE(b.values.empty());
        for (const auto& [id, v] : b.values) {
            const rwp::protocol::ParamInfo* info = rwp::protocol::findParam(id);
            ASSERT_NE(info, nullptr);
            EXPECT_EQ(rwp::protocol::validateValue(*info, v), rwp::protocol::ParamStatus::Ok) << info->name;
            EXPECT_EQ(b.params.get(id), v) << info->name; // the full set holds the same value
        }
        EXPECT_EQ(static_cast<int>(b.params.get(ParamId::Mode)), static_cast<int>(b.mode));
        EXPECT_EQ(rwp::protocol::validateReferenceProgram(b.reference), rwp::protocol::CommandResult::Ok);
    }
}

TEST(ScenarioToParams, TheDiscreteNominalWithoutTheDiscreteCbfRunsKdAtTheScenarioPeriod) {
    const BoardSettings fig9 = scenarioToParams(rwp::sim::loadScenario("paper-fig9", kDirs));
    EXPECT_EQ(fig9.mode, rwp::protocol::ControlMode::LqrOnly);
    EXPECT_EQ(valueOf(fig9, ParamId::K1), valueOf(fig9, ParamId::Kd1));
    EXPECT_EQ(valueOf(fig9, ParamId::K3), valueOf(fig9, ParamId::Kd3));
    EXPECT_EQ(valueOf(fig9, ParamId::KRef), valueOf(fig9, ParamId::KdRef));
    const Scenario s9 = rwp::sim::loadScenario("paper-fig9", kDirs);
    EXPECT_FLOAT_EQ(valueOf(fig9, ParamId::ControlPeriod), static_cast<float>(s9.controllerPeriodS));

    // the continuous scenarios keep K apart from Kd; the discrete CBF sets Ts, not control_period
    const BoardSettings fig6 = scenarioToParams(rwp::sim::loadScenario("paper-fig6", kDirs));
    EXPECT_NE(valueOf(fig6, ParamId::K1), valueOf(fig6, ParamId::Kd1));
    const BoardSettings fig10 = scenarioToParams(rwp::sim::loadScenario("paper-fig10", kDirs));
    EXPECT_EQ(fig10.mode, rwp::protocol::ControlMode::LqrDiscreteCbf);
    EXPECT_FLOAT_EQ(valueOf(fig10, ParamId::Ts), 0.02f);
    for (const auto& kv : fig10.values) {
        EXPECT_NE(kv.first, ParamId::ControlPeriod);
    }
}

TEST(ScenarioToParams, KeysTheScenarioDoesNotDecideKeepTheFirmwareDefaults) {
    const BoardSettings b = scenarioToParams(rwp::sim::loadScenario("paper-fig6", kDirs));
    const ParamSet defaults;
    for (const ParamId id : {ParamId::FallenAlpha, ParamId::WheelOverspeed, ParamId::LinkTimeout,
                             ParamId::TelemetryDecimation, ParamId::DeadZoneComp}) {
        EXPECT_EQ(b.params.get(id), defaults.get(id));
    }
}

TEST(ScenarioToParams, AKalmanFilterForAnotherPeriodTravelsAsTheHostGainSet) {
    Scenario s = rwp::sim::loadScenario("paper-fig6", kDirs);
    rwp::sim::setOption(s, "sensors.velocity", "kalman");
    const BoardSettings builtIn = scenarioToParams(s);
    EXPECT_EQ(builtIn.params.get(ParamId::KfPeriod), 0.0f); // the board's own 1 ms gains fit
    rwp::sim::setOption(s, "controller_period_s", "0.002");
    const BoardSettings own = scenarioToParams(s);
    EXPECT_FLOAT_EQ(own.params.get(ParamId::KfPeriod), 0.002f);
    EXPECT_NE(own.params.get(ParamId::KfL11), 0.0f);
    EXPECT_GT(own.params.get(ParamId::KfCov11), 0.0f);
}

TEST(ScenarioToParams, AValueTheTableRefusesNamesTheScenarioKey) {
    Scenario s = rwp::sim::loadScenario("paper-fig6", kDirs);
    s.gamma = -1.0; // past validate(): the table's range check must still catch it
    try {
        (void)scenarioToParams(s);
        FAIL() << "accepted gamma = -1";
    } catch (const rwp::sim::ScenarioError& e) {
        EXPECT_NE(std::string(e.what()).find("cbf.gamma"), std::string::npos) << e.what();
    }
}

} // namespace
