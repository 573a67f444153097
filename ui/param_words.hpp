#pragma once
/// Plain words for the parameters: what a student reads next to a field ("Barrier rate gamma
/// [1/s]"), one sentence for the tooltip with the paper's equation, and the section of the
/// in-app guide that explains it. The parameter table (core/protocol/params.hpp) keeps the
/// code names; this is the display side only.

#include "core/protocol/params.hpp"

#include <QString>
#include <QVector>

namespace rwp::ui {

struct ParamWords {
    QString label;    ///< "Barrier rate" (without symbol and unit)
    QString sentence; ///< one sentence: what it does
    QString equation; ///< "eq. 32" or ""
    QString anchor;   ///< section of the guide (help.html#anchor), "" if none
};

[[nodiscard]] ParamWords paramWords(protocol::ParamId id);
/// One named value of a parameter that is a choice (estimator, robust_cbf).
struct ParamChoiceWords {
    float value = 0.0f;
    QString label; ///< "Kalman filter", "backward Euler (paper)"
};
/// The named values of a choice parameter, in display order; empty for a number. The control
/// panel shows these as a drop-down instead of a number field.
[[nodiscard]] QVector<ParamChoiceWords> paramChoices(protocol::ParamId id);

/// "Barrier rate gamma [1/s]" (unit "-" is left out).
[[nodiscard]] QString paramLabel(protocol::ParamId id, const QString& symbol, const QString& unit);

} // namespace rwp::ui
