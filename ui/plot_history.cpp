#include "ui/plot_history.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rwp::ui {

float channelValue(const recording::Sample& s, Channel c) {
    switch (c) {
    case Channel::Alpha:
        return s.alpha;
    case Channel::AlphaDot:
        return s.alphaDot;
    case Channel::AlphaRef:
        return s.alphaRef;
    case Channel::Barrier:
        return s.barrier;
    case Channel::U:
        return s.u;
    case Channel::UNom:
        return s.uNom;
    case Channel::ThetaDot:
        return s.thetaDot;
    case Channel::CbfActive:
        return recording::filterChangedU(s) ? 1.0f : 0.0f;
    case Channel::Count:
        break;
    }
    return 0.0f;
}

PlotHistory::PlotHistory(std::size_t capacity) : m_store(capacity) {
    for (std::size_t k = 0; k < m_levels.size(); ++k) {
        m_levels[k].size = kLevels[k + 1];
        m_levels[k].ring.resize(static_cast<std::size_t>(capacity / kLevels[k + 1]) + 2);
    }
}

void PlotHistory::clear() { m_store.clear(); }

double PlotHistory::firstTime() const {
    return empty() ? 0.0 : m_store.at(m_store.firstIndex()).t_s;
}

double PlotHistory::lastTime() const { return empty() ? 0.0 : m_store.newest().t_s; }

bool PlotHistory::append(const recording::Sample& s) {
    bool restarted = false;
    if (!empty() && s.t_s < m_store.newest().t_s) {
        clear();
        restarted = true;
    }
    const std::uint64_t i = m_store.endIndex();
    m_store.append(s);
    std::array<float, kChannelCount> v{};
    for (int c = 0; c < kChannelCount; ++c) {
        v[static_cast<std::size_t>(c)] = channelValue(s, static_cast<Channel>(c));
    }
    for (Level& level : m_levels) {
        const std::uint64_t b = i / level.size;
        Bucket& k = level.ring[static_cast<std::size_t>(b % level.ring.size())];
        if (i % level.size == 0 || restarted) {
            k.t = s.t_s;
            k.lo = v;
            k.hi = v;
        } else {
            for (std::size_t c = 0; c < v.size(); ++c) {
                k.lo[c] = std::min(k.lo[c], v[c]);
                k.hi[c] = std::max(k.hi[c], v[c]);
            }
        }
    }
    return restarted;
}

void PlotHistory::indexRange(double t0, double t1, std::uint64_t* first,
                             std::uint64_t* end) const {
    *first = m_store.lowerBound(t0);
    *end = std::max(*first, m_store.lowerBound(std::nextafter(t1, std::numeric_limits<double>::infinity())));
}

void PlotHistory::columnize(Channel c, std::uint64_t first, std::uint64_t end, double t0,
                            double dt, int columns) const {
    const auto n = static_cast<std::size_t>(columns);
    m_colLo.assign(n, 0.0f);
    m_colHi.assign(n, 0.0f);
    m_colHas.assign(n, 0);
    const auto ci = static_cast<std::size_t>(c);
    auto columnOf = [&](double t) {
        const double x = std::floor((t - t0) / dt);
        if (!(x > 0.0)) {
            return std::size_t{0};
        }
        return std::min(n - 1, static_cast<std::size_t>(x));
    };
    auto add = [&](double t, float lo, float hi) {
        const std::size_t k = columnOf(t);
        if (m_colHas[k] == 0) {
            m_colLo[k] = lo;
            m_colHi[k] = hi;
            m_colHas[k] = 1;
        } else {
            m_colLo[k] = std::min(m_colLo[k], lo);
            m_colHi[k] = std::max(m_colHi[k], hi);
        }
    };
    auto addRaw = [&](std::uint64_t from, std::uint64_t to) {
        for (std::uint64_t i = from; i < to; ++i) {
            const recording::Sample& s = m_store.at(i);
            const float v = channelValue(s, c);
            add(s.t_s, v, v);
        }
    };
    // Coarsest level with at least two buckets per column.
    const double perColumn = static_cast<double>(end - first) / static_cast<double>(columns);
    const Level* level = nullptr;
    for (const Level& l : m_levels) {
        if (static_cast<double>(l.size) * 2.0 <= perColumn) {
            level = &l;
        }
    }
    if (level == nullptr) {
        addRaw(first, end);
        return;
    }
    const std::uint64_t L = level->size;
    const std::uint64_t b0 = (first + L - 1) / L; // first whole bucket
    const std::uint64_t b1 = end / L;             // one past the last whole bucket
    if (b1 <= b0) {
        addRaw(first, end);
        return;
    }
    addRaw(first, b0 * L);
    for (std::uint64_t b = b0; b < b1; ++b) {
        const Bucket& k = level->ring[static_cast<std::size_t>(b % level->ring.size())];
        add(k.t, k.lo[ci], k.hi[ci]);
    }
    addRaw(b1 * L, end);
}

std::size_t PlotHistory::decimate(Channel c, double t0, double t1, int columns, double scale,
                                  std::vector<PlotPoint>& out) const {
    out.clear();
    if (empty() || !(t1 > t0) || columns <= 0) {
        return 0;
    }
    std::uint64_t first = 0;
    std::uint64_t end = 0;
    indexRange(t0, t1, &first, &end);
    const std::uint64_t lo = first > m_store.firstIndex() ? first - 1 : first;
    const std::uint64_t hi = end < m_store.endIndex() ? end + 1 : end;
    const std::uint64_t n = end - first;
    auto raw = [&](std::uint64_t i) {
        const recording::Sample& s = m_store.at(i);
        out.push_back({s.t_s, static_cast<double>(channelValue(s, c)) * scale});
    };
    if (n <= static_cast<std::uint64_t>(2 * columns)) {
        out.reserve(static_cast<std::size_t>(hi - lo));
        for (std::uint64_t i = lo; i < hi; ++i) {
            raw(i);
        }
        return static_cast<std::size_t>(n);
    }
    const double dt = (t1 - t0) / static_cast<double>(columns);
    columnize(c, first, end, t0, dt, columns);
    out.reserve(2 * static_cast<std::size_t>(columns) + 2);
    if (lo < first) {
        raw(lo);
    }
    for (std::size_t k = 0; k < m_colHas.size(); ++k) {
        if (m_colHas[k] == 0) {
            continue;
        }
        const double tc = t0 + (static_cast<double>(k) + 0.5) * dt;
        out.push_back({tc, static_cast<double>(m_colLo[k]) * scale});
        if (m_colHi[k] != m_colLo[k]) {
            out.push_back({tc, static_cast<double>(m_colHi[k]) * scale});
        }
    }
    if (hi > end) {
        raw(end);
    }
    return static_cast<std::size_t>(n);
}

std::size_t PlotHistory::decimateFlag(Channel c, double t0, double t1, int columns, double y,
                                      std::vector<PlotPoint>& out) const {
    out.clear();
    if (empty() || !(t1 > t0) || columns <= 0) {
        return 0;
    }
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    std::uint64_t first = 0;
    std::uint64_t end = 0;
    indexRange(t0, t1, &first, &end);
    const std::uint64_t n = end - first;
    // Segments [ta, tb] at height y, separated by a NaN point.
    bool open = false;
    double segEnd = 0.0;
    auto on = [&](double ta, double tb) {
        if (!open) {
            out.push_back({ta, y});
            open = true;
        }
        segEnd = tb;
    };
    auto off = [&](double t) {
        if (open) {
            out.push_back({segEnd, y});
            out.push_back({t, kNaN});
            open = false;
        }
    };
    if (n <= static_cast<std::uint64_t>(2 * columns)) {
        for (std::uint64_t i = first; i < end; ++i) {
            const recording::Sample& s = m_store.at(i);
            const double tNext = i + 1 < m_store.endIndex() ? m_store.at(i + 1).t_s : s.t_s;
            if (channelValue(s, c) > 0.5f) {
                on(s.t_s, std::max(tNext, s.t_s + (t1 - t0) / static_cast<double>(columns)));
            } else {
                off(s.t_s);
            }
        }
    } else {
        const double dt = (t1 - t0) / static_cast<double>(columns);
        columnize(c, first, end, t0, dt, columns);
        for (std::size_t k = 0; k < m_colHas.size(); ++k) {
            const double ta = t0 + static_cast<double>(k) * dt;
            if (m_colHas[k] != 0 && m_colHi[k] > 0.5f) {
                on(ta, ta + dt);
            } else {
                off(ta);
            }
        }
    }
    off(t1);
    return static_cast<std::size_t>(n);
}

} // namespace rwp::ui
