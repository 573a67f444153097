// PlotHistory: the bounded store + min/max pyramid the plots are drawn from.
#include "ui/plot_history.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace {

using rwp::recording::Sample;
using rwp::ui::Channel;
using rwp::ui::PlotHistory;
using rwp::ui::PlotPoint;

constexpr double kDt = 0.001; // 1 kHz telemetry

Sample sampleAt(std::uint64_t i) {
    Sample s;
    s.t_s = static_cast<double>(i) * kDt;
    s.tick = static_cast<std::uint32_t>(i);
    s.alpha = static_cast<float>(std::sin(0.37 * static_cast<double>(i)) * 0.1 + 0.0001 * static_cast<double>(i % 1000));
    s.u = static_cast<float>(static_cast<double>(i % 7) * 0.1);
    s.cbfActive = (i / 500) % 4 == 1; // active for 0.5 s every 2 s
    s.supervisor = rwp::protocol::SupervisorState::Armed; // where the filter can act at all
    s.mode = rwp::protocol::ControlMode::LqrContinuousCbf;
    return s;
}

void fill(PlotHistory& h, std::uint64_t n, std::uint64_t from = 0) {
    for (std::uint64_t i = from; i < from + n; ++i) {
        (void)h.append(sampleAt(i));
    }
}

/// Exact min/max per column, by brute force, for comparison.
void bruteColumns(const PlotHistory& h, double t0, double t1, int columns, std::vector<double>& lo,
                  std::vector<double>& hi) {
    lo.assign(static_cast<std::size_t>(columns), std::numeric_limits<double>::infinity());
    hi.assign(static_cast<std::size_t>(columns), -std::numeric_limits<double>::infinity());
    const double dt = (t1 - t0) / columns;
    for (std::uint64_t i = h.store().firstIndex(); i < h.store().endIndex(); ++i) {
        const Sample& s = h.store().at(i);
        if (s.t_s < t0 || s.t_s > t1) continue;
        const auto c = static_cast<std::size_t>(std::min(columns - 1, static_cast<int>((s.t_s - t0) / dt)));
        lo[c] = std::min(lo[c], static_cast<double>(s.alpha));
        hi[c] = std::max(hi[c], static_cast<double>(s.alpha));
    }
}

TEST(PlotHistory, KeepsTwelveMinutesAtOneKilohertz) {
    PlotHistory h;
    EXPECT_GE(h.store().capacity(), 600000u); // >= 10 min at 1 kHz
    fill(h, 730000);
    EXPECT_EQ(h.store().size(), h.store().capacity());
    EXPECT_NEAR(h.lastTime() - h.firstTime(), 719.999, 1e-6);
}

TEST(PlotHistory, FewSamplesAreReturnedRaw) {
    PlotHistory h(10000);
    fill(h, 1000);
    std::vector<PlotPoint> out;
    const std::size_t n = h.decimate(Channel::Alpha, 0.2, 0.4, 800, 1.0, out);
    EXPECT_EQ(n, 201u);
    ASSERT_EQ(out.size(), 203u); // + one sample each side of the window
    EXPECT_DOUBLE_EQ(out[1].t, 0.2);
    EXPECT_FLOAT_EQ(static_cast<float>(out[1].v), sampleAt(200).alpha);
}

TEST(PlotHistory, DecimationIsBoundedByColumnsAndKeepsExtremes) {
    PlotHistory h(720000);
    fill(h, 600000);
    std::vector<PlotPoint> out;
    const int columns = 900;
    for (double window : {10.0, 60.0, 599.0}) {
        const double t1 = h.lastTime();
        const double t0 = t1 - window;
        const std::size_t n = h.decimate(Channel::Alpha, t0, t1, columns, 1.0, out);
        EXPECT_GT(n, static_cast<std::size_t>(window * 999));
        EXPECT_LE(out.size(), static_cast<std::size_t>(2 * columns + 2)) << window;
        // The decimated series holds the window's global extremes exactly (min/max, not samples).
        double lo = 1e9, hi = -1e9;
        for (const PlotPoint& p : out) {
            if (p.t >= t0 && p.t <= t1) { // not the neighbours outside the window
                lo = std::min(lo, p.v);
                hi = std::max(hi, p.v);
            }
        }
        std::vector<double> blo, bhi;
        bruteColumns(h, t0, t1, columns, blo, bhi);
        EXPECT_DOUBLE_EQ(lo, *std::min_element(blo.begin(), blo.end())) << window;
        EXPECT_DOUBLE_EQ(hi, *std::max_element(bhi.begin(), bhi.end())) << window;
    }
}

TEST(PlotHistory, ScaleConvertsUnits) {
    PlotHistory h(1000);
    fill(h, 100);
    std::vector<PlotPoint> rad, deg;
    (void)h.decimate(Channel::Alpha, 0.0, 0.1, 500, 1.0, rad);
    (void)h.decimate(Channel::Alpha, 0.0, 0.1, 500, 57.29577951308232, deg);
    ASSERT_EQ(rad.size(), deg.size());
    for (std::size_t i = 0; i < rad.size(); ++i) {
        EXPECT_NEAR(deg[i].v, rad[i].v * 57.29577951308232, 1e-9);
    }
}

TEST(PlotHistory, FlagSegmentsCoverActiveTimes) {
    PlotHistory h(100000);
    fill(h, 10000); // 10 s; active on [0.5, 1), [2.5, 3), ...
    std::vector<PlotPoint> out;
    (void)h.decimateFlag(Channel::CbfActive, 0.0, 10.0, 1000, 1.1, out);
    int segments = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
        if (std::isnan(out[i].v)) ++segments;
    }
    EXPECT_EQ(segments, 5); // 5 active intervals in 10 s, each closed by a NaN point
    for (const PlotPoint& p : out) {
        if (!std::isnan(p.v)) {
            const double phase = std::fmod(p.t, 2.0);
            EXPECT_TRUE(phase >= 0.49 && phase <= 1.01) << p.t;
        }
    }
}

// Issue 23: the "filter changed u" strip shows only ticks where the filter can act: the same
// flags while disarmed, or in LQR only, draw nothing.
TEST(PlotHistory, FlagStripIsEmptyWhereTheFilterCannotAct) {
    for (int variant = 0; variant < 2; ++variant) {
        PlotHistory h(100000);
        for (std::uint64_t i = 0; i < 10000; ++i) {
            Sample s = sampleAt(i);
            if (variant == 0) {
                s.supervisor = rwp::protocol::SupervisorState::Disarmed;
            } else {
                s.mode = rwp::protocol::ControlMode::LqrOnly;
            }
            (void)h.append(s);
        }
        std::vector<PlotPoint> out;
        (void)h.decimateFlag(Channel::CbfActive, 0.0, 10.0, 1000, 1.1, out);
        for (const PlotPoint& p : out) {
            EXPECT_TRUE(std::isnan(p.v) || p.v < 0.5) << "variant " << variant << " t = " << p.t;
        }
    }
}

TEST(PlotHistory, ClockRestartClearsHistory) {
    PlotHistory h(1000);
    fill(h, 500);
    Sample s;
    s.t_s = 0.0001;
    EXPECT_TRUE(h.append(s));
    EXPECT_EQ(h.store().size(), 1u);
    EXPECT_DOUBLE_EQ(h.firstTime(), 0.0001);
    // and the pyramid restarted too: a full-history query sees only the new sample
    std::vector<PlotPoint> out;
    (void)h.decimate(Channel::Alpha, 0.0, 1.0, 10, 1.0, out);
    EXPECT_EQ(out.size(), 1u);
}

} // namespace
