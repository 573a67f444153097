#pragma once
/// The safety bar: STOP (always enabled), Arm, Disarm, Clear fault, the supervisor state and
/// the faults in words; on its right the view controls (live, window length, angle unit).

#include "core/protocol/faults.hpp"
#include "ui/plain_words.hpp"
#include "ui/units.hpp"

#include <QToolBar>

#include <cstdint>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QToolButton;

namespace rwp::ui {

class SafetyBar final : public QToolBar {
    Q_OBJECT
public:
    explicit SafetyBar(QWidget* parent = nullptr);

    /// No link ("NO LINK") or no telemetry yet ("WAITING"); commands = the link takes commands.
    void showNoTelemetry(bool haveLink, bool commands);
    /// The supervisor's state and faults; commands = the link takes commands.
    void showSupervisor(protocol::SupervisorState state, std::uint32_t faults, bool commands,
                        const FaultLimits& limits = {});
    /// The link to a board that was seen is down: its state is not known ("LINK LOST"), the
    /// firmware's own failsafe stops the motor after linkTimeout [s]; Arm/Disarm/Clear are off,
    /// STOP stays on (sent when the link is back).
    void showLinkLost(double linkTimeout);
    /// A recording is shown: there is no board ("REPLAY"), every command is off.
    void showReplay();
    /// A sentence shown after the supervisor's while there is no fault ("" = none): what the
    /// board is doing that a student would otherwise not see (issue 23: the filter holding the
    /// pendulum away from the reference).
    void setNotice(const QString& notice) { m_notice = notice; }
    /// STOP was pressed: "STOPPING" until the answer.
    void showStopping();

    void setLive(bool live);
    void setWindowLength(double seconds);
    [[nodiscard]] double windowLength() const;
    void setAngleUnit(AngleUnit u);

    [[nodiscard]] QPushButton* stopButton() const { return m_stop; }
    [[nodiscard]] QLabel* supervisorLabel() const { return m_supervisorPill; }
    [[nodiscard]] QLabel* faultLabel() const { return m_faultText; }

signals:
    void stopClicked();
    void armClicked();
    void disarmClicked();
    void clearFaultClicked();
    void liveToggled(bool live);
    void windowLengthChanged(double seconds);
    void angleUnitChosen(AngleUnit u);

private:
    QPushButton* m_stop = nullptr;
    QPushButton* m_arm = nullptr;
    QPushButton* m_disarm = nullptr;
    QPushButton* m_clear = nullptr;
    QLabel* m_supervisorPill = nullptr;
    QLabel* m_faultText = nullptr;
    QString m_notice;
    QToolButton* m_live = nullptr;
    QDoubleSpinBox* m_windowSpin = nullptr;
    QComboBox* m_unitCombo = nullptr;
};

} // namespace rwp::ui
