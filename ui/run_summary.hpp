#pragma once
/// Run summary of a recording: fed with every recorded sample, it reports max |alpha|, the time
/// spent outside the safe set (barrier < 0), the safety filter's activity (share of ticks it
/// changed u, QP iterations, non-solved QPs) and the maximum control-loop time. Plain C++.

#include "device/recording/sample.hpp"

#include <QString>

#include <cstdint>

namespace rwp::ui {

class RunSummary {
public:
    void reset();
    void add(const recording::Sample& s);
    template <typename Container> void addAll(const Container& c) {
        for (const recording::Sample& s : c) {
            add(s);
        }
    }

    [[nodiscard]] std::uint64_t samples() const { return m_samples; }
    [[nodiscard]] double duration() const { return m_samples > 0 ? m_tLast - m_tFirst : 0.0; } ///< [s]
    [[nodiscard]] double maxAbsAlpha() const { return m_maxAbsAlpha; }          ///< [rad]
    [[nodiscard]] double timeOutsideSafeSet() const { return m_outside; }      ///< [s]
    [[nodiscard]] double cbfActiveFraction() const;                            ///< [0, 1]
    [[nodiscard]] std::uint64_t cbfActiveSamples() const { return m_active; }
    [[nodiscard]] double meanQpIterations() const;
    [[nodiscard]] int maxQpIterations() const { return m_maxIter; }
    [[nodiscard]] std::uint64_t qpNotSolved() const { return m_notSolved; }
    [[nodiscard]] int maxLoopTimeUs() const { return m_maxLoopUs; }            ///< [us]
    [[nodiscard]] std::uint32_t faultsSeen() const { return m_faults; }

    /// Multi-line text for the dialog and the log. alphaFactor/alphaUnit: display unit.
    [[nodiscard]] QString text(double alphaFactor, const QString& alphaUnit) const;

private:
    std::uint64_t m_samples = 0;
    double m_tFirst = 0.0;
    double m_tLast = 0.0;
    double m_maxAbsAlpha = 0.0;
    double m_outside = 0.0;
    bool m_lastOutside = false;
    std::uint64_t m_active = 0;
    std::uint64_t m_iterSum = 0;
    int m_maxIter = 0;
    std::uint64_t m_notSolved = 0;
    int m_maxLoopUs = 0;
    std::uint32_t m_faults = 0;
};

} // namespace rwp::ui
