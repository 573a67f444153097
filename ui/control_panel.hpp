#pragma once
/// The control panel: presets, the control mode (switchable live), the safety-filter
/// parameters, the gains (designed from Q, R with K shown, or as printed), timing, the
/// reference program and the advanced limits. Every value goes through a ParamField
/// (validated as typed, edited / pending / applied / refused visibly different) and is applied
/// per group with the firmware's readback deciding.

#include "core/protocol/faults.hpp"
#include "device/links/link.hpp"
#include "ui/param_field.hpp"
#include "ui/param_group_box.hpp"
#include "ui/presets.hpp"
#include "ui/reference_editor.hpp"
#include "ui/units.hpp"

#include <QPointer>
#include <QWidget>

#include <array>
#include <cstdint>

class QButtonGroup;
class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QRadioButton;
class QSettings;

namespace rwp::ui {

class ControlPanel final : public QWidget {
    Q_OBJECT
public:
    explicit ControlPanel(QWidget* parent = nullptr);

    void setLink(links::Link* link);
    void setAngleUnit(AngleUnit u);

    [[nodiscard]] ParamField* field(protocol::ParamId id) const;
    [[nodiscard]] ParamGroupBox* cbfGroup() const { return m_cbf; }
    [[nodiscard]] ParamGroupBox* gainsGroup() const { return m_gains; }
    [[nodiscard]] ParamGroupBox* timingGroup() const { return m_timing; }
    [[nodiscard]] ParamGroupBox* estimatorGroup() const { return m_estimator; }
    [[nodiscard]] ParamGroupBox* advancedGroup() const { return m_advanced; }
    [[nodiscard]] ReferenceEditor* referenceEditor() const { return m_reference; }
    /// Send reference at the top of the dock (the editor's own Send is a long scroll down).
    [[nodiscard]] QPushButton* sendReferenceTopButton() const { return m_sendReferenceTop; }
    /// Beside it: what the board says of the program sent last (the editor's state line).
    [[nodiscard]] QLabel* referenceStateTopLabel() const { return m_referenceStateTop; }
    [[nodiscard]] QRadioButton* modeButton(protocol::ControlMode m) const;
    [[nodiscard]] QLabel* modeLabel() const { return m_modeLabel; }
    [[nodiscard]] QComboBox* presetCombo() const { return m_presetCombo; }
    [[nodiscard]] QPushButton* saveToBoardButton() const { return m_saveButton; }
    [[nodiscard]] QPushButton* restoreDefaultsButton() const { return m_restoreButton; }

    /// Whether the board can store / restore parameters now (connected and not armed): enables
    /// "Save to board" and "Restore defaults" (unless one of them is in flight).
    void setBoardIdle(bool idle);

    /// Mode in force (telemetry / readback).
    [[nodiscard]] protocol::ControlMode modeInForce() const { return m_modeInForce; }
    /// Parameter in force [table unit] or the table default when unknown.
    [[nodiscard]] float valueInForce(protocol::ParamId id) const;

    /// Telemetry told us the current mode (called with each refresh).
    void noteMode(protocol::ControlMode mode);

    /// Save the parameter set in force, the reference and the design weights.
    void saveSettings(QSettings& s) const;
    /// Propose the saved parameter set (shown as edits, not sent). @return false if none
    bool restoreLastParameterSet(QSettings& s);
    void restoreDesignWeights(QSettings& s);

public slots:
    /// SAVE_PARAMS / RESTORE_DEFAULTS; the fields show the readback afterwards.
    /// @return false if there is no link or the board is not idle
    bool saveToBoard();
    bool restoreDefaults();
    /// Switch the mode live. @return false if there is no link
    bool requestMode(protocol::ControlMode mode);
    /// Propose a preset's values, select its mode radio (not sent) and load its reference.
    bool loadPreset(const QString& name);
    /// Apply every group with edits, the preset's mode and its reference.
    void applyAll();
    /// Fill the gain fields from the design of Q, R (or the printed gains).
    bool designGains();

signals:
    /// A parameter in force changed (readback) [table unit].
    void paramInForce(protocol::ParamId id, float value);
    /// A message for the log / status bar.
    void message(const QString& text, bool error);
    /// Open the guide at this section (a "?" next to a field was clicked).
    void helpRequested(const QString& anchor);

private:
    void onParamValueChanged(std::uint16_t id, float value, double t_s);
    void onCommandFinished(std::uint32_t id, const links::CommandOutcome& o);
    void updateModeButtons();
    void updateStoreButtons();
    void updateInactiveFields();
    QWidget* buildGainDesigner();

    links::Link* m_link = nullptr; ///< not owned (the main window owns it)
    QVector<QMetaObject::Connection> m_conns;
    AngleUnit m_unit = AngleUnit::Radian;
    QComboBox* m_presetCombo = nullptr;
    QVector<Preset> m_presets;
    QButtonGroup* m_modeGroup = nullptr;
    std::array<QRadioButton*, 3> m_modeButtons{};
    QLabel* m_modeLabel = nullptr;
    protocol::ControlMode m_modeInForce = protocol::ControlMode::LqrOnly;
    bool m_modeKnown = false;
    std::uint32_t m_modeRequest = 0;
    bool m_modeProposed = false;
    ParamGroupBox* m_cbf = nullptr;
    ParamGroupBox* m_estimator = nullptr; ///< estimator, robust_cbf, robust_k
    ParamGroupBox* m_gains = nullptr;
    ParamGroupBox* m_timing = nullptr;
    ParamGroupBox* m_advanced = nullptr;
    ReferenceEditor* m_reference = nullptr;
    bool m_referenceProposed = false;
    QRadioButton* m_gainsPrinted = nullptr;
    QRadioButton* m_gainsDesigned = nullptr;
    std::array<QLineEdit*, 4> m_q{};  ///< Q11, Q22, Q33, R
    std::array<QLineEdit*, 4> m_qd{}; ///< Qd11, Qd22, Qd33, Rd
    QLabel* m_designLabel = nullptr;
    QPushButton* m_applyAllButton = nullptr;
    QPushButton* m_saveButton = nullptr;
    QPushButton* m_restoreButton = nullptr;
    QPushButton* m_sendReferenceTop = nullptr;
    QLabel* m_referenceStateTop = nullptr;
    bool m_boardIdle = false;
    std::uint32_t m_storeRequest = 0; ///< SAVE_PARAMS / RESTORE_DEFAULTS in flight
};

} // namespace rwp::ui
