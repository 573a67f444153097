#pragma once
/// SimulatedLink: the offline demo and the test fake: the real firmware application
/// (rwp::fw::FirmwareApp, firmware/app) on the simulated board (fw::RigHal, firmware/rig: the
/// rig model and virtual clock rwp-fw-sil runs) in this process, talking real COBS/CRC frames
/// to the same ProtocolSession a SerialLink uses, through an in-memory pipe with seeded fault
/// injection (byte_pipe.hpp). Nothing of the firmware is restated here: what the board
/// accepts, refuses, latches and reports is what this link shows.
///
/// The worker thread steps the board in simulated time: paced to real time times a speed
/// factor (or free-running), with pause and single step (PlaybackControl). The session's
/// heartbeat, timeouts and liveness run on the simulated clock too. A request sent while
/// paused reaches the board at the next step (nothing moves while paused, not even STOP).
///
/// Default: the paper's scenario (alpha0 = 0.069 rad, continuous CBF, periodic +-0.14 rad
/// pulses every 2 s, paper gains), realistic rig. With autoArm the first 0.55 s of simulated time
/// run at once (the board accepts ARM after FirmwareApp::kLinkHealthyUs of a healthy link;
/// the pendulum is held at alpha0 until then), then the link arms it.

#include "device/links/byte_pipe.hpp"
#include "device/links/playback.hpp"
#include "device/links/session_link.hpp"
#include "firmware/rig/virtual_rig.hpp"

#include <cstdint>

namespace rwp::links {

class SimBoard;

/// Rig and scenario of a SimulatedLink.
struct SimulatedLinkOptions {
    /// false (the demo default, like rwp-fw-sil): the real rig's 2048 / 237.6 counts per rev and
    /// the 0.13 duty dead zone, so the demo shows what the bench does (the firmware's default
    /// Kalman filter balances it without chatter). true: fine encoders and no dead zone, like
    /// rwp-fw-sil --ideal.
    bool ideal = false;
    std::uint64_t seed = 1;            ///< rig seed (as rwp-fw-sil --seed)
    double alpha0 = 0.069;             ///< initial pendulum angle [rad] (as --alpha0)
    bool hold = true;                  ///< held at alpha0 until the first drive (else --no-hold)
    /// Send the scenario (mode, cbf_start_delay, reference) once connected.
    bool applyScenario = true;
    protocol::ControlMode mode = protocol::ControlMode::LqrContinuousCbf;
    float cbfStartDelay = 0.0f;        ///< parameter cbf_start_delay [s]
    ReferenceProgram reference = ReferenceProgram::paperPeriodic();
    bool autoArm = true;               ///< arm once the board allows it (the demo)
    double speed = 1.0;                ///< simulated seconds per wall-clock second (> 0)
    bool startPaused = false;
    bool freeRun = false;              ///< no pacing: as fast as possible (tests, benchmarks)
    /// pacing tick at speed 1: one samplesReady per tick [ms]; at speed F the tick is
    /// batchIntervalMs / F (at least 1 ms), so a batch is batchIntervalMs of board time
    int batchIntervalMs = 10;
    std::uint16_t protocolVersion = 0; ///< 0: this build's; another value fakes a mismatch
    FaultInjection faults{};
    /// The same rig as rwp-fw-sil with these options.
    [[nodiscard]] fw::RigOptions rig() const;
};

class SimulatedLink final : public SessionLink, public PlaybackControl {
    Q_OBJECT
public:
    explicit SimulatedLink(const SimulatedLinkOptions& options = {}, QObject* parent = nullptr);
    ~SimulatedLink() override;

    [[nodiscard]] LinkKind kind() const override { return LinkKind::Simulated; }
    [[nodiscard]] QString description() const override;
    [[nodiscard]] const SimulatedLinkOptions& options() const { return m_options; }
    [[nodiscard]] PlaybackControl* playback() override { return this; }

    void open() override;

    // PlaybackControl (take effect at the next pacing tick)
    void setSpeed(double factor) override;
    [[nodiscard]] double speed() const override { return m_options.speed; }
    void pause() override;
    void resume() override;
    [[nodiscard]] bool isPaused() const override { return m_paused; }
    [[nodiscard]] bool canStep() const override { return true; }
    /// While paused: advance exactly n control ticks.
    void step(int ticks = 1) override;
    [[nodiscard]] bool canResetPlant() const override { return true; }
    /// Stand the pendulum up again (Hal::resetPlant(): ignored while armed).
    void resetPlant() override;

    /// Change the line faults on the fly.
    void setFaultInjection(const FaultInjection& f);

protected:
    [[nodiscard]] std::unique_ptr<ByteTransport> makeTransport() override;

private:
    SimulatedLinkOptions m_options;
    SimBoard* m_board = nullptr; ///< owned by the session; used in its thread only
    bool m_paused = false;
};

} // namespace rwp::links
