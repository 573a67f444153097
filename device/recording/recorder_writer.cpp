// The Recorder's writer thread (recorder.hpp): takes items off the queue, holds samples back
// holdbackMs for late parameter readbacks, turns them into rows and '#' lines (csv_writer.hpp),
// writes, flushes and syncs, and counts only what reached the file. The caller's side (start,
// stop, append, the note* calls) is in recorder.cpp.

#include "device/recording/recorder.hpp"

#include "core/platform/platform.hpp"
#include "device/recording/csv_writer.hpp"

#include <QFile>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace rwp::recording {

namespace {
using Clock = std::chrono::steady_clock;
} // namespace

void Recorder::writerLoop() {
    struct Held {
        Item item;
        Clock::time_point arrived;
    };
    /// A row in the buffer not yet on disk: where it ends and what it counts.
    struct RowMark {
        std::size_t end = 0;      ///< offset in buf just after its '\n'
        double t_s = 0.0;
        enum class Kind : std::uint8_t { SampleRow, QueueGap, LinkGap, LinkDown } kind = Kind::SampleRow;
        std::uint64_t lost = 0;     ///< frames the link lost before this sample
        std::uint64_t rejected = 0; ///< frames it refused before this sample
    };
    std::deque<Held> held;         // samples and gaps waiting out the hold-back
    std::vector<Item> params;      // parameter events not written yet, by time
    std::vector<RowMark> marks;    // rows in buf
    std::string buf;
    buf.reserve(1 << 16);
    const auto flushEvery = std::chrono::milliseconds(m_options.flushIntervalMs);
    const auto syncEvery = std::chrono::milliseconds(m_options.syncIntervalMs);
    const auto holdback = std::chrono::milliseconds(m_options.holdbackMs);
    auto lastFlush = Clock::now();
    auto lastSync = Clock::now();
    bool failed = false;
    bool haveDiskSample = false;   // a sample row is on disk (m_firstT is set)
    std::uint64_t fileOffset = m_bytesWritten.load();

    auto writeParamLine = [&](const Item& p) {
        const protocol::ParamInfo* info = protocol::findParam(p.id);
        appendCsvParam(buf, p.t_s, info != nullptr ? info->name : ("id" + std::to_string(p.id)),
                       p.value);
    };
    double lastT = -1.0;
    bool havePrevSample = false;
    double prevSampleT = 0.0;
    protocol::SupervisorState prevSupervisor = protocol::SupervisorState::Disarmed;
    bool linkDown = false;           // a '# link_lost' is written, no '# link_restored' yet
    Clock::time_point downSince{};
    double downS = 0.0;              // finished outages [s]
    // frames that would have come during an outage of d seconds: the rate received while the
    // link was up (samples per wall second, set at each loss)
    double rate = 0.0;
    double upWall = 0.0;            // wall seconds with a link, up to the last loss
    std::uint64_t upSamples = 0;    // samples received in them
    Clock::time_point upSince = m_startWall;
    auto expectedFrames = [&](double d) -> std::uint64_t {
        return static_cast<std::uint64_t>(std::llround(std::max(0.0, d) * rate));
    };
    auto emitLinkUp = [&](double t_s, Clock::time_point wall) {
        const double d = std::chrono::duration<double>(wall - downSince).count();
        downS += d;
        m_missing += expectedFrames(d);
        {
            const std::lock_guard<std::mutex> lock(m_mutex);
            m_linkDownS = downS;
        }
        appendCsvLinkRestored(buf, t_s, d);
        linkDown = false;
        upSince = wall;
    };
    auto emitItem = [&](const Item& it) {
        if (it.kind == Item::Kind::LinkDown) {
            if (!linkDown) {
                const double at = havePrevSample ? prevSampleT : std::max(0.0, it.t_s);
                appendCsvLinkLost(buf, at, it.text, kCsvMeasuredColumns);
                marks.push_back({buf.size(), at, RowMark::Kind::LinkDown});
                linkDown = true;
                downSince = it.wall;
                upWall += std::chrono::duration<double>(it.wall - upSince).count();
                upSamples = it.dropped;
                rate = upWall > 0.0 ? static_cast<double>(upSamples) / upWall : 0.0;
            }
            return;
        }
        if (it.kind == Item::Kind::LinkUp) {
            return; // written with the first sample after it (its time is that sample's)
        }
        if (it.t_s < lastT && lastT >= 0.0) {
            // the source restarted (a reconnected firmware counts from 0 again): say so, so
            // that readers accept the jump back (csv_format.hpp "# source_restart")
            buf += "# source_restart previous_t_s=";
            buf += formatCsvNumber(lastT);
            buf += '\n';
            // parameter events of the previous source time base cannot be placed any more
            for (const Item& p : params) {
                if (p.t_s > lastT) {
                    break;
                }
                writeParamLine(p);
            }
            params.clear();
        }
        lastT = it.t_s;
        // parameter changes that took effect at or before this sample come first
        while (!params.empty() && params.front().t_s <= it.t_s) {
            writeParamLine(params.front());
            params.erase(params.begin());
        }
        if (it.kind == Item::Kind::Gap) {
            appendCsvGap(buf, it.t_s, it.dropped, kCsvMeasuredColumns);
            marks.push_back({buf.size(), it.t_s, RowMark::Kind::QueueGap});
        } else {
            RowMark row;
            if (havePrevSample) { // before the first sample it is not a hole of this file
                // (after a source restart the span would run backwards: counted, not marked)
                if (it.sample.lostBefore > 0 && it.sample.t_s >= prevSampleT && !linkDown) {
                    appendCsvLinkGap(buf, prevSampleT, it.sample.t_s, it.sample.lostBefore,
                                     kCsvMeasuredColumns);
                    marks.push_back({buf.size(), prevSampleT, RowMark::Kind::LinkGap});
                }
                row.lost = it.sample.lostBefore;
                row.rejected = it.sample.rejectedBefore;
            }
            if (!havePrevSample || it.sample.supervisor != prevSupervisor) {
                // the supervisor state is not a column: a line where it changes (a replay of
                // a disarmed run must not show ARMED)
                appendCsvSupervisor(buf, it.sample.t_s, it.sample.supervisor);
                prevSupervisor = it.sample.supervisor;
            }
            appendCsvRowMeasured(buf, it.sample, m_supplyVoltage);
            row.end = buf.size();
            row.t_s = it.sample.t_s;
            marks.push_back(row);
            havePrevSample = true;
            prevSampleT = it.sample.t_s;
        }
    };
    // rows of marks[0, n) are on disk now: count them
    auto commit = [&](std::size_t n) {
        std::uint64_t samples = 0;
        std::uint64_t lost = 0;
        std::uint64_t rejected = 0;
        std::uint64_t gaps = 0;
        std::uint64_t linkGaps = 0;
        std::uint64_t downs = 0;
        double first = 0.0;
        double last = 0.0;
        bool any = false;
        for (std::size_t i = 0; i < n; ++i) {
            const RowMark& m = marks[i];
            switch (m.kind) {
            case RowMark::Kind::SampleRow:
                if (!any) {
                    first = m.t_s;
                }
                any = true;
                last = m.t_s;
                ++samples;
                lost += m.lost;
                rejected += m.rejected;
                break;
            case RowMark::Kind::QueueGap:
                ++gaps;
                break;
            case RowMark::Kind::LinkGap:
                ++gaps;
                ++linkGaps;
                break;
            case RowMark::Kind::LinkDown:
                ++gaps;
                ++downs;
                break;
            }
        }
        m_framesLost += lost;
        m_framesRejected += rejected;
        m_gapRows += gaps;
        m_linkGaps += linkGaps;
        m_linkDowns += downs;
        if (any) {
            const std::lock_guard<std::mutex> lock(m_mutex);
            if (!haveDiskSample) {
                m_firstT = first;
            }
            m_lastT = last;
        }
        haveDiskSample = haveDiskSample || any;
        m_samplesWritten += samples;
        // the samples of the rows that did not make it are not in the file
        for (std::size_t i = n; i < marks.size(); ++i) {
            if (failed && marks[i].kind == RowMark::Kind::SampleRow) {
                ++m_unwritten;
            }
        }
        marks.clear();
    };
    auto flush = [&]() {
        if (!buf.empty() && !failed) {
            std::size_t written = 0;
            if (!platform::writeAll(m_fd, buf.data(), buf.size(), &written)) {
                failed = true;
                const int e = errno;
                // the file ends with the last complete line (a full disk can take half a row):
                // what a reader finds is then exactly what the summary counts
                const std::size_t nl = written == 0 ? std::string::npos : buf.rfind('\n', written - 1);
                const std::size_t keep = nl == std::string::npos ? 0 : nl + 1;
                if (keep != written) {
                    (void)platform::truncateFile(m_fd, static_cast<std::uint64_t>(fileOffset + keep));
                }
                fileOffset += keep;
                m_bytesWritten += keep;
                std::size_t n = 0;
                while (n < marks.size() && marks[n].end <= keep) {
                    ++n;
                }
                commit(n);
                std::string msg = "cannot write " + QFile::encodeName(m_path).toStdString() +
                                  ".part: " + std::strerror(e) +
                                  " (the recording stopped writing here; every row written "
                                  "before is kept)";
                {
                    const std::lock_guard<std::mutex> lock(m_mutex);
                    m_writeError = msg;
                }
                QMetaObject::invokeMethod(
                    this, [this, msg] { emit writeError(QString::fromStdString(msg)); },
                    Qt::QueuedConnection);
            } else {
                fileOffset += buf.size();
                m_bytesWritten += buf.size();
                commit(marks.size());
            }
        } else if (failed) {
            commit(0); // nothing of it reaches the file
        }
        marks.clear();
        buf.clear();
        lastFlush = Clock::now();
    };

    bool haveEnd = false;  // setEndTime: samples queued before it and after its time are dropped
    double endT = 0.0;
    bool sealed = false; // noteSourceReplaced came (read with the queue)
    for (;;) {
        std::deque<Item> incoming;
        bool stopping = false;
        // Poll every 10 ms instead of a timed condition-variable wait: libstdc++ implements timed
        // waits with pthread_cond_clockwait, which this toolchain's ThreadSanitizer does not
        // intercept (it then reports false races everywhere). 100 wake-ups per second cost nothing.
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        {
            const std::lock_guard<std::mutex> lock(m_mutex);
            incoming.swap(m_queue);
            m_queuedSamples = 0;
            stopping = m_stopRequested;
            sealed = m_sealed;
            haveEnd = m_haveEnd;
            endT = m_endT;
        }
        const auto now = Clock::now();
        for (Item& it : incoming) {
            if (it.kind == Item::Kind::Param) {
                auto pos = params.begin();
                while (pos != params.end() && pos->t_s <= it.t_s) {
                    ++pos;
                }
                params.insert(pos, it);
            } else {
                held.push_back(Held{std::move(it), now});
            }
        }
        while (!held.empty() && (stopping || now - held.front().arrived >= holdback)) {
            Held& h = held.front();
            if (h.item.kind == Item::Kind::LinkUp && sealed) {
                held.pop_front(); // the link came back to another board: not this file's link
                continue;
            }
            if (h.item.kind == Item::Kind::LinkUp && linkDown) {
                // '# link_restored' goes before the first sample after it
                auto next = std::find_if(held.begin(), held.end(), [](const Held& x) {
                    return x.item.kind == Item::Kind::SampleItem;
                });
                if (next == held.end() && !stopping) {
                    break; // wait for that sample
                }
                emitLinkUp(next != held.end() ? next->item.t_s : prevSampleT, h.item.wall);
            }
            if (!(haveEnd && (h.item.kind == Item::Kind::SampleItem || h.item.kind == Item::Kind::Gap) &&
                  h.item.t_s > endT)) {
                emitItem(h.item);
            }
            held.pop_front();
        }
        if (stopping) {
            for (const Item& p : params) {
                writeParamLine(p);
            }
            params.clear();
            if (linkDown) { // still without a link at the end
                const double d = std::chrono::duration<double>(Clock::now() - downSince).count();
                downS += d;
                m_missing += expectedFrames(d);
                const std::lock_guard<std::mutex> lock(m_mutex);
                m_linkDownS = downS;
            }
            // the footer counts what is on disk plus the rows written with it
            RecordingSummary sum = summary();
            for (const RowMark& m : marks) {
                if (m.kind == RowMark::Kind::SampleRow) {
                    ++sum.samples;
                    ++sum.framesReceived;
                    sum.framesLost += m.lost;
                    sum.framesRejected += m.rejected;
                } else if (m.kind == RowMark::Kind::LinkDown) {
                    ++sum.linkDowns;
                }
            }
            std::string aborted;
            {
                const std::lock_guard<std::mutex> lock(m_mutex);
                aborted = m_abortReason;
            }
            if (!aborted.empty()) {
                appendCsvAborted(buf, aborted);
            }
            if (!failed) {
                appendCsvFooter(buf, sum);
            }
            flush();
            return;
        }
        if (now - lastFlush >= flushEvery || buf.size() > (1u << 20)) {
            flush();
        }
        if (now - lastSync >= syncEvery) {
            if (!failed) {
                (void)platform::syncFile(m_fd);
            }
            lastSync = Clock::now();
        }
    }
}

} // namespace rwp::recording
