// core/metrics on synthetic series whose answers follow from their construction.
#include "core/metrics/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using rwp::metrics::Analyzer;
using rwp::metrics::Options;
using rwp::metrics::Sample;

namespace {

constexpr double kDt = 0.001; // 1 kHz

/// A first-order response to a reference pulse: alpha -> ref with time constant tau.
std::vector<Sample> firstOrderPulses(const std::vector<std::pair<double, double>>& pulses,
                                     double width, double tau, double duration) {
    std::vector<Sample> out;
    double alpha = 0.0;
    const auto n = static_cast<int>(std::lround(duration / kDt));
    for (int k = 0; k <= n; ++k) {
        Sample s;
        s.t = k * kDt;
        for (const auto& p : pulses) {
            if (s.t >= p.first - 1e-12 && s.t < p.first + width - 1e-12) {
                s.alphaRef = p.second;
            }
        }
        s.alpha = alpha;
        s.u = 0.1;
        s.uNom = 0.1;
        s.barrier = 1.0;
        out.push_back(s);
        alpha += (s.alphaRef - alpha) * (kDt / tau);
    }
    return out;
}

} // namespace

TEST(Metrics, FindsEveryPulseWithItsSignedAmplitudeAndOnOffTimes) {
    const auto series = firstOrderPulses({{1.0, 0.05}, {3.0, -0.04}, {5.0, 0.02}}, 0.5, 0.05, 7.0);
    const auto r = rwp::metrics::analyze(series);
    ASSERT_EQ(r.pulses.size(), 3u);
    EXPECT_EQ(r.run.pulses, 3u);
    EXPECT_DOUBLE_EQ(r.pulses[0].amplitude, 0.05);
    EXPECT_DOUBLE_EQ(r.pulses[1].amplitude, -0.04);
    EXPECT_NEAR(r.pulses[0].tOn, 1.0, 1e-9);
    EXPECT_NEAR(r.pulses[0].tOff, 1.5, 1e-9);
    EXPECT_NEAR(r.pulses[1].tOn, 3.0, 1e-9);
    // a window ends where the next pulse begins
    EXPECT_NEAR(r.pulses[0].tEnd, 3.0 - kDt, 1e-9);
    EXPECT_NEAR(r.pulses[2].tEnd, 7.0, 1e-9);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(r.pulses[static_cast<std::size_t>(i)].index, i + 1);
    }
}

TEST(Metrics, FirstOrderResponseHasNoOvershootAndSettlesAsTheExponentialPredicts) {
    // alpha(t) = A (1 - exp(-t/tau)) during the pulse, then decays back: within the 5 mrad band
    // of the reference once A exp(-t/tau) <= band during the pulse and again after the return
    const double A = 0.05;
    const double tau = 0.05;
    const double width = 1.0;
    const auto series = firstOrderPulses({{1.0, A}}, width, tau, 3.0);
    Options o;
    o.band = 0.005;
    const auto r = rwp::metrics::analyze(series, o);
    ASSERT_EQ(r.pulses.size(), 1u);
    const auto& p = r.pulses[0];
    EXPECT_DOUBLE_EQ(p.overshoot, 0.0);
    EXPECT_GT(p.peakRatio, 0.99);
    EXPECT_LE(p.peakRatio, 1.0);
    ASSERT_TRUE(p.settled);
    // the last out-of-band stretch is the return to rest after t = 2.0
    const double expected = width + tau * std::log(A / o.band);
    EXPECT_NEAR(p.settlingTime, expected, 3 * kDt);
}

TEST(Metrics, OvershootIsRelativeToTheAmplitudeAndInItsDirection) {
    // a negative pulse the response overshoots by 30 %
    std::vector<Sample> s;
    for (int k = 0; k <= 3000; ++k) {
        Sample x;
        x.t = k * kDt;
        x.alphaRef = (x.t >= 1.0 && x.t < 2.0) ? -0.02 : 0.0;
        x.alpha = x.alphaRef;
        if (std::fabs(x.t - 1.2) < 1e-9) {
            x.alpha = -0.026;
        }
        s.push_back(x);
    }
    const auto r = rwp::metrics::analyze(s);
    ASSERT_EQ(r.pulses.size(), 1u);
    EXPECT_NEAR(r.pulses[0].overshoot, 0.3, 1e-9);
    EXPECT_NEAR(r.pulses[0].peakRatio, 1.3, 1e-9);
    EXPECT_NEAR(r.pulses[0].peakAbsAlpha, 0.026, 1e-12);
    EXPECT_NEAR(r.pulses[0].tPeakAbsAlpha, 1.2, 1e-9);
    // out of band (6 mrad > 5 mrad) at 1.2 s only: settled from the next sample on
    EXPECT_TRUE(r.pulses[0].settled);
    EXPECT_NEAR(r.pulses[0].settlingTime, 0.2 + kDt, 1e-9);
}

TEST(Metrics, UnsettledWhenTheLastSampleIsOutsideTheBand) {
    auto series = firstOrderPulses({{1.0, 0.14}}, 5.0, 0.05, 2.0);
    for (auto& x : series) {
        x.alpha = std::min(x.alpha, 0.087); // a barrier keeps alpha below alpha_max
    }
    const auto r = rwp::metrics::analyze(series);
    ASSERT_EQ(r.pulses.size(), 1u);
    EXPECT_FALSE(r.pulses[0].settled);
    EXPECT_NEAR(r.pulses[0].peakRatio, 0.087 / 0.14, 1e-9);
    EXPECT_DOUBLE_EQ(r.pulses[0].overshoot, 0.0);
    EXPECT_NEAR(r.run.margin, 0.087 - 0.087, 1e-12);
}

TEST(Metrics, TimesIntegrateOverSampleIntervalsAndSkipGaps) {
    std::vector<Sample> s;
    for (int k = 0; k <= 1000; ++k) { // 0 .. 1 s
        Sample x;
        x.t = k * kDt;
        const bool mid = x.t >= 0.2 - 1e-12 && x.t < 0.5 - 1e-12; // 300 samples
        x.barrier = mid ? -0.01 : 0.5;
        x.u = mid ? 1.0 : 0.3;
        x.uNom = mid ? 1.7 : 0.3;   // saturated, but the filter did not change it
        x.cbfActive = x.t >= 0.7 - 1e-12 && x.t < 0.8 - 1e-12; // 100 samples
        s.push_back(x);
    }
    auto r = rwp::metrics::analyze(s);
    EXPECT_NEAR(r.run.timeUnsafe, 0.3, 1e-9);
    EXPECT_NEAR(r.run.timeSaturated, 0.3, 1e-9);
    EXPECT_NEAR(r.run.timeFiltered, 0.1, 1e-9);
    EXPECT_NEAR(r.run.minBarrier, -0.01, 1e-12);
    EXPECT_NEAR(r.run.peakAbsU, 1.0, 1e-12);
    EXPECT_EQ(r.run.pulses, 0u);
    EXPECT_EQ(r.run.samples, 1001u);
    // remove 0.3 .. 0.4 s and mark the hole: that tenth of a second is not counted
    std::vector<Sample> holed;
    for (const auto& x : s) {
        if (x.t > 0.3 + 1e-12 && x.t < 0.4 - 1e-12) {
            continue;
        }
        holed.push_back(x);
        if (std::fabs(x.t - 0.4) < 1e-9) {
            holed.back().gap = true;
        }
    }
    r = rwp::metrics::analyze(holed);
    EXPECT_NEAR(r.run.timeUnsafe, 0.2, 1e-9);
    EXPECT_EQ(r.run.gaps, 1u);
}

TEST(Metrics, FilterChangeCountsWhenUDiffersFromTheClampedNominal) {
    std::vector<Sample> s;
    for (int k = 0; k <= 100; ++k) {
        Sample x;
        x.t = k * kDt;
        x.uNom = 0.5;
        x.u = k < 50 ? 0.2 : 0.5; // changed without the active flag during the first half
        s.push_back(x);
    }
    const auto r = rwp::metrics::analyze(s);
    EXPECT_NEAR(r.run.timeFiltered, 0.05, 1e-9);
}

TEST(Metrics, IncrementalEqualsBatchAndReportsPulsesAsTheirWindowsClose) {
    const auto series = firstOrderPulses({{1.0, 0.05}, {3.0, -0.05}, {5.0, 0.05}, {7.0, -0.05}},
                                         0.3, 0.08, 9.0);
    Analyzer a;
    std::size_t finished = 0;
    for (const auto& x : series) {
        a.add(x);
        const auto done = a.takeFinished();
        for (const auto& p : done) {
            // a pulse is reported exactly when the next one starts
            EXPECT_NEAR(x.t, p.tEnd + kDt, 1e-9);
        }
        finished += done.size();
    }
    EXPECT_EQ(finished, 3u);
    rwp::metrics::PulseMetrics cur;
    ASSERT_TRUE(a.current(cur));
    EXPECT_EQ(cur.index, 4);
    a.finish();
    EXPECT_EQ(a.takeFinished().size(), 1u);
    const auto inc = a.report();
    const auto batch = rwp::metrics::analyze(series);
    ASSERT_EQ(inc.pulses.size(), batch.pulses.size());
    for (std::size_t i = 0; i < inc.pulses.size(); ++i) {
        EXPECT_EQ(inc.pulses[i].settlingTime, batch.pulses[i].settlingTime);
        EXPECT_EQ(inc.pulses[i].overshoot, batch.pulses[i].overshoot);
        EXPECT_EQ(inc.pulses[i].timeFiltered, batch.pulses[i].timeFiltered);
    }
    EXPECT_EQ(inc.run.peakAbsAlpha, batch.run.peakAbsAlpha);
}

TEST(Metrics, UStepsWhileTheFilterActsCountTicksNextToActiveOnesOnly) {
    // ticks every 1 ms; u steps of known size; the filter active on ticks 3..5
    //   tick:   0    1    2    3    4    5    6    7    8
    //   u:      0   0.1  0.2  0.9  0.2  0.3  0.35 1.0  1.0
    //   active: -    -    -    x    x    x    -    -    -
    // counted: 2->3 (0.7), 3->4 (0.7), 4->5 (0.1), 5->6 (0.05); not 6->7 (0.65: no active end)
    const double u[] = {0.0, 0.1, 0.2, 0.9, 0.2, 0.3, 0.35, 1.0, 1.0};
    std::vector<Sample> v;
    for (int k = 0; k < 9; ++k) {
        Sample s;
        s.t = 1e-3 * k;
        s.u = u[k];
        s.uNom = u[k] + 0.01 * k; // a new controller tick: u_nom changes
        s.cbfActive = k >= 3 && k <= 5;
        v.push_back(s);
    }
    const auto r = rwp::metrics::analyze(v);
    EXPECT_EQ(r.run.duActiveSteps, 4U);
    EXPECT_NEAR(r.run.duActiveMean, (0.7 + 0.7 + 0.1 + 0.05) / 4.0, 1e-12);
    EXPECT_NEAR(r.run.duActiveMax, 0.7, 1e-12);
    EXPECT_NEAR(r.run.duActiveP99, 0.7, 1e-12) << "nearest rank of 4 steps: the largest";
    EXPECT_EQ(r.run.duActiveOver, 2U);

    // the same run logged at 5x the controller rate (zero-order hold) gives the same steps,
    // and a gap before a sample drops the step into it
    std::vector<Sample> held;
    for (const Sample& s : v) {
        for (int j = 0; j < 5; ++j) {
            Sample h = s;
            h.t = s.t * 5.0 + 1e-3 * j;
            held.push_back(h);
        }
    }
    const auto rh = rwp::metrics::analyze(held);
    EXPECT_EQ(rh.run.duActiveSteps, 4U);
    EXPECT_NEAR(rh.run.duActiveMean, r.run.duActiveMean, 1e-12);
    v[4].gap = true;
    const auto rg = rwp::metrics::analyze(v);
    EXPECT_EQ(rg.run.duActiveSteps, 3U) << "no step across the gap before tick 4";
    // incremental equals batch, and the columns reach the CSV
    Analyzer a;
    for (const Sample& s : v) {
        a.add(s);
    }
    a.finish();
    EXPECT_EQ(a.report().run.duActiveSteps, rg.run.duActiveSteps);
    EXPECT_EQ(a.report().run.duActiveP99, rg.run.duActiveP99);
    EXPECT_NE(std::string(rwp::metrics::runCsvHeader()).find("du_active_p99_duty"), std::string::npos);
}

TEST(Metrics, CsvTablesHaveOneRowPerPulseAndTheHeaderColumnCount) {
    const auto series = firstOrderPulses({{1.0, 0.05}, {3.0, -0.05}}, 0.3, 0.05, 4.0);
    const auto r = rwp::metrics::analyze(series);
    const std::string csv = rwp::metrics::pulsesToCsv(r.pulses);
    std::vector<std::string> lines;
    std::size_t pos = 0;
    while (pos < csv.size()) {
        const std::size_t nl = csv.find('\n', pos);
        lines.push_back(csv.substr(pos, nl - pos));
        pos = nl + 1;
    }
    ASSERT_EQ(lines.size(), 3u);
    auto commas = [](const std::string& l) { return std::count(l.begin(), l.end(), ','); };
    EXPECT_EQ(commas(lines[1]), commas(lines[0]));
    EXPECT_EQ(commas(lines[2]), commas(lines[0]));
    EXPECT_EQ(lines[1].rfind("1,", 0), 0u);
    const std::string run = rwp::metrics::runToCsv(r.run);
    EXPECT_EQ(run.rfind(rwp::metrics::runCsvHeader(), 0), 0u);
    EXPECT_NE(rwp::metrics::reportToCsv(r).find("\n\npulses,"), std::string::npos);
}
