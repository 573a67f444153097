// Experiments (docs/experiments.md): the plan, its steps in words, its measures and limits.
// The file is read by experiment_parser.cpp, carried out by experiment_runner.cpp.
#include "device/lab/experiment.hpp"

#include "device/lab/experiment_values.hpp"

#include "core/platform/platform.hpp"
#include "core/protocol/reference_schedule.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>

#include <cmath>
#include <string>

namespace rwp::lab {

using detail::number;

/// Translation context of the step descriptions (shown in the rwpbench experiment dialog, which
/// installs the translation; rwpctl stays English): rwp::lab::Experiment in the .ts files.
struct ExperimentTr {
    Q_DECLARE_TR_FUNCTIONS(rwp::lab::Experiment)
};


const char* toString(ExperimentStepKind k) {
    switch (k) {
    case ExperimentStepKind::SetParams:
        return "set";
    case ExperimentStepKind::SetMode:
        return "mode";
    case ExperimentStepKind::SetReference:
        return "reference";
    case ExperimentStepKind::Arm:
        return "arm";
    case ExperimentStepKind::Disarm:
        return "disarm";
    case ExperimentStepKind::ClearFault:
        return "clear_fault";
    case ExperimentStepKind::Wait:
        return "wait";
    case ExperimentStepKind::WaitReference:
        return "wait_reference";
    case ExperimentStepKind::RecordStart:
        return "record";
    case ExperimentStepKind::RecordStop:
        return "stop_record";
    }
    return "?";
}

namespace {

QString modeWord(protocol::ControlMode m) {
    switch (m) {
    case protocol::ControlMode::LqrOnly:
        return QStringLiteral("lqr");
    case protocol::ControlMode::LqrContinuousCbf:
        return QStringLiteral("ccbf");
    case protocol::ControlMode::LqrDiscreteCbf:
        return QStringLiteral("dcbf");
    }
    return QStringLiteral("?");
}

double programEnd(const links::ReferenceProgram& p) { return referenceEndSeconds(p); }

} // namespace

double referenceEndSeconds(const links::ReferenceProgram& p) {
    protocol::ReferenceSchedule s;
    if (s.load(p.toMessage()) != protocol::CommandResult::Ok) {
        return -1.0;
    }
    if (s.endUs() == protocol::ReferenceSchedule::kUnbounded) {
        return -1.0;
    }
    return static_cast<double>(s.endUs()) * 1e-6;
}

namespace {

QString referenceText(const links::ReferenceProgram& p) {
    if (p.periodicEnabled) {
        return ExperimentTr::tr("periodic %1 rad, %2 s every %3 s from %4 s%5")
            .arg(number(p.periodicAmplitude), number(p.periodicWidth), number(p.periodicPeriod),
                 number(p.periodicStart),
                 p.periodicCount == 0 ? ExperimentTr::tr(", unbounded")
                                      : ExperimentTr::tr(", %1 pulses").arg(p.periodicCount));
    }
    if (p.pulses.isEmpty()) {
        return ExperimentTr::tr("none");
    }
    return (p.pulses.size() == 1 ? ExperimentTr::tr("1 pulse, ends at %1 s").arg(number(programEnd(p)))
                                 : ExperimentTr::tr("%1 pulses, ends at %2 s")
                                       .arg(p.pulses.size())
                                       .arg(number(programEnd(p))));
}

} // namespace

QString textLanguage() {
    //: The code of this translation's language (as in rwpbench_<code>.ts, e.g. pt_BR): a lab
    //: file's title_<code>, description_<code> and label_<code> are shown in this language.
    return ExperimentTr::tr("en");
}

namespace {
QString localOf(const QString& english, const QHash<QString, QString>& tr) {
    const QString lang = textLanguage();
    if (lang != QLatin1String("en")) {
        if (const auto it = tr.constFind(lang); it != tr.constEnd() && !it->isEmpty()) {
            return *it;
        }
    }
    return english;
}
} // namespace

QString ExperimentStep::localLabel() const { return localOf(label, labelTr); }
QString Experiment::localTitle() const { return localOf(title, titleTr); }
QString Experiment::localDescription() const { return localOf(description, descriptionTr); }

QString ExperimentStep::text() const {
    QString t;
    switch (kind) {
    case ExperimentStepKind::SetParams: {
        QStringList parts;
        for (const links::ParamWrite& w : params) {
            const protocol::ParamInfo* info = protocol::findParam(w.id);
            parts << QStringLiteral("%1 = %2")
                         .arg(info != nullptr ? QString::fromLatin1(info->name)
                                              : QString::number(w.id),
                              number(w.value));
        }
        t = ExperimentTr::tr("set %1").arg(parts.join(QStringLiteral(", ")));
        break;
    }
    case ExperimentStepKind::SetMode:
        t = ExperimentTr::tr("mode %1").arg(modeWord(mode));
        break;
    case ExperimentStepKind::SetReference:
        t = ExperimentTr::tr("reference: %1").arg(referenceText(reference));
        break;
    case ExperimentStepKind::Arm:
        t = ExperimentTr::tr("arm");
        break;
    case ExperimentStepKind::Disarm:
        t = ExperimentTr::tr("disarm");
        break;
    case ExperimentStepKind::ClearFault:
        t = ExperimentTr::tr("clear faults");
        break;
    case ExperimentStepKind::Wait:
        t = ExperimentTr::tr("wait %1 s").arg(number(seconds));
        break;
    case ExperimentStepKind::WaitReference:
        t = seconds > 0.0 ? ExperimentTr::tr("wait until the reference ends, then %1 s").arg(number(seconds))
                          : ExperimentTr::tr("wait until the reference ends");
        break;
    case ExperimentStepKind::RecordStart:
        t = ExperimentTr::tr("record %1").arg(fileName);
        break;
    case ExperimentStepKind::RecordStop:
        t = ExperimentTr::tr("stop recording");
        break;
    }
    if (const QString l = localLabel(); !l.isEmpty()) {
        t = l + QStringLiteral(": ") + t;
    }
    return t;
}

double Experiment::plannedSeconds() const {
    double total = 0.0;
    double refEnd = 0.0;
    for (const ExperimentStep& s : steps) {
        if (s.kind == ExperimentStepKind::Wait) {
            total += s.seconds;
        } else if (s.kind == ExperimentStepKind::SetReference) {
            refEnd = std::max(0.0, programEnd(s.reference));
        } else if (s.kind == ExperimentStepKind::WaitReference) {
            total += refEnd + s.seconds;
        }
    }
    return total;
}

double Experiment::recordedSeconds() const {
    double total = 0.0;
    double refEnd = 0.0;
    bool recording = false;
    for (const ExperimentStep& s : steps) {
        if (s.kind == ExperimentStepKind::RecordStart) {
            recording = true;
        } else if (s.kind == ExperimentStepKind::RecordStop) {
            recording = false;
        } else if (s.kind == ExperimentStepKind::SetReference) {
            refEnd = std::max(0.0, programEnd(s.reference));
        } else if (recording && s.kind == ExperimentStepKind::Wait) {
            total += s.seconds;
        } else if (recording && s.kind == ExperimentStepKind::WaitReference) {
            total += refEnd + s.seconds;
        }
    }
    return total;
}

int Experiment::recordingCount() const {
    int n = 0;
    for (const ExperimentStep& s : steps) {
        n += s.kind == ExperimentStepKind::RecordStart ? 1 : 0;
    }
    return n;
}

double Experiment::estimatedOutputBytes() const {
    namespace L = experiment_limits;
    return recordedSeconds() * L::kMaxRowsPerSecond * L::kRowBytes +
           recordingCount() * L::kReportBytesPerRecording;
}

QString recordingNameProblem(const QString& name) {
    if (name.isEmpty()) {
        return QStringLiteral("the name is empty");
    }
    const QByteArray utf8 = name.toUtf8();
    if (utf8.size() > experiment_limits::kMaxFileNameBytes) {
        return QStringLiteral("the name is %1 bytes long (at most %2)")
            .arg(utf8.size())
            .arg(experiment_limits::kMaxFileNameBytes);
    }
    for (const QChar c : name) {
        const char16_t u = c.unicode();
        const bool ok = (u >= 'A' && u <= 'Z') || (u >= 'a' && u <= 'z') || (u >= '0' && u <= '9') ||
                        u == '.' || u == '_' || u == '-' || u == '+';
        if (!ok) {
            return u < 0x20 || u == 0x7f
                       ? QStringLiteral("a control character (U+%1) in the name")
                             .arg(static_cast<int>(u), 4, 16, QLatin1Char('0'))
                   : u == '/' || u == '\\'
                       ? QStringLiteral("a directory separator '%1' in the name").arg(c)
                       : QStringLiteral("the character '%1' (U+%2) is not portable in a file name (use "
                                        "A-Z a-z 0-9 . _ - +)")
                             .arg(c)
                             .arg(static_cast<int>(u), 4, 16, QLatin1Char('0'));
        }
    }
    if (name.startsWith(QLatin1Char('.')) || name.startsWith(QLatin1Char('-'))) {
        return QStringLiteral("the name starts with '%1'").arg(name.front());
    }
    if (!name.endsWith(QStringLiteral(".csv")) || name.size() <= 4) {
        return QStringLiteral("the name must end in .csv");
    }
    return {};
}

QString ExperimentError::toString() const {
    QString out = source.isEmpty() ? QStringLiteral("experiment") : source;
    if (line > 0) {
        out += QStringLiteral(":%1").arg(line);
    }
    out += QStringLiteral(": ");
    if (!where.isEmpty()) {
        out += where + QStringLiteral(": ");
    }
    return out + message;
}

QStringList defaultScenarioDirs(const QString& experimentPath) {
    QStringList dirs;
    const QByteArray env = qgetenv("RWP_SCENARIO_DIR");
    for (const QString& d : QString::fromLocal8Bit(env).split(QLatin1Char(':'), Qt::SkipEmptyParts)) {
        dirs << d;
    }
    if (!experimentPath.isEmpty()) {
        dirs << QFileInfo(experimentPath).absoluteDir().filePath(QStringLiteral("../scenarios"));
    }
    const std::string data = platform::findData("scenarios");
    if (!data.empty()) {
        dirs << QString::fromStdString(data);
    }
    return dirs;
}

QStringList lockedViolations(const Experiment& experiment, const QStringList& locked) {
    QStringList out;
    const QString src = experiment.sourcePath.isEmpty() ? QStringLiteral("experiment") : experiment.sourcePath;
    for (const ExperimentStep& s : experiment.steps) {
        if (s.kind != ExperimentStepKind::SetParams) {
            continue;
        }
        for (const links::ParamWrite& w : s.params) {
            const protocol::ParamInfo* info = protocol::findParam(w.id);
            const QString name = info != nullptr ? QString::fromLatin1(info->name) : QString::number(w.id);
            if (locked.contains(name)) {
                out << QStringLiteral("%1:%2: %3: %4 is locked by the instructor")
                           .arg(src).arg(s.line).arg(s.where, name);
            }
        }
    }
    out.removeDuplicates();
    return out;
}

} // namespace rwp::lab