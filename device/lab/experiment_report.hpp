#pragma once
/// The lab report of an experiment run: report.html and report.pdf in the output directory,
/// written by the lab report writer (device/report: rwp::report::writeReport) from the run's
/// recordings (each labelled by its repeat values, "gamma = 5"), with the experiment's
/// description, its result (and which file an abort closed), the firmware identity and versions.
/// Part of rwp_lab (Qt Gui through rwp_report; never Widgets): rwpctl uses it, and the GUI can.

#include "device/lab/experiment.hpp"
#include "device/links/link.hpp"

#include <QString>
#include <QStringList>

#include <functional>

namespace rwp::lab {

struct ExperimentReportRequest {
    QString outputDir;               ///< report.html and report.pdf go here
    QString title;                   ///< empty: the experiment's title (or name)
    Experiment experiment;
    ExperimentResult result;
    links::FirmwareIdentity identity;
    QString linkDescription;
    QString appVersion;
    QString studentName;             ///< student / group name at the top (may be empty)
    /// Asked before each run is written (optional): true stops, and no report file is left.
    std::function<bool()> cancelled;
};

/// @param written the files written (complete files only)
/// @return false with *error when the report could not be written
[[nodiscard]] bool writeExperimentReport(const ExperimentReportRequest& request, QStringList* written,
                                         QString* error);

} // namespace rwp::lab
