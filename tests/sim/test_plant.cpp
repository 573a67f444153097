#include "core/sim/plant.hpp"

#include "core/model/paper.hpp"

#include <gtest/gtest.h>

#include <cmath>

using rwp::sim::Encoder;
using rwp::sim::Rng;
using rwp::sim::SensorModel;

TEST(Rng, SplitMix64ReferenceValue) {
    // Published first output of SplitMix64 from state 0 (Steele, Lea, Flood 2014 reference code).
    std::uint64_t s = 0;
    EXPECT_EQ(rwp::sim::splitMix64(s), 0xE220A8397B1DCDAFULL);
}

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
    Rng a(42);
    Rng b(42);
    Rng c(43);
    int differ = 0;
    for (int i = 0; i < 1000; ++i) {
        const std::uint64_t x = a.next();
        ASSERT_EQ(x, b.next());
        differ += x != c.next() ? 1 : 0;
    }
    EXPECT_EQ(differ, 1000);
}

TEST(Rng, Uniform01IsInRangeWithTheRightMoments) {
    Rng r(7);
    double sum = 0.0;
    double sum2 = 0.0;
    constexpr int kN = 200000;
    for (int i = 0; i < kN; ++i) {
        const double u = r.uniform01();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        sum += u;
        sum2 += u * u;
    }
    const double mean = sum / kN;
    const double var = sum2 / kN - mean * mean;
    EXPECT_NEAR(mean, 0.5, 0.005);
    EXPECT_NEAR(var, 1.0 / 12.0, 0.002);
}

TEST(DeadZone, SimulinkConvention) {
    using rwp::sim::deadZone;
    constexpr double kDz = rwp::model::paper::kDeadZone; // the rig's 0.13 duty
    EXPECT_EQ(deadZone(0.1, kDz), 0.0);
    EXPECT_EQ(deadZone(-kDz, kDz), 0.0);
    EXPECT_EQ(deadZone(kDz, kDz), 0.0);
    EXPECT_NEAR(deadZone(0.5, kDz), 0.5 - kDz, 1e-15);
    EXPECT_NEAR(deadZone(-0.5, kDz), -(0.5 - kDz), 1e-15);
    EXPECT_EQ(deadZone(0.5, 0.0), 0.5);
    const rwp::sim::Actuator act{1.0, rwp::model::paper::kDeadZone};
    EXPECT_NEAR(act.apply(2.0), 0.87, 1e-15); // saturated first, then the dead zone
    EXPECT_EQ(act.apply(std::nan("")), 0.0);
}

TEST(Encoder, UniformNoiseIsBoundedByHalfTheResolution) {
    Rng r(3);
    const Encoder e{2048.0, SensorModel::UniformNoise};
    const double res = 2.0 * M_PI / 2048.0;
    EXPECT_NEAR(e.resolution(), res, 1e-15);
    double maxErr = 0.0;
    double sum = 0.0;
    for (int i = 0; i < 100000; ++i) {
        const double err = e.measure(0.0123, r) - 0.0123;
        ASSERT_LE(std::fabs(err), res / 2.0);
        maxErr = std::max(maxErr, std::fabs(err));
        sum += err;
    }
    EXPECT_GT(maxErr, 0.49 * res);
    EXPECT_NEAR(sum / 100000.0, 0.0, 0.01 * res);
}

TEST(Encoder, QuantizeAndExact) {
    Rng r(3);
    const Encoder q{237.6, SensorModel::Quantize};
    const double res = 2.0 * M_PI / 237.6;
    for (const double a : {-1.0, -0.01, 0.0, 0.02, 3.0}) {
        const double m = q.measure(a, r);
        EXPECT_LE(m, a);
        EXPECT_GT(m, a - res);
        EXPECT_NEAR(m / res, std::round(m / res), 1e-9);
    }
    const Encoder x{2048.0, SensorModel::Exact};
    EXPECT_EQ(x.measure(0.0123, r), 0.0123);
}

TEST(Rk4, FourthOrderConvergence) {
    // Error of one second of simulation against a very fine reference shrinks ~16x per halving.
    const rwp::model::PlantParams p;
    rwp::model::FullState x0;
    x0 << 0.05, 0.0, 0.0, 0.0;
    auto simulate = [&](double h) {
        rwp::model::FullState x = x0;
        const int n = static_cast<int>(std::lround(0.5 / h));
        for (int i = 0; i < n; ++i) {
            x = rwp::sim::rk4Step(p, x, 0.2, h);
        }
        return x;
    };
    const rwp::model::FullState ref = simulate(1e-5);
    const double e1 = (simulate(4e-3) - ref).norm();
    const double e2 = (simulate(2e-3) - ref).norm();
    EXPECT_GT(e1 / e2, 12.0);
    EXPECT_LT(e1 / e2, 20.0);
}

TEST(Rk4, UprightEquilibriumWithZeroInput) {
    const rwp::model::PlantParams p;
    rwp::model::FullState x = rwp::model::FullState::Zero();
    for (int i = 0; i < 1000; ++i) {
        x = rwp::sim::rk4Step(p, x, 0.0, 1e-3);
    }
    EXPECT_EQ(x.norm(), 0.0);
}

TEST(Substeps, PlantStepDividesTheControllerPeriod) {
    using rwp::sim::substepsFor;
    EXPECT_EQ(substepsFor(0.001, 0.001), 1);
    EXPECT_EQ(substepsFor(0.02, 0.001), 20);
    EXPECT_EQ(substepsFor(0.0025, 0.001), 3);
    EXPECT_EQ(substepsFor(0.0005, 0.001), 1);
    for (const double Ts : {0.001, 0.0025, 0.01, 0.02, 0.0333}) {
        const int n = substepsFor(Ts, 0.001);
        EXPECT_LE(Ts / n, 0.001 * (1.0 + 1e-12));
    }
}
