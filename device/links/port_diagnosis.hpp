#pragma once
/// Why a serial port does not open, in the words a student can act on (the link's status line,
/// rwpctl's error, the flasher). The system is asked what it can tell: whether the device file
/// exists, its group and whether we are in it, whether the package's udev rule is installed,
/// which process holds the port, whether a Teensy sits in its bootloader (no serial port then).

#include "device/links/link.hpp"

#include <QSerialPort>
#include <QString>

#include <cstdint>

namespace rwp::links {

/// USB product ids of the Teensy (vendor kTeensyVendorId, device/links/link.hpp): the firmware's serial
/// port and the HalfKay bootloader.
inline constexpr std::uint16_t kTeensySerialProductId = 0x0483;
inline constexpr std::uint16_t kTeensyBootloaderProductId = 0x0478;
/// Where the rwp-bench package installs its udev rule (resources/packaging).
inline constexpr const char* kUdevRulePath = "/usr/lib/udev/rules.d/60-rwp-bench-teensy.rules";

/// One sentence (or two) for a port that failed to open: path as the user gave it, device the
/// file actually opened (the target of a symlink; may equal path), the QSerialPort error and
/// Qt's own text (kept at the end, in brackets, for a bug report).
[[nodiscard]] QString describeOpenFailure(const QString& path, const QString& device, QSerialPort::SerialPortError error,
                                          const QString& qtText);

/// "" if no Teensy is in its bootloader, else a sentence saying that one is and what to do.
[[nodiscard]] QString teensyBootloaderNote();

} // namespace rwp::links
