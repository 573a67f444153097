#include "core/sim/scenario.hpp"

#include "core/json/json.hpp"
#include "core/protocol/messages.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <fstream>
#include <functional>
#include <sstream>
#include <system_error>

namespace rwp::sim {

using json::JsonValue;
using json::parseJson;

double boardDefault(protocol::ParamId id) {
    const protocol::ParamInfo* info = protocol::findParam(id);
    return info != nullptr ? static_cast<double>(info->defaultValue) : 0.0;
}

control::Nominal Scenario::effectiveNominal() const {
    if (!nominalAuto) {
        return nominal;
    }
    return mode == control::Mode::LqrDiscreteCbf ? control::Nominal::Discrete
                                                 : control::Nominal::Continuous;
}

void makeIdeal(Scenario& s) {
    s.sensor = SensorModel::Exact;
    s.velocity = VelocitySource::Exact;
    s.deadZone = 0.0;
}

const char* toString(SensorModel m) {
    switch (m) {
    case SensorModel::Exact:
        return "exact";
    case SensorModel::UniformNoise:
        return "uniform_noise";
    case SensorModel::Quantize:
        return "quantize";
    }
    return "?";
}

const char* toString(VelocitySource v) {
    switch (v) {
    case VelocitySource::Exact:
        return "exact";
    case VelocitySource::Kalman:
        return "kalman";
    case VelocitySource::BackwardEuler:
        break;
    }
    return "backward_euler";
}

const char* toString(GainSource g) { return g == GainSource::Designed ? "designed" : "paper"; }

namespace {

/// A value to assign: text from the command line (parsed per key), or a typed JSON value.
struct OptValue {
    bool fromJson = false;
    const JsonValue* json = nullptr; // when fromJson
    std::string text;                // when !fromJson
};

[[noreturn]] void bad(const std::string& key, const std::string& msg) {
    throw ScenarioError("key '" + key + "': " + msg);
}

double parseDoubleText(const std::string& key, const std::string& t) {
    double v = 0.0;
    const char* first = t.data();
    const char* last = t.data() + t.size();
    if (first != last && *first == '+') {
        ++first;
    }
    const auto r = std::from_chars(first, last, v);
    if (t.empty() || r.ec != std::errc() || r.ptr != last) {
        bad(key, "expected a number, got '" + t + "'");
    }
    if (!std::isfinite(v)) {
        bad(key, "must be finite, got '" + t + "'");
    }
    return v;
}

double toNumber(const std::string& key, const OptValue& v) {
    if (v.fromJson) {
        if (v.json->type != JsonValue::Type::Number) {
            bad(key, std::string("expected a number, got ") + v.json->typeName());
        }
        return v.json->number;
    }
    return parseDoubleText(key, v.text);
}

long long toInteger(const std::string& key, const OptValue& v) {
    const std::string t = v.fromJson ? v.json->text : v.text;
    if (v.fromJson && v.json->type != JsonValue::Type::Number) {
        bad(key, std::string("expected an integer, got ") + v.json->typeName());
    }
    long long out = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size()) {
        bad(key, "expected an integer, got '" + t + "'");
    }
    return out;
}

std::uint64_t toSeed(const std::string& key, const OptValue& v) {
    const std::string t = v.fromJson ? v.json->text : v.text;
    if (v.fromJson && v.json->type != JsonValue::Type::Number) {
        bad(key, std::string("expected a non-negative integer, got ") + v.json->typeName());
    }
    std::uint64_t out = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size()) {
        bad(key, "expected a non-negative integer, got '" + t + "'");
    }
    return out;
}

bool toBool(const std::string& key, const OptValue& v) {
    if (v.fromJson) {
        if (v.json->type != JsonValue::Type::Bool) {
            bad(key, std::string("expected true or false, got ") + v.json->typeName());
        }
        return v.json->boolean;
    }
    if (v.text == "true" || v.text == "1" || v.text == "on" || v.text == "yes") {
        return true;
    }
    if (v.text == "false" || v.text == "0" || v.text == "off" || v.text == "no") {
        return false;
    }
    bad(key, "expected true or false, got '" + v.text + "'");
}

std::string toText(const std::string& key, const OptValue& v) {
    if (v.fromJson) {
        if (v.json->type != JsonValue::Type::String) {
            bad(key, std::string("expected a string, got ") + v.json->typeName());
        }
        return v.json->text;
    }
    return v.text;
}

template <typename E>
E toEnum(const std::string& key, const OptValue& v,
         const std::vector<std::pair<const char*, E>>& choices) {
    const std::string t = toText(key, v);
    std::string list;
    for (const auto& c : choices) {
        if (t == c.first) {
            return c.second;
        }
        list += (list.empty() ? "" : ", ") + std::string(c.first);
    }
    bad(key, "unknown value '" + t + "' (one of: " + list + ")");
}

std::vector<PulseSpec> parsePulsesText(const std::string& key, const std::string& t) {
    // "start:width:amplitude,start:width:amplitude,..."; "none" or "" = no pulses
    std::vector<PulseSpec> out;
    if (t.empty() || t == "none") {
        return out;
    }
    std::stringstream ss(t);
    std::string item;
    while (std::getline(ss, item, ',')) {
        PulseSpec p;
        std::string f[3];
        std::stringstream is(item);
        int n = 0;
        while (n < 3 && std::getline(is, f[n], ':')) {
            ++n;
        }
        std::string rest;
        if (n != 3 || std::getline(is, rest)) {
            bad(key, "expected start:width:amplitude, got '" + item + "'");
        }
        p.startS = parseDoubleText(key, f[0]);
        p.widthS = parseDoubleText(key, f[1]);
        p.amplitudeRad = parseDoubleText(key, f[2]);
        out.push_back(p);
    }
    return out;
}

std::vector<PulseSpec> parsePulsesJson(const std::string& key, const JsonValue& v) {
    if (v.type != JsonValue::Type::Array) {
        bad(key, std::string("expected an array of pulses, got ") + v.typeName());
    }
    std::vector<PulseSpec> out;
    for (const JsonValue& e : v.array) {
        const std::string where = key + "[" + std::to_string(out.size()) + "]";
        if (e.type != JsonValue::Type::Object) {
            bad(where, std::string("expected an object, got ") + e.typeName());
        }
        PulseSpec p;
        bool have[3] = {false, false, false};
        for (const auto& kv : e.object) {
            OptValue ov;
            ov.fromJson = true;
            ov.json = &kv.second;
            const std::string k = where + "." + kv.first;
            if (kv.first == "start_s") {
                p.startS = toNumber(k, ov);
                have[0] = true;
            } else if (kv.first == "width_s") {
                p.widthS = toNumber(k, ov);
                have[1] = true;
            } else if (kv.first == "amplitude_rad") {
                p.amplitudeRad = toNumber(k, ov);
                have[2] = true;
            } else {
                bad(k, "unknown key (expected start_s, width_s, amplitude_rad)");
            }
        }
        if (!have[0] || !have[1] || !have[2]) {
            bad(where, "needs start_s, width_s and amplitude_rad");
        }
        out.push_back(p);
    }
    return out;
}

using Setter = std::function<void(Scenario&, const std::string&, const OptValue&)>;

struct Option {
    const char* key;
    Setter set;
};

#define RWP_NUM(field) [](Scenario& s, const std::string& k, const OptValue& v) { s.field = toNumber(k, v); }

const std::vector<Option>& options() {
    static const std::vector<Option> kOptions = {
        {"name", [](Scenario& s, const std::string& k, const OptValue& v) { s.name = toText(k, v); }},
        {"description",
         [](Scenario& s, const std::string& k, const OptValue& v) { s.description = toText(k, v); }},
        {"duration_s", RWP_NUM(durationS)},
        {"controller_period_s", RWP_NUM(controllerPeriodS)},
        {"max_plant_step_s", RWP_NUM(maxPlantStepS)},
        {"mode",
         [](Scenario& s, const std::string& k, const OptValue& v) {
             s.mode = toEnum<control::Mode>(k, v,
                                            {{"lqr", control::Mode::LqrOnly},
                                             {"lqr+ccbf", control::Mode::LqrContinuousCbf},
                                             {"lqr+dcbf", control::Mode::LqrDiscreteCbf}});
         }},
        {"nominal",
         [](Scenario& s, const std::string& k, const OptValue& v) {
             const std::string t = toText(k, v);
             if (t == "auto") {
                 s.nominalAuto = true;
                 return;
             }
             s.nominal = toEnum<control::Nominal>(k, v,
                                                  {{"continuous", control::Nominal::Continuous},
                                                   {"discrete", control::Nominal::Discrete}});
             s.nominalAuto = false;
         }},
        {"gains",
         [](Scenario& s, const std::string& k, const OptValue& v) {
             s.gains = toEnum<GainSource>(k, v, {{"paper", GainSource::Paper},
                                                 {"designed", GainSource::Designed}});
         }},
        {"cbf.gamma", RWP_NUM(gamma)},
        {"cbf.c1", RWP_NUM(c1)},
        {"cbf.c2", RWP_NUM(c2)},
        {"cbf.alpha_max", RWP_NUM(alphaMax)},
        {"cbf.gamma_d", RWP_NUM(gammaD)},
        {"cbf.start_s", RWP_NUM(cbfStartS)},
        {"cbf.robust",
         [](Scenario& s, const std::string& k, const OptValue& v) { s.cbfRobust = toBool(k, v); }},
        {"cbf.robust_k", RWP_NUM(robustSigmas)},
        {"cbf.form",
         [](Scenario& s, const std::string& k, const OptValue& v) {
             s.cbfForm = toEnum<control::CbfForm>(
                 k, v, {{"paper", control::CbfForm::Paper}, {"ecbf", control::CbfForm::Ecbf}});
         }},
        {"cbf.p1", RWP_NUM(cbfP1)},
        {"cbf.model_error", RWP_NUM(cbfModelError)},
        {"kalman.input_noise_density", RWP_NUM(kalmanInputNoiseDensity)},
        {"kalman.accel_noise", RWP_NUM(kalmanAccelNoise)},
        {"kalman.dead_zone",
         [](Scenario& s, const std::string& k, const OptValue& v) { s.kalmanDeadZone = toBool(k, v); }},
        {"u_max", RWP_NUM(uMax)},
        {"qp.max_iterations",
         [](Scenario& s, const std::string& k, const OptValue& v) {
             const long long n = toInteger(k, v);
             if (n < 1 || n > 100000) {
                 bad(k, "must be in 1..100000");
             }
             s.maxIterations = static_cast<int>(n);
         }},
        {"qp.tolerance", RWP_NUM(tolerance)},
        {"initial_state.alpha", RWP_NUM(x0(0))},
        {"initial_state.alpha_dot", RWP_NUM(x0(1))},
        {"initial_state.theta", RWP_NUM(x0(2))},
        {"initial_state.theta_dot", RWP_NUM(x0(3))},
        {"initial_state.hold_s", RWP_NUM(holdS)},
        {"reference.type",
         [](Scenario& s, const std::string& k, const OptValue& v) {
             s.referenceKind = toEnum<ReferenceKind>(k, v,
                                                     {{"none", ReferenceKind::None},
                                                      {"pulses", ReferenceKind::Pulses},
                                                      {"periodic", ReferenceKind::Periodic}});
         }},
        {"reference.pulses",
         [](Scenario& s, const std::string& k, const OptValue& v) {
             s.pulses = v.fromJson ? parsePulsesJson(k, *v.json) : parsePulsesText(k, v.text);
         }},
        {"reference.periodic.period_s", RWP_NUM(periodic.periodS)},
        {"reference.periodic.width_s", RWP_NUM(periodic.widthS)},
        {"reference.periodic.amplitude_rad", RWP_NUM(periodic.amplitudeRad)},
        {"reference.periodic.start_s", RWP_NUM(periodic.startS)},
        {"reference.periodic.alternate",
         [](Scenario& s, const std::string& k, const OptValue& v) {
             s.periodic.alternate = toBool(k, v);
         }},
        {"reference.periodic.count",
         [](Scenario& s, const std::string& k, const OptValue& v) {
             const long long n = toInteger(k, v);
             if (n < 0 || n > 1000000) {
                 bad(k, "must be in 0..1000000 (0 = unbounded)");
             }
             s.periodic.count = static_cast<int>(n);
         }},
        {"sensors.model",
         [](Scenario& s, const std::string& k, const OptValue& v) {
             s.sensor = toEnum<SensorModel>(k, v,
                                            {{"exact", SensorModel::Exact},
                                             {"uniform_noise", SensorModel::UniformNoise},
                                             {"quantize", SensorModel::Quantize}});
         }},
        {"sensors.pendulum_counts_per_rev", RWP_NUM(pendulumCountsPerRev)},
        {"sensors.wheel_counts_per_rev", RWP_NUM(wheelCountsPerRev)},
        {"sensors.velocity",
         [](Scenario& s, const std::string& k, const OptValue& v) {
             s.velocity = toEnum<VelocitySource>(k, v,
                                                 {{"backward_euler", VelocitySource::BackwardEuler},
                                                  {"exact", VelocitySource::Exact},
                                                  {"kalman", VelocitySource::Kalman}});
         }},
        {"sensors.noise_hold_s", RWP_NUM(noiseHoldS)},
        {"actuator.dead_zone", RWP_NUM(deadZone)},
        {"seed",
         [](Scenario& s, const std::string& k, const OptValue& v) { s.seed = toSeed(k, v); }},
        {"ideal",
         [](Scenario& s, const std::string& k, const OptValue& v) {
             if (toBool(k, v)) {
                 makeIdeal(s);
             }
         }},
    };
    return kOptions;
}

#undef RWP_NUM

void apply(Scenario& s, const std::string& key, const OptValue& v) {
    for (const char* prefix : {"plant.", "model."}) {
        const std::string p(prefix);
        if (key.compare(0, p.size(), p) == 0) {
            const std::string name = key.substr(p.size());
            model::PlantParams& pp = (p == "plant.") ? s.plant : s.modelPlant;
            double* field = model::paramByName(pp, name.c_str());
            if (field == nullptr) {
                std::string list;
                for (const char* n : model::kPlantParamNames) {
                    list += (list.empty() ? "" : ", ") + std::string(n);
                }
                bad(key, "unknown plant parameter '" + name + "' (one of: " + list + ")");
            }
            *field = toNumber(key, v);
            return;
        }
    }
    for (const Option& o : options()) {
        if (key == o.key) {
            o.set(s, key, v);
            return;
        }
    }
    // description_<lang>: a translation of the description (lang as in the .ts files: pt_BR)
    static const std::string kDescriptionTr = "description_";
    if (key.compare(0, kDescriptionTr.size(), kDescriptionTr) == 0) {
        const std::string lang = key.substr(kDescriptionTr.size());
        const bool word = !lang.empty() && std::all_of(lang.begin(), lang.end(), [](char c) {
            return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
        });
        if (!word) {
            bad(key, "expected description_<language>, e.g. description_pt_BR");
        }
        s.descriptionTr[lang] = toText(key, v);
        return;
    }
    bad(key, "unknown key (see docs/scenarios.md)");
}

void walk(Scenario& s, const JsonValue& obj, const std::string& prefix,
          const std::string& source, std::map<std::string, int>& lines) {
    for (const auto& kv : obj.object) {
        const std::string key = prefix + kv.first;
        const JsonValue& v = kv.second;
        lines[key] = v.line; // for the errors of validate() (a range, a combination)
        if (v.type == JsonValue::Type::Object) {
            walk(s, v, key + ".", source, lines);
            continue;
        }
        OptValue ov;
        ov.fromJson = true;
        ov.json = &v;
        try {
            apply(s, key, ov);
        } catch (const ScenarioError& e) {
            throw ScenarioError(source + ":" + std::to_string(v.line) + ": " + e.what());
        }
    }
}

bool isRegularFile(const std::string& path) {
    std::error_code ec;
    return std::filesystem::is_regular_file(std::filesystem::path(path), ec);
}

} // namespace

void setOption(Scenario& s, const std::string& key, const std::string& value) {
    OptValue v;
    v.text = value;
    apply(s, key, v);
}

void validate(const Scenario& s) {
    auto positive = [](const char* key, double v) {
        if (!(v > 0.0) || !std::isfinite(v)) {
            bad(key, "must be a finite number > 0");
        }
    };
    positive("duration_s", s.durationS);
    positive("controller_period_s", s.controllerPeriodS);
    positive("max_plant_step_s", s.maxPlantStepS);
    if (s.durationS / s.controllerPeriodS > 1e8) {
        bad("duration_s", "more than 1e8 controller steps");
    }
    if (s.durationS < s.controllerPeriodS) {
        bad("duration_s", "shorter than one controller period");
    }
    positive("cbf.gamma", s.gamma);
    positive("cbf.c1", s.c1);
    positive("cbf.c2", s.c2);
    positive("cbf.alpha_max", s.alphaMax);
    if (!(s.gammaD > 0.0 && s.gammaD <= 1.0)) {
        bad("cbf.gamma_d", "must be in (0, 1]");
    }
    if (!(s.cbfStartS >= 0.0) || !std::isfinite(s.cbfStartS)) {
        bad("cbf.start_s", "must be finite and >= 0");
    }
    positive("cbf.p1", s.cbfP1);
    if (!(s.cbfModelError >= 0.0 && s.cbfModelError < 1.0)) {
        bad("cbf.model_error", "must be in [0, 1)");
    }
    positive("u_max", s.uMax);
    positive("qp.tolerance", s.tolerance);
    if (!(s.robustSigmas >= 0.0) || !std::isfinite(s.robustSigmas)) {
        bad("cbf.robust_k", "must be finite and >= 0");
    }
    if (!(s.kalmanInputNoiseDensity >= 0.0) || !std::isfinite(s.kalmanInputNoiseDensity)) {
        bad("kalman.input_noise_density", "must be finite and >= 0");
    }
    if (!(s.kalmanAccelNoise >= 0.0) || !std::isfinite(s.kalmanAccelNoise)) {
        bad("kalman.accel_noise", "must be finite and >= 0");
    }
    if (s.maxIterations < 1) {
        bad("qp.max_iterations", "must be >= 1");
    }
    for (int i = 0; i < 4; ++i) {
        if (!std::isfinite(s.x0(i))) {
            bad("initial_state", "must be finite");
        }
    }
    if (!(s.holdS >= 0.0) || !(s.holdS <= 3600.0)) {
        bad("initial_state.hold_s", "must be in [0, 3600] s");
    }
    if (s.pulses.size() > protocol::kMaxPulses) {
        bad("reference.pulses", "at most " +
                                    std::to_string(protocol::kMaxPulses) +
                                    " pulses");
    }
    for (std::size_t i = 0; i < s.pulses.size(); ++i) {
        if (!(s.pulses[i].widthS > 0.0)) {
            bad("reference.pulses[" + std::to_string(i) + "].width_s", "must be > 0");
        }
    }
    if (s.referenceKind == ReferenceKind::Periodic) {
        positive("reference.periodic.period_s", s.periodic.periodS);
        positive("reference.periodic.width_s", s.periodic.widthS);
        if (!(s.periodic.widthS < s.periodic.periodS)) {
            bad("reference.periodic.width_s", "must be shorter than period_s");
        }
    }
    positive("sensors.pendulum_counts_per_rev", s.pendulumCountsPerRev);
    positive("sensors.wheel_counts_per_rev", s.wheelCountsPerRev);
    if (!(s.noiseHoldS >= 0.0) || !std::isfinite(s.noiseHoldS)) {
        bad("sensors.noise_hold_s", "must be finite and >= 0");
    }
    if (!(s.deadZone >= 0.0) || !(s.deadZone < s.uMax)) {
        bad("actuator.dead_zone", "must be in [0, u_max)");
    }
    if (const char* p = model::firstInvalidParam(s.plant)) {
        bad(std::string("plant.") + p, "must be finite and positive");
    }
    if (const char* p = model::firstInvalidParam(s.modelPlant)) {
        bad(std::string("model.") + p, "must be finite and positive");
    }
}

Scenario parseScenario(const std::string& jsonText, const std::string& sourceName) {
    const JsonValue root = parseJson(jsonText, sourceName);
    if (root.type != JsonValue::Type::Object) {
        throw ScenarioError(sourceName + ":" + std::to_string(root.line) +
                            ": a scenario must be a JSON object");
    }
    Scenario s;
    std::map<std::string, int> lines;
    walk(s, root, "", sourceName, lines);
    try {
        validate(s);
    } catch (const ScenarioError& e) {
        // "key 'cbf.gamma_d': ..." -> the line of that key (or of its object) in the file
        const std::string what = e.what();
        std::string key;
        if (what.rfind("key '", 0) == 0) {
            key = what.substr(5, what.find('\'', 5) - 5);
        }
        for (std::string k = key; !k.empty();) {
            const auto it = lines.find(k);
            if (it != lines.end()) {
                throw ScenarioError(sourceName + ":" + std::to_string(it->second) + ": " + what);
            }
            const std::size_t dot = k.find_last_of(".[");
            k = dot == std::string::npos ? std::string() : k.substr(0, dot);
        }
        throw ScenarioError(sourceName + ": " + what);
    }
    return s;
}

std::string resolveScenarioFile(const std::string& nameOrPath,
                                const std::vector<std::string>& searchDirs) {
    if (isRegularFile(nameOrPath)) {
        return nameOrPath;
    }
    std::string tried = nameOrPath;
    const bool looksLikePath = nameOrPath.find('/') != std::string::npos ||
                               (nameOrPath.size() > 5 &&
                                nameOrPath.compare(nameOrPath.size() - 5, 5, ".json") == 0);
    if (!looksLikePath) {
        for (const std::string& d : searchDirs) {
            const std::string p = d + "/" + nameOrPath + ".json";
            if (isRegularFile(p)) {
                return p;
            }
            tried += ", " + p;
        }
    }
    throw ScenarioError("scenario '" + nameOrPath + "' not found (looked at: " + tried + ")");
}

Scenario loadScenario(const std::string& nameOrPath, const std::vector<std::string>& searchDirs) {
    const std::string path = resolveScenarioFile(nameOrPath, searchDirs);
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw ScenarioError("cannot open scenario file " + path);
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    return parseScenario(ss.str(), path);
}

std::vector<std::string> listScenarios(const std::vector<std::string>& searchDirs) {
    std::vector<std::string> names;
    for (const std::string& d : searchDirs) {
        std::error_code ec;
        for (std::filesystem::directory_iterator it(std::filesystem::path(d), ec), end; !ec && it != end;
             it.increment(ec)) {
            const std::string n = it->path().filename().string();
            if (n.size() > 5 && n.compare(n.size() - 5, 5, ".json") == 0) {
                names.push_back(n.substr(0, n.size() - 5));
            }
        }
    }
    std::sort(names.begin(), names.end());
    names.erase(std::unique(names.begin(), names.end()), names.end());
    return names;
}

std::vector<std::string> optionKeys() {
    std::vector<std::string> keys;
    for (const Option& o : options()) {
        keys.emplace_back(o.key);
    }
    for (const char* n : model::kPlantParamNames) {
        keys.push_back(std::string("plant.") + n);
    }
    for (const char* n : model::kPlantParamNames) {
        keys.push_back(std::string("model.") + n);
    }
    return keys;
}

} // namespace rwp::sim
