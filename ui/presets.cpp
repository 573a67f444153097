#include "ui/presets.hpp"

#include "core/platform/platform.hpp"
#include "core/sim/scenario.hpp"
#include "core/sim/scenario_params.hpp"

#include <QCollator>
#include <QtGlobal>

#include <algorithm>
#include <exception>
#include <string>
#include <vector>

namespace rwp::ui {

QVector<Preset> scenarioPresets(const QString& language) {
    QVector<Preset> out;
    const std::string dir = platform::findData("scenarios");
    if (dir.empty()) {
        return out;
    }
    const std::vector<std::string> dirs{dir};
    for (const std::string& name : sim::listScenarios(dirs)) {
        try {
            const sim::Scenario sc = sim::loadScenario(name, dirs);
            const sim::BoardSettings board = sim::scenarioToParams(sc);
            Preset p;
            p.name = QString::fromStdString(sc.name);
            p.description = QString::fromStdString(sc.description);
            if (const auto it = sc.descriptionTr.find(language.toStdString());
                it != sc.descriptionTr.end() && !it->second.empty()) {
                p.description = QString::fromStdString(it->second);
            }
            p.mode = board.mode;
            for (const auto& [id, value] : board.values) {
                p.values.push_back({id, value});
            }
            p.reference = links::ReferenceProgram::fromMessage(board.reference);
            out.push_back(p);
        } catch (const std::exception& e) {
            qWarning("preset %s left out: %s", name.c_str(), e.what());
        }
    }
    QCollator natural;
    natural.setNumericMode(true);
    const QString paper = QStringLiteral("paper-");
    std::stable_sort(out.begin(), out.end(), [&](const Preset& a, const Preset& b) {
        const bool pa = a.name.startsWith(paper);
        const bool pb = b.name.startsWith(paper);
        if (pa != pb) {
            return pa;
        }
        return natural.compare(a.name, b.name) < 0;
    });
    return out;
}

} // namespace rwp::ui
