// The exponential CBF (cbf.form = ecbf, docs/model.md "A barrier with uniform relative degree"):
// properties checked against the definitions, not against the implementation's own numbers.
//  - the barrier conditions hold at the filter's output for every plant at the corners of the
//    covered model-error box, through the dead zone, wherever the output is inside |u| <= u_max;
//  - the output is Lipschitz in the state (bounded change for a small change of the state),
//    where the paper's barrier of eq. (32) is not (its L_g h vanishes at alpha_dot = 0);
//  - no input satisfies the rows only where the design says so (beyond the braking authority).
#include "core/control/model_error.hpp"
#include "core/model/paper.hpp"
#include "core/control/paper_config.hpp"
#include "core/control/safety_filter.hpp"
#include "core/model/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using rwp::control::CbfForm;
using rwp::control::FilterConfig;
using rwp::control::Mode;
using rwp::control::SafetyController;
using rwp::control::Vec3;

namespace {

constexpr double kDeadZone = rwp::model::paper::kDeadZone;

/// Model (nominal linearization) and the filter configured for the exponential CBF with the
/// +-10 % error range and the rig's dead zone, no estimation margin.
FilterConfig<double> ecbfConfig(Mode mode) {
    FilterConfig<double> c = rwp::control::paperConfig<double>(mode);
    const rwp::model::LinearModel lm = rwp::model::linearize(rwp::model::PlantParams{});
    c.A = lm.A;
    c.B = lm.B;
    c.form = CbfForm::Ecbf;
    c.p1 = 24.0;
    c.deadZone = kDeadZone;
    const rwp::control::ModelErrorRange r = rwp::control::modelErrorRange(rwp::model::PlantParams{}, 0.1);
    c.aErr = std::max(r.aHi - 1.0, 1.0 - r.aLo);
    c.betaLo = r.betaLo;
    c.betaHi = r.betaHi;
    c.rhoErr = r.rhoErr;
    return c;
}

double deadZone(double u, double dz) {
    return u > dz ? u - dz : (u < -dz ? u + dz : 0.0);
}

/// The continuous ECBF conditions of both sides, written from their definition for a plant
/// alpha_ddot = a alpha + beta (u_a - rho theta_dot): h0 = alpha_max -+ alpha,
/// h1 = h0_dot + p1 h0, psi = h1_dot + gamma h1 (>= 0 required). Returns min(psi_up, psi_down).
double continuousPsi(const FilterConfig<double>& c, double a, double beta, double rho, const Vec3<double>& x,
                     double u) {
    const double ua = deadZone(u, c.deadZone);
    const double acc = a * x(0) + beta * (ua - rho * x(2));
    double worst = HUGE_VAL;
    for (const double s : {1.0, -1.0}) {
        const double h0 = c.alphaMax - s * x(0);
        const double h0dot = -s * x(1);
        const double h1 = h0dot + c.p1 * h0;
        const double h1dot = -s * acc + c.p1 * h0dot;
        worst = std::min(worst, h1dot + c.gamma * h1);
    }
    return worst;
}

/// Nominal a, beta, rho of the pendulum row and the corner plants of the error box.
struct Plant {
    double a, beta, rho;
};
std::vector<Plant> cornerPlants() {
    const rwp::model::PlantParams p{};
    std::vector<Plant> out;
    for (unsigned mask = 0; mask < 512U; mask += 7U) { // a spread of the 512 corners
        rwp::model::PlantParams q = p;
        double* v[9] = {&q.m_p, &q.m_r, &q.J_p, &q.J_r, &q.l_p, &q.l_cp, &q.K_m, &q.K_e, &q.R_m};
        for (unsigned i = 0; i < 9U; ++i) {
            *v[i] *= ((mask >> i) & 1U) != 0U ? 1.1 : 0.9;
        }
        const double M = q.pendulumInertia();
        out.push_back({q.gravityMoment() / M, -q.K_m * q.V_supply / (q.R_m * M), q.K_e / q.V_supply});
    }
    const double M = p.pendulumInertia();
    out.push_back({p.gravityMoment() / M, -p.K_m * p.V_supply / (p.R_m * M), p.K_e / p.V_supply});
    return out;
}

} // namespace

TEST(Ecbf, ContinuousConditionHoldsForEveryCornerPlantThroughTheDeadZone) {
    const FilterConfig<double> c = ecbfConfig(Mode::LqrContinuousCbf);
    const SafetyController<double> ctrl(c);
    const std::vector<Plant> plants = cornerPlants();
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> ua(-0.087, 0.087), uad(-1.5, 1.5), uth(-20.0, 20.0),
        unom(-1.0, 1.0);
    int checked = 0;
    int active = 0;
    for (int i = 0; i < 4000; ++i) {
        const Vec3<double> x(ua(rng), uad(rng), uth(rng));
        // only states inside the safe set of the ECBF (h0 >= 0, h1 >= 0 on both sides)
        if (x(1) > c.p1 * (c.alphaMax - x(0)) || -x(1) > c.p1 * (c.alphaMax + x(0))) {
            continue;
        }
        const auto r = ctrl.filter(x, unom(rng));
        if (r.fallback) {
            continue; // beyond the braking authority: checked separately
        }
        ++checked;
        active += r.active ? 1 : 0;
        for (const Plant& p : plants) {
            EXPECT_GE(continuousPsi(c, p.a, p.beta, p.rho, x, r.u), -1e-9)
                << "x = " << x.transpose() << " u = " << r.u << " a = " << p.a << " beta = " << p.beta;
        }
    }
    EXPECT_GT(checked, 1500);
    EXPECT_GT(active, 200) << "the test must exercise the active rows";
}

TEST(Ecbf, ContinuousOutputIsLipschitzInTheStateWhereThePapersIsNot) {
    FilterConfig<double> c = ecbfConfig(Mode::LqrContinuousCbf);
    const SafetyController<double> ecbf(c);
    FilterConfig<double> pc = rwp::control::paperConfig<double>(Mode::LqrContinuousCbf);
    const SafetyController<double> paper(pc);
    // Along states near the barrier, where the filter acts: a step of the state by delta moves u
    // by at most L |delta|, L from the rows (|w~| / (betaLo |beta|) times the dead-zone ramp).
    const double beta = c.A.row(0).dot(c.B);
    const Vec3<double> w(c.A(1, 0) + c.p1 * c.gamma, c.p1 + c.gamma, 0.0);
    // the state-dependent model margins add their slopes, the back-EMF share of the duty rho
    const double ma = c.aErr * c.A(1, 0);
    const double mc = c.betaHi * c.rhoErr * c.A(1, 2);
    const double rho = c.A(1, 2) / std::fabs(beta);
    const double L = 1.25 * ((std::fabs(w(0)) + std::fabs(w(1)) + ma + mc) / (c.betaLo * std::fabs(beta)) + rho);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ua(0.06, 0.087), uad(-0.3, 0.3), uth(-10.0, 10.0);
    double worstEcbf = 0.0;
    double worstPaper = 0.0;
    const double d = 1e-4;
    for (int i = 0; i < 4000; ++i) {
        const Vec3<double> x(ua(rng), uad(rng), uth(rng));
        Vec3<double> dx(d, d, d);
        const double uNom = -1.0; // pushing outward: the filter acts
        const auto e0 = ecbf.filter(x, uNom);
        const auto e1 = ecbf.filter(x + dx, uNom);
        worstEcbf = std::max(worstEcbf, std::fabs(e1.u - e0.u) / d);
        const auto p0 = paper.filter(x, uNom);
        const auto p1 = paper.filter(x + dx, uNom);
        worstPaper = std::max(worstPaper, std::fabs(p1.u - p0.u) / d);
    }
    EXPECT_LE(worstEcbf, L) << "ECBF: |du| / |dx|_inf";
    EXPECT_GT(worstPaper, 50.0 * L) << "the paper's barrier switches (its row loses u at alpha_dot = 0)";
}

TEST(Ecbf, BothSidesAtOnceAndNoSideSwitchAtAlphaZero) {
    // The paper's discrete barrier picks its side by sign(alpha): u jumps when alpha crosses 0
    // while the row is active. The ECBF rows are both always present. (States inside the safe
    // set: |alpha_dot| below the speed the rows allow at alpha = 0.)
    for (const Mode m : {Mode::LqrContinuousCbf, Mode::LqrDiscreteCbf}) {
        const SafetyController<double> ecbf(ecbfConfig(m));
        const double eps = 1e-7;
        for (const double ad : {-0.8, -0.3, 0.0, 0.3, 0.8}) {
            const auto a = ecbf.filter(Vec3<double>(-eps, ad, 0.0), ad > 0 ? -1.0 : 1.0);
            const auto b = ecbf.filter(Vec3<double>(eps, ad, 0.0), ad > 0 ? -1.0 : 1.0);
            EXPECT_NEAR(a.u, b.u, 1e-4) << "mode " << static_cast<int>(m) << " alpha_dot " << ad;
        }
    }
}

TEST(Ecbf, DiscreteSafetyConditionHoldsOnTheLinearModelForEveryCornerInputGain) {
    // The discrete safety rows: B1s = gamma (alpha_max - s alpha) - s alpha_dot must not drop
    // below e^{-gamma Ts} of its value in one step of x_{k+1} = G x + H u_a, with the input gain
    // scaled over the error range and the dead zone applied, wherever the filter reports no
    // fallback: the shaping rows (nominal model, gamma_d) never override them. Several seeds.
    FilterConfig<double> c = ecbfConfig(Mode::LqrDiscreteCbf);
    const SafetyController<double> ctrl(c);
    const double ts = 0.02; // paperConfig's discrete model
    const double kappa = std::exp(-c.gamma * ts);
    const double rho = c.A(1, 2) / -c.A.row(0).dot(c.B);
    int checked = 0;
    for (const unsigned seed : {5U, 11U, 2026U}) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> ua(-0.087, 0.087), uad(-1.2, 1.2), uth(-15.0, 15.0),
            unom(-1.0, 1.0);
        for (int i = 0; i < 3000; ++i) {
            const Vec3<double> x(ua(rng), uad(rng), uth(rng));
            const auto r = ctrl.filter(x, unom(rng));
            if (r.fallback) {
                continue;
            }
            const double uaIn = deadZone(r.u, c.deadZone);
            for (const double lam : {c.betaLo, 1.0, c.betaHi}) {
                // the input part of the step (H v, v = u_a - rho theta_dot) scaled by the gain ratio
                const Vec3<double> xn = c.G * x + lam * c.H * (uaIn - rho * x(2)) + c.H * rho * x(2);
                for (const double s : {1.0, -1.0}) {
                    const double b0 = c.gamma * (c.alphaMax - s * x(0)) - s * x(1);
                    const double b1 = c.gamma * (c.alphaMax - s * xn(0)) - s * xn(1);
                    if (b0 < 0) {
                        continue;
                    }
                    EXPECT_GE(b1 - kappa * b0, -1e-9)
                        << "x = " << x.transpose() << " u = " << r.u << " lambda = " << lam << " s = " << s;
                }
            }
            ++checked;
        }
    }
    EXPECT_GT(checked, 4500);
}

TEST(Ecbf, DiscreteOnsetFromRestIsBoundedAndTheFilterActsOnlyAboveOnePwmCount) {
    // At rest at alpha = 0 a nominal input pushing as hard as it can gets at most the onset
    // push of the shaping rows (docs/model.md: 1/6 duty after the dead zone), on both sides.
    const FilterConfig<double> c = ecbfConfig(Mode::LqrDiscreteCbf);
    const SafetyController<double> ctrl(c);
    const Vec3<double> rest(0.0, 0.0, 0.0);
    for (const double un : {-1.0, 1.0}) {
        const auto r = ctrl.filter(rest, un);
        EXPECT_TRUE(r.active);
        EXPECT_FALSE(r.fallback);
        EXPECT_LE(std::fabs(deadZone(r.u, c.deadZone)), 1.0 / 6.0 + 1e-9) << "u_nom " << un;
        EXPECT_GT(r.u * un, 0.0) << "the rows still let it start";
    }
    // acting = moving u by at least one count of the 10-bit PWM from the nominal input
    for (const Mode m : {Mode::LqrContinuousCbf, Mode::LqrDiscreteCbf}) {
        const SafetyController<double> f(ecbfConfig(m));
        const Vec3<double> x(0.07, 0.3, 2.0); // moving out, near the boundary: a lower bound
        const double lo = f.filter(x, -1.0).u;
        ASSERT_GT(lo, -0.99);
        const double lsb = 1.0 / 1023.0;
        EXPECT_FALSE(f.filter(x, lo - 0.5 * lsb).active) << "mode " << static_cast<int>(m);
        EXPECT_TRUE(f.filter(x, lo - 2.0 * lsb).active) << "mode " << static_cast<int>(m);
        EXPECT_NEAR(f.filter(x, lo - 0.5 * lsb).u, lo, 1e-12) << "the bound still holds";
        EXPECT_FALSE(f.filter(x, lo + 0.1).active);
    }
}

TEST(Ecbf, BeyondTheBrakingAuthorityTheOutputIsTheFullBrakeAndSaysSo) {
    const SafetyController<double> ctrl(ecbfConfig(Mode::LqrContinuousCbf));
    // at the boundary moving outward fast: no |u| <= 1 stops it within the ECBF's rates
    const auto r = ctrl.filter(Vec3<double>(0.085, 1.5, 0.0), -1.0);
    EXPECT_TRUE(r.fallback);
    EXPECT_EQ(r.status, rwp::control::QpStatus::Infeasible);
    EXPECT_DOUBLE_EQ(r.u, 1.0) << "u > 0 brakes alpha > 0 (beta < 0)";
    const auto l = ctrl.filter(Vec3<double>(-0.085, -1.5, 0.0), 1.0);
    EXPECT_DOUBLE_EQ(l.u, -1.0);
    // and the paper form is untouched by the new fields
    FilterConfig<double> pc = rwp::control::paperConfig<double>(Mode::LqrContinuousCbf);
    FilterConfig<double> pc2 = pc;
    pc2.p1 = 3.0;
    pc2.deadZone = 0.2;
    pc2.betaLo = 0.5;
    const Vec3<double> x(0.08, 0.1, 1.0);
    EXPECT_EQ(SafetyController<double>(pc).filter(x, -0.5).u, SafetyController<double>(pc2).filter(x, -0.5).u);
}

TEST(Ecbf, FloatMatchesDouble) {
    for (const Mode m : {Mode::LqrContinuousCbf, Mode::LqrDiscreteCbf}) {
        const FilterConfig<double> c = ecbfConfig(m);
        FilterConfig<float> cf = rwp::control::paperConfig<float>(m);
        cf.A = c.A.cast<float>();
        cf.B = c.B.cast<float>();
        cf.form = CbfForm::Ecbf;
        cf.p1 = static_cast<float>(c.p1);
        cf.deadZone = static_cast<float>(c.deadZone);
        cf.aErr = static_cast<float>(c.aErr);
        cf.betaLo = static_cast<float>(c.betaLo);
        cf.betaHi = static_cast<float>(c.betaHi);
        cf.rhoErr = static_cast<float>(c.rhoErr);
        const SafetyController<double> cd(c);
        const SafetyController<float> cfl(cf);
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> ua(-0.087, 0.087), uad(-1.0, 1.0), uth(-10.0, 10.0);
        for (int i = 0; i < 500; ++i) {
            const Vec3<double> x(ua(rng), uad(rng), uth(rng));
            const double un = std::uniform_real_distribution<double>(-1, 1)(rng);
            EXPECT_NEAR(cd.filter(x, un).u, cfl.filter(x.cast<float>(), static_cast<float>(un)).u, 2e-4);
        }
    }
}
