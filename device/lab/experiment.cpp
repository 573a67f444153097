// Experiment files: parsing into a flat plan (docs/experiments.md). The runner is in
// experiment_runner.cpp.
#include "device/lab/experiment.hpp"

#include "core/model/paper.hpp"
#include "core/platform/platform.hpp"
#include "core/protocol/reference_schedule.hpp"
#include "core/sim/json.hpp"
#include "core/sim/scenario.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QRegularExpression>

#include <cmath>
#include <stdexcept>
#include <string>

namespace rwp::lab {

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

QString number(double v) { return QString::number(v, 'g', 7); }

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

// ---------------------------------------------------------------------------------------------
// The parser.

namespace {

using sim::JsonValue;

/// A parse error at a value.
struct ParseFailure {
    int line = 0;
    QString where;
    QString message;
};

[[noreturn]] void fail(const JsonValue& v, const QString& where, const QString& message) {
    throw ParseFailure{v.line, where, message};
}

QString qs(const std::string& s) { return QString::fromStdString(s); }

/// A repeat variable in force.
struct Binding {
    QString name;
    double value = 0.0;
};

class Parser {
public:
    QHash<QString, QString> m_curLabels; ///< label_<lang> of the step being parsed
    Parser(const QStringList& scenarioDirs, Experiment& out) : m_dirs(scenarioDirs), m_out(out) {}

    void parseTop(const JsonValue& root) {
        if (root.type != JsonValue::Type::Object) {
            fail(root, {}, QStringLiteral("the experiment must be a JSON object with a \"steps\" list"));
        }
        const JsonValue* steps = nullptr;
        for (const auto& [key, v] : root.object) {
            if (key == "name") {
                m_out.name = string(v, QStringLiteral("name"));
            } else if (key == "title") {
                m_out.title = string(v, QStringLiteral("title"));
            } else if (key == "description") {
                m_out.description = string(v, QStringLiteral("description"));
            } else if (key.rfind("title_", 0) == 0 && key.size() > 6) {
                m_out.titleTr.insert(qs(key.substr(6)), string(v, qs(key)));
            } else if (key.rfind("description_", 0) == 0 && key.size() > 12) {
                m_out.descriptionTr.insert(qs(key.substr(12)), string(v, qs(key)));
            } else if (key == "locked") {
                m_out.locked = paramNames(v, QStringLiteral("locked"));
            } else if (key == "steps") {
                steps = &v;
            } else {
                fail(v, {}, QStringLiteral("unknown key '%1' (expected name, title, description, "
                                           "title_<lang>, description_<lang>, locked, steps)")
                                .arg(qs(key)));
            }
        }
        if (steps == nullptr) {
            fail(root, {}, QStringLiteral("no \"steps\" list"));
        }
        std::vector<Binding> none;
        parseSteps(*steps, QStringLiteral("steps"), none);
        if (m_out.steps.isEmpty()) {
            fail(*steps, QStringLiteral("steps"), QStringLiteral("the experiment has no steps"));
        }
    }

    static QStringList paramNames(const JsonValue& v, const QString& where) {
        if (v.type != JsonValue::Type::Array) {
            fail(v, where, QStringLiteral("expected a list of parameter names"));
        }
        QStringList names;
        for (std::size_t i = 0; i < v.array.size(); ++i) {
            const JsonValue& e = v.array[i];
            const QString w = QStringLiteral("%1[%2]").arg(where).arg(i);
            if (e.type != JsonValue::Type::String) {
                fail(e, w, QStringLiteral("expected a parameter name, got a %1").arg(QLatin1String(e.typeName())));
            }
            if (protocol::findParamByName(e.text.c_str()) == nullptr) {
                fail(e, w, QStringLiteral("unknown parameter '%1'").arg(qs(e.text)));
            }
            names << qs(e.text);
        }
        return names;
    }

private:
    static QString string(const JsonValue& v, const QString& where) {
        if (v.type != JsonValue::Type::String) {
            fail(v, where, QStringLiteral("expected a string, got a %1").arg(QLatin1String(v.typeName())));
        }
        return qs(v.text);
    }

    static double numberOf(const JsonValue& v, const QString& where) {
        if (v.type != JsonValue::Type::Number || !std::isfinite(v.number)) {
            fail(v, where, QStringLiteral("expected a number, got a %1").arg(QLatin1String(v.typeName())));
        }
        return v.number;
    }

    static bool trueFlag(const JsonValue& v, const QString& where, const QString& key) {
        if (v.type != JsonValue::Type::Bool || !v.boolean) {
            fail(v, where, QStringLiteral("\"%1\" takes true").arg(key));
        }
        return true;
    }

    /// A parameter value: a number, or "{name}" of a repeat variable.
    static double paramValue(const JsonValue& v, const QString& where,
                             const std::vector<Binding>& vars) {
        if (v.type == JsonValue::Type::String) {
            static const QRegularExpression re(QStringLiteral("^\\{([A-Za-z_][A-Za-z0-9_]*)\\}$"));
            const QRegularExpressionMatch m = re.match(qs(v.text));
            if (m.hasMatch()) {
                for (const Binding& b : vars) {
                    if (b.name == m.captured(1)) {
                        return b.value;
                    }
                }
                fail(v, where, QStringLiteral("'%1' is not a repeat variable here").arg(qs(v.text)));
            }
            fail(v, where, QStringLiteral("expected a number or \"{variable}\", got \"%1\"").arg(qs(v.text)));
        }
        return numberOf(v, where);
    }

    /// Host-side check of one value against the parameter table.
    static links::ParamWrite checkedWrite(const JsonValue& at, const QString& where, const QString& name,
                                   double value) {
        const protocol::ParamInfo* info = protocol::findParamByName(name.toStdString().c_str());
        if (info == nullptr) {
            fail(at, where, QStringLiteral("unknown parameter '%1'").arg(name));
        }
        if (info->id == protocol::ParamId::Mode) {
            fail(at, where, QStringLiteral("set the mode with a \"mode\" step, not as a parameter"));
        }
        const float f = static_cast<float>(value);
        const protocol::ParamStatus st = protocol::validateValue(*info, f);
        if (st != protocol::ParamStatus::Ok) {
            fail(at, where, QStringLiteral("%1 = %2: %3 (range [%4, %5] %6)")
                                .arg(name, number(value),
                                     QLatin1String(protocol::paramStatusName(st)),
                                     number(info->minValue), number(info->maxValue),
                                     QLatin1String(info->unit)));
        }
        return links::ParamWrite{static_cast<std::uint16_t>(info->id), f};
    }

    static std::optional<protocol::ControlMode> modeOf(const std::string& s) {
        if (s == "lqr" || s == "0") {
            return protocol::ControlMode::LqrOnly;
        }
        if (s == "ccbf" || s == "lqr+ccbf" || s == "1") {
            return protocol::ControlMode::LqrContinuousCbf;
        }
        if (s == "dcbf" || s == "lqr+dcbf" || s == "2") {
            return protocol::ControlMode::LqrDiscreteCbf;
        }
        return std::nullopt;
    }

    static links::ReferenceProgram reference(const JsonValue& v, const QString& where) {
        links::ReferenceProgram p;
        if (v.type == JsonValue::Type::String) {
            if (v.text == "none") {
                return p;
            }
            if (v.text == "paper-pulses") {
                return links::ReferenceProgram::paperPulses();
            }
            fail(v, where, QStringLiteral("expected an object, \"none\" or \"paper-pulses\""));
        }
        if (v.type != JsonValue::Type::Object) {
            fail(v, where, QStringLiteral("expected a reference object"));
        }
        const JsonValue* pulses = v.find("pulses");
        const JsonValue* periodic = v.find("periodic");
        for (const auto& [key, x] : v.object) {
            if (key != "pulses" && key != "periodic") {
                fail(x, where, QStringLiteral("unknown reference key '%1' (pulses, periodic)").arg(qs(key)));
            }
        }
        if ((pulses != nullptr) == (periodic != nullptr)) {
            fail(v, where, QStringLiteral("a reference has either \"pulses\" or \"periodic\""));
        }
        if (pulses != nullptr) {
            if (pulses->type != JsonValue::Type::Array) {
                fail(*pulses, where, QStringLiteral("\"pulses\" must be a list"));
            }
            if (pulses->array.size() > protocol::kMaxPulses) {
                fail(*pulses, where, QStringLiteral("at most %1 pulses").arg(protocol::kMaxPulses));
            }
            for (std::size_t i = 0; i < pulses->array.size(); ++i) {
                const JsonValue& e = pulses->array[i];
                const QString w = QStringLiteral("%1.pulses[%2]").arg(where).arg(i);
                if (e.type != JsonValue::Type::Object) {
                    fail(e, w, QStringLiteral("expected {start_s, width_s, amplitude_rad}"));
                }
                protocol::Pulse pulse;
                bool haveStart = false;
                bool haveWidth = false;
                bool haveAmp = false;
                for (const auto& [key, x] : e.object) {
                    if (key == "start_s") {
                        pulse.start = static_cast<float>(numberOf(x, w + QStringLiteral(".start_s")));
                        haveStart = true;
                    } else if (key == "width_s") {
                        pulse.width = static_cast<float>(numberOf(x, w + QStringLiteral(".width_s")));
                        haveWidth = true;
                    } else if (key == "amplitude_rad") {
                        pulse.amplitude = static_cast<float>(numberOf(x, w + QStringLiteral(".amplitude_rad")));
                        haveAmp = true;
                    } else {
                        fail(x, w, QStringLiteral("unknown pulse key '%1'").arg(qs(key)));
                    }
                }
                if (!haveStart || !haveWidth || !haveAmp) {
                    fail(e, w, QStringLiteral("a pulse needs start_s, width_s and amplitude_rad"));
                }
                p.pulses.push_back(pulse);
            }
        } else {
            if (periodic->type != JsonValue::Type::Object) {
                fail(*periodic, where, QStringLiteral("\"periodic\" must be an object"));
            }
            p = links::ReferenceProgram::paperPeriodic();
            const QString w = where + QStringLiteral(".periodic");
            for (const auto& [key, x] : periodic->object) {
                if (key == "period_s") {
                    p.periodicPeriod = static_cast<float>(numberOf(x, w));
                } else if (key == "width_s") {
                    p.periodicWidth = static_cast<float>(numberOf(x, w));
                } else if (key == "amplitude_rad") {
                    p.periodicAmplitude = static_cast<float>(numberOf(x, w));
                } else if (key == "start_s") {
                    p.periodicStart = static_cast<float>(numberOf(x, w));
                } else if (key == "alternate") {
                    if (x.type != JsonValue::Type::Bool) {
                        fail(x, w, QStringLiteral("\"alternate\" is true or false"));
                    }
                    p.periodicAlternate = x.boolean;
                } else if (key == "count") {
                    const double c = numberOf(x, w);
                    if (c < 0 || c > 65535 || c != std::floor(c)) {
                        fail(x, w, QStringLiteral("\"count\" is a whole number 0..65535"));
                    }
                    p.periodicCount = static_cast<std::uint16_t>(c);
                } else {
                    fail(x, w, QStringLiteral("unknown periodic key '%1'").arg(qs(key)));
                }
            }
        }
        const protocol::CommandResult r = protocol::validateReferenceProgram(p.toMessage());
        if (r != protocol::CommandResult::Ok) {
            fail(v, where, QStringLiteral("the board would refuse this reference (pulses need start >= 0 "
                                          "and width > 0; a period must exceed the width)"));
        }
        return p;
    }

    /// File name with {variable} and {n} substituted.
    QString pattern(const JsonValue& v, const QString& where, const std::vector<Binding>& vars,
                    int iteration) const {
        const QString raw = string(v, where);
        auto printable = [](const QString& n) {
            QString o;
            for (const QChar c : n) {
                o += c.unicode() < 0x20 || c.unicode() == 0x7f
                         ? QStringLiteral("\\u%1").arg(static_cast<int>(c.unicode()), 4, 16, QLatin1Char('0'))
                         : QString(c);
            }
            return o.size() > 60 ? o.left(57) + QStringLiteral("...") : o;
        };
        if (raw.isEmpty() || raw.contains(QLatin1Char('/')) || raw.contains(QLatin1Char('\\')) ||
            raw.startsWith(QLatin1Char('.'))) {
            fail(v, where, QStringLiteral("a recording is a plain file name in the output directory "
                                          "(no '/', not starting with '.'): \"%1\"").arg(printable(raw)));
        }
        static const QRegularExpression re(QStringLiteral("\\{([^{}]*)\\}"));
        QString out;
        qsizetype last = 0;
        auto it = re.globalMatch(raw);
        while (it.hasNext()) {
            const QRegularExpressionMatch m = it.next();
            out += raw.mid(last, m.capturedStart() - last);
            const QString name = m.captured(1);
            bool found = false;
            if (name == QStringLiteral("n")) {
                if (iteration < 0) {
                    fail(v, where, QStringLiteral("{n} is the repeat iteration: only inside a repeat"));
                }
                out += QString::number(iteration + 1);
                found = true;
            } else {
                for (const Binding& b : vars) {
                    if (b.name == name) {
                        out += number(b.value);
                        found = true;
                    }
                }
            }
            if (!found) {
                fail(v, where, QStringLiteral("{%1} in \"%2\" is not a repeat variable here").arg(name, raw));
            }
            last = m.capturedEnd();
        }
        out += raw.mid(last);
        if (!out.endsWith(QStringLiteral(".csv"))) {
            fail(v, where, QStringLiteral("a recording's name must end in .csv: \"%1\"").arg(printable(raw)));
        }
        const QString problem = recordingNameProblem(out);
        if (!problem.isEmpty()) {
            fail(v, where, QStringLiteral("\"%1\" is not a portable file name: %2").arg(printable(out), problem));
        }
        return out;
    }

    void parseSteps(const JsonValue& list, const QString& where, std::vector<Binding>& vars,
                    int iteration = -1) {
        if (list.type != JsonValue::Type::Array) {
            fail(list, where, QStringLiteral("\"steps\" must be a list of step objects"));
        }
        for (std::size_t i = 0; i < list.array.size(); ++i) {
            parseStep(list.array[i], QStringLiteral("%1[%2]").arg(where).arg(i), vars, iteration);
        }
    }

    void push(ExperimentStep s, const JsonValue& at, const QString& where, const QString& label,
              const std::vector<Binding>& vars, int iteration) {
        s.line = at.line;
        s.where = where;
        s.label = label;
        s.labelTr = m_curLabels;
        s.iteration = iteration;
        for (const Binding& b : vars) {
            s.variables.push_back({b.name, b.value});
        }
        namespace L = experiment_limits;
        if (m_out.steps.size() >= L::kMaxSteps) {
            fail(at, where, QStringLiteral("the experiment has more than %1 steps with its repeats "
                                           "expanded (limit: %1 steps)").arg(L::kMaxSteps));
        }
        if (s.kind == ExperimentStepKind::SetReference) {
            m_haveFiniteReference = programEnd(s.reference) >= 0.0;
            m_haveReference = true;
            m_refEnd = std::max(0.0, programEnd(s.reference));
        }
        if (s.kind == ExperimentStepKind::RecordStart) {
            m_recordings += 1;
            m_recordingOpen = true;
            if (m_recordings > L::kMaxRecordings) {
                fail(at, where, QStringLiteral("the experiment makes more than %1 recordings with its "
                                               "repeats expanded (limit: %1 recordings)").arg(L::kMaxRecordings));
            }
        } else if (s.kind == ExperimentStepKind::RecordStop) {
            m_recordingOpen = false;
        }
        if (s.kind == ExperimentStepKind::Wait || s.kind == ExperimentStepKind::WaitReference) {
            const double d = s.kind == ExperimentStepKind::Wait ? s.seconds : m_refEnd + s.seconds;
            m_boardSeconds += d;
            if (m_recordingOpen) {
                m_recordedSeconds += d;
            }
            if (m_boardSeconds > L::kMaxBoardSeconds) {
                fail(at, where, QStringLiteral("the experiment waits more than %1 s of board time in all "
                                               "(limit: %1 s)").arg(L::kMaxBoardSeconds));
            }
        }
        const double bytes = m_recordedSeconds * L::kMaxRowsPerSecond * L::kRowBytes +
                             m_recordings * L::kReportBytesPerRecording;
        if (bytes > L::kMaxOutputBytes) {
            fail(at, where, QStringLiteral("the experiment's output would reach about %1 MiB (%2 s recorded "
                                           "at up to %3 rows/s, %4 recordings; limit: %5 MiB)")
                                .arg(bytes / (1024.0 * 1024.0), 0, 'f', 0)
                                .arg(m_recordedSeconds, 0, 'f', 1)
                                .arg(L::kMaxRowsPerSecond)
                                .arg(m_recordings)
                                .arg(L::kMaxOutputBytes / (1024.0 * 1024.0), 0, 'f', 0));
        }
        if (s.kind == ExperimentStepKind::RecordStart) {
            for (const QString& f : m_files) {
                if (f == s.fileName) {
                    fail(at, where, QStringLiteral("the recording \"%1\" would be written twice "
                                                   "(put a {variable} or {n} in its name)").arg(f));
                }
            }
            m_files << s.fileName;
        }
        m_out.steps.push_back(std::move(s));
    }

    void parseStep(const JsonValue& v, const QString& where, std::vector<Binding>& vars,
                   int iteration) {
        if (v.type != JsonValue::Type::Object) {
            fail(v, where, QStringLiteral("a step is an object such as {\"arm\": true}"));
        }
        static const char* const kActions[] = {"scenario", "preset", "set", "mode", "reference",
                                               "arm", "disarm", "clear_fault", "wait", "record",
                                               "stop_record", "repeat"};
        const std::string* action = nullptr;
        const JsonValue* arg = nullptr;
        QString label;
        QHash<QString, QString> labelTr;
        const JsonValue* extra = nullptr;
        const JsonValue* body = nullptr;
        for (const auto& [key, x] : v.object) {
            bool isAction = false;
            for (const char* a : kActions) {
                isAction = isAction || key == a;
            }
            if (isAction) {
                if (action != nullptr) {
                    fail(x, where, QStringLiteral("one action per step: both \"%1\" and \"%2\"")
                                       .arg(qs(*action), qs(key)));
                }
                action = &key;
                arg = &x;
            } else if (key == "label") {
                label = string(x, where + QStringLiteral(".label"));
            } else if (key.rfind("label_", 0) == 0 && key.size() > 6) {
                labelTr.insert(qs(key.substr(6)), string(x, where + QStringLiteral(".") + qs(key)));
            } else if (key == "plus_s") {
                extra = &x;
            } else if (key == "steps") {
                body = &x;
            } else {
                fail(x, where, QStringLiteral("unknown key '%1' (actions: scenario, set, mode, reference, arm, "
                                              "disarm, clear_fault, wait, record, stop_record, repeat)")
                                   .arg(qs(key)));
            }
        }
        if (action == nullptr) {
            fail(v, where, QStringLiteral("the step has no action (scenario, set, mode, reference, arm, "
                                          "disarm, clear_fault, wait, record, stop_record, repeat)"));
        }
        // the steps this one pushes carry its translated labels (restored for the caller's)
        struct LabelScope {
            QHash<QString, QString>& cur;
            QHash<QString, QString> saved;
            ~LabelScope() { cur = saved; }
        } scope{m_curLabels, m_curLabels};
        m_curLabels = labelTr;
        const std::string& a = *action;
        if (body != nullptr && a != "repeat") {
            fail(*body, where, QStringLiteral("\"steps\" belongs to a repeat step"));
        }
        if (extra != nullptr && a != "wait") {
            fail(*extra, where, QStringLiteral("\"plus_s\" belongs to {\"wait\": \"reference\"}"));
        }
        ExperimentStep s;
        if (a == "scenario" || a == "preset") {
            scenario(*arg, where, label, vars, iteration);
            return;
        }
        if (a == "set") {
            if (arg->type != JsonValue::Type::Object || arg->object.empty()) {
                fail(*arg, where, QStringLiteral("\"set\" takes an object {\"name\": value, ...}"));
            }
            if (arg->object.size() > protocol::kMaxBatchEntries) {
                fail(*arg, where, QStringLiteral("at most %1 parameters in one set step").arg(protocol::kMaxBatchEntries));
            }
            s.kind = ExperimentStepKind::SetParams;
            for (const auto& [name, x] : arg->object) {
                const QString w = where + QStringLiteral(".set.") + qs(name);
                s.params.push_back(checkedWrite(x, w, qs(name), paramValue(x, w, vars)));
            }
        } else if (a == "mode") {
            if (arg->type != JsonValue::Type::String || !modeOf(arg->text)) {
                fail(*arg, where, QStringLiteral("\"mode\" is \"lqr\", \"ccbf\" or \"dcbf\""));
            }
            s.kind = ExperimentStepKind::SetMode;
            s.mode = *modeOf(arg->text);
        } else if (a == "reference") {
            s.kind = ExperimentStepKind::SetReference;
            s.reference = reference(*arg, where + QStringLiteral(".reference"));
        } else if (a == "arm" || a == "disarm" || a == "clear_fault" || a == "stop_record") {
            (void)trueFlag(*arg, where, qs(a));
            s.kind = a == "arm"      ? ExperimentStepKind::Arm
                     : a == "disarm" ? ExperimentStepKind::Disarm
                     : a == "clear_fault" ? ExperimentStepKind::ClearFault
                                          : ExperimentStepKind::RecordStop;
            if (s.kind == ExperimentStepKind::RecordStop) {
                if (!m_recording) {
                    fail(v, where, QStringLiteral("stop_record without a recording running"));
                }
                m_recording = false;
            }
        } else if (a == "wait") {
            if (arg->type == JsonValue::Type::String && arg->text == "reference") {
                if (!m_haveReference) {
                    fail(*arg, where, QStringLiteral("wait for the reference: no reference step before it"));
                }
                if (!m_haveFiniteReference) {
                    fail(*arg, where, QStringLiteral("wait for the reference: the reference in force never "
                                                     "ends (periodic with count 0, or none)"));
                }
                s.kind = ExperimentStepKind::WaitReference;
                s.seconds = extra != nullptr ? numberOf(*extra, where + QStringLiteral(".plus_s")) : 0.0;
                if (s.seconds < 0.0) {
                    fail(*extra, where, QStringLiteral("\"plus_s\" must be >= 0"));
                }
            } else {
                if (extra != nullptr) {
                    fail(*extra, where, QStringLiteral("\"plus_s\" belongs to {\"wait\": \"reference\"}"));
                }
                s.kind = ExperimentStepKind::Wait;
                s.seconds = numberOf(*arg, where + QStringLiteral(".wait"));
                if (s.seconds < 0.0 || s.seconds > 3600.0) {
                    fail(*arg, where, QStringLiteral("\"wait\" is 0..3600 seconds or \"reference\""));
                }
            }
        } else if (a == "record") {
            if (m_recording) {
                fail(v, where, QStringLiteral("a recording is already running (stop_record first)"));
            }
            s.kind = ExperimentStepKind::RecordStart;
            s.fileName = pattern(*arg, where + QStringLiteral(".record"), vars, iteration);
            m_recording = true;
        } else if (a == "repeat") {
            repeat(*arg, body, where, label, vars);
            return;
        }
        push(std::move(s), v, where, label, vars, iteration);
    }

    void repeat(const JsonValue& arg, const JsonValue* body, const QString& where,
                const QString& label, std::vector<Binding>& vars) {
        if (body == nullptr) {
            fail(arg, where, QStringLiteral("a repeat step needs \"steps\""));
        }
        if (arg.type != JsonValue::Type::Object || arg.object.size() != 1) {
            fail(arg, where, QStringLiteral("\"repeat\" takes one parameter and its values: "
                                            "{\"gamma\": [1, 5, 14, 55]}"));
        }
        const auto& [name, list] = arg.object.front();
        const QString w = where + QStringLiteral(".repeat.") + qs(name);
        if (list.type != JsonValue::Type::Array || list.array.empty()) {
            fail(list, w, QStringLiteral("expected a non-empty list of values"));
        }
        for (const Binding& b : vars) {
            if (b.name == qs(name)) {
                fail(arg, where, QStringLiteral("repeat over '%1' inside a repeat over '%1'").arg(b.name));
            }
        }
        const bool wasRecording = m_recording;
        for (std::size_t i = 0; i < list.array.size(); ++i) {
            const JsonValue& x = list.array[i];
            const QString wi = QStringLiteral("%1[%2]").arg(w).arg(i);
            const double value = numberOf(x, wi);
            ExperimentStep set;
            set.kind = ExperimentStepKind::SetParams;
            set.params.push_back(checkedWrite(x, wi, qs(name), value));
            vars.push_back({qs(name), value});
            push(std::move(set), arg, where, label, vars, static_cast<int>(i));
            parseSteps(*body, where + QStringLiteral(".steps"), vars, static_cast<int>(i));
            vars.pop_back();
            if (m_recording != wasRecording) {
                fail(*body, where, QStringLiteral("a recording started in a repeat must stop in it"));
            }
        }
    }

    /// {"scenario": NAME}: the scenario's controller parameters, mode and reference.
    void scenario(const JsonValue& arg, const QString& where, const QString& label,
                  const std::vector<Binding>& vars, int iteration) {
        if (arg.type != JsonValue::Type::String) {
            fail(arg, where, QStringLiteral("\"scenario\" takes a scenario name or file"));
        }
        sim::Scenario sc;
        try {
            std::vector<std::string> dirs;
            for (const QString& d : m_dirs) {
                dirs.push_back(d.toStdString());
            }
            sc = sim::loadScenario(arg.text, dirs);
        } catch (const std::exception& e) {
            fail(arg, where, QStringLiteral("scenario '%1': %2").arg(qs(arg.text), QString::fromUtf8(e.what())));
        }
        if (sc.gains != sim::GainSource::Paper) {
            fail(arg, where, QStringLiteral("scenario '%1' designs its own gains: on a board use the "
                                            "paper gains or set K1..k1 explicitly").arg(qs(arg.text)));
        }
        const QString lab = label.isEmpty() ? QStringLiteral("scenario ") + qs(arg.text) : label;
        namespace p = model::paper;
        using protocol::ParamId;
        ExperimentStep set;
        set.kind = ExperimentStepKind::SetParams;
        auto add = [&](ParamId id, double value) {
            const protocol::ParamInfo* info = protocol::findParam(id);
            set.params.push_back(checkedWrite(arg, where, QString::fromLatin1(info->name), value));
        };
        // gains: the continuous modes use K at control_period; the discrete CBF mode uses Kd at
        // Ts; a discrete nominal without the discrete CBF (Fig. 9) runs Kd as the LQR gains at
        // control_period = the scenario's period.
        const bool dcbf = sc.mode == control::Mode::LqrDiscreteCbf;
        const bool discreteLqr = !dcbf && sc.effectiveNominal() == control::Nominal::Discrete;
        const double* k = discreteLqr ? p::kKd : p::kK;
        add(ParamId::K1, k[0]);
        add(ParamId::K2, k[1]);
        add(ParamId::K3, k[2]);
        add(ParamId::KRef, discreteLqr ? p::kKd1 : p::kK1);
        add(ParamId::Kd1, p::kKd[0]);
        add(ParamId::Kd2, p::kKd[1]);
        add(ParamId::Kd3, p::kKd[2]);
        add(ParamId::KdRef, p::kKd1);
        add(ParamId::Gamma, sc.gamma);
        add(ParamId::C1, sc.c1);
        add(ParamId::C2, sc.c2);
        add(ParamId::AlphaMax, sc.alphaMax);
        add(ParamId::GammaD, sc.gammaD);
        add(ParamId::CbfStartDelay, sc.cbfStartS);
        add(ParamId::QpMaxIterations, sc.maxIterations);
        add(ParamId::QpTolerance, sc.tolerance);
        // the scenario's barrier (a paper scenario runs eq. (32) / (37), whatever the board's
        // default form is)
        add(ParamId::CbfForm, sc.cbfForm == control::CbfForm::Ecbf ? 1.0 : 0.0);
        add(ParamId::CbfP1, sc.cbfP1);
        add(ParamId::ModelError, sc.cbfModelError);
        if (dcbf) {
            add(ParamId::Ts, sc.controllerPeriodS);
        } else {
            add(ParamId::ControlPeriod, sc.controllerPeriodS);
        }
        push(std::move(set), arg, where, lab, vars, iteration);

        ExperimentStep mode;
        mode.kind = ExperimentStepKind::SetMode;
        mode.mode = static_cast<protocol::ControlMode>(static_cast<std::uint8_t>(sc.mode));
        push(std::move(mode), arg, where, lab, vars, iteration);

        ExperimentStep ref;
        ref.kind = ExperimentStepKind::SetReference;
        if (sc.referenceKind == sim::ReferenceKind::Pulses) {
            for (const sim::PulseSpec& ps : sc.pulses) {
                protocol::Pulse pulse;
                pulse.start = static_cast<float>(ps.startS);
                pulse.width = static_cast<float>(ps.widthS);
                pulse.amplitude = static_cast<float>(ps.amplitudeRad);
                ref.reference.pulses.push_back(pulse);
            }
        } else if (sc.referenceKind == sim::ReferenceKind::Periodic) {
            const sim::PeriodicSpec& q = sc.periodic;
            ref.reference = links::ReferenceProgram::paperPeriodic(
                static_cast<float>(q.amplitudeRad), static_cast<float>(q.periodS),
                static_cast<float>(q.widthS), static_cast<float>(q.startS));
            ref.reference.periodicAlternate = q.alternate;
            ref.reference.periodicCount = static_cast<std::uint16_t>(q.count);
        }
        push(std::move(ref), arg, where, lab, vars, iteration);
    }

    QStringList m_dirs;
    Experiment& m_out;
    QStringList m_files;
    bool m_recording = false;
    bool m_haveReference = false;
    bool m_haveFiniteReference = false;
    // running totals for the limits (experiment_limits)
    double m_refEnd = 0.0;
    int m_recordings = 0;
    bool m_recordingOpen = false;
    double m_boardSeconds = 0.0;
    double m_recordedSeconds = 0.0;
};

} // namespace

bool parseExperiment(const QString& text, const QString& sourceName, const QStringList& scenarioDirs,
                     Experiment& out, ExperimentError& err) {
    out = Experiment{};
    err = ExperimentError{};
    err.source = sourceName;
    try {
        const JsonValue root = sim::parseJson(text.toStdString(), sourceName.toStdString());
        Parser parser(scenarioDirs, out);
        parser.parseTop(root);
    } catch (const sim::JsonError& e) {
        // "<source>:<line>:<column>: <message>"
        const QString what = QString::fromUtf8(e.what());
        static const QRegularExpression re(QStringLiteral("^.*?:(\\d+):(\\d+): (.*)$"));
        const QRegularExpressionMatch m = re.match(what);
        if (m.hasMatch()) {
            err.line = m.captured(1).toInt();
            err.message = QStringLiteral("JSON syntax (column %1): %2").arg(m.captured(2), m.captured(3));
        } else {
            err.message = what;
        }
        out = Experiment{};
        return false;
    } catch (const ParseFailure& f) {
        err.line = f.line;
        err.where = f.where;
        err.message = f.message;
        out = Experiment{};
        return false;
    }
    if (out.name.isEmpty()) {
        out.name = QFileInfo(sourceName).completeBaseName();
    }
    return true;
}

bool loadExperimentFile(const QString& path, Experiment& out, ExperimentError& err) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) {
        out = Experiment{};
        err = ExperimentError{path, 0, {}, QStringLiteral("cannot read: %1").arg(f.errorString())};
        return false;
    }
    const QString text = QString::fromUtf8(f.readAll());
    if (!parseExperiment(text, path, defaultScenarioDirs(path), out, err)) {
        return false;
    }
    out.sourcePath = path;
    return true;
}

bool loadInstructorFile(const QString& path, QStringList& locked, QString* error) {
    auto failWith = [&](const QString& m) {
        if (error != nullptr) {
            *error = m;
        }
        return false;
    };
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) {
        return failWith(QStringLiteral("%1: cannot read: %2").arg(path, f.errorString()));
    }
    try {
        const JsonValue root = sim::parseJson(f.readAll().toStdString(), path.toStdString());
        if (root.type != JsonValue::Type::Object) {
            return failWith(QStringLiteral("%1:%2: expected {\"locked\": [...]}").arg(path).arg(root.line));
        }
        for (const auto& [key, v] : root.object) {
            if (key != "locked") {
                return failWith(QStringLiteral("%1:%2: unknown key '%3' (expected locked)")
                                    .arg(path).arg(v.line).arg(qs(key)));
            }
        }
        const JsonValue* l = root.find("locked");
        if (l == nullptr) {
            return failWith(QStringLiteral("%1: no \"locked\" list").arg(path));
        }
        locked = Parser::paramNames(*l, QStringLiteral("locked"));
    } catch (const sim::JsonError& e) {
        return failWith(QString::fromUtf8(e.what()));
    } catch (const ParseFailure& p) {
        return failWith(QStringLiteral("%1:%2: %3: %4").arg(path).arg(p.line).arg(p.where, p.message));
    }
    return true;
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
