#pragma once
/// Plain words for the parameters: what a student reads next to a field ("Barrier rate gamma
/// [1/s]"), one sentence for the tooltip with the paper's equation, and the section of the
/// in-app guide that explains it. The parameter table (core/protocol/params.hpp) keeps the
/// code names; this is the display side only.

#include "core/protocol/params.hpp"

#include <QString>

namespace rwp::ui {

struct ParamWords {
    QString label;    ///< "Barrier rate" (without symbol and unit)
    QString sentence; ///< one sentence: what it does
    QString equation; ///< "eq. 32" or ""
    QString anchor;   ///< section of the guide (help.html#anchor), "" if none
};

[[nodiscard]] ParamWords paramWords(protocol::ParamId id);
/// "Barrier rate gamma [1/s]" (unit "-" is left out).
[[nodiscard]] QString paramLabel(protocol::ParamId id, const QString& symbol, const QString& unit);

} // namespace rwp::ui
