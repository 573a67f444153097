#pragma once
/// rwpctl's report after an experiment: report.html and report.pdf in the output directory,
/// written by the lab report writer of device/ (writeReport) from the run's recordings.

#include "device/experiment.hpp"
#include "device/link.hpp"

#include <QString>
#include <QStringList>

namespace rwp::ctl {

struct ReportRequest {
    QString outputDir;
    QString title;
    device::Experiment experiment;
    device::ExperimentResult result;
    QStringList recordings;          ///< CSV paths, in run order
    device::FirmwareIdentity identity;
};

/// @param written the files written (paths)
/// @return false with *error when the report could not be written
[[nodiscard]] bool writeExperimentReport(const ReportRequest& request, QStringList* written,
                                         QString* error);

} // namespace rwp::ctl
