#pragma once
/// Cross-thread hand-off of work between a Link (GUI thread) and its worker thread.
///
/// Qt's queued connections carry their arguments through Qt's event queue, whose locking lives in
/// the (uninstrumented) Qt library: ThreadSanitizer cannot see that synchronization and reports
/// every argument as a race. So payloads never travel as signal arguments here: the sender posts a
/// closure into a TaskQueue (a std::mutex, which ThreadSanitizer sees), then wakes the receiver
/// with a payload-free QMetaObject::invokeMethod(receiver, "slotName", Qt::QueuedConnection); the
/// receiver's slot runs every posted closure in its own thread. Wake-ups are coalesced (only the
/// first post into an empty queue wakes).

#include <QMetaObject>
#include <QObject>

#include <deque>
#include <functional>
#include <mutex>

namespace rwp::links {

class TaskQueue {
public:
    /// Queue f and, if the queue was empty, wake `receiver` by calling its slot `slot` queued.
    /// The wake-up is posted while the mutex is held: the receiver can only take the closure
    /// after it, so the sender's wake-up write (an eventfd inside Qt) happens-before anything
    /// the receiver does next, up to closing that eventfd when its thread ends (which
    /// ThreadSanitizer otherwise reports as a race on the descriptor).
    void post(std::function<void()> f, QObject* receiver, const char* slot) {
        const std::lock_guard<std::mutex> lock(m_mutex);
        const bool wake = m_tasks.empty();
        m_tasks.push_back(std::move(f));
        if (wake && receiver != nullptr) {
            QMetaObject::invokeMethod(receiver, slot, Qt::QueuedConnection);
        }
    }

    /// Run everything posted so far, in order (in the caller's thread).
    void runAll() {
        std::deque<std::function<void()>> tasks;
        {
            const std::lock_guard<std::mutex> lock(m_mutex);
            tasks.swap(m_tasks);
        }
        for (auto& t : tasks) {
            t();
        }
        // the closures (and what they captured) are destroyed here, in the receiver's thread
    }

    /// Drop everything posted (after the receiver is gone).
    void clear() {
        std::deque<std::function<void()>> tasks;
        {
            const std::lock_guard<std::mutex> lock(m_mutex);
            tasks.swap(m_tasks);
        }
    }

    /// Lock and unlock the queue's mutex: the worker calls it as the very last thing it does, the
    /// link after joining the thread, so that ThreadSanitizer sees the hand-back of the worker
    /// object (QThread::wait() synchronizes inside Qt, which it cannot see).
    void sync() { const std::lock_guard<std::mutex> lock(m_mutex); }

private:
    std::mutex m_mutex;
    std::deque<std::function<void()>> m_tasks;
};

} // namespace rwp::links
