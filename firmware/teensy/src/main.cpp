/// Teensy 3.2 entry points: setup() brings up the HAL and the application and starts the
/// control timer; the IntervalTimer callback is the control tick (interrupt context); loop()
/// is the background task (host frames, USB transmit drain).

#include "firmware/app/firmware_app.hpp"
#include "firmware/app/image_identity.hpp"
#include "hal_teensy.hpp"
#include "pins.hpp"

#include <Arduino.h>
#include <IntervalTimer.h>

namespace {

using rwp::fw::FirmwareApp;
using rwp::fw::FirmwareConfig;
// Fully qualified on purpose: the core's inplace_function.h (via IntervalTimer.h) declares a
// top-level `namespace teensy`, so a bare `teensy::` after a using-directive is ambiguous.
namespace board = rwp::fw::teensy31;

board::TeensyHal g_hal;
IntervalTimer g_controlTimer;
FirmwareApp* g_app = nullptr;
volatile std::uint32_t g_periodUs = 1000;

FirmwareConfig makeConfig() {
    FirmwareConfig c;
    c.name = "rwp-fw-teensy31";
    c.target = rwp::protocol::FirmwareTarget::Teensy31;
    c.pendulumCountsPerRev = board::pins::kPendulumCountsPerRev;
    c.wheelCountsPerRev = board::pins::kWheelCountsPerRev;
    c.bootFaults = board::TeensyHal::resetByWatchdog() ? rwp::protocol::fault::kWatchdog : 0U;
    return c;
}

/// Control tick. Interrupt context (IntervalTimer, PIT).
void controlTick() {
    g_app->tick();
    const std::uint32_t next = g_app->tickPeriodUs();
    if (next != g_periodUs) {
        g_periodUs = next;
        g_controlTimer.update(next); // takes effect from the next period
    }
}

} // namespace

/// What this image is, readable in the .hex before it is flashed (firmware/app/image_identity.hpp).
/// setup() takes its address so --gc-sections keeps it (this toolchain has no `retain`).
extern "C" __attribute__((used)) const rwp::fw::ImageIdentity rwp_image_identity =
    rwp::fw::makeImageIdentity(rwp::protocol::FirmwareTarget::Teensy31);

void setup() {
    asm volatile("" : : "r"(&rwp_image_identity)); // keep the identity record in the image
    Serial.begin(115200); // USB CDC: the baud rate is ignored
    g_hal.begin();
    static FirmwareApp app(g_hal, makeConfig());
    g_app = &app;
    app.begin();
    g_periodUs = app.tickPeriodUs();
    g_hal.enableWatchdog();
    g_controlTimer.priority(64); // above USB (112): the control tick preempts USB handling
    g_controlTimer.begin(controlTick, static_cast<unsigned int>(g_periodUs));
}

void loop() {
    g_app->poll();
    g_hal.drainTx();
}
