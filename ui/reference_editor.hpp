#pragma once
/// Editor of the alpha_ref program: a table of pulses (start, width, amplitude) or the periodic
/// form (start, period, width, amplitude, alternating sign, count), a preview of the resulting
/// alpha_ref(t), and Send, which hands the program to the link (links::Link::setReference).
/// Times in seconds, amplitudes in the display angle unit.

#include "device/links/link.hpp"
#include "ui/units.hpp"

#include <QGroupBox>
#include <QPointer>

#include <cstdint>

class QCheckBox;
class QCustomPlot;
class QLabel;
class QLineEdit;
class QPushButton;
class QRadioButton;
class QSpinBox;
class QTableWidget;

namespace rwp::ui {

class ReferenceEditor final : public QGroupBox {
    Q_OBJECT
public:
    explicit ReferenceEditor(QWidget* parent = nullptr);

    void setLink(links::Link* link);
    void setAngleUnit(AngleUnit u);

    /// The program as edited [SI]. @return false (with *error) if a cell is invalid.
    [[nodiscard]] bool program(links::ReferenceProgram* out, QString* error = nullptr) const;
    void setProgram(const links::ReferenceProgram& p);
    /// alpha_ref of the edited program at t [s] -> [rad] (what the preview shows).
    [[nodiscard]] double preview(double t) const;

    [[nodiscard]] QTableWidget* table() const { return m_table; }
    [[nodiscard]] QPushButton* sendButton() const { return m_send; }
    [[nodiscard]] QLabel* messageLabel() const { return m_message; }
    /// What the board says of the program sent last (TELEMETRY flag bit 2, "reference
    /// running"): "running since t = ... s", "ended at t = ... s", or "" before anything was sent.
    [[nodiscard]] QString programState() const { return m_runText; }

public slots:
    /// Sends the program. @return false if it is invalid or there is no link
    bool send();

signals:
    void sent(bool ok, const QString& message);
    /// Enabled-ness of Send changed (a second Send button, at the top of the dock, follows it).
    void sendEnabledChanged(bool enabled);
    /// The state line under the title changed (error: a refusal or an invalid cell).
    void messageChanged(const QString& text, bool error);
    /// The program sent last ended on the board (flag bit 2 cleared) at source time t_s [s].
    void programEnded(double t_s, const QString& message);

private:
    void addRow(double start, double width, double amplitudeRad);
    void onEdited();
    void updatePreview();
    void onCommandFinished(std::uint32_t id, const links::CommandOutcome& o);
    void onSamples(const recording::SampleBatch& batch);
    /// A program took effect at source time at_s (-1 if unknown): watch the flag from there.
    void startWatching(double at_s);
    void showRunText();
    void setMessage(const QString& text, const QString& styleSheet);

    AngleUnit m_unit = AngleUnit::Radian;
    QRadioButton* m_listMode = nullptr;
    QRadioButton* m_periodicMode = nullptr;
    QTableWidget* m_table = nullptr;
    QWidget* m_listPage = nullptr;
    QWidget* m_periodicPage = nullptr;
    QLineEdit* m_pStart = nullptr;
    QLineEdit* m_pPeriod = nullptr;
    QLineEdit* m_pWidth = nullptr;
    QLineEdit* m_pAmplitude = nullptr;
    QLabel* m_pAmplitudeLabel = nullptr;
    QCheckBox* m_pAlternate = nullptr;
    QSpinBox* m_pCount = nullptr;
    QCustomPlot* m_preview = nullptr;
    QPushButton* m_send = nullptr;
    QLabel* m_message = nullptr;
    links::Link* m_link = nullptr; ///< not owned (the main window owns it)
    QMetaObject::Connection m_conn;
    QMetaObject::Connection m_samplesConn;
    // the program in force, as the telemetry says (issue 23, item 5)
    enum class Run : std::uint8_t { None, Running, Ended };
    Run m_run = Run::None;
    QString m_runText;
    double m_since = -1.0;   ///< source time it took effect [s] (-1 unknown)
    double m_lastT = -1.0;   ///< source time of the latest sample [s]
    bool m_lastFlag = false; ///< its flag bit 2
    std::uint32_t m_request = 0;
    bool m_updating = false;
};

} // namespace rwp::ui
