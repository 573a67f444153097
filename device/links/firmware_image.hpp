#pragma once
/// A Teensy 3.2 firmware image (.hex) read and checked before anything is written to a board
/// (rwpctl flash, Board > Update firmware). The checks, in order, each with its own reason:
///   - Intel HEX syntax: every line ':' + hex, its byte count and checksum right, known record
///     types, an end-of-file record last (a truncated download has none);
///   - every byte inside the MK20DX256's 256 KiB program flash (a Teensy 4.x image lives at
///     0x60000000, a Teensy 3.5/3.6 image is larger);
///   - a Cortex-M vector table at 0 whose initial stack pointer is the top of the MK20DX256's
///     RAM (0x20008000; a Teensy LC, 3.0 or 3.5/3.6 image names its own, an AVR image is no
///     ARM vector table) and whose reset vector is a Thumb address inside the image;
///   - the Kinetis flash configuration field at 0x400 present and not securing the chip;
///   - an RWP Bench identity record (firmware/app/image_identity.hpp) built for the Teensy 3.2.

#include <QByteArray>
#include <QString>

#include <cstdint>

namespace rwp::links {

/// What the image's identity record says.
struct ImageIdentityInfo {
    int major = 0;
    int minor = 0;
    int patch = 0;
    int target = 0;                   ///< protocol::FirmwareTarget
    std::uint16_t protocolVersion = 0;
    std::uint16_t paramCount = 0;
    std::uint32_t schemaHash = 0;
    /// "0.1.0, protocol v3, schema 0x1234abcd".
    [[nodiscard]] QString summary() const;
};

struct FirmwareImage {
    bool ok = false;
    QString path;
    QString error;                 ///< why the image is refused (empty when ok)
    std::uint32_t bytes = 0;       ///< data bytes in the image
    std::uint32_t highestAddress = 0;
    ImageIdentityInfo identity;
};

/// MK20DX256 (Teensy 3.2) memory map as far as the checks need it.
namespace mk20dx256 {
inline constexpr std::uint32_t kFlashBytes = 256U * 1024U;
inline constexpr std::uint32_t kStackTop = 0x20008000U; ///< end of SRAM_U
inline constexpr std::uint32_t kFlashConfigAddress = 0x400U;
} // namespace mk20dx256

/// Reads and checks a Teensy 3.2 image; never throws. ok == false names the first failed check.
[[nodiscard]] FirmwareImage readTeensy32Image(const QString& path);
/// The same on the file's contents (tests; the name is only used in messages).
[[nodiscard]] FirmwareImage parseTeensy32Image(const QByteArray& hexText, const QString& name);

} // namespace rwp::links
