#include "ui/status_stats.hpp"

#include <QLabel>
#include <QStatusBar>

#include <algorithm>
#include <cmath>

namespace rwp::ui {

StatusStats::StatusStats(QStatusBar* bar) : QObject(bar) {
    add(bar, QStringLiteral("fps"),
        tr("Telemetry frames received per second. The controller sends one per control step: "
           "about 1000/s at the 1 ms period of the continuous modes, about 50/s in the discrete "
           "CBF mode, whose period is Ts = 20 ms. Both are normal."));
    add(bar, QStringLiteral("bad"),
        tr("Frames that arrived damaged (wrong checksum, length or encoding) and were thrown away. "
           "Should stay 0; a growing count points to the USB cable or a noisy connection."));
    add(bar, QStringLiteral("lost"),
        tr("Frames that never arrived: counted from gaps in their sequence numbers. A few after "
           "connecting are normal; a steady rise means the computer cannot keep up."));
    add(bar, QStringLiteral("fwdrop"),
        tr("Firmware drops: frames the controller could not send because its send buffer was full "
           "(the computer read too slowly). Control is not affected, only the plots miss samples."));
    add(bar, QStringLiteral("qp"),
        tr("Iterations the safety filter's quadratic program (QP) needed per control step over the "
           "last second: mean / maximum. 0 means the LQR input was already safe; the maximum must "
           "stay below the iteration limit."));
    add(bar, QStringLiteral("loop"),
        tr("Time one control step takes on the controller: last / maximum [\u00B5s]. It must stay "
           "well below the control period."));
    add(bar, QStringLiteral("rtt"),
        tr("Round-trip time: how long the controller takes to answer a heartbeat, last / maximum "
           "[ms]. Tens of ms over USB are normal."));
    add(bar, QStringLiteral("history"),
        tr("How many seconds of samples are held for the plots (up to 12 min at 1 kHz)."));
    showNoLink();
}

QLabel* StatusStats::add(QStatusBar* bar, const QString& key, const QString& tip) {
    auto* l = new QLabel(bar);
    l->setObjectName(QStringLiteral("status_%1").arg(key));
    l->setToolTip(QStringLiteral("<p>%1</p>").arg(tip.toHtmlEscaped()));
    l->setContentsMargins(6, 0, 6, 0);
    bar->addPermanentWidget(l);
    m_labels.push_back({key, l});
    return l;
}

QLabel* StatusStats::label(const QString& key) const {
    for (const auto& p : m_labels) {
        if (p.first == key) {
            return p.second;
        }
    }
    return nullptr;
}

QStringList StatusStats::keys() const {
    QStringList k;
    for (const auto& p : m_labels) {
        k << p.first;
    }
    return k;
}

void StatusStats::set(const QString& key, const QString& text) {
    if (QLabel* l = label(key)) {
        l->setText(text);
        l->setVisible(!text.isEmpty());
    }
}

void StatusStats::showNoLink() {
    set(QStringLiteral("fps"), tr("not connected"));
    for (const char* k : {"bad", "lost", "fwdrop", "qp", "loop", "rtt", "history"}) {
        set(QString::fromLatin1(k), QString());
    }
}

void StatusStats::show(const links::LinkStats& s, const SecondAggregates& second, const recording::Sample& latest,
                       double historySeconds, double controlPeriodS) {
    QString fps = tr("%1 frames/s").arg(s.framesPerSecond, 0, 'f', 0);
    if (controlPeriodS > 0.0015) { // a slower controller: say why the rate is lower
        fps += tr(" (period %1 ms)").arg(controlPeriodS * 1e3, 0, 'f', 0);
    }
    set(QStringLiteral("fps"), fps);
    set(QStringLiteral("bad"), tr("damaged %1").arg(s.badFrames));
    set(QStringLiteral("lost"), tr("lost %1").arg(s.lostBySeqGap));
    set(QStringLiteral("fwdrop"), tr("firmware drops %1").arg(s.firmwareTxDropped));
    set(QStringLiteral("qp"), tr("QP iterations %1 / %2").arg(second.qpMean(), 0, 'f', 1).arg(second.qpMax));
    const double loop = s.loopTimeUs > 0.0 ? s.loopTimeUs : static_cast<double>(latest.loopTimeUs);
    const double loopMax = std::max(s.loopTimeMaxUs, static_cast<double>(latest.loopTimeMaxUs));
    set(QStringLiteral("loop"), tr("step %1 / %2 \u00B5s").arg(loop, 0, 'f', 0).arg(loopMax, 0, 'f', 0));
    set(QStringLiteral("rtt"), s.rttMs >= 0.0
                                   ? tr("round trip %1 / %2 ms").arg(s.rttMs, 0, 'f', 1).arg(s.rttMaxMs, 0, 'f', 1)
                                   : tr("round trip \u2014"));
    set(QStringLiteral("history"), tr("history %1 s").arg(historySeconds, 0, 'f', 0));
}

} // namespace rwp::ui
