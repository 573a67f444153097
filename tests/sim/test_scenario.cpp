#include "core/json/json.hpp"
#include "core/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <string>

using rwp::control::Mode;
using rwp::sim::Scenario;
using rwp::sim::ScenarioError;

namespace {
const std::vector<std::string> kDirs = {std::string(RWP_SOURCE_DIR) + "/resources/scenarios"};

std::string errorOf(const std::string& text) {
    try {
        (void)rwp::sim::parseScenario(text, "s.json");
    } catch (const ScenarioError& e) {
        return e.what();
    } catch (const rwp::json::JsonError& e) {
        return e.what();
    }
    return "no error";
}
} // namespace

TEST(Scenario, PaperScenariosLoadWithTheCommonSettings) {
    const std::vector<std::string> names = rwp::sim::listScenarios(kDirs);
    for (const char* n : {"paper-fig5", "paper-fig6", "paper-fig9", "paper-fig10"}) {
        EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
        const Scenario s = rwp::sim::loadScenario(n, kDirs);
        EXPECT_EQ(s.name, n);
        EXPECT_EQ(s.durationS, 10.0);
        EXPECT_EQ(s.x0(0), 0.069);
        EXPECT_EQ(s.x0(1), 0.0);
        EXPECT_EQ(s.cbfStartS, 0.5);
        EXPECT_EQ(s.alphaMax, 0.087);
        EXPECT_EQ(s.uMax, 1.0);
        ASSERT_EQ(s.pulses.size(), 4U);
        const double starts[] = {2.0, 4.0, 6.0, 8.0};
        for (std::size_t i = 0; i < 4; ++i) {
            EXPECT_EQ(s.pulses[i].startS, starts[i]);
            EXPECT_EQ(s.pulses[i].widthS, 0.2);
            EXPECT_EQ(s.pulses[i].amplitudeRad, i % 2 == 0 ? 0.14 : -0.14);
        }
        EXPECT_EQ(s.sensor, rwp::sim::SensorModel::UniformNoise);
        EXPECT_EQ(s.velocity, rwp::sim::VelocitySource::BackwardEuler);
        EXPECT_EQ(s.deadZone, 0.13);
        EXPECT_EQ(s.gains, rwp::sim::GainSource::Paper);
    }
    EXPECT_EQ(rwp::sim::loadScenario("paper-fig5", kDirs).mode, Mode::LqrOnly);
    EXPECT_EQ(rwp::sim::loadScenario("paper-fig5", kDirs).controllerPeriodS, 0.001);
    const Scenario f6 = rwp::sim::loadScenario("paper-fig6", kDirs);
    EXPECT_EQ(f6.mode, Mode::LqrContinuousCbf);
    EXPECT_EQ(f6.gamma, 55.0);
    EXPECT_EQ(f6.c1, 0.5);
    EXPECT_EQ(f6.c2, 0.001);
    const Scenario f9 = rwp::sim::loadScenario("paper-fig9", kDirs);
    EXPECT_EQ(f9.mode, Mode::LqrOnly);
    EXPECT_EQ(f9.effectiveNominal(), rwp::control::Nominal::Discrete);
    EXPECT_EQ(f9.controllerPeriodS, 0.02);
    const Scenario f10 = rwp::sim::loadScenario("paper-fig10", kDirs);
    EXPECT_EQ(f10.mode, Mode::LqrDiscreteCbf);
    EXPECT_EQ(f10.gammaD, 0.25);
    EXPECT_EQ(f10.controllerPeriodS, 0.02);
}

TEST(Scenario, ErrorsNameTheKeyAndTheLine) {
    EXPECT_EQ(errorOf("{\n \"cbf\": {\n  \"gama\": 3\n }\n}"),
              "s.json:3: key 'cbf.gama': unknown key (see docs/scenarios.md)");
    EXPECT_EQ(errorOf("{\"cbf\": {\"gamma\": \"55\"}}"),
              "s.json:1: key 'cbf.gamma': expected a number, got string");
    EXPECT_EQ(errorOf("{\"mode\": \"lqr+xcbf\"}"),
              "s.json:1: key 'mode': unknown value 'lqr+xcbf' (one of: lqr, lqr+ccbf, lqr+dcbf)");
    EXPECT_EQ(errorOf("{\"cbf\": {\"gamma_d\": 1.5}}"), "s.json:1: key 'cbf.gamma_d': must be in (0, 1]");
    EXPECT_EQ(errorOf("{\"plant\": {\"m_x\": 1}}").rfind("s.json:1: key 'plant.m_x': unknown plant parameter", 0),
              0U);
    EXPECT_EQ(errorOf("{\"plant\": {\"R_m\": -1}}"), "s.json:1: key 'plant.R_m': must be finite and positive");
    EXPECT_EQ(errorOf("{\"reference\": {\"pulses\": [{\"start_s\": 1, \"width_s\": 0.2}]}}"),
              "s.json:1: key 'reference.pulses[0]': needs start_s, width_s and amplitude_rad");
    EXPECT_EQ(errorOf("{\"seed\": -3}"), "s.json:1: key 'seed': expected a non-negative integer, got '-3'");
    EXPECT_EQ(errorOf("[1]"), "s.json:1: a scenario must be a JSON object");
    EXPECT_EQ(errorOf("{\"duration_s\": 10,\n\"x\" 1}"), "s.json:2:5: expected ':' after key \"x\"");
}

TEST(Scenario, SetOptionOverridesAndValidates) {
    Scenario s;
    rwp::sim::setOption(s, "cbf.gamma", "30");
    EXPECT_EQ(s.gamma, 30.0);
    rwp::sim::setOption(s, "plant.m_p", "0.12");
    EXPECT_EQ(s.plant.m_p, 0.12);
    EXPECT_EQ(s.modelPlant.m_p, 0.117); // the controller's model is separate
    rwp::sim::setOption(s, "mode", "lqr+dcbf");
    EXPECT_EQ(s.effectiveNominal(), rwp::control::Nominal::Discrete);
    rwp::sim::setOption(s, "nominal", "continuous");
    EXPECT_EQ(s.effectiveNominal(), rwp::control::Nominal::Continuous);
    rwp::sim::setOption(s, "reference.pulses", "1:0.5:0.1,3:0.25:-0.2");
    ASSERT_EQ(s.pulses.size(), 2U);
    EXPECT_EQ(s.pulses[1].amplitudeRad, -0.2);
    rwp::sim::setOption(s, "ideal", "true");
    EXPECT_EQ(s.deadZone, 0.0);
    EXPECT_EQ(s.sensor, rwp::sim::SensorModel::Exact);
    EXPECT_THROW(rwp::sim::setOption(s, "cbf.gamma", "abc"), ScenarioError);
    EXPECT_THROW(rwp::sim::setOption(s, "cbf.gamma", "nan"), ScenarioError);
    EXPECT_THROW(rwp::sim::setOption(s, "reference.pulses", "1:2"), ScenarioError);
    EXPECT_THROW(rwp::sim::setOption(s, "qp.max_iterations", "0"), ScenarioError);
    rwp::sim::setOption(s, "controller_period_s", "0");
    EXPECT_THROW(rwp::sim::validate(s), ScenarioError);
    try {
        rwp::sim::setOption(s, "sensors.model", "perfect");
        FAIL();
    } catch (const ScenarioError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "key 'sensors.model': unknown value 'perfect' (one of: exact, uniform_noise, quantize)");
    }
}

TEST(Scenario, ResolveReportsWhereItLooked) {
    try {
        (void)rwp::sim::resolveScenarioFile("no-such-scenario", kDirs);
        FAIL();
    } catch (const ScenarioError& e) {
        EXPECT_NE(std::string(e.what()).find("no-such-scenario.json"), std::string::npos);
    }
}

// Issue 24: a range or combination error found after the file is read (validate) names the
// line of its key, like every other scenario error.
TEST(Scenario, RangeErrorsNameTheLineOfTheirKey) {
    EXPECT_NE(errorOf("{\n \"name\": \"x\",\n \"cbf\": {\n  \"gamma_d\": 2\n }\n}").find("s.json:4: key 'cbf.gamma_d'"),
              std::string::npos)
        << errorOf("{\n \"name\": \"x\",\n \"cbf\": {\n  \"gamma_d\": 2\n }\n}");
    const std::string pulses =
        "{\n \"reference\": {\n  \"pulses\": [{\"start_s\": 1, \"width_s\": 0, \"amplitude_rad\": 0.1}]\n }\n}";
    EXPECT_NE(errorOf(pulses).find("s.json:3: key 'reference.pulses[0].width_s'"), std::string::npos)
        << errorOf(pulses);
    const std::string deadZone = "{\n \"u_max\": 0.1,\n \"actuator\": {\"dead_zone\": 0.2}\n}";
    EXPECT_NE(errorOf(deadZone).find("s.json:3: key 'actuator.dead_zone'"), std::string::npos)
        << errorOf(deadZone);
}

TEST(Scenario, DescriptionsInOtherLanguagesAreKeptByLanguage) {
    const Scenario s = rwp::sim::parseScenario(
        R"({"name": "x", "description": "english", "description_pt_BR": "português"})", "s.json");
    EXPECT_EQ(s.description, "english");
    ASSERT_EQ(s.descriptionTr.count("pt_BR"), 1U);
    EXPECT_EQ(s.descriptionTr.at("pt_BR"), "português");
    EXPECT_NE(errorOf(R"({"description_": "?"})").find("description_<language>"), std::string::npos);
    EXPECT_NE(errorOf(R"({"description_pt-BR": "?"})").find("description_<language>"), std::string::npos);
    // every shipped scenario says what it is in the shipped translation too (the GUI presets)
    for (const std::string& n : rwp::sim::listScenarios(kDirs)) {
        const Scenario f = rwp::sim::loadScenario(n, kDirs);
        EXPECT_FALSE(f.description.empty()) << n;
        EXPECT_EQ(f.descriptionTr.count("pt_BR"), 1U) << n;
    }
}
