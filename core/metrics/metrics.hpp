#pragma once
/// Per-pulse and whole-run metrics of a recorded or simulated run (docs/metrics.md).
/// Plain C++17, no Qt, no Eigen; host only (it allocates: one entry per finished pulse).
///
/// Input: a time series of metrics::Sample (recording::Sample and the simulator's log map onto it).
/// Pulse rule: the reference "rests" at Options::restingReference. A pulse is a maximal run of
/// consecutive samples whose |alpha_ref - rest| > Options::referenceTolerance; its amplitude is
/// the signed alpha_ref - rest of largest magnitude within that run. A pulse is *evaluated* over
/// its window: from its first sample up to (not including) the first sample of the next pulse,
/// or to the end of the run, so the return to rest belongs to the pulse it follows.
///
/// Time quantities (outside the safe set, saturated, filter active) integrate sample i over
/// [t_i, t_{i+1}); an interval that ends at a sample marked gap (samples missing before it) is
/// not counted, nor is the last sample (no next time).
///
/// Use analyze() on a whole series, or an Analyzer incrementally (the GUI's live table):
/// add() samples in time order, takeFinished() the pulses whose window closed, finish() at the end.

#include <cstddef>
#include <string>
#include <vector>

namespace rwp::metrics {

/// One sample of the series.
struct Sample {
    double t = 0.0;          ///< [s], non-decreasing
    double alpha = 0.0;      ///< pendulum angle [rad]
    double alphaRef = 0.0;   ///< reference [rad]
    double u = 0.0;          ///< applied (filtered) command [duty, -1..1]
    double uNom = 0.0;       ///< nominal command [duty]
    double barrier = 0.0;    ///< h(x) or B_d [-]; < 0 outside the safe set
    bool cbfActive = false;  ///< the barrier constraint was active
    /// The filter can change u at this tick: armed, no fault, in a CBF mode (issue 23). A tick
    /// without (disarmed or faulted: u = 0; LQR only: u = clamp(u_nom)) never counts as
    /// filtered, whatever cbfActive and u - u_nom say.
    bool filterCanAct = true;
    bool gap = false;        ///< samples are missing just before this one
};

/// A u step larger than this counts as large (duActiveOver) [duty].
inline constexpr double kLargeDuStep = 0.5;

struct Options {
    double band = 0.005;              ///< settling band around the reference [rad]
    double alphaMax = 0.087;          ///< safety bound for the margin [rad]
    double saturation = 1.0;          ///< |u| at or above this counts as saturated [duty]
    double restingReference = 0.0;    ///< the reference between pulses [rad]
    double referenceTolerance = 1e-6; ///< |alpha_ref - rest| above this is a pulse [rad]
    double filterEps = 1e-6;          ///< |u - clamp(u_nom)| above this: the filter changed u [duty]
};

/// What is measured over an interval (a pulse window or the whole run).
struct IntervalMetrics {
    double tStart = 0.0;         ///< first sample [s]
    double tEnd = 0.0;           ///< last sample [s]
    std::size_t samples = 0;
    std::size_t gaps = 0;        ///< samples marked gap (holes in the data)
    double peakAbsAlpha = 0.0;   ///< max |alpha| [rad]
    double tPeakAbsAlpha = 0.0;  ///< when [s]
    double margin = 0.0;         ///< alphaMax - peakAbsAlpha [rad]; < 0: the bound was crossed
    double minBarrier = 0.0;     ///< min barrier [-]
    double timeUnsafe = 0.0;     ///< time with barrier < 0 [s]
    double peakAbsU = 0.0;       ///< max |u| [duty]
    double timeSaturated = 0.0;  ///< time with |u| >= saturation [s]
    double timeFiltered = 0.0;   ///< time the safety filter changed u [s]
    /// u steps while the filter acts (issue 21): |u_k - u_{k-1}| between consecutive controller
    /// ticks of which at least one had cbf_active (the active ticks plus one either side). A
    /// sample with the same u and u_nom as the previous one continues that tick (a zero-order
    /// hold logged faster than the controller, as rwpsim's 1 ms log of a 20 ms controller) and
    /// is no step; no step is taken across a gap or a NaN.
    std::size_t duActiveSteps = 0;
    double duActiveMean = 0.0;   ///< their mean [duty] (0 when none)
    double duActiveP99 = 0.0;    ///< 99th percentile, nearest rank [duty]
    double duActiveMax = 0.0;    ///< the largest [duty]
    std::size_t duActiveOver = 0; ///< those > kLargeDuStep
    [[nodiscard]] double duration() const { return tEnd - tStart; }
};

/// One reference pulse.
struct PulseMetrics : IntervalMetrics {
    int index = 0;               ///< 1-based, in time order
    double tOn = 0.0;            ///< first sample of the pulse [s] (== tStart)
    double tOff = 0.0;           ///< first sample back at rest [s] (last sample of the pulse if none)
    double amplitude = 0.0;      ///< signed alpha_ref - rest of largest magnitude [rad]
    /// Largest excursion of alpha - rest in the pulse's direction over the window, divided by
    /// |amplitude| (1 = reached the reference exactly) [-].
    double peakRatio = 0.0;
    /// max(0, peakRatio - 1): how far alpha went beyond the reference, relative to it [-].
    double overshoot = 0.0;
    /// Time from tOn to the first sample after which |alpha - alpha_ref| <= band holds up to the
    /// end of the window [s]; valid only when settled.
    double settlingTime = 0.0;
    bool settled = false;        ///< the last sample of the window is within the band
};

/// The whole run.
struct RunMetrics : IntervalMetrics {
    std::size_t pulses = 0;
};

struct Report {
    Options options;
    std::vector<PulseMetrics> pulses;
    RunMetrics run;
};

/// Incremental computation: O(1) per sample, one allocation per finished pulse.
class Analyzer {
public:
    explicit Analyzer(const Options& options = {});
    /// Feed the next sample (t must not decrease; NaN fields are skipped for their metric).
    void add(const Sample& s);
    /// Close the pulse in progress (end of run). Further add() calls start a new run segment
    /// of the same analysis.
    void finish();
    /// Pulses whose window closed since the last call (moved out; also kept in report()).
    [[nodiscard]] std::vector<PulseMetrics> takeFinished();
    /// The pulse whose window is still open, if any (its numbers so far).
    [[nodiscard]] bool current(PulseMetrics& out) const;
    /// Everything so far: finished pulses and the whole-run numbers.
    [[nodiscard]] Report report() const;
    [[nodiscard]] const Options& options() const { return m_options; }

private:
    struct Acc {
        IntervalMetrics m;
        bool haveAlpha = false;
        bool haveBarrier = false;
        bool haveU = false;
        std::vector<double> duSteps; ///< the u steps while the filter acts (for the percentile)
        double duSum = 0.0;
    };
    struct OpenPulse {
        PulseMetrics p;
        Acc acc;
        bool inPulse = true;       ///< still in the reference pulse (not yet back at rest)
        bool haveExcursion = false;
        double peakExcursion = 0.0; ///< max sign(A) (alpha - rest) over the window [rad]
        bool lastOutOfBand = true;  ///< the newest sample was outside the band
    };
    void addPoint(Acc& a, const Sample& s) const;
    void addInterval(Acc& a, const Sample& from, double dt) const;
    static void addStep(Acc& a, double du);
    static void finishSteps(const Acc& a, IntervalMetrics& m);
    void closeOpen();
    [[nodiscard]] PulseMetrics finalize(const OpenPulse& op) const;
    [[nodiscard]] bool offRest(double alphaRef) const;

    Options m_options;
    Acc m_run;
    std::vector<PulseMetrics> m_done;
    std::size_t m_taken = 0;
    OpenPulse m_open;
    bool m_haveOpen = false;
    bool m_havePrev = false;
    Sample m_prev{};
};

/// All metrics of a whole series at once.
[[nodiscard]] Report analyze(const std::vector<Sample>& samples, const Options& options = {});

/// The pulse table as CSV (header + one row per pulse), numbers in SI units.
[[nodiscard]] std::string pulsesToCsv(const std::vector<PulseMetrics>& pulses);
/// The whole-run table as CSV (header + one row).
[[nodiscard]] std::string runToCsv(const RunMetrics& run);
/// Both tables in one CSV file: the pulse table, an empty line, the run table.
[[nodiscard]] std::string reportToCsv(const Report& report);
/// Column names of the pulse CSV, comma-separated.
[[nodiscard]] const char* pulseCsvHeader();
[[nodiscard]] const char* runCsvHeader();

} // namespace rwp::metrics
