#include "core/metrics/metrics.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <utility>

namespace rwp::metrics {
namespace {

void appendNumber(std::string& out, double v) {
    if (!std::isfinite(v)) {
        out += "nan";
        return;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v);
    out.append(buf, r.ptr);
}

void appendInterval(std::string& out, const IntervalMetrics& m) {
    for (const double v : {m.tStart, m.tEnd, m.peakAbsAlpha, m.tPeakAbsAlpha, m.margin,
                           m.minBarrier, m.timeUnsafe, m.peakAbsU, m.timeSaturated,
                           m.timeFiltered}) {
        out.push_back(',');
        appendNumber(out, v);
    }
    out.push_back(',');
    out += std::to_string(m.samples);
    out.push_back(',');
    out += std::to_string(m.gaps);
    out.push_back(',');
    out += std::to_string(m.duActiveSteps);
    for (const double v : {m.duActiveMean, m.duActiveP99, m.duActiveMax}) {
        out.push_back(',');
        appendNumber(out, v);
    }
    out.push_back(',');
    out += std::to_string(m.duActiveOver);
}

constexpr const char* kIntervalColumns =
    "t_start_s,t_end_s,peak_abs_alpha_rad,t_peak_abs_alpha_s,margin_rad,min_barrier,"
    "time_unsafe_s,peak_abs_u_duty,time_saturated_s,time_filtered_s,samples,gaps,"
    "du_active_steps,du_active_mean_duty,du_active_p99_duty,du_active_max_duty,du_active_over_0p5";

} // namespace

Analyzer::Analyzer(const Options& options) : m_options(options) {}

bool Analyzer::offRest(double alphaRef) const {
    return std::isfinite(alphaRef) &&
           std::fabs(alphaRef - m_options.restingReference) > m_options.referenceTolerance;
}

void Analyzer::addPoint(Acc& a, const Sample& s) const {
    IntervalMetrics& m = a.m;
    if (m.samples == 0) {
        m.tStart = s.t;
    }
    m.tEnd = s.t;
    ++m.samples;
    if (s.gap) {
        ++m.gaps;
    }
    if (std::isfinite(s.alpha) && (!a.haveAlpha || std::fabs(s.alpha) > m.peakAbsAlpha)) {
        m.peakAbsAlpha = std::fabs(s.alpha);
        m.tPeakAbsAlpha = s.t;
        a.haveAlpha = true;
    }
    if (std::isfinite(s.barrier) && (!a.haveBarrier || s.barrier < m.minBarrier)) {
        m.minBarrier = s.barrier;
        a.haveBarrier = true;
    }
    if (std::isfinite(s.u) && (!a.haveU || std::fabs(s.u) > m.peakAbsU)) {
        m.peakAbsU = std::fabs(s.u);
        a.haveU = true;
    }
    m.margin = m_options.alphaMax - m.peakAbsAlpha;
}

void Analyzer::addInterval(Acc& a, const Sample& from, double dt) const {
    IntervalMetrics& m = a.m;
    if (from.barrier < 0.0) { // NaN compares false: not counted
        m.timeUnsafe += dt;
    }
    if (std::fabs(from.u) >= m_options.saturation) {
        m.timeSaturated += dt;
    }
    const double sat = m_options.saturation;
    const double uNomClamped = std::clamp(from.uNom, -sat, sat);
    if (from.filterCanAct && (from.cbfActive || std::fabs(from.u - uNomClamped) > m_options.filterEps)) {
        m.timeFiltered += dt;
    }
}

void Analyzer::addStep(Acc& a, double du) {
    a.duSteps.push_back(du);
    a.duSum += du;
    IntervalMetrics& m = a.m;
    m.duActiveSteps = a.duSteps.size();
    m.duActiveMax = du > m.duActiveMax ? du : m.duActiveMax;
    m.duActiveOver += du > kLargeDuStep ? 1U : 0U;
    m.duActiveMean = a.duSum / static_cast<double>(a.duSteps.size());
}

void Analyzer::finishSteps(const Acc& a, IntervalMetrics& m) {
    if (a.duSteps.empty()) {
        m.duActiveP99 = 0.0;
        return;
    }
    std::vector<double> v = a.duSteps;
    const std::size_t n = v.size();
    auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n)));
    rank = std::min(std::max<std::size_t>(rank, 1U), n);
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(rank - 1), v.end());
    m.duActiveP99 = v[rank - 1];
}

void Analyzer::add(const Sample& s) {
    // 1. the interval [prev.t, s.t) belongs to the previous sample (and to its window)
    if (m_havePrev && !s.gap) {
        const double dt = s.t - m_prev.t;
        if (std::isfinite(dt) && dt > 0.0) {
            addInterval(m_run, m_prev, dt);
            if (m_haveOpen) {
                addInterval(m_open.acc, m_prev, dt);
            }
        }
    }
    // 1b. the u step from the previous controller tick, while the filter acts
    bool step = false;
    double du = 0.0;
    if (m_havePrev && !s.gap && std::isfinite(s.u) && std::isfinite(m_prev.u) &&
        ((s.filterCanAct && s.cbfActive) || (m_prev.filterCanAct && m_prev.cbfActive))) {
        const bool held = s.u == m_prev.u && s.uNom == m_prev.uNom;
        if (!held) {
            step = true;
            du = std::fabs(s.u - m_prev.u);
            addStep(m_run, du);
        }
    }
    // 2. does s start a pulse?
    const bool off = offRest(s.alphaRef);
    if (off && (!m_haveOpen || !m_open.inPulse)) {
        closeOpen();
        m_open = OpenPulse{};
        m_open.p.index = static_cast<int>(m_done.size()) + 1;
        m_open.p.tOn = s.t;
        m_open.p.tOff = s.t;
        m_haveOpen = true;
    }
    // 3. the sample's own values
    addPoint(m_run, s);
    if (m_haveOpen) {
        OpenPulse& op = m_open;
        addPoint(op.acc, s);
        if (step) {
            addStep(op.acc, du);
        }
        if (op.inPulse) {
            if (off) {
                const double a = s.alphaRef - m_options.restingReference;
                if (std::fabs(a) > std::fabs(op.p.amplitude)) {
                    op.p.amplitude = a;
                }
                op.p.tOff = s.t;
            } else {
                op.inPulse = false;
                op.p.tOff = s.t;
            }
        }
        if (std::isfinite(s.alpha) && op.p.amplitude != 0.0) {
            const double exc = (op.p.amplitude > 0.0 ? 1.0 : -1.0) *
                               (s.alpha - m_options.restingReference);
            if (!op.haveExcursion || exc > op.peakExcursion) {
                op.peakExcursion = exc;
                op.haveExcursion = true;
            }
        }
        const double err = std::fabs(s.alpha - s.alphaRef);
        const bool out = !(err <= m_options.band); // NaN counts as outside
        if (!out && op.lastOutOfBand) {
            op.p.settlingTime = s.t - op.p.tOn;
        }
        op.lastOutOfBand = out;
    }
    m_prev = s;
    m_havePrev = true;
}

PulseMetrics Analyzer::finalize(const OpenPulse& op) const {
    PulseMetrics p = op.p;
    static_cast<IntervalMetrics&>(p) = op.acc.m;
    finishSteps(op.acc, p);
    const double amp = std::fabs(p.amplitude);
    p.peakRatio = (amp > 0.0 && op.haveExcursion) ? op.peakExcursion / amp : 0.0;
    p.overshoot = std::max(0.0, p.peakRatio - 1.0);
    p.settled = !op.lastOutOfBand;
    if (!p.settled) {
        p.settlingTime = 0.0;
    }
    return p;
}

void Analyzer::closeOpen() {
    if (m_haveOpen) {
        m_done.push_back(finalize(m_open));
        m_haveOpen = false;
    }
}

void Analyzer::finish() {
    closeOpen();
    m_havePrev = false;
}

std::vector<PulseMetrics> Analyzer::takeFinished() {
    std::vector<PulseMetrics> out(m_done.begin() + static_cast<std::ptrdiff_t>(m_taken),
                                  m_done.end());
    m_taken = m_done.size();
    return out;
}

bool Analyzer::current(PulseMetrics& out) const {
    if (!m_haveOpen) {
        return false;
    }
    out = finalize(m_open);
    return true;
}

Report Analyzer::report() const {
    Report r;
    r.options = m_options;
    r.pulses = m_done;
    static_cast<IntervalMetrics&>(r.run) = m_run.m;
    finishSteps(m_run, r.run);
    r.run.pulses = m_done.size();
    return r;
}

Report analyze(const std::vector<Sample>& samples, const Options& options) {
    Analyzer a(options);
    for (const Sample& s : samples) {
        a.add(s);
    }
    a.finish();
    return a.report();
}

const char* pulseCsvHeader() {
    static const std::string h =
        std::string("pulse,t_on_s,t_off_s,amplitude_rad,peak_ratio,overshoot,settled,"
                    "settling_time_s,") +
        kIntervalColumns;
    return h.c_str();
}

const char* runCsvHeader() {
    static const std::string h = std::string("pulses,") + kIntervalColumns;
    return h.c_str();
}

std::string pulsesToCsv(const std::vector<PulseMetrics>& pulses) {
    std::string out = pulseCsvHeader();
    out.push_back('\n');
    for (const PulseMetrics& p : pulses) {
        out += std::to_string(p.index);
        for (const double v : {p.tOn, p.tOff, p.amplitude, p.peakRatio, p.overshoot}) {
            out.push_back(',');
            appendNumber(out, v);
        }
        out += p.settled ? ",1," : ",0,";
        if (p.settled) {
            appendNumber(out, p.settlingTime);
        }
        appendInterval(out, p);
        out.push_back('\n');
    }
    return out;
}

std::string runToCsv(const RunMetrics& run) {
    std::string out = runCsvHeader();
    out.push_back('\n');
    out += std::to_string(run.pulses);
    appendInterval(out, run);
    out.push_back('\n');
    return out;
}

std::string reportToCsv(const Report& report) {
    return pulsesToCsv(report.pulses) + "\n" + runToCsv(report.run);
}

} // namespace rwp::metrics
