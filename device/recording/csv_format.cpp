#include "device/recording/csv_format.hpp"

#include <cstdio>

namespace rwp::recording {

const char* toString(GapReason r) {
    switch (r) {
    case GapReason::Queue:
        return "queue";
    case GapReason::Link:
        return "link";
    case GapReason::LinkDown:
        return "link_down";
    }
    return "?";
}

double RecordingSummary::coverage() const {
    const double total = static_cast<double>(samples) + static_cast<double>(framesLost) +
                         static_cast<double>(queueDropped) + static_cast<double>(missingFrames) +
                         static_cast<double>(unwritten);
    return total > 0.0 ? static_cast<double>(samples) / total : 0.0;
}

std::string RecordingSummary::toText() const {
    char buf[512];
    std::snprintf(buf, sizeof(buf),
                  "%.3f s recorded, %llu samples; the link lost %llu frames (%llu gaps) and "
                  "rejected %llu damaged frames; the recorder dropped %llu samples (%llu gaps); "
                  "the file covers %.1f %% of the run.",
                  samples > 0 ? lastT - firstT : 0.0, static_cast<unsigned long long>(samples),
                  static_cast<unsigned long long>(framesLost),
                  static_cast<unsigned long long>(linkGaps),
                  static_cast<unsigned long long>(framesRejected),
                  static_cast<unsigned long long>(queueDropped),
                  static_cast<unsigned long long>(queueGaps), 100.0 * coverage());
    std::string o = buf;
    if (linkDowns > 0) {
        std::snprintf(buf, sizeof(buf),
                      " The link was lost %llu time(s), %.3f s without it (about %llu frames missing).",
                      static_cast<unsigned long long>(linkDowns), linkDownSeconds,
                      static_cast<unsigned long long>(missingFrames));
        o += buf;
    }
    if (unwritten > 0) {
        std::snprintf(buf, sizeof(buf), " %llu samples received after the write error are not in the file.",
                      static_cast<unsigned long long>(unwritten));
        o += buf;
    }
    if (writeFailed) {
        o += " WRITE ERROR: " + (writeError.empty() ? std::string("unknown") : writeError);
    }
    return o;
}

} // namespace rwp::recording
