#pragma once
/// rwpctl flash: writes a firmware image to the Teensy 3.2 and checks the board that comes back
/// (device/links/firmware_flasher; docs/rwpctl.md "flash").
///
///   rwpctl [--port P] [--loader PATH] [--json] flash [FILE.hex]
///
/// FILE.hex defaults to the packaged image (share/rwp-bench/firmware/rwp-fw-teensy31.hex). It
/// runs without a connection first (the board may be in its bootloader), so run() hands it over
/// before opening any link.

#include <QStringList>

namespace rwp::ctl {

/// true if the command word of argv is "flash".
[[nodiscard]] bool isFlashCommand(const QStringList& argv);
/// Runs rwpctl flash; returns the exit code (docs/rwpctl.md).
[[nodiscard]] int runFlash(const QStringList& argv);

} // namespace rwp::ctl
