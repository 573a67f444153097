#pragma once
/// The connection bar: port box, Connect / Demo, the link state, the firmware's identity, and
/// the Record button with what is being recorded. It shows; the main window decides.

#include "device/links/link.hpp"

#include <QToolBar>
#include <QVector>

class QComboBox;
class QLabel;
class QPushButton;
class QToolButton;

namespace rwp::ui {

class ConnectionBar final : public QToolBar {
    Q_OBJECT
public:
    explicit ConnectionBar(QWidget* parent = nullptr);

    /// Fill the port box (Teensy first as discovered), keeping what was typed.
    void setPorts(const QVector<links::PortInfo>& ports);
    /// The path chosen or typed.
    [[nodiscard]] QString portPath() const;
    void setPortText(const QString& path);
    [[nodiscard]] QString portText() const;

    void showLinkState(links::LinkState state, const QString& reason);
    /// The identity line: firmware summary, or the link description.
    void showIdentity(const QString& text, const QString& tooltip);
    /// The reason of a version mismatch, emphasized.
    void showMismatch(const QString& text);
    /// What is open: buttons say Disconnect / Stop demo; the port box is off in demo/replay.
    void showConnection(const links::Link* link);
    void showRecording(bool recording);
    void showRecordInfo(const QString& text, const QString& tooltip, bool recording);

    [[nodiscard]] QLabel* stateLabel() const { return m_statePill; }
    [[nodiscard]] QLabel* identityLabel() const { return m_identity; }
    [[nodiscard]] QLabel* recordLabel() const { return m_recordInfo; }
    [[nodiscard]] QComboBox* portCombo() const { return m_portCombo; }
    [[nodiscard]] QPushButton* connectButton() const { return m_connect; }

signals:
    void connectClicked(const QString& path);
    void disconnectClicked();
    void demoClicked();
    void stopDemoClicked();
    void refreshClicked();
    void recordClicked(bool start);

private:
    QComboBox* m_portCombo = nullptr;
    QToolButton* m_refresh = nullptr;
    QPushButton* m_connect = nullptr;
    QPushButton* m_demo = nullptr;
    QLabel* m_statePill = nullptr;
    QLabel* m_identity = nullptr;
    QPushButton* m_record = nullptr;
    QLabel* m_recordInfo = nullptr;
    bool m_serialOpen = false;
    bool m_demoOpen = false;
};

} // namespace rwp::ui
