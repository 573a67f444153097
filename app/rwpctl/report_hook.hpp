#pragma once
/// rwpctl's report after an experiment: report.html and report.pdf in the output directory,
/// written by the lab report writer (device/report: rwp::report::writeReport) from the run's
/// recordings, with the experiment's description, result and identity.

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
    device::FirmwareIdentity identity;
    QString linkDescription;
    QString appVersion;
    QString studentName;             ///< student / group name at the top (may be empty)
};

/// @param written the files written (paths)
/// @return false with *error when the report could not be written
[[nodiscard]] bool writeExperimentReport(const ReportRequest& request, QStringList* written,
                                         QString* error);

} // namespace rwp::ctl
