#include "app/rwpctl/report_hook.hpp"

namespace rwp::ctl {

bool writeExperimentReport(const ReportRequest& /*request*/, QStringList* written, QString* error) {
    // TODO(issue 12): call the lab report writer (device/report.hpp, branch labcore) once it is
    // merged; until then rwpctl says so and exits 4, and tests/app/test_rwpctl.py fails on the
    // missing report.html / report.pdf.
    if (written != nullptr) {
        written->clear();
    }
    if (error != nullptr) {
        *error = QStringLiteral("the lab report writer is not in this build yet (TODO: issue 12)");
    }
    return false;
}

} // namespace rwp::ctl
