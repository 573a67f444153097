// Experiments as files: the parser (plan, errors with line and step, locked parameters) and the
// ExperimentRunner on the simulated board (a sweep, STOP, a fault, a lost link, locked limits).
// The same runner against rwp-fw-sil is exercised through rwpctl in tests/app/test_rwpctl.py.
#include "device/recording/csv_reader.hpp"
#include "device/lab/experiment.hpp"
#include "device/links/simulated_link.hpp"
#include "device_test_util.hpp"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QTemporaryDir>
#include <QTimer>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <map>

using namespace rwp::links;
using namespace rwp::recording;
using namespace rwp::lab;
using rwp::test::spin;
using rwp::test::waitUntil;
namespace proto = rwp::protocol;

namespace {

const QString kLabs = QStringLiteral(RWP_SOURCE_DIR "/resources/labs/");
const QStringList kScenarioDirs = {QStringLiteral(RWP_SOURCE_DIR "/resources/scenarios")};

Experiment parseOk(const char* text) {
    Experiment e;
    ExperimentError err;
    EXPECT_TRUE(parseExperiment(QString::fromUtf8(text), QStringLiteral("t.json"), kScenarioDirs, e, err))
        << err.toString().toStdString();
    return e;
}

ExperimentError parseBad(const char* text) {
    Experiment e;
    ExperimentError err;
    EXPECT_FALSE(parseExperiment(QString::fromUtf8(text), QStringLiteral("t.json"), kScenarioDirs, e, err))
        << "accepted: " << text;
    EXPECT_TRUE(e.steps.isEmpty()) << "a refused file yields no plan";
    return err;
}

std::uint16_t pid(proto::ParamId id) { return static_cast<std::uint16_t>(id); }

/// The simulated board as rwpctl --demo makes it: defaults, disarmed, 10x real time.
SimulatedLinkOptions demo() {
    SimulatedLinkOptions o;
    o.applyScenario = false;
    o.autoArm = false;
    o.speed = 10.0;
    return o;
}

/// Everything a runner emits.
struct RunnerProbe {
    explicit RunnerProbe(ExperimentRunner& r) {
        QObject::connect(&r, &ExperimentRunner::stepStarted, [this](int i, const QString&) { started.push_back(i); });
        QObject::connect(&r, &ExperimentRunner::stepFinished, [this](int i, bool ok, const QString& m) {
            finished.push_back({i, ok});
            messages << m;
        });
        QObject::connect(&r, &ExperimentRunner::progress, [this](double f, double) { fractions.push_back(f); });
        QObject::connect(&r, &ExperimentRunner::finished, [this](const ExperimentResult& res) {
            result = res;
            done = true;
        });
    }
    std::vector<int> started;
    std::vector<std::pair<int, bool>> finished;
    QStringList messages;
    std::vector<double> fractions;
    ExperimentResult result;
    bool done = false;
};

/// Requests the link answered (any id): what "nothing sent" is checked against.
struct RequestCounter {
    explicit RequestCounter(Link& link) {
        QObject::connect(&link, &Link::paramWriteFinished, [this](std::uint32_t, const ParamWriteResult&) { ++n; });
        QObject::connect(&link, &Link::commandFinished, [this](std::uint32_t, const CommandOutcome&) { ++n; });
    }
    int n = 0;
};

struct BoardState {
    explicit BoardState(Link& link) {
        QObject::connect(&link, &Link::samplesReady, [this](const SampleBatch& b) {
            if (!b.isEmpty()) {
                last = b.back();
            }
        });
    }
    Sample last;
};

bool connect(Link& link) {
    link.open();
    return waitUntil([&] { return link.state() == LinkState::Connected && link.paramValues().complete(); }, 5000);
}

Recording readCsv(const QString& path, bool allowCut = false) {
    Recording r;
    CsvError err;
    EXPECT_TRUE(parseRecordingFile(path.toStdString(), r, err, allowCut)) << err.toString(path.toStdString());
    return r;
}

std::optional<float> initialParam(const Recording& r, const std::string& name) {
    for (const auto& [n, v] : r.initialParams) {
        if (n == name) {
            return v;
        }
    }
    return std::nullopt;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Parser

TEST(ExperimentParse, ShippedLabsParseIntoAPlanWithOneRecordingPerSweepValue) {
    struct Lab {
        const char* file;
        const char* param;
        std::vector<double> values;
    };
    const Lab labs[] = {{"lab2-cbf-gamma.json", "gamma", {1, 5, 14, 55}},
                        {"lab3-discrete-cbf.json", "gamma_d", {0.05, 0.1, 0.25, 0.5}}};
    for (const Lab& lab : labs) {
        Experiment e;
        ExperimentError err;
        ASSERT_TRUE(loadExperimentFile(kLabs + QString::fromLatin1(lab.file), e, err)) << err.toString().toStdString();
        EXPECT_FALSE(e.title.isEmpty());
        EXPECT_TRUE(e.locked.contains(QStringLiteral("u_max")));
        const proto::ParamInfo* info = proto::findParamByName(lab.param);
        ASSERT_NE(info, nullptr);
        std::vector<double> swept;
        std::vector<QString> files;
        float inForce = NAN;
        int arms = 0;
        for (const ExperimentStep& s : e.steps) {
            EXPECT_GT(s.line, 0) << "every step knows its line";
            if (s.kind == ExperimentStepKind::SetParams) {
                for (const ParamWrite& w : s.params) {
                    if (w.id == static_cast<std::uint16_t>(info->id)) {
                        inForce = w.value;
                    }
                }
            }
            if (s.kind == ExperimentStepKind::RecordStart) {
                // the value in force when the recording starts is the iteration's value
                ASSERT_FALSE(s.variables.isEmpty());
                EXPECT_EQ(s.variables.back().first, QString::fromLatin1(lab.param));
                EXPECT_FLOAT_EQ(inForce, static_cast<float>(s.variables.back().second));
                swept.push_back(s.variables.back().second);
                files.push_back(s.fileName);
            }
            arms += s.kind == ExperimentStepKind::Arm ? 1 : 0;
            for (const ParamWrite& w : s.params) {
                EXPECT_FALSE(e.locked.contains(QString::fromLatin1(proto::findParam(w.id)->name)))
                    << "a shipped lab does not write what it locks";
            }
        }
        EXPECT_EQ(swept, lab.values) << lab.file;
        EXPECT_EQ(std::set<QString>(files.begin(), files.end()).size(), lab.values.size()) << "distinct names";
        EXPECT_EQ(arms, 1);
        EXPECT_EQ(e.steps.back().kind, ExperimentStepKind::Disarm);
        EXPECT_GT(e.plannedSeconds(), 5.0);
        EXPECT_LT(e.plannedSeconds(), 20.0) << "short enough for the tests";
    }
    Experiment e1;
    ExperimentError err;
    ASSERT_TRUE(loadExperimentFile(kLabs + QStringLiteral("lab1-lqr.json"), e1, err)) << err.toString().toStdString();
    int records = 0;
    for (const ExperimentStep& s : e1.steps) {
        records += s.kind == ExperimentStepKind::RecordStart ? 1 : 0;
        if (s.kind == ExperimentStepKind::SetMode) {
            EXPECT_EQ(s.mode, proto::ControlMode::LqrOnly);
        }
    }
    EXPECT_EQ(records, 1);
}

TEST(ExperimentParse, ScenarioStepSetsControllerParametersModeAndReferenceButNoLimits) {
    const Experiment e = parseOk(R"({"steps": [{"scenario": "paper-fig10"}]})");
    ASSERT_EQ(e.steps.size(), 3);
    EXPECT_EQ(e.steps[0].kind, ExperimentStepKind::SetParams);
    EXPECT_EQ(e.steps[1].kind, ExperimentStepKind::SetMode);
    EXPECT_EQ(e.steps[1].mode, proto::ControlMode::LqrDiscreteCbf);
    EXPECT_EQ(e.steps[2].kind, ExperimentStepKind::SetReference);
    EXPECT_EQ(e.steps[2].reference.pulses.size(), 4);
    std::map<std::uint16_t, float> v;
    for (const ParamWrite& w : e.steps[0].params) {
        v[w.id] = w.value;
    }
    EXPECT_FLOAT_EQ(v.at(pid(proto::ParamId::GammaD)), 0.25f);
    EXPECT_FLOAT_EQ(v.at(pid(proto::ParamId::Ts)), 0.02f) << "the discrete mode's period";
    for (proto::ParamId limit : {proto::ParamId::UMax, proto::ParamId::FallenAlpha,
                                 proto::ParamId::WheelOverspeed, proto::ParamId::LinkTimeout}) {
        EXPECT_EQ(v.count(pid(limit)), 0u) << "limits are the bench's, not the scenario's";
    }
    EXPECT_TRUE(lockedViolations(e, {QStringLiteral("u_max"), QStringLiteral("fallen_alpha")}).isEmpty());
}

TEST(ExperimentParse, MalformedFilesNameTheLineAndTheStep) {
    struct Case {
        const char* text;
        int line;
        const char* where;
        const char* words;
    };
    const Case cases[] = {
        {"{\"steps\": [\n {\"arm\": true},\n {\"set\": {\"gama\": 5}}\n]}", 3, "steps[1].set.gama", "unknown parameter 'gama'"},
        {"{\"steps\": [\n {\"set\": {\"gamma\": 5000}}\n]}", 2, "steps[0].set.gamma", "out_of_range"},
        {"{\"steps\": [\n {\"arm\": true},\n {\"jump\": true}\n]}", 3, "steps[1]", "unknown key 'jump'"},
        {"{\"steps\": [\n {\"arm\": true, \"disarm\": true}\n]}", 2, "steps[0]", "one action per step"},
        {"{\"steps\": [\n {\"wait\": \"reference\"}\n]}", 2, "steps[0]", "no reference step"},
        {"{\"steps\": [\n {\"reference\": {\"periodic\": {\"count\": 0}}},\n {\"wait\": \"reference\"}\n]}", 3, "steps[1]", "never"},
        {"{\"steps\": [\n {\"record\": \"../x.csv\"}\n]}", 2, "steps[0].record", "plain file name"},
        {"{\"steps\": [\n {\"record\": \"a.txt\"}\n]}", 2, "steps[0].record", ".csv"},
        {"{\"steps\": [\n {\"stop_record\": true}\n]}", 2, "steps[0]", "without a recording"},
        {"{\"steps\": [\n {\"repeat\": {\"gamma\": [1, 2]}, \"steps\": [\n  {\"record\": \"g.csv\"},\n  {\"stop_record\": true}]}\n]}",
         3, "steps[0].steps[0]", "written twice"},
        {"{\"steps\": [\n {\"repeat\": {\"gamma\": [1, 2]}, \"steps\": [\n  {\"record\": \"g-{gama}.csv\"}]}\n]}",
         3, "steps[0].steps[0].record", "not a repeat variable"},
        {"{\"steps\": [\n {\"mode\": \"fast\"}\n]}", 2, "steps[0]", "lqr"},
        {"{\"steps\": [\n {\"scenario\": \"no-such-scenario\"}\n]}", 2, "steps[0]", "no-such-scenario"},
        {"{\"steps\": [\n {\"arm\": true},\n ]}", 3, "", "JSON syntax"},
        {"{\"locked\": [\"u_maxx\"], \"steps\": [{\"arm\": true}]}", 1, "locked[0]", "unknown parameter"},
    };
    for (const Case& c : cases) {
        const ExperimentError err = parseBad(c.text);
        EXPECT_EQ(err.line, c.line) << c.text << "\n-> " << err.toString().toStdString();
        EXPECT_EQ(err.where.toStdString(), c.where) << c.text;
        EXPECT_TRUE(err.message.contains(QString::fromLatin1(c.words))) << err.toString().toStdString();
        EXPECT_TRUE(err.toString().startsWith(QStringLiteral("t.json:%1: ").arg(c.line))) << err.toString().toStdString();
    }
}

TEST(ExperimentParse, LockedParametersAreFoundWithTheirLine) {
    const Experiment e = parseOk("{\"steps\": [\n {\"set\": {\"gamma\": 5}},\n {\"set\": {\"u_max\": 0.5, \"c1\": 1}},\n"
                                 " {\"repeat\": {\"fallen_alpha\": [0.2, 0.3]}, \"steps\": [{\"wait\": 0}]}\n]}");
    const QStringList v = lockedViolations(e, {QStringLiteral("u_max"), QStringLiteral("fallen_alpha")});
    ASSERT_EQ(v.size(), 2) << v.join(QLatin1Char('\n')).toStdString();
    EXPECT_TRUE(v[0].contains(QStringLiteral(":3: steps[1]: u_max is locked"))) << v[0].toStdString();
    EXPECT_TRUE(v[1].contains(QStringLiteral(":4: steps[2]: fallen_alpha is locked"))) << v[1].toStdString();
    EXPECT_TRUE(lockedViolations(e, {QStringLiteral("wheel_overspeed")}).isEmpty());
}

TEST(ExperimentParse, InstructorFile) {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("instructor.json"));
    QFile f(path);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("{\"locked\": [\"u_max\", \"wheel_overspeed\"]}");
    f.close();
    QStringList locked;
    QString why;
    ASSERT_TRUE(loadInstructorFile(path, locked, &why)) << why.toStdString();
    EXPECT_EQ(locked, QStringList({QStringLiteral("u_max"), QStringLiteral("wheel_overspeed")}));
    ASSERT_TRUE(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
    f.write("{\n\"locked\": [\"u_max\", \"speed\"]}");
    f.close();
    EXPECT_FALSE(loadInstructorFile(path, locked, &why));
    EXPECT_TRUE(why.contains(QStringLiteral(":2:")) && why.contains(QStringLiteral("speed"))) << why.toStdString();
}

// ---------------------------------------------------------------------------------------------
// Runner on the simulated board

TEST(ExperimentRunner, GammaSweepRecordsOneCompleteFilePerValueWithItsParamLine) {
    SimulatedLink link(demo());
    ASSERT_TRUE(connect(link));
    BoardState board(link);
    Experiment e;
    ExperimentError err;
    ASSERT_TRUE(loadExperimentFile(kLabs + QStringLiteral("lab2-cbf-gamma.json"), e, err));
    QTemporaryDir dir;
    ExperimentRunner runner(link);
    RunnerProbe probe(runner);
    ExperimentRunnerOptions o;
    o.outputDir = dir.path();
    QString why;
    ASSERT_TRUE(runner.start(e, o, &why)) << why.toStdString();
    EXPECT_TRUE(runner.isRunning());
    ASSERT_TRUE(waitUntil([&] { return probe.done; }, 30000));
    const ExperimentResult& r = probe.result;
    EXPECT_TRUE(r.ok) << r.message.toStdString();
    EXPECT_FALSE(r.aborted);
    EXPECT_TRUE(r.disarmConfirmed);
    EXPECT_EQ(probe.started.size(), static_cast<std::size_t>(e.steps.size())) << "every step started once, in order";
    for (std::size_t i = 0; i < probe.started.size(); ++i) {
        EXPECT_EQ(probe.started[i], static_cast<int>(i));
        EXPECT_TRUE(probe.finished[i].second) << probe.messages[static_cast<int>(i)].toStdString();
    }
    ASSERT_FALSE(probe.fractions.empty());
    for (std::size_t i = 1; i < probe.fractions.size(); ++i) {
        EXPECT_GE(probe.fractions[i], probe.fractions[i - 1]) << "progress never goes back";
    }
    EXPECT_DOUBLE_EQ(probe.fractions.back(), 1.0);
    spin(200);
    EXPECT_EQ(board.last.supervisor, proto::SupervisorState::Disarmed) << "the run ends disarmed";

    const double gammas[] = {1, 5, 14, 55};
    ASSERT_EQ(r.recordings.size(), 4);
    double prevPeak = 0.0;
    for (int i = 0; i < 4; ++i) {
        const ExperimentRecording& rec = r.recordings[i];
        EXPECT_TRUE(rec.complete);
        EXPECT_EQ(QFileInfo(rec.path).fileName(), QStringLiteral("gamma-%1.csv").arg(gammas[i]));
        EXPECT_FALSE(QFile::exists(rec.path + QStringLiteral(".part")));
        const Recording csv = readCsv(rec.path);
        EXPECT_FALSE(csv.truncatedLastLine);
        EXPECT_EQ(csv.samples.size(), rec.samples);
        ASSERT_TRUE(initialParam(csv, "gamma").has_value());
        EXPECT_FLOAT_EQ(*initialParam(csv, "gamma"), static_cast<float>(gammas[i]));
        EXPECT_EQ(csv.meta("experiment"), "lab2-cbf-gamma");
        EXPECT_EQ(csv.meta("experiment_gamma"), QString::number(gammas[i]).toStdString());
        for (const ParamEvent& p : csv.params) {
            EXPECT_NE(p.name, "gamma") << "gamma does not change inside its recording";
        }
        // the recording holds the two pulses and the board armed throughout
        double peak = 0.0;
        bool pos = false;
        bool neg = false;
        for (const Sample& s : csv.samples) {
            EXPECT_EQ(s.faults, 0u);
            EXPECT_EQ(s.mode, proto::ControlMode::LqrContinuousCbf);
            pos = pos || s.alphaRef > 0.1f;
            neg = neg || s.alphaRef < -0.1f;
            peak = std::max(peak, static_cast<double>(std::fabs(s.alpha)));
        }
        EXPECT_TRUE(pos && neg) << "both pulses recorded";
        EXPECT_GE(csv.samples.back().t_s - csv.samples.front().t_s, 2.1) << "to the end of the reference + 0.8 s";
        EXPECT_LT(peak, 0.087 + 0.003) << "the CBF keeps |alpha| <= alpha_max";
        EXPECT_GT(peak, prevPeak) << "a faster rate lets the pendulum closer to the limit";
        prevPeak = peak;
    }
    link.close();
}

TEST(ExperimentRunner, LockedLimitIsRefusedBeforeAnythingIsSent) {
    SimulatedLink link(demo());
    ASSERT_TRUE(connect(link));
    RequestCounter requests(link);
    const Experiment e = parseOk("{\"steps\": [{\"set\": {\"gamma\": 3}}, {\"arm\": true},\n"
                                 " {\"set\": {\"u_max\": 0.3}}, {\"wait\": 1}]}");
    ExperimentRunner runner(link);
    RunnerProbe probe(runner);
    ExperimentRunnerOptions o;
    o.locked = QStringList{QStringLiteral("u_max")};
    QString why;
    EXPECT_FALSE(runner.start(e, o, &why));
    EXPECT_TRUE(why.contains(QStringLiteral("u_max is locked"))) << why.toStdString();
    EXPECT_TRUE(why.contains(QStringLiteral(":2:"))) << "names the line: " << why.toStdString();
    EXPECT_TRUE(runner.result().refused);
    EXPECT_FALSE(runner.isRunning());
    spin(500);
    EXPECT_EQ(requests.n, 0) << "nothing was sent";
    EXPECT_TRUE(probe.started.empty());
    EXPECT_FALSE(probe.done);
    EXPECT_FLOAT_EQ(*link.paramValues().value(proto::ParamId::Gamma), proto::findParam(proto::ParamId::Gamma)->defaultValue)
        << "not even the steps before the locked one";
    // the experiment's own list locks too
    Experiment e2 = e;
    e2.locked = QStringList{QStringLiteral("u_max")};
    EXPECT_FALSE(runner.start(e2, ExperimentRunnerOptions{}, &why));
    spin(200);
    EXPECT_EQ(requests.n, 0);
    link.close();
}

TEST(ExperimentRunner, StopDisarmsKeepsFinishedFilesAndClosesTheCurrentOne) {
    SimulatedLink link(demo());
    ASSERT_TRUE(connect(link));
    BoardState board(link);
    const Experiment e = parseOk(R"({"steps": [
        {"arm": true},
        {"repeat": {"gamma": [2, 4]}, "steps": [
            {"record": "g{n}-{gamma}.csv"}, {"wait": 1.0}, {"stop_record": true}]},
        {"record": "long.csv"}, {"wait": 60}, {"stop_record": true}, {"disarm": true}]})");
    QTemporaryDir dir;
    ExperimentRunner runner(link);
    RunnerProbe probe(runner);
    QString abortReason;
    QObject::connect(&runner, &ExperimentRunner::aborting, [&](const QString& w) { abortReason = w; });
    ExperimentRunnerOptions o;
    o.outputDir = dir.path();
    ASSERT_TRUE(runner.start(e, o));
    // stop inside the long wait, once the last recording has rows
    ASSERT_TRUE(waitUntil([&] {
        return runner.currentStep() >= 0 && e.steps[runner.currentStep()].kind == ExperimentStepKind::Wait &&
               e.steps[runner.currentStep()].seconds > 10 && board.last.supervisor == proto::SupervisorState::Armed;
    }, 20000));
    spin(100);
    runner.stop(QStringLiteral("STOP pressed"));
    ASSERT_TRUE(waitUntil([&] { return probe.done; }, 5000));
    const ExperimentResult& r = probe.result;
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(r.aborted);
    EXPECT_EQ(r.message, QStringLiteral("STOP pressed"));
    EXPECT_EQ(abortReason, QStringLiteral("STOP pressed"));
    EXPECT_TRUE(r.disarmConfirmed);
    spin(300);
    EXPECT_EQ(board.last.supervisor, proto::SupervisorState::Disarmed) << "read from the board's telemetry";
    ASSERT_EQ(r.recordings.size(), 3);
    EXPECT_EQ(QFileInfo(r.recordings[0].path).fileName(), QStringLiteral("g1-2.csv"));
    EXPECT_EQ(QFileInfo(r.recordings[1].path).fileName(), QStringLiteral("g2-4.csv"));
    for (int i = 0; i < 2; ++i) {
        EXPECT_TRUE(r.recordings[i].complete);
        const Recording csv = readCsv(r.recordings[i].path);
        EXPECT_FALSE(csv.aborted) << "a finished recording says nothing of the later abort";
        // at least the whole wait (plus the board time the stop request took: at 10x real time
        // a loaded host adds seconds of board time)
        EXPECT_GE(csv.samples.back().t_s - csv.samples.front().t_s, 0.99) << "a whole wait";
        EXPECT_LT(csv.samples.back().t_s - csv.samples.front().t_s, 10.0);
    }
    const ExperimentRecording& cut = r.recordings[2];
    EXPECT_FALSE(cut.complete) << "closed by the abort";
    EXPECT_TRUE(QFile::exists(cut.path)) << "closed cleanly: renamed from .part";
    EXPECT_FALSE(QFile::exists(cut.path + QStringLiteral(".part")));
    const Recording csv = readCsv(cut.path);
    EXPECT_GT(csv.samples.size(), 50u) << "the rows so far are kept";
    EXPECT_EQ(csv.samples.size(), cut.samples);
    EXPECT_TRUE(csv.aborted) << "the file itself says it was cut short";
    EXPECT_EQ(csv.abortReason, "STOP pressed");
    EXPECT_TRUE(csv.haveFooter);
    // (the CSV has no supervisor column: a disarmed board's output is exactly 0)
    EXPECT_EQ(csv.samples.back().u, 0.0f) << "the file ends after the disarm took effect";
    EXPECT_TRUE(std::any_of(csv.samples.begin(), csv.samples.end(), [](const Sample& x) { return x.u != 0.0f; }))
        << "armed before";
    link.close();
}

TEST(ExperimentRunner, FaultLatchedByTheBoardAbortsTheRun) {
    SimulatedLink link(demo());
    ASSERT_TRUE(connect(link));
    // a small fallen_alpha (above alpha0 = 0.069 rad): a large pulse trips the supervisor
    const Experiment e = parseOk(R"({"steps": [
        {"mode": "lqr"}, {"set": {"fallen_alpha": 0.1}}, {"arm": true}, {"record": "f.csv"},
        {"reference": {"pulses": [{"start_s": 0.1, "width_s": 0.5, "amplitude_rad": 0.3}]}},
        {"wait": 5}, {"stop_record": true}, {"set": {"gamma": 2}}]})");
    QTemporaryDir dir;
    ExperimentRunner runner(link);
    RunnerProbe probe(runner);
    ExperimentRunnerOptions o;
    o.outputDir = dir.path();
    ASSERT_TRUE(runner.start(e, o));
    ASSERT_TRUE(waitUntil([&] { return probe.done; }, 10000));
    const ExperimentResult& r = probe.result;
    EXPECT_TRUE(r.aborted);
    EXPECT_TRUE(r.message.contains(QStringLiteral("pendulum_fallen"))) << r.message.toStdString();
    EXPECT_NE(r.faults & proto::fault::kPendulumFallen, 0u);
    EXPECT_TRUE(r.disarmConfirmed) << "a latched fault holds the output at 0";
    EXPECT_EQ(r.failedStep, 5) << "during the wait";
    ASSERT_EQ(r.recordings.size(), 1);
    EXPECT_FALSE(r.recordings[0].complete);
    const Recording csv = readCsv(r.recordings[0].path);
    EXPECT_GT(csv.samples.size(), 0u);
    EXPECT_NE(csv.samples.back().faults & proto::fault::kPendulumFallen, 0u) << "the file shows the fault";
    EXPECT_EQ(csv.samples.back().u, 0.0f);
    EXPECT_FLOAT_EQ(*link.paramValues().value(proto::ParamId::Gamma), proto::findParam(proto::ParamId::Gamma)->defaultValue)
        << "no step after the abort was sent";
    link.close();
}

TEST(ExperimentRunner, LostLinkAbortsAndTheBoardFailsSafe) {
    SimulatedLink link(demo());
    ASSERT_TRUE(connect(link));
    BoardState board(link);
    const Experiment e = parseOk(R"({"steps": [{"arm": true}, {"record": "l.csv"}, {"wait": 60}, {"stop_record": true}]})");
    QTemporaryDir dir;
    ExperimentRunner runner(link);
    RunnerProbe probe(runner);
    ExperimentRunnerOptions o;
    o.outputDir = dir.path();
    ASSERT_TRUE(runner.start(e, o));
    ASSERT_TRUE(waitUntil([&] { return runner.currentStep() == 2 && board.last.supervisor == proto::SupervisorState::Armed; }, 10000));
    spin(200);
    // nothing from the board reaches the host (the board still hears the host): the link is
    // Lost; the line comes back a moment after the runner noticed
    QObject::connect(&runner, &ExperimentRunner::aborting, [&link] {
        QTimer::singleShot(300, [&link] { link.setFaultInjection(FaultInjection{}); });
    });
    FaultInjection silent;
    silent.dropProbability = 1.0;
    link.setFaultInjection(silent);
    ASSERT_TRUE(waitUntil([&] { return probe.done; }, 10000));
    EXPECT_TRUE(probe.result.aborted);
    EXPECT_TRUE(probe.result.message.contains(QStringLiteral("lost"))) << probe.result.message.toStdString();
    ASSERT_EQ(probe.result.recordings.size(), 1);
    EXPECT_TRUE(QFile::exists(probe.result.recordings[0].path));
    EXPECT_GT(readCsv(probe.result.recordings[0].path).samples.size(), 50u);
    EXPECT_TRUE(probe.result.disarmConfirmed) << "the disarm is sent again once the link is back";
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 5000));
    spin(300);
    EXPECT_NE(board.last.supervisor, proto::SupervisorState::Armed);
    link.close();
}

TEST(ExperimentRunner, RefusesWithoutAConnectedLinkOrOutputDirectory) {
    SimulatedLink link(demo());
    const Experiment e = parseOk(R"({"steps": [{"record": "x.csv"}, {"wait": 0.1}]})");
    ExperimentRunner runner(link);
    QString why;
    ExperimentRunnerOptions o;
    o.outputDir = QStringLiteral("/tmp");
    EXPECT_FALSE(runner.start(e, o, &why));
    EXPECT_TRUE(why.contains(QStringLiteral("not connected"))) << why.toStdString();
    ASSERT_TRUE(connect(link));
    EXPECT_FALSE(runner.start(e, ExperimentRunnerOptions{}, &why));
    EXPECT_TRUE(why.contains(QStringLiteral("output directory"))) << why.toStdString();
    link.close();
}

// Issue 24: an experiment cannot exhaust the machine. The limits are checked while the file is
// parsed (repeats expanded), with the line and the step of the first step beyond them.
namespace {

/// {"repeat": {"gamma": [1, 2, ..., n]}, "steps": [record, wait, stop_record]} on line 3.
std::string sweepOf(int n, double waitS) {
    std::string values;
    for (int i = 1; i <= n; ++i) {
        values += (i > 1 ? "," : "") + std::to_string(i);
    }
    return "{\"steps\": [\n {\"arm\": true},\n {\"repeat\": {\"gamma\": [" + values +
           "]}, \"steps\": [{\"record\": \"g-{n}.csv\"}, {\"wait\": " + std::to_string(waitS) +
           "}, {\"stop_record\": true}]}\n]}";
}

} // namespace

TEST(ExperimentLimits, TheFiveThousandRecordingSweepIsRefusedWithItsLimit) {
    namespace L = experiment_limits;
    const std::string text = sweepOf(5000, 0.001);
    const ExperimentError err = parseBad(text.c_str());
    EXPECT_EQ(err.line, 3) << err.toString().toStdString();
    EXPECT_TRUE(err.message.contains(QStringLiteral("limit: %1 recordings").arg(L::kMaxRecordings)))
        << err.toString().toStdString();
    // the step that would make recording kMaxRecordings + 1
    EXPECT_EQ(err.where.toStdString(), "steps[1].steps[0]");
}

TEST(ExperimentLimits, AnExperimentAtTheLimitParses) {
    namespace L = experiment_limits;
    const std::string text = sweepOf(L::kMaxRecordings, 0.001);
    const Experiment e = parseOk(text.c_str());
    EXPECT_EQ(e.recordingCount(), L::kMaxRecordings);
    EXPECT_LE(e.steps.size(), L::kMaxSteps);
    EXPECT_LE(e.estimatedOutputBytes(), L::kMaxOutputBytes);
}

TEST(ExperimentLimits, StepsBoardTimeAndOutputSizeAreBounded) {
    namespace L = experiment_limits;
    // steps: 2 per iteration (the repeat's set and one wait) -> more than kMaxSteps
    std::string values;
    for (int i = 0; i < L::kMaxSteps / 2 + 1; ++i) {
        values += (i > 0 ? "," : "") + std::to_string(1 + i % 100);
    }
    const std::string steps = "{\"steps\": [\n {\"repeat\": {\"gamma\": [" + values +
                              "]}, \"steps\": [{\"wait\": 0}]}\n]}";
    ExperimentError err = parseBad(steps.c_str());
    EXPECT_TRUE(err.message.contains(QStringLiteral("limit: %1 steps").arg(L::kMaxSteps)))
        << err.toString().toStdString();
    // board time: three waits of an hour
    err = parseBad("{\"steps\": [\n {\"wait\": 3600},\n {\"wait\": 3600},\n {\"wait\": 3600}\n]}");
    EXPECT_EQ(err.line, 4);
    EXPECT_TRUE(err.message.contains(QStringLiteral("limit: %1 s").arg(L::kMaxBoardSeconds)))
        << err.toString().toStdString();
    // output: an hour recorded at up to 2 kHz is more than the output limit
    err = parseBad("{\"steps\": [\n {\"record\": \"long.csv\"},\n {\"wait\": 3600},\n {\"stop_record\": true}\n]}");
    EXPECT_EQ(err.line, 3);
    EXPECT_TRUE(err.message.contains(QStringLiteral("limit: %1 MiB").arg(L::kMaxOutputBytes / (1024.0 * 1024.0), 0, 'f', 0)))
        << err.toString().toStdString();
    // the shipped labs are far inside every limit
    for (const char* lab : {"lab1-lqr.json", "lab2-cbf-gamma.json", "lab3-discrete-cbf.json"}) {
        Experiment e;
        ASSERT_TRUE(loadExperimentFile(kLabs + QString::fromLatin1(lab), e, err)) << err.toString().toStdString();
        EXPECT_LT(e.estimatedOutputBytes(), L::kMaxOutputBytes / 10.0) << lab;
    }
}

TEST(ExperimentLimits, RecordingNamesArePortableFileNamesCheckedAtParseTime) {
    struct Case {
        std::string name;
        const char* words;
    };
    const std::string longName = std::string(300, 'a') + ".csv";
    const Case bad[] = {
        {"a\\u0000b.csv", "control character"},   // NUL: it used to write out/a
        {"a\\nb.csv", "control character"},
        {"a\\u001fb.csv", "control character"},
        {longName, "at most 200"},
        {"a b.csv", "not portable"},
        {"a:b.csv", "not portable"},
        {"-x.csv", "starts with '-'"},
        {".csv", "plain file name"},
    };
    for (const Case& c : bad) {
        const std::string text = "{\"steps\": [\n {\"record\": \"" + c.name + "\"},\n {\"stop_record\": true}\n]}";
        const ExperimentError err = parseBad(text.c_str());
        EXPECT_EQ(err.line, 2) << c.name;
        EXPECT_TRUE(err.message.contains(QString::fromLatin1(c.words))) << c.name << " -> " << err.toString().toStdString();
    }
    // what the shipped labs and the numbers of a sweep give is accepted
    for (const char* ok : {"gamma-1e+06.csv", "gamma_d-0.05.csv", "run-{n}.csv"}) {
        const std::string text = std::string("{\"steps\": [{\"repeat\": {\"gamma\": [1]}, \"steps\": [{\"record\": \"") +
                                 ok + "\"}, {\"stop_record\": true}]}]}";
        (void)parseOk(text.c_str());
    }
    EXPECT_TRUE(recordingNameProblem(QStringLiteral("gamma-5.csv")).isEmpty());
    EXPECT_FALSE(recordingNameProblem(QString(201, QLatin1Char('b')) + QStringLiteral(".csv")).isEmpty());
}

TEST(ExperimentRunner, TheOutputDirectoryIsCreatedAlsoWithoutARecording) {
    SimulatedLink link(demo());
    ASSERT_TRUE(connect(link));
    QTemporaryDir dir;
    const QString out = dir.filePath(QStringLiteral("not/yet/there"));
    const Experiment e = parseOk(R"({"steps": [{"wait": 0.01}]})");
    ExperimentRunner runner(link);
    ExperimentRunnerOptions o;
    o.outputDir = out;
    QString why;
    ASSERT_TRUE(runner.start(e, o, &why)) << why.toStdString();
    EXPECT_TRUE(QFileInfo(out).isDir()) << "created before anything is sent: the results go there";
    ASSERT_TRUE(waitUntil([&] { return !runner.isRunning(); }, 10000));
    link.close();
}

// Issue 24: a board-time wait does not depend on the simulated board's speed factor: it counts
// from the end of the step before, and a recording that it ends ends at its target ("wait 0.001"
// used to record 10 ms at speed 1 and 100-200 ms at speed 10: a batch is 10 ms x speed).
TEST(ExperimentRunner, AShortWaitRecordsAboutTheSameBoardTimeAtSpeed1And10) {
    const Experiment e = parseOk(R"({"steps": [{"arm": true}, {"repeat": {"gamma": [1, 2, 3]}, "steps": [
        {"record": "g-{n}.csv"}, {"wait": 0.001}, {"stop_record": true}]}]})");
    for (double speed : {1.0, 10.0}) {
        SimulatedLinkOptions so = demo();
        so.speed = speed;
        SimulatedLink link(so);
        ASSERT_TRUE(connect(link));
        QTemporaryDir dir;
        ExperimentRunner runner(link);
        RunnerProbe probe(runner);
        ExperimentRunnerOptions o;
        o.outputDir = dir.path();
        ASSERT_TRUE(runner.start(e, o));
        ASSERT_TRUE(waitUntil([&] { return probe.done; }, 30000));
        ASSERT_TRUE(probe.result.ok) << probe.result.message.toStdString();
        ASSERT_EQ(probe.result.recordings.size(), 3);
        for (const ExperimentRecording& rec : probe.result.recordings) {
            const double span = rec.summary.samples > 0 ? rec.summary.lastT - rec.summary.firstT : 0.0;
            EXPECT_LE(span, 0.001 + 1e-9) << "speed " << speed << ": " << rec.summaryText.toStdString();
            EXPECT_LE(rec.summary.samples, 2u) << "speed " << speed << ": " << rec.summaryText.toStdString();
        }
        link.close();
    }
}

namespace {

/// Runs one shipped lab to its end on the link; every step must succeed.
void runLabToCompletion(Link& link, const QString& file, QStringList* messages = nullptr) {
    Experiment e;
    ExperimentError err;
    ASSERT_TRUE(loadExperimentFile(kLabs + file, e, err)) << err.toString().toStdString();
    QTemporaryDir dir;
    ExperimentRunner runner(link);
    RunnerProbe probe(runner);
    ExperimentRunnerOptions o;
    o.outputDir = dir.path();
    QString why;
    ASSERT_TRUE(runner.start(e, o, &why)) << file.toStdString() << ": " << why.toStdString();
    ASSERT_TRUE(waitUntil([&] { return probe.done; }, 90000)) << file.toStdString();
    EXPECT_TRUE(probe.result.ok) << file.toStdString() << ": " << probe.result.message.toStdString();
    for (std::size_t i = 0; i < probe.finished.size(); ++i) {
        EXPECT_TRUE(probe.finished[i].second)
            << file.toStdString() << " step " << i + 1 << ": " << probe.messages[static_cast<int>(i)].toStdString();
    }
    EXPECT_EQ(probe.started.size(), static_cast<std::size_t>(e.steps.size())) << file.toStdString();
    for (const ExperimentRecording& rec : probe.result.recordings) {
        EXPECT_TRUE(rec.complete) << rec.path.toStdString();
    }
    if (messages != nullptr) {
        *messages = probe.messages;
    }
}

} // namespace

// Issue 23: the demo as the window starts it (the paper's scenario, armed at once): every
// shipped lab runs to its end from there, one after the other (lab 2 writes control_period,
// which cannot change while armed: it is equal to the one in force, so it is not written).
TEST(ExperimentRunner, ShippedLabsRunFromTheDemosFirstScreen) {
    SimulatedLinkOptions o; // the GUI's demo: scenario applied, armed by itself
    o.speed = 10.0;
    SimulatedLink link(o);
    ASSERT_TRUE(connect(link));
    BoardState board(link);
    ASSERT_TRUE(waitUntil([&] { return board.last.supervisor == proto::SupervisorState::Armed; }, 5000));
    for (const char* lab : {"lab1-lqr.json", "lab2-cbf-gamma.json", "lab3-discrete-cbf.json"}) {
        runLabToCompletion(link, QString::fromLatin1(lab));
    }
    link.close();
}

// Issue 23: a board that was armed and whose pendulum then fell (disarmed: it lies on its
// stop, ARM is refused while the condition is present): the experiment stands the virtual
// pendulum up (PLANT_RESET), clears the fault and arms, and says so in the arm step.
TEST(ExperimentRunner, ShippedLabsStandAFallenVirtualPendulumUp) {
    SimulatedLinkOptions o;
    o.speed = 10.0;
    SimulatedLink link(o);
    ASSERT_TRUE(connect(link));
    BoardState board(link);
    ASSERT_TRUE(waitUntil([&] { return board.last.supervisor == proto::SupervisorState::Armed; }, 5000));
    for (const char* lab : {"lab1-lqr.json", "lab2-cbf-gamma.json", "lab3-discrete-cbf.json"}) {
        (void)link.disarm();
        ASSERT_TRUE(waitUntil([&] { return std::fabs(board.last.alpha) > 0.6f; }, 10000)) << "the pendulum falls past fallen_alpha";
        QStringList messages;
        runLabToCompletion(link, QString::fromLatin1(lab), &messages);
        EXPECT_TRUE(messages.join(QLatin1Char('\n')).contains(QStringLiteral("stood up")))
            << lab << ": " << messages.join(QLatin1Char('\n')).toStdString();
    }
    link.close();
}
