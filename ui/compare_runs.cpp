#include "ui/compare_runs.hpp"

#include "core/protocol/params.hpp"
#include "device/recording/recording_metrics.hpp"
#include "ui/palette.hpp"
#include "ui/plain_words.hpp"

#include <QCoreApplication>
#include <QFileInfo>

#include <array>
#include <cmath>

namespace rwp::ui {

double CompareRun::offset(CompareAlign align) const {
    if (align == CompareAlign::FirstPulse && firstPulse) {
        return *firstPulse;
    }
    return startTime();
}

namespace {
/// The first pulse by the metrics' own pulse rule (one rule for the tables and the alignment).
std::optional<double> firstPulseOf(const metrics::Report& r) {
    if (r.pulses.empty()) {
        return std::nullopt;
    }
    return r.pulses.front().tOn;
}
} // namespace

bool loadCompareRun(const QString& path, CompareRun& out, QString* error) {
    recording::Recording rec;
    recording::CsvError err;
    if (!recording::parseRecordingFile(path.toStdString(), rec, err)) {
        if (error != nullptr) {
            *error = QString::fromStdString(err.toString(path.toStdString()));
        }
        return false;
    }
    if (rec.samples.empty()) {
        if (error != nullptr) {
            *error = QCoreApplication::translate("rwp::ui::CompareRuns", "%1: the recording holds no samples").arg(path);
        }
        return false;
    }
    out = CompareRun();
    out.metrics = recording::analyzeRecording(rec, recording::metricsOptionsFor(rec));
    out.path = path;
    out.name = QFileInfo(path).fileName();
    out.samples = std::move(rec.samples);
    out.gaps = std::move(rec.gaps);
    out.mode = rec.meta("mode");
    out.firstPulse = firstPulseOf(out.metrics);
    for (const auto& p : rec.initialParams) {
        out.params[p.first] = p.second;
    }
    // changes made before the experiment started (before the first pulse) are part of its set-up
    const double until = out.firstPulse.value_or(out.startTime());
    for (const recording::ParamEvent& e : rec.params) {
        if (e.t_s <= until) {
            out.params[e.name] = e.value;
        }
    }
    return true;
}

CompareRun liveCompareRun(const PlotHistory& history, const recording::ParamTable& params) {
    CompareRun run;
    run.name = QCoreApplication::translate("rwp::ui::CompareRuns", "live session");
    const recording::SampleStore& store = history.store();
    run.samples.reserve(store.size());
    for (std::uint64_t i = store.firstIndex(); i < store.endIndex(); ++i) {
        run.samples.push_back(store.at(i));
    }
    for (std::size_t i = 0; i < protocol::kParamCount; ++i) {
        if (params.known[i]) {
            run.params[protocol::kParamTable[i].name] = params.values[i];
        }
    }
    if (!run.samples.empty()) {
        run.mode = modeSlug(run.samples.back().mode).toStdString();
    }
    metrics::Options opt;
    if (const std::optional<float> am = params.value(protocol::ParamId::AlphaMax)) {
        opt.alphaMax = static_cast<double>(*am);
    }
    if (const std::optional<float> um = params.value(protocol::ParamId::UMax)) {
        opt.saturation = static_cast<double>(*um);
    }
    std::vector<metrics::Sample> ms;
    ms.reserve(run.samples.size());
    for (const recording::Sample& s : run.samples) {
        ms.push_back(recording::toMetricsSample(s));
    }
    run.metrics = metrics::analyze(ms, opt);
    run.firstPulse = firstPulseOf(run.metrics);
    return run;
}

QStringList differingParams(const std::vector<CompareRun>& runs) {
    QStringList out;
    if (runs.size() < 2) {
        return out;
    }
    auto differs = [&runs](const std::string& name) {
        const auto first = runs.front().params.find(name);
        for (const CompareRun& r : runs) {
            const auto it = r.params.find(name);
            const bool haveFirst = first != runs.front().params.end();
            if ((it != r.params.end()) != haveFirst) {
                return true;
            }
            if (haveFirst && it->second != first->second) {
                return true;
            }
        }
        return false;
    };
    for (std::size_t i = 0; i < protocol::kParamCount; ++i) {
        const std::string name = protocol::kParamTable[i].name;
        if (differs(name)) {
            out << QString::fromStdString(name);
        }
    }
    return out;
}

QString differenceText(const CompareRun& run, const QStringList& names) {
    QStringList parts;
    for (const QString& n : names) {
        const auto it = run.params.find(n.toStdString());
        if (n == QLatin1String("mode") && it != run.params.end()) {
            const int m = static_cast<int>(std::lround(it->second));
            parts << QStringLiteral("mode=%1").arg(m >= 0 && m <= 2 ? modeText(static_cast<protocol::ControlMode>(m))
                                                                    : QString::number(m));
            continue;
        }
        parts << (it != run.params.end() ? QStringLiteral("%1=%2").arg(n).arg(static_cast<double>(it->second), 0, 'g', 6)
                                         : QCoreApplication::translate("rwp::ui::CompareRuns", "%1 not recorded").arg(n));
    }
    return parts.join(QStringLiteral(", "));
}

RunStyle compareRunStyle(int index) {
    // yellow is left out: it does not read on white
    const std::array<QColor, 7> colors = {palette::blue(),          palette::orange(), palette::bluishGreen(),
                                          palette::vermillion(),    palette::black(),  palette::reddishPurple(),
                                          palette::skyBlue()};
    const std::array<Qt::PenStyle, 5> dashes = {Qt::SolidLine, Qt::DashLine, Qt::DotLine, Qt::DashDotLine,
                                                Qt::DashDotDotLine};
    const auto i = static_cast<std::size_t>(index < 0 ? 0 : index);
    return RunStyle{colors[i % colors.size()], dashes[i % dashes.size()]};
}

} // namespace rwp::ui
