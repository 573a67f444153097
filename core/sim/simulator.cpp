#include "core/sim/simulator.hpp"

#include "core/design/estimator_design.hpp"
#include "core/protocol/reference_schedule.hpp"
#include "core/runtime/control_step.hpp"
#include "core/sim/scenario_params.hpp"

#include <algorithm>
#include <cmath>

namespace rwp::sim {

design::KalmanDesign buildKalmanDesign(const Scenario& s) {
    const model::LinearModel lin = model::linearize(s.modelPlant); // eq. (9)
    // in the order of KalmanDesignInputs: A, B, Ts, encoders, noise densities, u_max, dead zone
    const design::KalmanDesignInputs in{lin.A,
                                        lin.B,
                                        s.controllerPeriodS,
                                        s.pendulumCountsPerRev,
                                        s.wheelCountsPerRev,
                                        s.kalmanInputNoiseDensity,
                                        s.kalmanAccelNoise,
                                        s.uMax,
                                        s.kalmanDeadZone ? s.deadZone : 0.0};
    return design::designKalman(in);
}

runtime::RuntimeConfig buildRuntimeConfig(const Scenario& s) {
    const BoardSettings board = scenarioToParams(s);
    runtime::ConfigBuilder builder(s.modelPlant);
    runtime::RuntimeConfig c;
    std::uint16_t culprit = 0;
    const protocol::ParamStatus st = builder.build(board.params, c, &culprit);
    if (st != protocol::ParamStatus::Ok) {
        const protocol::ParamInfo* info = protocol::findParam(static_cast<protocol::ParamId>(culprit));
        throw ScenarioError(std::string("the board refuses this configuration: ") +
                            protocol::paramStatusName(st) + " (parameter " +
                            (info != nullptr ? info->name : "?") + ")");
    }
    return c;
}

control::FilterConfig<double> buildFilterConfig(const Scenario& s) {
    return castConfig<double>(buildRuntimeConfig(s).filter);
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

RunResult simulate(const Scenario& s, const runtime::RuntimeConfig& boardConfig,
                   const RunOptions& opt) {
    RunResult out;
    Metrics& m = out.metrics;
    m.alphaMax = s.alphaMax;
    m.cbfStartS = s.cbfStartS;
    m.minBarrier = HUGE_VAL;

    // The board's clock: the period in force in whole microseconds.
    runtime::RuntimeConfig cfg = boardConfig;
    const std::uint32_t periodUs = cfg.periodUs;
    const double Ts = static_cast<double>(periodUs) * 1e-6;
    const auto nSteps = static_cast<long long>(std::llround(s.durationS / Ts));
    const int nSub = substepsFor(Ts, s.maxPlantStepS);
    const double h = Ts / static_cast<double>(nSub);
    const long long noiseHoldSteps =
        s.noiseHoldS > Ts ? static_cast<long long>(std::llround(s.noiseHoldS / Ts)) : 1;

    // The firmware's control step; a double twin of its barrier for the truth.
    runtime::ControlStep step(static_cast<float>(s.pendulumCountsPerRev),
                              static_cast<float>(s.wheelCountsPerRev));
    step.setKalmanGains(cfg.kalman);
    const control::SafetyController<double> truth(castConfig<double>(cfg.filter));
    {
        protocol::ReferenceSchedule program;
        // the reference alone: simulate() runs once per Monte Carlo plant, and the rest of
        // scenarioToParams() (gain and Kalman designs) is already in boardConfig
        if (program.load(referenceProgram(s)) == protocol::CommandResult::Ok) {
            step.startReference(program); // t = 0 at the ARM tick
        }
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

    // the measurement of tick k and the estimate (the board's sensing)
    const auto sense = [&](long long k, runtime::StepRecord& rec) {
        const model::FullState& x = plant.state();
        if (s.sensor == SensorModel::Quantize) {
            runtime::EncoderCounts enc;
            enc.pendulum = encoderCounts(x(0), s.pendulumCountsPerRev);
            enc.wheel = encoderCounts(x(2), s.wheelCountsPerRev);
            (void)step.sense(enc, periodUs, cfg, rec);
        } else {
            double alphaMeas = 0.0;
            double thetaMeas = 0.0;
            plant.measure(alphaMeas, thetaMeas, k % noiseHoldSteps == 0);
            (void)step.senseAngles(static_cast<float>(alphaMeas), static_cast<float>(thetaMeas),
                                   periodUs, cfg, rec);
        }
        if (s.velocity == VelocitySource::Exact) {
            rec.alphaDot = static_cast<float>(x(1)); // a simulation's truth
            rec.thetaDot = static_cast<float>(x(3));
        }
    };

    // initial_state.hold_s: the pendulum held still before ARM, the step running disarmed
    const auto holdTicks = static_cast<long long>(std::llround(s.holdS / Ts));
    for (long long k = -holdTicks; k < 0; ++k) {
        runtime::StepRecord rec;
        sense(k, rec);
        (void)step.control(cfg, runtime::ControlStep::cbfScheduled(cfg, false, 0), rec);
        step.applied(0.0f); // disarmed: the motor gets 0
    }

    for (long long k = 0; k < nSteps; ++k) {
        const double tk = static_cast<double>(k) * Ts;

        // 1-2. reference clock, measurement and state estimate (the board's tick order); ARM
        // takes effect at tick 0 between sensing and the control law, as on the board
        if (k > 0) {
            step.advanceReference(periodUs);
        }
        runtime::StepRecord rec;
        sense(k, rec);
        if (k == 0) {
            step.arm();
        }

        // 3. CBF schedule and control law (ARM at t = 0)
        const auto sinceArmUs = static_cast<std::uint64_t>(k) * periodUs;
        const bool cbfOn = runtime::ControlStep::cbfScheduled(cfg, true, sinceArmUs);
        const float command = step.control(cfg, cbfOn, rec);
        const control::FilterResult<float>& r = rec.result;
        // the supervisor writes 0 for a non-finite command
        const float output = std::isfinite(command) ? command : 0.0f;
        step.applied(output);

        const double u = static_cast<double>(output);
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

        smp.alphaHat = static_cast<double>(rec.alpha);
        smp.alphaDotHat = static_cast<double>(rec.alphaDot);
        smp.thetaDotHat = static_cast<double>(rec.thetaDot);
        smp.alphaRef = static_cast<double>(rec.alphaRef);
        smp.u = u;
        smp.uNom = static_cast<double>(r.uNom);
        smp.uApplied = plant.actuator.apply(u);
        smp.barrierHat = static_cast<double>(r.barrier);
        smp.iterations = r.iterations;
        smp.status = r.status;
        smp.cbfOn = cbfOn;
        smp.active = r.active;
        smp.fallback = r.fallback;

        // 4. ZOH over the period, one sample per plant step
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
    return simulate(s, buildRuntimeConfig(s), opt);
}

} // namespace rwp::sim
