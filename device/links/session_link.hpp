#pragma once
/// SessionLink: the thread facade of every link that talks to firmware over bytes (SerialLink,
/// SimulatedLink). It owns the worker QThread, the ProtocolSession living in it and the
/// ByteTransport under the session (made by the subclass), and implements the Link requests by
/// posting them to the session (task_queue.hpp: payloads never travel as signal arguments);
/// the session's signals come back the same way and are re-emitted in the Link's thread.

#include "device/links/byte_transport.hpp"
#include "device/links/link.hpp"
#include "device/links/protocol_session.hpp"

#include <QThread>

#include <functional>
#include <memory>
#include <vector>

namespace rwp::links {

class TaskQueue;

class SessionLink : public Link {
    Q_OBJECT
public:
    ~SessionLink() override;

    /// Start the worker thread and the transport (asynchronous). Idempotent.
    void open() override;
    /// Stop the worker (bounded by joinTimeoutMs); pending requests finish as failed.
    void close() override;

    std::uint32_t writeParams(const ParamGroupWrite& group) override;
    void refreshParams() override;
    std::uint32_t setMode(protocol::ControlMode mode) override;
    std::uint32_t setReference(const ReferenceProgram& program) override;
    std::uint32_t arm() override;
    std::uint32_t disarm() override;
    std::uint32_t clearFault(std::uint32_t mask = 0xFFFFFFFFu) override;
    std::uint32_t saveParams() override;
    std::uint32_t restoreDefaults() override;
    std::uint32_t plantReset() override;

protected:
    SessionLink(const SessionOptions& session, int joinTimeoutMs, QObject* parent);
    /// Called by open() in the Link's thread: the transport the session will run over.
    [[nodiscard]] virtual std::unique_ptr<ByteTransport> makeTransport() = 0;
    /// Whether the worker runs (between open() and close()).
    [[nodiscard]] bool running() const { return m_session != nullptr; }
    /// Run f in the worker thread (in order with the requests). No-op when not running.
    void postToWorker(std::function<void()> f);
    /// The session, for closures run in the worker thread only.
    [[nodiscard]] ProtocolSession* session() const { return m_session; }

private slots:
    /// Runs what the worker posted (see task_queue.hpp).
    void drainWorker();

private:
    std::uint32_t sendCommand(Command c, std::uint32_t arg, const ReferenceProgram& program);
    void stopThread();
    /// Until the worker reported running (bounded by the join timeout).
    bool waitForWorker();

    SessionOptions m_sessionOptions;
    int m_joinTimeoutMs;
    QThread* m_thread = nullptr;
    ProtocolSession* m_session = nullptr;  ///< lives in m_thread
    std::unique_ptr<TaskQueue> m_toWorker; ///< link -> worker closures
    std::unique_ptr<TaskQueue> m_toLink;   ///< worker -> link closures
    /// Posts made before the worker's event loop runs wait here (waking a thread whose event
    /// dispatcher is still being created is a race inside Qt that ThreadSanitizer reports).
    bool m_workerRunning = false;
    std::vector<std::function<void()>> m_early;
};

} // namespace rwp::links
