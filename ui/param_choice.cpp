#include "ui/param_choice.hpp"

#include "ui/param_field.hpp"

#include <QStyle>

#include <cmath>
#include <limits>

namespace rwp::ui {

ParamChoice::ParamChoice(ParamField* field, const QVector<ParamChoiceWords>& choices, QWidget* parent)
    : QComboBox(parent), m_field(field), m_choices(choices) {
    setObjectName(QStringLiteral("choice_%1").arg(QString::fromLatin1(field->info().name)));
    for (const ParamChoiceWords& c : m_choices) {
        addItem(c.label, static_cast<double>(c.value));
    }
    setPlaceholderText(tr("unknown"));
    setSizeAdjustPolicy(QComboBox::AdjustToContents);
    connect(this, &QComboBox::activated, this, [this](int index) {
        if (index >= 0 && index < m_choices.size()) {
            m_field->propose(m_choices[index].value); // Edited, or Applied if it is in force
        }
    });
    connect(m_field, &QLineEdit::textChanged, this, &ParamChoice::syncFromField);
    connect(m_field, &ParamField::fieldStateChanged, this, &ParamChoice::syncFromField);
    syncFromField();
}

float ParamChoice::shownValue() const {
    const int i = currentIndex();
    return i >= 0 && i < m_choices.size() ? m_choices[i].value : std::numeric_limits<float>::quiet_NaN();
}

void ParamChoice::syncFromField() {
    int index = -1;
    const std::optional<float> v = m_field->typedValue();
    if (v) {
        for (int i = 0; i < m_choices.size(); ++i) {
            if (std::fabs(m_choices[i].value - *v) < 0.5f) {
                index = i;
            }
        }
    }
    if (index != currentIndex()) {
        const QSignalBlocker block(this);
        setCurrentIndex(index);
    }
    const QVariant state = m_field->property("fieldState");
    if (property("fieldState") != state) {
        setProperty("fieldState", state);
        style()->unpolish(this);
        style()->polish(this);
    }
    setToolTip(m_field->toolTip());
}

} // namespace rwp::ui
