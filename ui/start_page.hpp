#pragma once
/// The start page: what rwpbench can connect to (the ports found, a typed path), the offline
/// demo and opening a recording; and, after a failed start, what failed.

#include "device/links/link.hpp"

#include <QVector>
#include <QWidget>

class QLabel;
class QLineEdit;
class QListWidget;

namespace rwp::ui {

class StartPage final : public QWidget {
    Q_OBJECT
public:
    explicit StartPage(QWidget* parent = nullptr);

    /// List the ports; a Teensy (or another USB ACM port) is pre-selected, never a plain
    /// on-board serial port such as /dev/ttyS0.
    void setPorts(const QVector<links::PortInfo>& ports);
    /// The path that Connect would use ("" if none chosen).
    [[nodiscard]] QString chosenPath() const;
    /// Show why the last attempt failed (empty: hide).
    void showProblem(const QString& text);
    [[nodiscard]] QListWidget* portList() const { return m_ports; }
    [[nodiscard]] QLabel* problemLabel() const { return m_problem; }

signals:
    void connectRequested(const QString& path);
    void demoRequested();
    void openRecordingRequested();

private:
    QListWidget* m_ports = nullptr;
    QLineEdit* m_path = nullptr;
    QLabel* m_problem = nullptr;
};

/// Index of the port to pre-select: the first Teensy, else the first /dev/ttyACM*, else -1.
[[nodiscard]] int preferredPort(const QVector<links::PortInfo>& ports);

} // namespace rwp::ui
