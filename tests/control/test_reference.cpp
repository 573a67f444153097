#include "core/control/reference.hpp"
#include "core/control/saturation.hpp"

#include <gtest/gtest.h>

using rwp::control::PeriodicPulses;
using rwp::control::PulseTrain;
using rwp::control::Reference;

TEST(Reference, PulseTrainIsHalfOpenAndAdds) {
    PulseTrain<double, 4> t;
    EXPECT_TRUE(t.add(1.0, 0.5, 0.1));
    EXPECT_TRUE(t.add(1.25, 0.5, 0.2)); // overlaps the first
    EXPECT_EQ(t.value(0.999), 0.0);
    EXPECT_EQ(t.value(1.0), 0.1);
    EXPECT_DOUBLE_EQ(t.value(1.3), 0.3);
    EXPECT_EQ(t.value(1.5), 0.2);
    EXPECT_EQ(t.value(1.75), 0.0);
}

TEST(Reference, PulseTrainRejectsBadPulsesAndOverflow) {
    PulseTrain<float, 2> t;
    EXPECT_FALSE(t.add(0.0f, 0.0f, 1.0f)); // zero width
    EXPECT_FALSE(t.add(0.0f, -1.0f, 1.0f));
    EXPECT_TRUE(t.add(0.0f, 1.0f, 1.0f));
    EXPECT_TRUE(t.add(2.0f, 1.0f, 1.0f));
    EXPECT_FALSE(t.add(4.0f, 1.0f, 1.0f)); // full
    EXPECT_EQ(t.count(), 2);
}

TEST(Reference, PaperPulseTrain) {
    const auto t = rwp::control::paperPulseTrain<double>();
    EXPECT_EQ(t.count(), 4);
    EXPECT_EQ(t.value(1.9), 0.0);
    EXPECT_EQ(t.value(2.1), 0.14);
    EXPECT_EQ(t.value(2.25), 0.0);
    EXPECT_EQ(t.value(4.1), -0.14);
    EXPECT_EQ(t.value(6.1), 0.14);
    EXPECT_EQ(t.value(8.19), -0.14);
    EXPECT_EQ(t.value(8.21), 0.0);
}

TEST(Reference, PeriodicAlternatesAndStops) {
    PeriodicPulses<double> p;
    p.period = 2.0;
    p.width = 0.2;
    p.amplitude = 0.14;
    p.start = 2.0;
    p.alternate = true;
    p.count = 4;
    EXPECT_EQ(p.value(1.0), 0.0);
    EXPECT_EQ(p.value(2.1), 0.14);
    EXPECT_EQ(p.value(3.0), 0.0);
    EXPECT_EQ(p.value(4.1), -0.14);
    EXPECT_EQ(p.value(6.1), 0.14);
    EXPECT_EQ(p.value(8.1), -0.14);
    EXPECT_EQ(p.value(10.1), 0.0); // count reached
    p.count = 0;
    EXPECT_EQ(p.value(10.1), 0.14);
    p.alternate = false;
    EXPECT_EQ(p.value(4.1), 0.14);
    // same as the explicit paper train at every millisecond
    p.alternate = true;
    p.count = 4;
    const auto train = rwp::control::paperPulseTrain<double>();
    for (int k = 0; k < 10000; ++k) {
        const double t = 0.001 * k + 0.0005;
        ASSERT_EQ(p.value(t), train.value(t)) << t;
    }
}

TEST(Reference, ReferenceDispatch) {
    Reference<double> r;
    EXPECT_EQ(r.value(2.1), 0.0);
    r.setTrain(rwp::control::paperPulseTrain<double>());
    EXPECT_EQ(r.value(2.1), 0.14);
    PeriodicPulses<double> p;
    p.amplitude = 0.5;
    r.setPeriodic(p);
    EXPECT_EQ(r.value(2.1), 0.5);
    r.setZero();
    EXPECT_EQ(r.value(2.1), 0.0);
}

TEST(Saturation, ClampsAndKillsNaN) {
    using rwp::control::saturate;
    EXPECT_EQ(saturate(0.5, 1.0), 0.5);
    EXPECT_EQ(saturate(1.5, 1.0), 1.0);
    EXPECT_EQ(saturate(-1.5, 1.0), -1.0);
    EXPECT_EQ(saturate(std::numeric_limits<double>::quiet_NaN(), 1.0), 0.0);
    EXPECT_EQ(saturate(std::numeric_limits<float>::infinity(), 1.0f), 1.0f);
}
