#pragma once
/// The GUI's bounded history (conventions 8): a recording::SampleStore holding the full session
/// (default 12 min at 1 kHz, so >= 10 min are always visible) plus a min/max pyramid of the
/// plotted channels, updated incrementally as batches arrive. A 30-60 Hz timer asks for the
/// visible window decimated to the plot's pixel columns: raw samples when there are few, else
/// per-column min/max computed from the coarsest pyramid level that still resolves a column,
/// so the cost per frame is bounded by the pixel width, not by the history length.
/// Plain C++ (no Qt), single-threaded (the GUI thread).

#include "device/recording/sample.hpp"
#include "device/recording/sample_store.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rwp::ui {

/// Channels that can be plotted (SI units as in recording::Sample).
enum class Channel : int {
    Alpha = 0,    ///< [rad]
    AlphaDot,     ///< [rad/s]
    AlphaRef,     ///< [rad]
    Barrier,      ///< h(x) [-] or B_d [rad]
    U,            ///< [duty]
    UNom,         ///< [duty]
    ThetaDot,     ///< [rad/s]
    CbfActive,    ///< 1 when the safety filter changed u, else 0
    Count
};
inline constexpr int kChannelCount = static_cast<int>(Channel::Count);

/// Value of a channel in a sample [SI].
[[nodiscard]] float channelValue(const recording::Sample& s, Channel c);

/// A point of a decimated series (same layout as QCPGraphData: key, value).
struct PlotPoint {
    double t = 0.0; ///< [s]
    double v = 0.0;
};

class PlotHistory {
public:
    /// @param capacity samples kept (720000 = 12 min at 1 kHz)
    explicit PlotHistory(std::size_t capacity = 720000);

    void clear();
    /// Appends samples (time-ordered; a sample older than the newest is a clock restart and
    /// clears the history first, returning true).
    bool append(const recording::Sample& s);
    template <typename Container> bool appendAll(const Container& batch) {
        bool restarted = false;
        for (const recording::Sample& s : batch) {
            restarted = append(s) || restarted;
        }
        return restarted;
    }

    [[nodiscard]] const recording::SampleStore& store() const { return m_store; }
    [[nodiscard]] bool empty() const { return m_store.size() == 0; }
    /// Oldest and newest time held [s] (0 when empty).
    [[nodiscard]] double firstTime() const;
    [[nodiscard]] double lastTime() const;

    /// The samples of channel c with t in [t0, t1] reduced to at most about 2*columns points
    /// (min then max per pixel column, at the column's centre), plus one point on each side
    /// of the window so lines reach the edges. scale multiplies every value (units).
    /// @return the number of raw samples the window covers
    std::size_t decimate(Channel c, double t0, double t1, int columns, double scale,
                         std::vector<PlotPoint>& out) const;

    /// Marker series for a boolean channel (CbfActive): y where any sample of a column is
    /// active, NaN elsewhere (QCustomPlot breaks the line at NaN). Same windowing as decimate.
    std::size_t decimateFlag(Channel c, double t0, double t1, int columns, double y,
                             std::vector<PlotPoint>& out) const;

    /// Index range [first, end) of the samples with t in [t0, t1].
    void indexRange(double t0, double t1, std::uint64_t* first, std::uint64_t* end) const;

    /// Samples per bucket of the pyramid levels (level 0 = raw samples).
    /// (Every 8x: a window is read from the level with 2-16 buckets per pixel column, so a
    /// column costs at most 16 reads, the 10 s window as the full history.)
    static constexpr std::array<std::uint64_t, 5> kLevels = {1, 8, 64, 512, 4096};

private:
    struct Bucket {
        double t = 0.0; ///< time of the bucket's first sample [s]
        std::array<float, kChannelCount> lo{};
        std::array<float, kChannelCount> hi{};
    };
    struct Level {
        std::uint64_t size = 1;     ///< samples per bucket
        std::vector<Bucket> ring;   ///< bucket b at ring[b % ring.size()]
    };
    /// Per pixel column min/max of channel c over the samples [first, end), using the
    /// coarsest pyramid level that still gives >= 2 buckets per column.
    void columnize(Channel c, std::uint64_t first, std::uint64_t end, double t0, double dt,
                   int columns) const;

    recording::SampleStore m_store;
    // scratch of columnize (reused, never shrinks: no allocation per frame once warm)
    mutable std::vector<float> m_colLo;
    mutable std::vector<float> m_colHi;
    mutable std::vector<unsigned char> m_colHas;
    std::array<Level, kLevels.size() - 1> m_levels; ///< kLevels[1], kLevels[2], ...
};

} // namespace rwp::ui
