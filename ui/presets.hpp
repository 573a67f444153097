#pragma once
/// The paper's four simulation scenarios as control-panel presets (resources/scenarios/*.json
/// hold the same numbers for rwpsim). A preset proposes parameter values (shown as edits until
/// applied), a mode and a reference program.

#include "core/protocol/params.hpp"
#include "device/links/link.hpp"

#include <QString>
#include <QVector>

#include <utility>

namespace rwp::ui {

struct Preset {
    QString name;        ///< "paper-fig6"
    QString description; ///< one line for the combo's tooltip
    protocol::ControlMode mode = protocol::ControlMode::LqrOnly;
    QVector<std::pair<protocol::ParamId, float>> values; ///< [table units]
    links::ReferenceProgram reference;
};

/// paper-fig5 (LQR), paper-fig6 (LQR + continuous CBF, gamma 55), paper-fig9 (discrete LQR at
/// Ts = 20 ms), paper-fig10 (LQR + discrete CBF, gamma_d 0.25).
[[nodiscard]] QVector<Preset> paperPresets();

} // namespace rwp::ui
