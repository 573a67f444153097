#pragma once
/// The link statistics in the status bar: one label per figure, each with a tooltip saying in
/// plain words what it counts and what is normal. Updated once a second, never per frame.

#include "device/links/link.hpp"
#include "ui/session.hpp"

#include <QObject>
#include <QPair>
#include <QString>
#include <QVector>

class QLabel;
class QStatusBar;

namespace rwp::ui {

class StatusStats final : public QObject {
    Q_OBJECT
public:
    /// Adds the labels (permanent widgets) to bar.
    explicit StatusStats(QStatusBar* bar);

    /// Nothing connected: the figures are blank (not "unknown" or zero).
    void showNoLink();
    /// The figures of one second. controlPeriodS: the controller's period in force [s].
    void show(const links::LinkStats& s, const SecondAggregates& second, const recording::Sample& latest,
              double historySeconds, double controlPeriodS);

    /// The label of a figure: fps, bad, lost, fwdrop, qp, loop, rtt, history.
    [[nodiscard]] QLabel* label(const QString& key) const;
    [[nodiscard]] QStringList keys() const;

private:
    QLabel* add(QStatusBar* bar, const QString& key, const QString& tip);
    void set(const QString& key, const QString& text);
    QVector<QPair<QString, QLabel*>> m_labels;
};

} // namespace rwp::ui
