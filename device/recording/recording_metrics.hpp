#pragma once
/// core/metrics on recordings: recording::Sample -> metrics::Sample, and the options a recording
/// implies (alpha_max and u_max from its '# param_initial' lines). Plain C++17, no Qt.

#include "core/metrics/metrics.hpp"
#include "device/recording/csv_reader.hpp"
#include "device/recording/sample.hpp"

namespace rwp::recording {

/// The fields the metrics read; gap is set when the sample follows a hole.
[[nodiscard]] metrics::Sample toMetricsSample(const Sample& s);

/// base with alphaMax = param alpha_max and saturation = param u_max when the recording has them.
[[nodiscard]] metrics::Options metricsOptionsFor(const Recording& r,
                                                 const metrics::Options& base = {});

/// Per-pulse and whole-run metrics of a recording with the given options.
[[nodiscard]] metrics::Report analyzeRecording(const Recording& r, const metrics::Options& options);

} // namespace rwp::recording
