#include "device/links/simulated_link.hpp"

#include "firmware/app/firmware_app.hpp"
#include "firmware/hal/byte_ring.hpp"
#include "firmware/rig/rig_hal.hpp"

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <vector>

namespace rwp::links {

fw::RigOptions SimulatedLinkOptions::rig() const {
    fw::RigOptions r;
    r.ideal = ideal;
    r.seed = seed;
    r.alpha0 = alpha0;
    r.hold = hold;
    r.speed = speed;
    r.protocolVersion = protocolVersion;
    return r;
}

namespace {

/// The simulated board's serial port: two byte rings in memory.
class LoopbackHal final : public fw::RigHal {
public:
    explicit LoopbackHal(const fw::RigOptions& o) : RigHal(o) {}
    [[nodiscard]] std::size_t serialRead(std::uint8_t* buf, std::size_t max) override {
        return rx.popSome(buf, max);
    }
    [[nodiscard]] std::size_t serialTxSpace() const override { return tx.space(); }
    [[nodiscard]] bool serialWrite(const std::uint8_t* data, std::size_t n) override {
        return tx.pushAll(data, n);
    }
    // Parameter store: RAM, kept while this simulated board runs (erased = 0xFF), so Save to
    // board / Restore defaults work in the demo too.
    [[nodiscard]] std::size_t storageSize() const override { return store.size(); }
    [[nodiscard]] bool storageRead(std::size_t offset, void* dst, std::size_t n) override {
        if (offset > store.size() || n > store.size() - offset) {
            return false;
        }
        std::memcpy(dst, store.data() + offset, n);
        return true;
    }
    [[nodiscard]] bool storageWrite(std::size_t offset, const void* src, std::size_t n) override {
        if (offset > store.size() || n > store.size() - offset) {
            return false;
        }
        std::memcpy(store.data() + offset, src, n);
        return true;
    }
    fw::ByteRing<8192> rx; ///< host -> board
    fw::ByteRing<8192> tx; ///< board -> host (through the pipe)
    std::array<std::uint8_t, 512> store = makeErased();

private:
    static std::array<std::uint8_t, 512> makeErased() {
        std::array<std::uint8_t, 512> a{};
        a.fill(0xFF);
        return a;
    }
};

constexpr std::uint64_t kWarmUpUs = fw::FirmwareApp::kLinkHealthyUs + 50000U;
constexpr std::uint64_t kReopenUs = 200000U; ///< reconnect interval of the loopback [us]

} // namespace

/// The transport of a SimulatedLink: the board (FirmwareApp on a LoopbackHal), the pipe to the
/// session, and the pacing of simulated time. Worker thread only.
class SimBoard final : public ByteTransport {
public:
    SimBoard(const SimulatedLinkOptions& o, std::function<void()> onWarm)
        : m_o(o), m_hal(o.rig()), m_pipe(o.faults), m_onWarm(std::move(onWarm)) {
        fw::FirmwareConfig c;
        c.name = "rwp-fw-sim";
        c.target = protocol::FirmwareTarget::Simulated;
        c.protocolVersion = o.protocolVersion;
        m_hal.configure(c);
        m_app = std::make_unique<fw::FirmwareApp>(m_hal, c);
        m_paused = o.startPaused;
    }

    /// Run the warm-up (then the auto-arm) from the next pace on. Posted by open() after the
    /// scenario's requests, so the session holds them before the ARM and sends them first.
    void startWarmUp() { m_warmPending = m_o.autoArm; }
    ~SimBoard() override { delete m_context; }

    void start(TransportEvents& events) override {
        m_events = &events;
        m_context = new QObject();
        m_timer = new QTimer(m_context);
        m_timer->setTimerType(Qt::PreciseTimer);
        QObject::connect(m_timer, &QTimer::timeout, m_context, [this] { pace(); });
        m_app->begin();
        m_connected = true;
        m_events->transportOpened(QStringLiteral("simulated board"));
        exchange(); // HELLO -> IDENTITY before the first tick
        m_app->poll();
        exchange();
        m_events->flushSamples();
        m_wall.start();
        rebase();
        m_timer->start(paceIntervalMs());
    }
    /// The pacing tick [ms]: batchIntervalMs of wall time at speed 1, and shorter at a higher
    /// speed (at least 1 ms), so that a batch holds at most batchIntervalMs of board time up to
    /// speed batchIntervalMs: what the host sees of the board, and how far the board runs
    /// before a request can reach it (an experiment's wait of 1 ms), does not grow with the
    /// speed factor.
    [[nodiscard]] int paceIntervalMs() const {
        if (m_o.freeRun) {
            return 0;
        }
        const double ms = static_cast<double>(m_o.batchIntervalMs) / std::max(1.0, m_o.speed);
        return std::max(1, static_cast<int>(std::lround(ms)));
    }
    void stop() override {
        if (m_timer != nullptr) {
            m_timer->stop();
        }
        delete m_context;
        m_context = nullptr;
        m_timer = nullptr;
        m_events = nullptr;
    }
    void disconnect(bool reconnect) override {
        m_connected = false;
        m_pipe.clear();
        m_reopenAtUs = reconnect ? m_hal.nowUs() + kReopenUs : 0;
    }
    [[nodiscard]] bool write(const std::uint8_t* data, std::size_t n) override {
        return m_connected && m_hal.rx.pushAll(data, n);
    }
    [[nodiscard]] std::uint64_t nowUs() const override { return m_hal.nowUs(); }

    // teaching controls
    void setSpeed(double f) {
        if (f > 0.0 && std::isfinite(f)) {
            rebase();
            m_o.speed = f;
            if (m_timer != nullptr && m_timer->isActive()) {
                m_timer->setInterval(paceIntervalMs());
            }
        }
    }
    void setPaused(bool p) {
        rebase();
        m_paused = p;
    }
    void step(int n) {
        if (!m_paused || m_events == nullptr) {
            return;
        }
        for (int i = 0; i < n; ++i) {
            runTick();
        }
        m_events->flushSamples();
        rebase();
    }
    void resetPlant() {
        if (m_app->supervisorState() != protocol::SupervisorState::Armed) {
            (void)m_hal.resetPlant();
        }
    }
    void setFaults(const FaultInjection& f) { m_pipe.setFaults(f); }

private:
    /// Sim time to wall time from now on.
    void rebase() {
        m_wallBaseMs = m_wall.isValid() ? m_wall.elapsed() : 0;
        m_simBaseUs = m_hal.nowUs();
    }

    /// Bytes the board sent go into the pipe; what the pipe lets through reaches the session.
    void exchange() {
        std::size_t len = 0;
        for (const std::uint8_t* p = m_hal.tx.peekContiguous(len); len != 0;
             p = m_hal.tx.peekContiguous(len)) {
            if (m_connected) {
                m_pipe.push(p, len, m_hal.nowUs());
            }
            m_hal.tx.consume(len);
        }
        if (m_connected && m_events != nullptr) {
            m_pipe.take(m_hal.nowUs(), m_rx);
            if (!m_rx.empty()) {
                m_events->bytesReceived(m_rx.data(), m_rx.size());
            }
        }
    }

    /// One control period of the board, then its background task, like rwp-fw-sil's loop.
    void runTick() {
        (void)m_hal.step(*m_app);
        exchange();
        m_app->poll();
        exchange();
        if (!m_connected && m_reopenAtUs != 0 && m_hal.nowUs() >= m_reopenAtUs) {
            m_reopenAtUs = 0;
            m_connected = true;
            m_events->transportOpened(QStringLiteral("simulated board"));
        }
        m_events->service();
    }

    void pace() {
        if (m_events == nullptr) {
            return;
        }
        if (m_paused) {
            return;
        }
        if (m_warmPending) {
            while (m_hal.nowUs() < kWarmUpUs) {
                runTick();
            }
            m_warmPending = false;
            if (m_onWarm) {
                m_onWarm();
            }
            m_events->flushSamples();
            rebase();
            return;
        }
        if (m_o.freeRun) {
            // a slice of at most 10 ms of wall time or 2000 ticks, then the batch goes out
            QElapsedTimer slice;
            slice.start();
            for (int n = 0; n < 20 && slice.elapsed() < 10; ++n) {
                for (int i = 0; i < 100; ++i) {
                    runTick();
                }
            }
        } else {
            const double wallMs = static_cast<double>(m_wall.elapsed() - m_wallBaseMs);
            const std::uint64_t targetUs =
                m_simBaseUs + static_cast<std::uint64_t>(wallMs * 1000.0 * m_o.speed);
            int guard = 0;
            while (m_hal.nowUs() < targetUs && guard < 20000) {
                runTick();
                ++guard;
            }
            if (guard >= 20000) {
                rebase(); // cannot keep up: drop the backlog of time rather than spiral
            }
        }
        m_events->flushSamples();
    }

    SimulatedLinkOptions m_o;
    LoopbackHal m_hal;
    std::unique_ptr<fw::FirmwareApp> m_app;
    FaultyPipe m_pipe;
    std::function<void()> m_onWarm;
    TransportEvents* m_events = nullptr;
    QObject* m_context = nullptr;
    QTimer* m_timer = nullptr;
    QElapsedTimer m_wall;
    qint64 m_wallBaseMs = 0;
    std::uint64_t m_simBaseUs = 0;
    std::uint64_t m_reopenAtUs = 0;
    std::vector<std::uint8_t> m_rx;
    bool m_connected = false;
    bool m_paused = false;
    bool m_warmPending = false;
};

// ---------------------------------------------------------------------------------------------

SimulatedLink::SimulatedLink(const SimulatedLinkOptions& options, QObject* parent)
    : SessionLink(SessionOptions{}, 1000, parent), m_options(options),
      m_paused(options.startPaused) {}

SimulatedLink::~SimulatedLink() { close(); }

QString SimulatedLink::description() const {
    return QStringLiteral("simulated board (%1%2)")
        .arg(m_options.ideal ? QStringLiteral("ideal") : QStringLiteral("realistic"))
        .arg(m_options.freeRun ? QStringLiteral(", free-running")
                               : QStringLiteral(", %1x").arg(m_options.speed));
}

std::unique_ptr<ByteTransport> SimulatedLink::makeTransport() {
    SimulatedLinkOptions o = m_options;
    o.startPaused = m_paused;
    std::function<void()> onWarm;
    if (o.autoArm) {
        // worker thread, after the warm-up: the board now accepts ARM
        onWarm = [this] { session()->command(nextRequestId(), Command::Arm, 0, {}); };
    }
    auto board = std::make_unique<SimBoard>(o, std::move(onWarm));
    m_board = board.get();
    return board;
}

void SimulatedLink::open() {
    if (running()) {
        return;
    }
    SessionLink::open();
    if (m_options.applyScenario) {
        // queued in the session until the handshake is done, then sent in this order
        (void)setMode(m_options.mode);
        if (m_options.cbfStartDelay != 0.0f) {
            (void)writeParams({{static_cast<std::uint16_t>(protocol::ParamId::CbfStartDelay),
                                m_options.cbfStartDelay}});
        }
        const ReferenceProgram& r = m_options.reference;
        if (!r.pulses.isEmpty() || r.periodicEnabled) {
            (void)setReference(r);
        }
    }
    // the worker runs posted tasks in order: the scenario above is queued before the warm-up
    // ends with the ARM, so the board is in the scenario's mode before it drives the motor
    SimBoard* b = m_board;
    postToWorker([b] { b->startWarmUp(); });
}

void SimulatedLink::setSpeed(double factor) {
    m_options.speed = factor;
    SimBoard* b = m_board;
    postToWorker([b, factor] { b->setSpeed(factor); });
}

void SimulatedLink::pause() {
    m_paused = true;
    SimBoard* b = m_board;
    postToWorker([b] { b->setPaused(true); });
}

void SimulatedLink::resume() {
    m_paused = false;
    SimBoard* b = m_board;
    postToWorker([b] { b->setPaused(false); });
}

void SimulatedLink::step(int ticks) {
    if (ticks > 0) {
        SimBoard* b = m_board;
        postToWorker([b, ticks] { b->step(ticks); });
    }
}

void SimulatedLink::resetPlant() {
    SimBoard* b = m_board;
    postToWorker([b] { b->resetPlant(); });
}

void SimulatedLink::setFaultInjection(const FaultInjection& f) {
    m_options.faults = f;
    SimBoard* b = m_board;
    postToWorker([b, f] { b->setFaults(f); });
}

} // namespace rwp::links
