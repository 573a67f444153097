/// The paper's matrices and gains (Section V) reproduced from its physical parameters.
/// Reference numbers: tests/reference/paper_printed.json (as printed) and design_scipy.json
/// (regenerated independently by tests/reference/regenerate.py with SciPy).

#include "common/reference_json.hpp"
#include "core/design/pendulum_design.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>

namespace {

using rwp::design::PendulumDesign;
using rwp::testing::ReferenceJson;

const PendulumDesign& design() {
    static const PendulumDesign d = rwp::design::designPendulum({});
    return d;
}

ReferenceJson printed() { return ReferenceJson(RWP_SOURCE_DIR "/tests/reference/paper_printed.json"); }
ReferenceJson scipy() { return ReferenceJson(RWP_SOURCE_DIR "/tests/reference/design_scipy.json"); }

/// Per-entry relative error; entries printed as exactly 0 must be 0 to 1e-12.
void expectRelClose(const Eigen::MatrixXd& ours, const Eigen::MatrixXd& ref, double relTol,
                    const char* what) {
    ASSERT_EQ(ours.rows(), ref.rows()) << what;
    ASSERT_EQ(ours.cols(), ref.cols()) << what;
    for (Eigen::Index r = 0; r < ref.rows(); ++r) {
        for (Eigen::Index c = 0; c < ref.cols(); ++c) {
            if (ref(r, c) == 0.0) {
                EXPECT_NEAR(ours(r, c), 0.0, 1e-12) << what << "(" << r << "," << c << ")";
            } else {
                const double rel = std::abs(ours(r, c) - ref(r, c)) / std::abs(ref(r, c));
                EXPECT_LE(rel, relTol) << what << "(" << r << "," << c << ") ours " << ours(r, c)
                                       << " printed " << ref(r, c);
            }
        }
    }
}

TEST(PaperReproduction, Eq28_A_and_B_within_2e3_relative) {
    expectRelClose(design().A, printed().matrix("A"), 2e-3, "A");
    expectRelClose(design().B, printed().matrix("B"), 2e-3, "B");
}

TEST(PaperReproduction, Eq33_G_and_H_within_1e3_relative) {
    EXPECT_DOUBLE_EQ(design().Ts, printed().number("Ts"));
    expectRelClose(design().G, printed().matrix("G"), 1e-3, "G");
    expectRelClose(design().H, printed().matrix("H"), 1e-3, "H");
}

TEST(PaperReproduction, Eq35_Kd_within_1e3_absolute) {
    const Eigen::MatrixXd ref = printed().matrix("Kd");
    for (Eigen::Index i = 0; i < 3; ++i) {
        EXPECT_NEAR(design().Kd(i), ref(0, i), 1e-3) << "K_d(" << i << ")";
    }
}

TEST(PaperReproduction, Eq30_K1_K2_within_2e3_absolute) {
    const Eigen::MatrixXd ref = printed().matrix("K");
    EXPECT_NEAR(design().K(0), ref(0, 0), 2e-3);
    EXPECT_NEAR(design().K(1), ref(0, 1), 2e-3);
}

TEST(PaperReproduction, Eq30_K3_as_printed_is_not_reproducible) {
    // docs/model.md: no Q_33 gives the printed -0.0569 without changing K_1; the software offers
    // both the designed and the printed gain. This test pins the documented discrepancy.
    const Eigen::MatrixXd ref = printed().matrix("K");
    EXPECT_GT(std::abs(design().K(2) - ref(0, 2)), 0.01);
    EXPECT_EQ(rwp::design::paperK()(2), ref(0, 2));
}

TEST(PaperReproduction, MatchesIndependentScipyDesign) {
    const ReferenceJson s = scipy();
    expectRelClose(design().A, s.matrix("A"), 1e-12, "A");
    expectRelClose(design().B, s.matrix("B"), 1e-12, "B");
    expectRelClose(design().G, s.matrix("G"), 1e-9, "G");
    expectRelClose(design().H, s.matrix("H"), 1e-9, "H");
    expectRelClose(design().K, s.matrix("K"), 1e-7, "K");
    expectRelClose(design().Kd, s.matrix("Kd"), 1e-7, "Kd");
}

TEST(PaperReproduction, UprightIsUnstableAndBothLoopsStabilize) {
    const Eigen::VectorXcd open = Eigen::EigenSolver<Eigen::MatrixXd>(design().A).eigenvalues();
    double maxReal = -1e9;
    for (Eigen::Index i = 0; i < open.size(); ++i) {
        maxReal = std::max(maxReal, open(i).real());
    }
    EXPECT_GT(maxReal, 0.0);
    for (Eigen::Index i = 0; i < 3; ++i) {
        EXPECT_LT(design().continuous.closedLoopPoles(i).real(), 0.0);
        EXPECT_LT(std::abs(design().discrete.closedLoopPoles(i)), 1.0);
    }
}

TEST(PaperReproduction, InvalidPlantParameterIsNamed) {
    rwp::design::PendulumDesignInputs in;
    in.plant.m_p = -0.1;
    try {
        (void)rwp::design::designPendulum(in);
        FAIL() << "negative mass accepted";
    } catch (const rwp::design::DesignError& e) {
        EXPECT_NE(std::string(e.what()).find("m_p"), std::string::npos) << e.what();
    }
    in = {};
    in.plant.R_m = std::nan("");
    EXPECT_THROW((void)rwp::design::designPendulum(in), rwp::design::DesignError);
}

} // namespace
