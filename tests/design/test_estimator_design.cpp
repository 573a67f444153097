// The Kalman filter design (core/design/estimator_design): the dual DARE, the error model the
// robust barrier uses, and the precomputed firmware defaults.
#include "core/design/estimator_design.hpp"

#include "core/control/kalman_defaults.hpp"
#include "core/model/paper.hpp"
#include "core/model/plant.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <fstream>
#include <sstream>

using rwp::design::KalmanDesign;
using rwp::design::KalmanDesignInputs;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCountsP = rwp::model::paper::kPendulumCountsPerRev; // 2048 counts/rev
constexpr double kCountsW = rwp::model::paper::kWheelCountsPerRev;    // kCountsW counts/rev

KalmanDesignInputs nominalInputs(double Ts) {
    const rwp::model::LinearModel lm = rwp::model::linearize(rwp::model::PlantParams{});
    KalmanDesignInputs in;
    in.A = lm.A;
    in.B = lm.B;
    in.Ts = Ts;
    in.deadZone = rwp::model::paper::kDeadZone;
    return in;
}

Eigen::Matrix<double, 2, 4> measurementMatrix() {
    Eigen::Matrix<double, 2, 4> C = Eigen::Matrix<double, 2, 4>::Zero();
    C(0, 0) = 1.0;
    C(1, 2) = 1.0;
    return C;
}

double maxAbs(const Eigen::MatrixXd& M) { return M.cwiseAbs().maxCoeff(); }

} // namespace

TEST(KalmanDesign, PriorCovarianceSolvesTheFilterRiccatiEquation) {
    for (const double Ts : {0.001, 0.005, 0.02}) {
        const KalmanDesign d = rwp::design::designKalman(nominalInputs(Ts));
        const auto C = measurementMatrix();
        const Eigen::Matrix4d& P = d.Prior;
        const Eigen::Matrix2d S = C * P * C.transpose() + d.Rv;
        const Eigen::Matrix4d rhs = d.Phi * P * d.Phi.transpose() -
                                    d.Phi * P * C.transpose() * S.inverse() * C * P *
                                        d.Phi.transpose() +
                                    d.Qw;
        EXPECT_LT(maxAbs(rhs - P), 1e-9 * std::max(1.0, maxAbs(P))) << "Ts " << Ts;
        // the gain is the Kalman gain of that covariance
        EXPECT_LT(maxAbs(d.L - P * C.transpose() * S.inverse()), 1e-9 * maxAbs(d.L));
        // the measurement noise is one count's uniform quantization variance
        const double resP = 2.0 * kPi / kCountsP;
        const double resW = 2.0 * kPi / kCountsW;
        EXPECT_DOUBLE_EQ(d.Rv(0, 0), resP * resP / 12.0);
        EXPECT_DOUBLE_EQ(d.Rv(1, 1), resW * resW / 12.0);
        // the error dynamics are stable and the update never increases the uncertainty
        const Eigen::Matrix4d F = (Eigen::Matrix4d::Identity() - d.L * C) * d.Phi;
        const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::Matrix4d>(F).eigenvalues();
        for (Eigen::Index i = 0; i < ev.size(); ++i) {
            EXPECT_LT(std::abs(ev(i)), 1.0);
        }
        const Eigen::VectorXd dv =
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(d.Prior - d.Post).eigenvalues();
        EXPECT_GE(dv.minCoeff(), -1e-12 * maxAbs(d.Prior));
        // the filtered angle is better than one raw reading
        EXPECT_LT(d.Post(0, 0), d.Rv(0, 0));
    }
}

TEST(KalmanDesign, MoreProcessNoiseTrustsTheEncodersMore) {
    KalmanDesignInputs lo = nominalInputs(0.001);
    KalmanDesignInputs hi = lo;
    hi.inputNoiseDensity = 100.0 * lo.inputNoiseDensity;
    const KalmanDesign a = rwp::design::designKalman(lo);
    const KalmanDesign b = rwp::design::designKalman(hi);
    EXPECT_GT(b.L(0, 0), a.L(0, 0));
    EXPECT_GT(b.errorCov(1, 1), a.errorCov(1, 1));
}

TEST(KalmanDesign, ErrorBiasIsTheSteadyStateErrorOfAHalfCountOffset) {
    // Run the designed filter on its own exact model with the pendulum reading offset by half a
    // count low (a floor-quantizing encoder on average): the steady error must be errorBias.
    for (const double Ts : {0.001, 0.02}) {
        KalmanDesignInputs in = nominalInputs(Ts);
        in.deadZone = 0.0;
        const KalmanDesign d = rwp::design::designKalman(in);
        rwp::control::KalmanEstimator<double> kf(d.gains());
        const double half = 0.5 * 2.0 * kPi / kCountsP;
        Eigen::Vector4d z = Eigen::Vector4d::Zero(); // at rest upright: an equilibrium
        for (int k = 0; k < 20000; ++k) {
            kf.setAppliedInput(0.0);
            (void)kf.update(z(0) - half, z(2));
        }
        const Eigen::Vector4d e = z - kf.state();
        EXPECT_NEAR(e(0), d.errorBias(0), 1e-9) << "Ts " << Ts;
        EXPECT_NEAR(e(1), d.errorBias(1), 1e-7) << "Ts " << Ts;
        EXPECT_NEAR(e(3), d.errorBias(2), 1e-6) << "Ts " << Ts;
    }
}

TEST(KalmanDesign, BadInputsAreNamed) {
    KalmanDesignInputs in = nominalInputs(0.001);
    in.Ts = 0.0;
    EXPECT_THROW((void)rwp::design::designKalman(in), rwp::design::DesignError);
    in = nominalInputs(0.001);
    in.pendulumCountsPerRev = -1.0;
    try {
        (void)rwp::design::designKalman(in);
        FAIL() << "negative counts accepted";
    } catch (const rwp::design::DesignError& e) {
        EXPECT_NE(std::string(e.what()).find("pendulum_counts_per_rev"), std::string::npos);
    }
    in = nominalInputs(0.001);
    in.inputNoiseDensity = std::nan("");
    EXPECT_THROW((void)rwp::design::designKalman(in), rwp::design::DesignError);
    in = nominalInputs(0.001);
    in.deadZone = 2.0;
    EXPECT_THROW((void)rwp::design::designKalman(in), rwp::design::DesignError);
}

TEST(KalmanDefaults, ConstantsEqualAFreshDesign) {
    namespace kd = rwp::control::kalman_defaults;
    EXPECT_EQ(kd::kInputNoiseDensity, rwp::design::kDefaultInputNoiseDensity);
    EXPECT_EQ(kd::kAccelNoise, rwp::design::kDefaultAccelNoise);
    EXPECT_EQ(kd::kRobustSigmas, rwp::design::kDefaultRobustSigmas);
    EXPECT_EQ(kd::kDeadZone, rwp::model::paper::kDeadZone);
    struct Case {
        double Ts;
        const double* phi;
        const double* gamma;
        const double* l;
        const double* cov;
        const double* bias;
    };
    for (const Case& c : {Case{kd::kPeriod1ms, kd::kPhi1ms, kd::kGamma1ms, kd::kL1ms,
                               kd::kErrorCov1ms, kd::kErrorBias1ms},
                          Case{kd::kPeriod20ms, kd::kPhi20ms, kd::kGamma20ms, kd::kL20ms,
                               kd::kErrorCov20ms, kd::kErrorBias20ms}}) {
        const KalmanDesign d = rwp::design::designKalman(nominalInputs(c.Ts));
        auto rel = [](double a, double b) { return std::fabs(a - b) / std::max(1e-12, std::fabs(b)); };
        for (int i = 0; i < 4; ++i) {
            EXPECT_LT(rel(c.gamma[i], d.Gamma(i)), 1e-9);
            for (int j = 0; j < 4; ++j) {
                EXPECT_NEAR(c.phi[4 * i + j], d.Phi(i, j), 1e-12);
            }
            for (int j = 0; j < 2; ++j) {
                EXPECT_LT(rel(c.l[2 * i + j], d.L(i, j)), 1e-7) << "L " << i << j << " Ts " << c.Ts;
            }
        }
        for (int i = 0; i < 3; ++i) {
            EXPECT_LT(rel(c.bias[i], d.errorBias(i)), 1e-6);
            for (int j = 0; j < 3; ++j) {
                EXPECT_LT(rel(c.cov[3 * i + j], d.errorCov(i, j)), 1e-6);
            }
        }
        EXPECT_LT(rel(c.Ts < 0.01 ? kd::kStepNoiseVar1ms : kd::kStepNoiseVar20ms, d.Qw(0, 0)), 1e-9);
        // and the gains the firmware builds from them
        const rwp::control::KalmanGains<double> g = kd::defaultGains<double>(c.Ts);
        EXPECT_EQ(g.period, c.Ts);
        EXPECT_EQ(g.deadZone, rwp::model::paper::kDeadZone);
        EXPECT_EQ(g.firstInvalidField(), nullptr);
    }
}

TEST(KalmanDefaults, CheckedInHeaderIsTheGeneratedText) {
    std::ifstream in(std::string(RWP_SOURCE_DIR) + "/core/control/kalman_defaults.hpp");
    ASSERT_TRUE(in.good());
    std::ostringstream ss;
    ss << in.rdbuf();
    EXPECT_EQ(ss.str(), rwp::design::kalmanDefaultsHeader())
        << "regenerate with: build/bin/rwpsim design --write-kalman-defaults "
           "core/control/kalman_defaults.hpp";
}

TEST(BackwardEulerErrorModel, VarianceOfADifferenceOfTwoReadings) {
    Eigen::Matrix3d cov;
    Eigen::Vector3d bias;
    rwp::design::backwardEulerErrorModel(0.001, kCountsP, kCountsW, cov, bias);
    const double sp2 = std::pow(2.0 * kPi / kCountsP, 2) / 12.0;
    EXPECT_NEAR(cov(1, 1), 2.0 * sp2 / 1e-6, 1e-9 * cov(1, 1));
    EXPECT_GT(cov(2, 2), cov(1, 1)); // the wheel encoder is coarser
    EXPECT_DOUBLE_EQ(bias(0), 0.5 * 2.0 * kPi / kCountsP);
    EXPECT_THROW(rwp::design::backwardEulerErrorModel(0.0, kCountsP, kCountsW, cov, bias),
                 rwp::design::DesignError);
}
