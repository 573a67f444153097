#pragma once
// Internal to rwp_lab (the experiment and its runner): how an experiment file's JSON values
// are read, and the words for numbers and parameter names. Each reader either returns the
// value or throws ParseFailure naming the value's line, its JSON path and what was wrong.

#include "core/protocol/params.hpp"
#include "core/json/json.hpp"
#include "device/links/link.hpp"

#include <QString>
#include <QStringList>

#include <optional>
#include <string>
#include <vector>

namespace rwp::lab::detail {

using json::JsonValue;

/// A parse error at a value.
struct ParseFailure {
    int line = 0;
    QString where;
    QString message;
};

/// Throws ParseFailure at v.
[[noreturn]] void fail(const JsonValue& v, const QString& where, const QString& message);

[[nodiscard]] inline QString qs(const std::string& s) { return QString::fromStdString(s); }

/// A number as the texts and messages show it (7 significant digits).
[[nodiscard]] inline QString number(double v) { return QString::number(v, 'g', 7); }

/// The parameter's table name ("gamma"), or its id in digits if the table has none.
[[nodiscard]] inline QString paramName(std::uint16_t id) {
    const protocol::ParamInfo* info = protocol::findParam(id);
    return info != nullptr ? QString::fromLatin1(info->name) : QString::number(id);
}

/// A repeat variable in force.
struct Binding {
    QString name;
    double value = 0.0;
};

/// A list of parameter names of the table.
[[nodiscard]] QStringList paramNames(const JsonValue& v, const QString& where);

[[nodiscard]] QString string(const JsonValue& v, const QString& where);

[[nodiscard]] double numberOf(const JsonValue& v, const QString& where);

[[nodiscard]] bool trueFlag(const JsonValue& v, const QString& where, const QString& key);

/// A parameter value: a number, or "{name}" of a repeat variable.
[[nodiscard]] double paramValue(const JsonValue& v, const QString& where,
                         const std::vector<Binding>& vars);

/// Host-side check of one value against the parameter table.
[[nodiscard]] links::ParamWrite checkedWrite(const JsonValue& at, const QString& where, const QString& name,
                               double value);

[[nodiscard]] std::optional<protocol::ControlMode> modeOf(const std::string& s);

[[nodiscard]] links::ReferenceProgram reference(const JsonValue& v, const QString& where);

} // namespace rwp::lab::detail
