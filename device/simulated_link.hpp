#pragma once
/// SimulatedLink: the offline demo and the test fake. Runs the core controller
/// (control::SafetyController<float>, like the firmware) and the virtual plant (core/sim) on its
/// own thread, paced to real time times a speed factor, with pause and single-step for teaching.
/// It accepts the same parameters with the same validation as the firmware
/// (protocol::validateParamWrite, all-or-nothing groups at one tick), follows the firmware's
/// supervisor rules where they make sense in-process (boots disarmed unless autoArm, arming
/// refused with a latched fault, fallen / overspeed / non-finite -> u = 0 and a latched fault),
/// and produces the same Samples. Seeded fault injection (drop, delay, corrupt, stall) makes it
/// behave like a bad link.
///
/// Default: the paper's scenario (alpha0 = 0.069 rad, continuous CBF, periodic +-0.14 rad
/// pulses every 2 s, paper gains), armed at once, ideal rig (see SimulatedLinkOptions::ideal).

#include "core/model/plant.hpp"
#include "device/link.hpp"

#include <QThread>

#include <memory>

#include <cstdint>

namespace rwp::device {

class SimWorker;
class TaskQueue;

/// Seeded link faults. Probabilities are per telemetry frame.
struct FaultInjection {
    double dropProbability = 0.0;    ///< frame lost (seen as a sequence gap)
    double corruptProbability = 0.0; ///< frame corrupted (counted as a bad frame, dropped)
    int delayMs = 0;                 ///< extra latency of every batch [ms]
    double stallProbability = 0.0;   ///< per second of source time: the link goes silent
    int stallMs = 0;                 ///< length of a stall [ms] (> 250 ms: the link is Lost)
    std::uint64_t seed = 1;
};

/// Plant and scenario of a SimulatedLink.
struct SimulatedLinkOptions {
    model::PlantParams plant{};        ///< the simulated (true) plant
    model::FullState x0 = (model::FullState() << 0.069, 0.0, 0.0, 0.0).finished(); ///< [rad, rad/s, rad, rad/s]
    /// Ideal rig (the demo default): fine encoders (2^20 / 2^16 counts per rev, like
    /// rwp-fw-sil --ideal) and no dead zone. false: the real rig's 2048 / 237.6 counts per rev
    /// and the 0.13 duty dead zone (then gamma = 55 does not keep |alpha| <= alpha_max at the
    /// pulses: the backward-Euler velocities of a 2048-count encoder are too coarse).
    bool ideal = true;
    double deadZone = 0.13;            ///< actuator dead zone [duty] (ignored when ideal)
    std::uint64_t seed = 1;            ///< sensor-noise seed
    protocol::ControlMode mode = protocol::ControlMode::LqrContinuousCbf;
    float cbfStartDelay = 0.0f;        ///< parameter cbf_start_delay [s]
    ReferenceProgram reference = ReferenceProgram::paperPeriodic();
    bool autoArm = true;               ///< arm at start (the demo); false: boot disarmed
    double speed = 1.0;                ///< simulated seconds per wall-clock second (> 0)
    bool startPaused = false;
    bool freeRun = false;              ///< no pacing: as fast as possible (tests, benchmarks)
    int batchIntervalMs = 10;          ///< pacing tick: one samplesReady per tick [ms]
    double stopAngle = 0.7;            ///< mechanical stop |alpha| [rad]; the pendulum rests there
    std::uint16_t protocolVersion = 0; ///< 0: this build's; another value fakes a mismatch
    FaultInjection faults{};
};

class SimulatedLink final : public Link {
    Q_OBJECT
public:
    explicit SimulatedLink(const SimulatedLinkOptions& options = {}, QObject* parent = nullptr);
    ~SimulatedLink() override;

    [[nodiscard]] LinkKind kind() const override { return LinkKind::Simulated; }
    [[nodiscard]] QString description() const override;
    [[nodiscard]] const SimulatedLinkOptions& options() const { return m_options; }

    void open() override;
    void close() override;

    std::uint32_t writeParams(const ParamGroupWrite& group) override;
    void refreshParams() override;
    std::uint32_t setMode(protocol::ControlMode mode) override;
    std::uint32_t setReference(const ReferenceProgram& program) override;
    std::uint32_t arm() override;
    std::uint32_t disarm() override;
    std::uint32_t clearFault(std::uint32_t mask = 0xFFFFFFFFu) override;

    /// Teaching controls (thread-safe, take effect at the next pacing tick).
    void setSpeed(double factor);
    void pause();
    void resume();
    /// While paused: advance exactly n control ticks.
    void step(int ticks = 1);
    [[nodiscard]] bool isPaused() const;
    /// Put the pendulum back at a state (default: the options' x0), keeping the supervisor.
    void resetPlant();
    void resetPlant(const model::FullState& x);
    /// Change the link faults on the fly.
    void setFaultInjection(const FaultInjection& f);

private slots:
    /// Runs what the worker posted (see task_queue.hpp).
    void drainWorker();
    void onWorkerState(rwp::device::LinkState state, const QString& reason);
    void onWorkerSamples(const rwp::device::SampleBatch& batch, const rwp::device::LinkStats& stats);
    void onWorkerParam(std::uint16_t id, float value, std::uint16_t epoch, double t_s);
    void onWorkerParamWrite(std::uint32_t requestId, const rwp::device::ParamWriteResult& r);
    void onWorkerCommand(std::uint32_t requestId, const rwp::device::CommandOutcome& o);

private:
    SimulatedLinkOptions m_options;
    QThread* m_thread = nullptr;
    SimWorker* m_worker = nullptr;
    std::unique_ptr<TaskQueue> m_toWorker; ///< link -> worker closures
    std::unique_ptr<TaskQueue> m_toLink;   ///< worker -> link closures
    bool m_paused = false;
};

} // namespace rwp::device
