// Reading an experiment file's values (experiment_values.hpp): strings, numbers, flags,
// parameter values and names checked against the table, modes and reference programs.
#include "device/lab/experiment_values.hpp"

#include "core/model/paper.hpp"

#include <QRegularExpression>

#include <cmath>

namespace rwp::lab::detail {

void fail(const JsonValue& v, const QString& where, const QString& message) {
    throw ParseFailure{v.line, where, message};
}

QStringList paramNames(const JsonValue& v, const QString& where) {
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

QString string(const JsonValue& v, const QString& where) {
    if (v.type != JsonValue::Type::String) {
        fail(v, where, QStringLiteral("expected a string, got a %1").arg(QLatin1String(v.typeName())));
    }
    return qs(v.text);
}

double numberOf(const JsonValue& v, const QString& where) {
    if (v.type != JsonValue::Type::Number || !std::isfinite(v.number)) {
        fail(v, where, QStringLiteral("expected a number, got a %1").arg(QLatin1String(v.typeName())));
    }
    return v.number;
}

bool trueFlag(const JsonValue& v, const QString& where, const QString& key) {
    if (v.type != JsonValue::Type::Bool || !v.boolean) {
        fail(v, where, QStringLiteral("\"%1\" takes true").arg(key));
    }
    return true;
}

/// A parameter value: a number, or "{name}" of a repeat variable.
double paramValue(const JsonValue& v, const QString& where,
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
links::ParamWrite checkedWrite(const JsonValue& at, const QString& where, const QString& name,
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

std::optional<protocol::ControlMode> modeOf(const std::string& s) {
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

links::ReferenceProgram reference(const JsonValue& v, const QString& where) {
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

} // namespace rwp::lab::detail
