#include "ui/run_summary.hpp"

#include "ui/plain_words.hpp"

#include <algorithm>
#include <cmath>

#include <QCoreApplication>

namespace rwp::ui {

/// Translation context of this file (docs/gui.md "Translating").
struct RunSummaryTr {
    Q_DECLARE_TR_FUNCTIONS(rwp::ui::RunSummary)
};

void RunSummary::reset() { *this = RunSummary(); }

void RunSummary::add(const recording::Sample& s) {
    if (s.gap) {
        m_lastOutside = false;
        return;
    }
    if (m_samples == 0) {
        m_tFirst = s.t_s;
    } else if (m_lastOutside && s.t_s > m_tLast) {
        m_outside += s.t_s - m_tLast; // the previous sample was outside until this one
    }
    ++m_samples;
    m_tLast = s.t_s;
    m_maxAbsAlpha = std::max(m_maxAbsAlpha, std::fabs(static_cast<double>(s.alpha)));
    m_lastOutside = s.barrier < 0.0f;
    if (recording::filterChangedU(s)) {
        ++m_active;
    }
    m_iterSum += s.qpIterations;
    m_maxIter = std::max(m_maxIter, static_cast<int>(s.qpIterations));
    if (s.qpStatus != protocol::QpStatus::Solved) {
        ++m_notSolved;
    }
    m_maxLoopUs = std::max({m_maxLoopUs, static_cast<int>(s.loopTimeUs), static_cast<int>(s.loopTimeMaxUs)});
    m_faults |= s.faults;
}

double RunSummary::cbfActiveFraction() const {
    return m_samples > 0 ? static_cast<double>(m_active) / static_cast<double>(m_samples) : 0.0;
}

double RunSummary::meanQpIterations() const {
    return m_samples > 0 ? static_cast<double>(m_iterSum) / static_cast<double>(m_samples) : 0.0;
}

QString RunSummary::text(double alphaFactor, const QString& alphaUnit) const {
    QString t;
    t += RunSummaryTr::tr("duration: %1 s (%2 samples)\n").arg(duration(), 0, 'f', 2).arg(m_samples);
    t += RunSummaryTr::tr("max |alpha|: %1 %2\n").arg(m_maxAbsAlpha * alphaFactor, 0, 'g', 4).arg(alphaUnit);
    t += RunSummaryTr::tr("time outside the safe set (barrier < 0): %1 s (%2 %)\n")
             .arg(m_outside, 0, 'f', 3)
             .arg(duration() > 0.0 ? 100.0 * m_outside / duration() : 0.0, 0, 'f', 1);
    t += RunSummaryTr::tr("safety filter changed u: %1 % of ticks (%2)\n")
             .arg(100.0 * cbfActiveFraction(), 0, 'f', 1)
             .arg(m_active);
    t += RunSummaryTr::tr("QP iterations: mean %1, max %2; not solved: %3\n")
             .arg(meanQpIterations(), 0, 'f', 2)
             .arg(m_maxIter)
             .arg(m_notSolved);
    t += RunSummaryTr::tr("max control-loop time: %1 us\n").arg(m_maxLoopUs);
    const QStringList f = faultSentences(m_faults);
    t += RunSummaryTr::tr("faults: %1").arg(f.isEmpty() ? RunSummaryTr::tr("none") : f.join(QStringLiteral("; ")));
    return t;
}

} // namespace rwp::ui
