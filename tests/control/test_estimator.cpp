#include "core/control/estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using rwp::control::BackwardEulerEstimator;

TEST(Estimator, BackwardEulerOfARamp) {
    constexpr double kTs = 0.001; // 1 kHz
    BackwardEulerEstimator<double> est(kTs);
    auto x = est.update(0.1, 2.0);
    EXPECT_EQ(x(0), 0.1);
    EXPECT_EQ(x(1), 0.0); // first sample: no velocity yet
    EXPECT_EQ(x(2), 0.0);
    for (int k = 1; k < 10; ++k) {
        x = est.update(0.1 + 0.5 * kTs * k, 2.0 - 30.0 * kTs * k);
        EXPECT_NEAR(x(1), 0.5, 1e-9);
        EXPECT_NEAR(x(2), -30.0, 1e-9);
    }
    est.reset();
    x = est.update(1.0, 1.0);
    EXPECT_EQ(x(1), 0.0);
}

TEST(Estimator, NonFiniteSampleIsPassedThroughAndSkipped) {
    constexpr float kTs = 0.02f; // 50 Hz
    BackwardEulerEstimator<float> est(kTs);
    (void)est.update(0.0f, 0.0f);
    auto x = est.update(std::numeric_limits<float>::quiet_NaN(), 0.1f);
    EXPECT_TRUE(std::isnan(x(0)));
    // the next finite sample differentiates over the two periods since the last finite one
    x = est.update(0.04f, 0.4f);
    EXPECT_NEAR(x(1), 1.0f, 1e-5f);
    EXPECT_NEAR(x(2), 10.0f, 1e-4f);
}
