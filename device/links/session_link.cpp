#include "device/links/session_link.hpp"

#include "device/links/task_queue.hpp"

#include <QElapsedTimer>


namespace rwp::links {

SessionLink::SessionLink(const SessionOptions& session, int joinTimeoutMs, QObject* parent)
    : Link(parent), m_sessionOptions(session), m_joinTimeoutMs(joinTimeoutMs) {}

SessionLink::~SessionLink() { stopThread(); }

void SessionLink::open() {
    if (m_thread != nullptr) {
        return;
    }
    m_thread = new QThread();
    m_thread->setObjectName(QStringLiteral("rwp-link"));
    m_toWorker = std::make_unique<TaskQueue>();
    m_toLink = std::make_unique<TaskQueue>();
    m_session = new ProtocolSession(m_sessionOptions, makeTransport());
    m_session->inbox = m_toWorker.get();
    m_session->moveToThread(m_thread);
    // the transport's ports and timers are created in the worker's thread, in start()
    connect(m_thread, &QThread::started, m_session, &ProtocolSession::start);
    // Session signals run these lambdas in the worker thread (direct); they hand the payload
    // over through m_toLink, which drainWorker() runs in this thread (task_queue.hpp).
    TaskQueue* q = m_toLink.get();
    auto relay = [this, q](std::function<void()> f) { q->post(std::move(f), this, "drainWorker"); };
    ProtocolSession* s = m_session;
    m_workerRunning = false;
    connect(s, &ProtocolSession::running, s, [this, relay] {
        relay([this] {
            if (!running()) {
                return;
            }
            m_workerRunning = true;
            std::vector<std::function<void()>> early;
            early.swap(m_early);
            for (auto& f : early) {
                m_toWorker->post(std::move(f), m_session, "drainInbox");
            }
        });
    }, Qt::DirectConnection);
    connect(s, &ProtocolSession::stateChanged, s, [this, relay](LinkState st, const QString& why) {
        relay([this, st, why] {
            if (running()) {
                setState(st, why);
            }
        });
    }, Qt::DirectConnection);
    connect(s, &ProtocolSession::identity, s, [this, relay](const FirmwareIdentity& i) {
        relay([this, i] { setIdentity(i); });
    }, Qt::DirectConnection);
    connect(s, &ProtocolSession::samples, s, [this, relay](const recording::SampleBatch& b) {
        relay([this, b] {
            if (running() && !b.isEmpty()) {
                setLastSampleTime(b.back().t_s);
                emit samplesReady(b);
            }
        });
    }, Qt::DirectConnection);
    connect(s, &ProtocolSession::stats, s, [this, relay](const LinkStats& st) {
        relay([this, st] { setStats(st); });
    }, Qt::DirectConnection);
    connect(s, &ProtocolSession::paramValue, s,
            [this, relay](std::uint16_t pid, float value, std::uint16_t e, double t) {
                relay([this, pid, value, e, t] { setParamValue(pid, value, e, t); });
            }, Qt::DirectConnection);
    connect(s, &ProtocolSession::paramWriteDone, s,
            [this, relay](std::uint32_t rid, const ParamWriteResult& r) {
                relay([this, rid, r] { emit paramWriteFinished(rid, r); });
            }, Qt::DirectConnection);
    connect(s, &ProtocolSession::commandDone, s,
            [this, relay](std::uint32_t rid, const CommandOutcome& o) {
                relay([this, rid, o] { emit commandFinished(rid, o); });
            }, Qt::DirectConnection);
    connect(s, &ProtocolSession::boardReplaced, s, [this, relay](const QString& why) {
        relay([this, why] {
            if (running()) {
                emit boardReplaced(why);
            }
        });
    }, Qt::DirectConnection);
    connect(s, &ProtocolSession::log, s, [this, relay](int level, const QString& text) {
        relay([this, level, text] { emit logMessage(level, text); });
    }, Qt::DirectConnection);
    setState(LinkState::Connecting, QStringLiteral("opening %1").arg(description()));
    m_thread->start();
}

void SessionLink::close() {
    stopThread();
    setState(LinkState::Disconnected, QStringLiteral("closed"));
}

void SessionLink::stopThread() {
    if (m_thread == nullptr) {
        return;
    }
    ProtocolSession* s = m_session;
    if (!m_workerRunning) {
        // not started yet: let the worker come up before it is told to stop
        (void)waitForWorker();
    }
    m_early.clear();
    m_toWorker->post([s] { s->shutdown(); }, s, "drainInbox");
    if (!m_thread->wait(static_cast<unsigned long>(m_joinTimeoutMs))) {
        qWarning("link: worker thread did not stop within %d ms", m_joinTimeoutMs);
        m_thread->quit();
        if (!m_thread->wait(static_cast<unsigned long>(m_joinTimeoutMs))) {
            // never block the GUI forever: leak the stuck thread rather than hang
            m_session = nullptr;
            m_thread = nullptr;
            return;
        }
    }
    m_toWorker->sync(); // pairs with the worker's last action (see TaskQueue::sync)
    delete m_session;   // its thread has finished: safe to delete from here
    m_session = nullptr;
    delete m_thread;
    m_thread = nullptr;
    drainWorker(); // results still in flight (failed requests of close()) are delivered
    m_toWorker->clear();
}

bool SessionLink::waitForWorker() {
    QElapsedTimer t;
    t.start();
    while (!m_workerRunning && t.elapsed() < m_joinTimeoutMs) {
        QThread::msleep(1);
        drainWorker();
    }
    return m_workerRunning;
}

void SessionLink::drainWorker() {
    if (m_toLink) {
        m_toLink->runAll();
    }
}

void SessionLink::postToWorker(std::function<void()> f) {
    if (m_session == nullptr) {
        return;
    }
    if (!m_workerRunning) {
        m_early.push_back(std::move(f));
        return;
    }
    m_toWorker->post(std::move(f), m_session, "drainInbox");
}

std::uint32_t SessionLink::writeParams(const ParamGroupWrite& group) {
    const std::uint32_t id = nextRequestId();
    if (m_session == nullptr) {
        refuseWriteLater(id, QStringLiteral("not connected"));
        return id;
    }
    ProtocolSession* s = m_session;
    postToWorker([s, id, group] { s->writeParams(id, group); });
    return id;
}

void SessionLink::refreshParams() {
    ProtocolSession* s = m_session;
    postToWorker([s] { s->refresh(); });
}

std::uint32_t SessionLink::sendCommand(Command c, std::uint32_t arg,
                                       const ReferenceProgram& program) {
    const std::uint32_t id = nextRequestId();
    if (m_session == nullptr) {
        refuseCommandLater(id, c, protocol::CommandResult::NotAllowedInState,
                           QStringLiteral("not connected"));
        return id;
    }
    ProtocolSession* s = m_session;
    postToWorker([s, id, c, arg, program] { s->command(id, c, arg, program); });
    return id;
}

std::uint32_t SessionLink::setMode(protocol::ControlMode mode) {
    return sendCommand(Command::SetMode, static_cast<std::uint32_t>(mode), {});
}
std::uint32_t SessionLink::setReference(const ReferenceProgram& program) {
    return sendCommand(Command::SetReference, 0, program);
}
std::uint32_t SessionLink::arm() { return sendCommand(Command::Arm, 0, {}); }
std::uint32_t SessionLink::disarm() { return sendCommand(Command::Disarm, 0, {}); }
std::uint32_t SessionLink::saveParams() { return sendCommand(Command::SaveParams, 0, {}); }
std::uint32_t SessionLink::restoreDefaults() {
    return sendCommand(Command::RestoreDefaults, 0, {});
}
std::uint32_t SessionLink::plantReset() { return sendCommand(Command::PlantReset, 0, {}); }
std::uint32_t SessionLink::clearFault(std::uint32_t mask) {
    return sendCommand(Command::ClearFault, mask, {});
}

} // namespace rwp::links
