#include "core/sim/simulator.hpp"

#include "core/control/estimator.hpp"
#include "core/control/kalman.hpp"
#include "core/control/model_error.hpp"
#include "core/control/reference.hpp"
#include "core/design/pendulum_design.hpp"
#include "core/model/paper.hpp"

#include <algorithm>
#include <cmath>

namespace rwp::sim {

namespace {
using Real = rwp::Real;
} // namespace

design::KalmanDesign buildKalmanDesign(const Scenario& s) {
    const model::LinearModel lin = model::linearize(s.modelPlant); // eq. (9)
    design::KalmanDesignInputs in;
    in.A = lin.A;
    in.B = lin.B;
    in.Ts = s.controllerPeriodS;
    in.pendulumCountsPerRev = s.pendulumCountsPerRev;
    in.wheelCountsPerRev = s.wheelCountsPerRev;
    in.inputNoiseDensity = s.kalmanInputNoiseDensity;
    in.accelNoise = s.kalmanAccelNoise;
    in.uMax = s.uMax;
    in.deadZone = s.kalmanDeadZone ? s.deadZone : 0.0;
    return design::designKalman(in);
}

control::FilterConfig<double> buildFilterConfig(const Scenario& s) {
    design::PendulumDesignInputs in;
    in.plant = s.modelPlant;
    in.Ts = s.controllerPeriodS;
    const design::PendulumDesign d = design::designPendulum(in);

    control::FilterConfig<double> c;
    c.mode = s.mode;
    c.nominal = s.effectiveNominal();
    c.cbfEnabled = s.mode != control::Mode::LqrOnly;
    c.gamma = s.gamma;
    c.c1 = s.c1;
    c.c2 = s.c2;
    c.alphaMax = s.alphaMax;
    c.gammaD = s.gammaD;
    c.uMax = s.uMax;
    c.A = d.A;
    c.B = d.B;
    c.G = d.G;
    c.H = d.H;
    if (s.gains == GainSource::Paper) {
        for (int i = 0; i < 3; ++i) {
            c.K(i) = model::paper::kK[static_cast<std::size_t>(i)];
            c.Kd(i) = model::paper::kKd[static_cast<std::size_t>(i)];
        }
        c.k1 = model::paper::kK1; // eq. (31)
        c.kd1 = model::paper::kKd1; // eq. (36)
    } else {
        c.K = d.K.transpose();
        c.Kd = d.Kd.transpose();
        c.k1 = d.K(0);   // k_1 = K_1 (eq. 31)
        c.kd1 = d.Kd(0); // k_d1 = K_d1 (eq. 36)
    }
    c.maxIterations = s.maxIterations;
    c.tolerance = s.tolerance;
    c.robust = s.cbfRobust;
    c.robustK = s.robustSigmas;
    // The error model of the estimator in use (what the robust margin bounds).
    switch (s.velocity) {
    case VelocitySource::Kalman: {
        const design::KalmanDesign kd = buildKalmanDesign(s);
        c.estCov = kd.errorCov;
        c.estBias = kd.errorBias;
        c.stepNoiseVar = kd.Qw(0, 0);
        break;
    }
    case VelocitySource::BackwardEuler:
        design::backwardEulerErrorModel(s.controllerPeriodS, s.pendulumCountsPerRev,
                                        s.wheelCountsPerRev, c.estCov, c.estBias);
        break;
    case VelocitySource::Exact: {
        // only alpha comes from the encoder
        Eigen::Matrix3d cov;
        Eigen::Vector3d bias;
        design::backwardEulerErrorModel(s.controllerPeriodS, s.pendulumCountsPerRev,
                                        s.wheelCountsPerRev, cov, bias);
        c.estCov.setZero();
        c.estCov(0, 0) = cov(0, 0);
        c.estBias = bias;
        break;
    }
    }
    // The mean estimation error the Ecbf takes with its sign: a floor-quantizing encoder reads
    // half a count low on average (estBias is the estimator's response to that); the uniform
    // noise of Section V has zero mean.
    c.meanError = s.sensor == SensorModel::Quantize ? c.estBias : Eigen::Vector3d::Zero();
    if (s.sensor == SensorModel::Exact) {
        c.estCov.setZero();
        c.estBias.setZero();
        c.stepNoiseVar = 0.0;
    }
    c.form = s.cbfForm;
    c.p1 = s.cbfP1;
    // The Ecbf rows allow for the identified dead zone (the actuator's; the Monte Carlo does not
    // vary it) and for the model error range of cbf.model_error around the controller's model.
    c.deadZone = s.deadZone;
    const control::ModelErrorRange mer = control::modelErrorRange(s.modelPlant, s.cbfModelError);
    c.aErr = std::max(mer.aHi - 1.0, 1.0 - mer.aLo);
    c.betaLo = mer.betaLo;
    c.betaHi = mer.betaHi;
    c.rhoErr = mer.rhoErr;
    if (const char* bad = c.firstInvalidField()) {
        throw ScenarioError(std::string("filter configuration: invalid ") + bad);
    }
    return c;
}

void summarizeSteps(std::vector<double>& steps, double large, double& mean, double& p99,
                    double& max, long long& over) {
    mean = 0.0;
    p99 = 0.0;
    max = 0.0;
    over = 0;
    if (steps.empty()) {
        return;
    }
    double sum = 0.0;
    for (const double d : steps) {
        sum += d;
        max = d > max ? d : max;
        over += d > large ? 1 : 0;
    }
    mean = sum / static_cast<double>(steps.size());
    // nearest rank: the smallest step with at least 99 % of the steps <= it
    const auto n = steps.size();
    auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n)));
    rank = rank < 1 ? 1 : (rank > n ? n : rank);
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(rank - 1), steps.end());
    p99 = steps[rank - 1];
}

const char* csvHeader() {
    return "t,alpha,alpha_dot,theta,theta_dot,alpha_hat,alpha_dot_hat,theta_dot_hat,alpha_ref,"
           "u,u_nom,u_applied,barrier,barrier_hat,iterations,status,mode,cbf_on,active,fallback";
}

RunResult simulate(const Scenario& s, const control::FilterConfig<double>& cfg,
                   const RunOptions& opt) {
    RunResult out;
    Metrics& m = out.metrics;
    m.alphaMax = s.alphaMax;
    m.cbfStartS = s.cbfStartS;
    m.minBarrier = HUGE_VAL;

    const double Ts = s.controllerPeriodS;
    const auto nSteps = static_cast<long long>(std::llround(s.durationS / Ts));
    const int nSub = substepsFor(Ts, s.maxPlantStepS);
    const double h = Ts / static_cast<double>(nSub);
    const long long noiseHoldSteps =
        s.noiseHoldS > Ts ? static_cast<long long>(std::llround(s.noiseHoldS / Ts)) : 1;

    // The real-time controller in the build's scalar; a double twin for the true barrier.
    control::SafetyController<Real> ctrl(castConfig<Real>(cfg));
    const control::SafetyController<double> truth(cfg);
    control::BackwardEulerEstimator<Real> est(static_cast<Real>(Ts));
    control::KalmanEstimator<Real> kf;
    if (s.velocity == VelocitySource::Kalman) {
        kf.setGains(buildKalmanDesign(s).gains().cast<Real>());
    }

    control::Reference<Real> ref;
    if (s.referenceKind == ReferenceKind::Pulses) {
        control::PulseTrain<Real> train;
        for (const PulseSpec& p : s.pulses) {
            (void)train.add(static_cast<Real>(p.startS), static_cast<Real>(p.widthS),
                            static_cast<Real>(p.amplitudeRad));
        }
        ref.setTrain(train);
    } else if (s.referenceKind == ReferenceKind::Periodic) {
        control::PeriodicPulses<Real> pp;
        pp.period = static_cast<Real>(s.periodic.periodS);
        pp.width = static_cast<Real>(s.periodic.widthS);
        pp.amplitude = static_cast<Real>(s.periodic.amplitudeRad);
        pp.start = static_cast<Real>(s.periodic.startS);
        pp.alternate = s.periodic.alternate;
        pp.count = s.periodic.count;
        ref.setPeriodic(pp);
    }

    VirtualPlant plant(s.plant, s.x0, s.seed);
    plant.pendulumEncoder = Encoder{s.pendulumCountsPerRev, s.sensor};
    plant.wheelEncoder = Encoder{s.wheelCountsPerRev, s.sensor};
    plant.actuator = Actuator{s.uMax, s.deadZone};

    if (opt.keepLog) {
        out.log.reserve(static_cast<std::size_t>(nSteps * nSub + 1));
    }

    long long stepsAfterStart = 0;
    long long activeAfterStart = 0;
    double sumAbsDu = 0.0;
    double uPrev = 0.0;
    bool activePrev = false;
    std::vector<double> duActive;
    duActive.reserve(static_cast<std::size_t>(nSteps / 4 + 16));
    Sample smp;
    smp.mode = s.mode;

    auto record = [&](double t, const model::FullState& x) {
        const model::ReducedState xr = model::reduce(x);
        const double barrier = truth.barrier(xr);
        if (t >= s.cbfStartS) {
            const double a = std::fabs(x(0));
            m.maxAbsAlpha = a > m.maxAbsAlpha ? a : m.maxAbsAlpha;
            if (a > s.alphaMax) {
                ++m.safetyViolations;
            }
            m.minBarrier = barrier < m.minBarrier ? barrier : m.minBarrier;
        }
        ++m.samples;
        if (opt.keepLog) {
            smp.t = t;
            smp.alpha = x(0);
            smp.alphaDot = x(1);
            smp.theta = x(2);
            smp.thetaDot = x(3);
            smp.barrier = barrier;
            out.log.push_back(smp);
        }
    };

    for (long long k = 0; k < nSteps; ++k) {
        const double tk = static_cast<double>(k) * Ts;
        const model::FullState& x = plant.state();

        // 1-2. measurement and state estimate
        double alphaMeas = 0.0;
        double thetaMeas = 0.0;
        plant.measure(alphaMeas, thetaMeas, k % noiseHoldSteps == 0);
        control::Vec3<Real> xhat;
        if (s.velocity == VelocitySource::BackwardEuler) {
            xhat = est.update(static_cast<Real>(alphaMeas), static_cast<Real>(thetaMeas));
        } else if (s.velocity == VelocitySource::Kalman) {
            xhat = kf.update(static_cast<Real>(alphaMeas), static_cast<Real>(thetaMeas));
        } else {
            xhat << static_cast<Real>(alphaMeas), static_cast<Real>(x(1)), static_cast<Real>(x(3));
        }

        // 3-4. control law
        const bool cbfOn = s.mode != control::Mode::LqrOnly && tk >= s.cbfStartS;
        ctrl.setCbfEnabled(cbfOn);
        const Real aref = ref.value(static_cast<Real>(tk));
        const control::FilterResult<Real> r = ctrl.step(xhat, aref);

        const double u = static_cast<double>(r.u);
        kf.setAppliedInput(r.u);
        m.maxAbsU = std::fabs(u) > m.maxAbsU ? std::fabs(u) : m.maxAbsU;
        m.maxQpIterations = r.iterations > m.maxQpIterations ? r.iterations : m.maxQpIterations;
        if (r.fallback) {
            ++m.fallbacks;
        }
        if (tk >= s.cbfStartS) {
            sumAbsDu += std::fabs(u - uPrev);
            ++stepsAfterStart;
            if (r.active) {
                ++activeAfterStart;
            }
            if ((r.active || activePrev) && k > 0) {
                duActive.push_back(std::fabs(u - uPrev));
            }
        }
        ++m.steps;
        uPrev = u;
        activePrev = r.active;

        smp.alphaHat = static_cast<double>(xhat(0));
        smp.alphaDotHat = static_cast<double>(xhat(1));
        smp.thetaDotHat = static_cast<double>(xhat(2));
        smp.alphaRef = static_cast<double>(aref);
        smp.u = u;
        smp.uNom = static_cast<double>(r.uNom);
        smp.uApplied = plant.actuator.apply(u);
        smp.barrierHat = static_cast<double>(r.barrier);
        smp.iterations = r.iterations;
        smp.status = r.status;
        smp.cbfOn = cbfOn;
        smp.active = r.active;
        smp.fallback = r.fallback;

        // 5. ZOH over the period, one sample per plant step
        for (int j = 0; j < nSub; ++j) {
            record(tk + static_cast<double>(j) * h, plant.state());
            (void)plant.advance(u, h, 1);
        }
    }
    record(static_cast<double>(nSteps) * Ts, plant.state());
    m.finalAlpha = plant.state()(0);
    m.qpActiveFraction = stepsAfterStart > 0 ? static_cast<double>(activeAfterStart) /
                                                   static_cast<double>(stepsAfterStart)
                                             : 0.0;
    m.meanAbsDu = stepsAfterStart > 0 ? sumAbsDu / static_cast<double>(stepsAfterStart) : 0.0;
    if (m.minBarrier == HUGE_VAL) {
        m.minBarrier = 0.0;
    }
    m.duActiveCount = static_cast<long long>(duActive.size());
    if (opt.keepDuSteps) {
        m.duActiveSteps = duActive;
    }
    summarizeSteps(duActive, Metrics::kLargeDuStep, m.duActiveMean, m.duActiveP99, m.duActiveMax,
                   m.duActiveOver);
    return out;
}

RunResult simulate(const Scenario& s, const RunOptions& opt) {
    validate(s);
    return simulate(s, buildFilterConfig(s), opt);
}

} // namespace rwp::sim
