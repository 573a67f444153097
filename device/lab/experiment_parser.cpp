// Experiment files: parsing into a flat plan (docs/experiments.md). The plan itself is in
// experiment.cpp, the value readers in experiment_values.cpp.
#include "device/lab/experiment.hpp"

#include "device/lab/experiment_values.hpp"

#include "core/platform/platform.hpp"
#include "core/json/json.hpp"
#include "core/sim/scenario.hpp"
#include "core/sim/scenario_params.hpp"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QRegularExpression>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace rwp::lab {

namespace {

using namespace detail; // the value readers and ParseFailure (experiment_values.hpp)

/// What a scenario step leaves to the board: the bench's limits (u_max, fallen_alpha, ...: the
/// instructor locks them) and its estimator with the margin built on it (estimator,
/// robust_cbf, robust_k, the kf_* gain set). A scenario's saturation and sensors describe a
/// simulation; on a board the step sets the controller: gains, barrier, QP, period.
bool leftToTheBoard(protocol::ParamId id) {
    using protocol::ParamId;
    if (id == ParamId::UMax || id == ParamId::FallenAlpha || id == ParamId::WheelOverspeed ||
        id == ParamId::LinkTimeout || id == ParamId::Estimator || id == ParamId::RobustCbf ||
        id == ParamId::RobustK) {
        return true;
    }
    const protocol::ParamInfo* info = protocol::findParam(id);
    return info != nullptr && std::string(info->name).rfind("kf_", 0) == 0;
}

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
            m_haveFiniteReference = referenceEndSeconds(s.reference) >= 0.0;
            m_haveReference = true;
            m_refEnd = std::max(0.0, referenceEndSeconds(s.reference));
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
        // The scenario's controller settings as the firmware's parameters, mode and reference:
        // sim::scenarioToParams, the one mapping (the simulator and the GUI presets use it too).
        sim::BoardSettings board;
        try {
            board = sim::scenarioToParams(sc);
        } catch (const std::exception& e) {
            fail(arg, where, QStringLiteral("scenario '%1': %2").arg(qs(arg.text), QString::fromUtf8(e.what())));
        }
        const QString lab = label.isEmpty() ? QStringLiteral("scenario ") + qs(arg.text) : label;
        // one group write (at most a PARAM_BATCH: more would go into a second step)
        ExperimentStep set;
        set.kind = ExperimentStepKind::SetParams;
        for (const auto& [id, value] : board.values) {
            if (leftToTheBoard(id)) {
                continue;
            }
            if (set.params.size() == protocol::kMaxBatchEntries) {
                push(std::move(set), arg, where, lab, vars, iteration);
                set = ExperimentStep{};
                set.kind = ExperimentStepKind::SetParams;
            }
            const protocol::ParamInfo* info = protocol::findParam(id);
            set.params.push_back(checkedWrite(arg, where, QString::fromLatin1(info->name), value));
        }
        push(std::move(set), arg, where, lab, vars, iteration);

        ExperimentStep mode;
        mode.kind = ExperimentStepKind::SetMode;
        mode.mode = board.mode;
        push(std::move(mode), arg, where, lab, vars, iteration);

        ExperimentStep ref;
        ref.kind = ExperimentStepKind::SetReference;
        ref.reference = links::ReferenceProgram::fromMessage(board.reference);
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
        const JsonValue root = json::parseJson(text.toStdString(), sourceName.toStdString());
        Parser parser(scenarioDirs, out);
        parser.parseTop(root);
    } catch (const json::JsonError& e) {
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
        const JsonValue root = json::parseJson(f.readAll().toStdString(), path.toStdString());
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
        locked = paramNames(*l, QStringLiteral("locked"));
    } catch (const json::JsonError& e) {
        return failWith(QString::fromUtf8(e.what()));
    } catch (const ParseFailure& p) {
        return failWith(QStringLiteral("%1:%2: %3: %4").arg(path).arg(p.line).arg(p.where, p.message));
    }
    return true;
}

} // namespace rwp::lab
