#pragma once
/// A drop-down for a parameter whose values are named choices (estimator: Kalman filter /
/// backward Euler; robust_cbf: on / off). It is a view of a ParamField, which keeps the value,
/// the state (edited, pending, refused, ...) and the atomic group write: picking an entry
/// proposes that value to the field, and the field's readbacks select the entry in force. The
/// field itself stays hidden; the drop-down carries its state colours and tooltip.

#include "ui/param_words.hpp"

#include <QComboBox>

namespace rwp::ui {

class ParamField;

class ParamChoice final : public QComboBox {
    Q_OBJECT
public:
    ParamChoice(ParamField* field, const QVector<ParamChoiceWords>& choices, QWidget* parent = nullptr);

    [[nodiscard]] ParamField* field() const { return m_field; }
    /// The value of the entry shown, or NaN if none (no readback yet, or not one of the choices).
    [[nodiscard]] float shownValue() const;

private:
    void syncFromField();

    ParamField* m_field;
    QVector<ParamChoiceWords> m_choices;
};

} // namespace rwp::ui
