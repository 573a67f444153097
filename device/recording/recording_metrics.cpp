#include "device/recording/recording_metrics.hpp"

namespace rwp::recording {

metrics::Sample toMetricsSample(const Sample& s) {
    metrics::Sample m;
    m.t = s.t_s;
    m.alpha = static_cast<double>(s.alpha);
    m.alphaRef = static_cast<double>(s.alphaRef);
    m.u = static_cast<double>(s.u);
    m.uNom = static_cast<double>(s.uNom);
    m.barrier = static_cast<double>(s.barrier);
    m.cbfActive = s.cbfActive;
    m.filterCanAct = filterCanAct(s);
    m.gap = s.gap || s.lostBefore > 0;
    return m;
}

metrics::Options metricsOptionsFor(const Recording& r, const metrics::Options& base) {
    metrics::Options o = base;
    o.alphaMax = r.initialParam("alpha_max", base.alphaMax);
    o.saturation = r.initialParam("u_max", base.saturation);
    return o;
}

metrics::Report analyzeRecording(const Recording& r, const metrics::Options& options) {
    metrics::Analyzer a(options);
    for (const Sample& s : r.samples) {
        a.add(toMetricsSample(s));
    }
    a.finish();
    return a.report();
}

} // namespace rwp::recording
