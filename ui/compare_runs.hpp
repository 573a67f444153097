#pragma once
/// The data of File > Compare...: runs (recordings, simulated runs in the recording format,
/// the live session) laid over each other on one time axis. A run keeps its samples, its
/// parameters (the file's '# param_initial' lines with every '# param' change before the first
/// pulse applied, or the live board's values in force) and its first reference pulse (as core/metrics finds
/// pulses) and its metrics, so it can be aligned at t = 0 or at that pulse. Plain Qt Core (no widgets).

#include "core/metrics/metrics.hpp"
#include "device/recording/csv_reader.hpp"
#include "device/links/link.hpp"
#include "device/recording/sample.hpp"
#include "ui/plot_history.hpp"

#include <QColor>
#include <QString>
#include <QStringList>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rwp::ui {

/// Where the runs are put on the common time axis.
enum class CompareAlign {
    Start = 0,      ///< t = 0 at each run's first sample
    FirstPulse = 1, ///< t = 0 at each run's first reference pulse (the start if it has none)
};

/// One run of a comparison.
struct CompareRun {
    QString path;  ///< file, or empty for the live session
    QString name;  ///< file name ("live session" for the session)
    std::vector<recording::Sample> samples;
    std::vector<recording::GapEvent> gaps;
    std::map<std::string, float> params; ///< name -> value in force at the start of the experiment
    std::string mode;                     ///< metadata "mode" (or the live mode), "" if unknown
    std::optional<double> firstPulse;     ///< time of the first reference pulse [s] (metrics' rule)
    metrics::Report metrics;              ///< per-pulse and whole-run metrics (core/metrics)
    [[nodiscard]] bool isLive() const { return path.isEmpty(); }
    /// Time of the first sample [s] (0 when empty).
    [[nodiscard]] double startTime() const { return samples.empty() ? 0.0 : samples.front().t_s; }
    /// What is subtracted from the run's times for an alignment [s].
    [[nodiscard]] double offset(CompareAlign align) const;
};

/// Reads a recording (recording::parseRecordingFile) into a run. @return false with *error
/// ("FILE: line N: what")
bool loadCompareRun(const QString& path, CompareRun& out, QString* error = nullptr);
/// The live session as a run: what the plot history holds and the values in force.
[[nodiscard]] CompareRun liveCompareRun(const PlotHistory& history, const recording::ParamTable& params);


/// Names of the parameters ("mode" among them) whose values are not the same in every run, in the
/// parameter table's order; a parameter known in some runs only counts as differing.
[[nodiscard]] QStringList differingParams(const std::vector<CompareRun>& runs);
/// "name=value" of the differing parameters of one run, comma separated ("gamma=5, u_max=0.8").
[[nodiscard]] QString differenceText(const CompareRun& run, const QStringList& names);

/// How run i of a comparison is drawn: an Okabe-Ito colour and a dash pattern, so that no two
/// of the first 35 runs look alike even without colour.
struct RunStyle {
    QColor color;
    Qt::PenStyle dash = Qt::SolidLine;
};
[[nodiscard]] RunStyle compareRunStyle(int index);

} // namespace rwp::ui
