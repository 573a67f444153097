#pragma once
/// Control-panel presets: the scenarios of the data folder (resources/scenarios/*.json, the same
/// files rwpsim runs), each turned into the firmware's parameters, mode and reference by
/// sim::scenarioToParams. A preset proposes parameter values (shown as edits until applied), a
/// mode and a reference program. No scenario number is written here.

#include "core/protocol/params.hpp"
#include "device/links/link.hpp"

#include <QString>
#include <QVector>

#include <utility>

namespace rwp::ui {

struct Preset {
    QString name;        ///< the scenario's name, "paper-fig6"
    QString description; ///< its description (in the GUI's language if the file has one)
    protocol::ControlMode mode = protocol::ControlMode::LqrOnly;
    QVector<std::pair<protocol::ParamId, float>> values; ///< [table units]
    links::ReferenceProgram reference;
};

/// Every scenario of the data folder's scenarios/ (platform::findData), paper-* first, then by
/// name with numbers in order (paper-fig5 before paper-fig10). A file that does not load or that
/// the parameter table refuses is left out (with a warning on stderr).
/// @param language the GUI's language ("en", "pt_BR"): description_<language> if the file has it
[[nodiscard]] QVector<Preset> scenarioPresets(const QString& language);

} // namespace rwp::ui
