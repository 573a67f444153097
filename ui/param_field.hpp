#pragma once
/// An editor for one parameter of the protocol's table. It validates as the user types (range,
/// integrality and unit from protocol::kParamTable, all shown in the tooltip), shows in its
/// colour whether the text is the value in force, an edit not yet applied, invalid, waiting for
/// the firmware's readback, or refused (then it shows the value still in force and the
/// firmware's reason). The text is in display units (rad or deg); values are kept in the
/// table's unit.

#include "core/protocol/params.hpp"
#include "device/links/link.hpp"
#include "ui/units.hpp"

#include <QLineEdit>
#include <QString>

#include <optional>

namespace rwp::ui {

class ParamField final : public QLineEdit {
    Q_OBJECT
public:
    enum class State {
        Unknown,  ///< no readback yet
        Applied,  ///< the text is the value in force
        Edited,   ///< a valid value, different from the one in force, not sent yet
        Invalid,  ///< not a number, out of range or not integral (Apply refuses)
        Pending,  ///< sent, waiting for the readback
        Refused,  ///< the firmware refused the last write; the text is the value in force
    };
    Q_ENUM(State)

    explicit ParamField(const protocol::ParamInfo& info, QWidget* parent = nullptr);

    [[nodiscard]] const protocol::ParamInfo& info() const { return m_info; }
    [[nodiscard]] std::uint16_t id() const { return static_cast<std::uint16_t>(m_info.id); }
    [[nodiscard]] State state() const { return m_state; }
    /// Name of the state as used by the style sheet ("applied", "edited", ...).
    [[nodiscard]] static const char* stateName(State s);

    void setAngleUnit(AngleUnit u);
    /// The parameter's unit as displayed ("rad" or "deg", ...).
    [[nodiscard]] QString displayUnit() const;

    /// Value in force [table unit], if a readback was seen.
    [[nodiscard]] std::optional<float> inForce() const { return m_inForce; }
    /// A readback (or a refresh): updates the text unless the user is editing it.
    void setInForce(float value);
    /// The typed value [table unit] if valid.
    [[nodiscard]] std::optional<float> typedValue() const;
    /// True when the typed value is valid and differs from the value in force (or none known).
    [[nodiscard]] bool hasEdit() const;
    /// A programmatic proposal (preset, gain design): shown as an edit [table unit].
    void propose(float value);
    /// Drop the edit and show the value in force.
    void revert();
    /// The value went out in a write.
    void markPending();
    /// The write's outcome for this parameter.
    void applyResult(const links::ParamResult& result);
    /// The write timed out: back to the edit, with a note.
    void markTimedOut(const QString& message);
    /// Last refusal reason ("" when none).
    [[nodiscard]] QString refusal() const { return m_refusal; }
    /// Why the typed text is invalid ("" when it is valid).
    [[nodiscard]] QString invalidReason() const { return m_invalidReason; }

signals:
    void fieldStateChanged(rwp::ui::ParamField::State state);

private:
    void onTextEdited();
    void setState(State s);
    void showValue(float value);
    void updateToolTip();
    [[nodiscard]] double factor() const;
    [[nodiscard]] static bool sameValue(float a, float b);

    /// The text is the one showValue() put there for the value in force.
    [[nodiscard]] bool showsInForce() const;
    QString m_shownText;
    float m_shownValue = 0.0f; ///< the value m_shownText stands for [table unit]
    protocol::ParamInfo m_info;
    AngleUnit m_unit = AngleUnit::Radian;
    State m_state = State::Unknown;
    std::optional<float> m_inForce;
    std::optional<float> m_pendingValue;
    QString m_refusal;
    QString m_invalidReason;
};

/// Range of a parameter in display units, e.g. "0.001 ... 1000 1/s".
[[nodiscard]] QString rangeText(const protocol::ParamInfo& info, AngleUnit u);

} // namespace rwp::ui
