#pragma once
/// Scenarios of the batch simulator (host only): what to simulate, as data. Loaded from JSON
/// files in resources/scenarios/ (format in docs/scenarios.md) and overridden key by key with
/// `rwpsim run --set key=value`. Every error names the key (and the file line when it came from
/// a file).

#include "core/model/paper.hpp"
#include "core/control/types.hpp"
#include "core/design/estimator_design.hpp"
#include "core/model/plant.hpp"
#include "core/protocol/params.hpp"
#include "core/sim/plant.hpp"

#include <cstdint>
#include <stdexcept>
#include <map>
#include <string>
#include <vector>

namespace rwp::sim {

/// A bad scenario key or value; what() names the key.
class ScenarioError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// One reference pulse.
struct PulseSpec {
    double startS = 0.0;       ///< [s]
    double widthS = 0.2;       ///< [s]
    double amplitudeRad = 0.0; ///< [rad]
};

/// Periodic reference: pulse n starts at startS + n periodS, sign alternates if alternate.
struct PeriodicSpec {
    double periodS = 2.0;
    double widthS = 0.2;
    double amplitudeRad = 0.14;
    double startS = 2.0;
    bool alternate = true;
    int count = 0; ///< 0 = unbounded
};

enum class GainSource : std::uint8_t { Paper, Designed };
/// How the controller gets the velocities: backward Euler (Section V), the true state (alpha
/// still from the encoder), or the steady-state Kalman filter of core/control/kalman.hpp.
enum class VelocitySource : std::uint8_t { BackwardEuler, Exact, Kalman };
enum class ReferenceKind : std::uint8_t { None, Pulses, Periodic };

/// The firmware's default of a parameter (the table's default column), as a scenario default.
[[nodiscard]] double boardDefault(protocol::ParamId id);

/// Everything one simulation run needs. The controller keys default to the firmware's defaults
/// (boardDefault(): what a board runs when nobody sets them; the paper's scenario files set the
/// paper's values); the rest to the paper's simulations (Section V).
struct Scenario {
    std::string name = "custom";
    std::string description;
    /// The description in other languages: key description_<lang> (e.g. description_pt_BR),
    /// by <lang> (the GUI shows the one of its language, else `description`).
    std::map<std::string, std::string> descriptionTr;

    double durationS = 10.0;          ///< [s]
    double controllerPeriodS = 0.001; ///< [s] (continuous-time designs: 1 kHz)
    double maxPlantStepS = 0.001;     ///< RK4 step bound [s]; the step divides the period

    control::Mode mode = control::Mode::LqrOnly;
    bool nominalAuto = true; ///< nominal from the mode (discrete for lqr+dcbf, else continuous)
    control::Nominal nominal = control::Nominal::Continuous;
    GainSource gains = GainSource::Paper;

    double gamma = boardDefault(protocol::ParamId::Gamma);
    double c1 = boardDefault(protocol::ParamId::C1);
    double c2 = boardDefault(protocol::ParamId::C2);
    double alphaMax = boardDefault(protocol::ParamId::AlphaMax); ///< [rad]
    double gammaD = boardDefault(protocol::ParamId::GammaD);
    double uMax = boardDefault(protocol::ParamId::UMax); ///< [duty]
    /// barrier constraint switched on this long after ARM (t = 0) [s]
    double cbfStartS = boardDefault(protocol::ParamId::CbfStartDelay);
    int maxIterations = static_cast<int>(boardDefault(protocol::ParamId::QpMaxIterations));
    double tolerance = boardDefault(protocol::ParamId::QpTolerance);
    /// Measurement-robust barrier (docs/model.md, "Beyond the paper"): tighten eq. (32) / (37)
    /// by a margin from the velocity estimator's error model.
    bool cbfRobust = boardDefault(protocol::ParamId::RobustCbf) >= 0.5;
    double robustSigmas = boardDefault(protocol::ParamId::RobustK); ///< cbf.robust_k
    /// cbf.form: the paper's barriers (eqs. 32, 37) or the exponential CBF of docs/model.md.
    control::CbfForm cbfForm =
        boardDefault(protocol::ParamId::CbfForm) >= 0.5 ? control::CbfForm::Ecbf : control::CbfForm::Paper;
    double cbfP1 = boardDefault(protocol::ParamId::CbfP1); ///< cbf.p1: inner rate of the continuous ECBF [1/s]
    double cbfModelError = boardDefault(protocol::ParamId::ModelError); ///< cbf.model_error: relative plant-parameter error the ECBF covers

    /// Kalman filter process noise (core/design/estimator_design.hpp).
    double kalmanInputNoiseDensity = design::kDefaultInputNoiseDensity; ///< kalman.input_noise_density [duty^2 s]
    /// kalman.dead_zone: the filter's prediction models the actuator dead zone
    /// (actuator.dead_zone, the identified value; the Monte Carlo does not vary it).
    bool kalmanDeadZone = true;
    double kalmanAccelNoise = design::kDefaultAccelNoise; ///< kalman.accel_noise [rad/s^2/sqrt(Hz)]

    /// initial_state.hold_s: the experimenter holds the pendulum still at the initial state this
    /// long before ARM (as on the bench and the virtual rig), the board's control step running
    /// disarmed (output 0): its estimator starts ARM from what it saw meanwhile [s].
    double holdS = 0.0;
    /// Initial full state [alpha, alpha_dot, theta, theta_dot].
    model::FullState x0 = (model::FullState() << 0.069, 0.0, 0.0, 0.0).finished();

    ReferenceKind referenceKind = ReferenceKind::Pulses;
    std::vector<PulseSpec> pulses = {
        {2.0, 0.2, 0.14}, {4.0, 0.2, -0.14}, {6.0, 0.2, 0.14}, {8.0, 0.2, -0.14}};
    PeriodicSpec periodic;

    SensorModel sensor = SensorModel::UniformNoise;
    double pendulumCountsPerRev = model::paper::kPendulumCountsPerRev;
    double wheelCountsPerRev = model::paper::kWheelCountsPerRev;
    VelocitySource velocity = boardDefault(protocol::ParamId::Estimator) >= 0.5 ? VelocitySource::Kalman
                                                                                 : VelocitySource::BackwardEuler;
    /// Noise held for this long before a new draw [s]; 0 = a new draw at every controller sample.
    /// (The paper does not say; Simulink's Uniform Random Number block has its own sample time.)
    double noiseHoldS = 0.0;
    double deadZone = model::paper::kDeadZone; ///< [duty]

    model::PlantParams plant;      ///< the simulated (true) plant
    model::PlantParams modelPlant; ///< the controller's model (design, CBF Lie derivatives)

    std::uint64_t seed = 1;

    /// The effective nominal controller.
    [[nodiscard]] control::Nominal effectiveNominal() const;
};

/// Exact full-state measurement (no noise, exact velocities) and no dead zone; saturation stays.
void makeIdeal(Scenario& s);

/// Apply one "key=value" override (the keys of docs/scenarios.md, e.g. "cbf.gamma", "plant.m_p",
/// "mode", "ideal"). Throws ScenarioError naming the key.
void setOption(Scenario& s, const std::string& key, const std::string& value);

/// Check consistency (positive periods, gamma_d in (0,1], ...). Throws ScenarioError naming the key.
void validate(const Scenario& s);

/// Parse a scenario JSON text; keys missing from the file keep the defaults of Scenario.
/// @param sourceName file name for the error messages ("<file>:<line>: key 'x': ...")
[[nodiscard]] Scenario parseScenario(const std::string& jsonText, const std::string& sourceName);

/// Load a scenario by file path, or by name from the scenario directories (see
/// scenarioSearchPath()): NAME resolves to <dir>/NAME.json.
[[nodiscard]] Scenario loadScenario(const std::string& nameOrPath,
                                    const std::vector<std::string>& searchDirs);

/// Resolve NAME or path to an existing file, or throw ScenarioError listing where it looked.
[[nodiscard]] std::string resolveScenarioFile(const std::string& nameOrPath,
                                              const std::vector<std::string>& searchDirs);

/// Names of the *.json scenarios in the given directories (sorted, unique).
[[nodiscard]] std::vector<std::string> listScenarios(const std::vector<std::string>& searchDirs);

/// All keys accepted by setOption(), for --help.
[[nodiscard]] std::vector<std::string> optionKeys();

[[nodiscard]] const char* toString(SensorModel m);
[[nodiscard]] const char* toString(VelocitySource v);
[[nodiscard]] const char* toString(GainSource g);

} // namespace rwp::sim
