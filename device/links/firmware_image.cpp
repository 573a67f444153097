#include "device/links/firmware_image.hpp"

#include "core/protocol/messages.hpp"
#include "device/links/link.hpp"
#include "firmware/app/image_identity.hpp"

#include <QFile>
#include <QList>

#include <vector>

namespace rwp::links {

namespace {

namespace off = fw::image_identity_offset;

/// The image as a byte map of its data records (address -> byte); 256 KiB fit in a vector.
struct Memory {
    std::vector<std::uint8_t> bytes = std::vector<std::uint8_t>(mk20dx256::kFlashBytes, 0xFF);
    std::vector<bool> present = std::vector<bool>(mk20dx256::kFlashBytes, false);
    [[nodiscard]] bool has(std::uint32_t a, std::uint32_t n) const {
        for (std::uint32_t i = 0; i < n; ++i) {
            if (a + i >= mk20dx256::kFlashBytes || !present[a + i]) {
                return false;
            }
        }
        return true;
    }
    [[nodiscard]] std::uint32_t u32(std::uint32_t a) const {
        return static_cast<std::uint32_t>(bytes[a]) | static_cast<std::uint32_t>(bytes[a + 1]) << 8U |
               static_cast<std::uint32_t>(bytes[a + 2]) << 16U | static_cast<std::uint32_t>(bytes[a + 3]) << 24U;
    }
    [[nodiscard]] std::uint16_t u16(std::uint32_t a) const {
        return static_cast<std::uint16_t>(bytes[a] | bytes[a + 1] << 8U);
    }
};

int hexDigit(char c) {
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

QString hex32(std::uint32_t v) { return QStringLiteral("0x%1").arg(v, 8, 16, QLatin1Char('0')); }

/// Which board an initial stack pointer belongs to (the top of its RAM in the Teensyduino
/// linker scripts), for the refusal message.
QString boardOfStackTop(std::uint32_t sp) {
    switch (sp) {
    case 0x20001800U: return QStringLiteral("a Teensy LC (MKL26Z64)");
    case 0x20002000U: return QStringLiteral("a Teensy 3.0 (MK20DX128)");
    case 0x1FFF0000U + 262136U: return QStringLiteral("a Teensy 3.5 (MK64FX512)");
    case 0x1FFF0000U + 256U * 1024U: return QStringLiteral("a Teensy 3.6 (MK66FX1M0)");
    default: break;
    }
    if (sp >= 0x1FFF0000U && sp <= 0x20040000U) {
        return QStringLiteral("another Kinetis chip");
    }
    return {};
}

} // namespace

QString ImageIdentityInfo::summary() const {
    return QStringLiteral("%1.%2.%3, protocol v%4, schema %5").arg(major).arg(minor).arg(patch).arg(protocolVersion).arg(hex32(schemaHash));
}

FirmwareImage parseTeensy32Image(const QByteArray& text, const QString& name) {
    FirmwareImage img;
    img.path = name;
    auto refuse = [&](const QString& why) {
        img.ok = false;
        img.error = QStringLiteral("%1: %2").arg(name, why);
        return img;
    };
    if (text.isEmpty()) {
        return refuse(QStringLiteral("the file is empty"));
    }
    Memory mem;
    std::uint32_t base = 0;
    bool eof = false;
    int lineNo = 0;
    const QList<QByteArray> lines = text.split('\n');
    for (QByteArray line : lines) {
        ++lineNo;
        line = line.trimmed();
        if (line.isEmpty()) {
            continue;
        }
        if (eof) {
            return refuse(QStringLiteral("line %1: data after the end-of-file record").arg(lineNo));
        }
        if (line.at(0) != ':' || line.size() < 11 || (line.size() - 1) % 2 != 0) {
            return refuse(lineNo == 1 ? QStringLiteral("not an Intel HEX file (line 1 does not start a record)")
                                      : QStringLiteral("line %1: not an Intel HEX record").arg(lineNo));
        }
        std::vector<std::uint8_t> rec;
        rec.reserve(static_cast<std::size_t>((line.size() - 1) / 2));
        for (int i = 1; i + 1 < line.size(); i += 2) {
            const int hi = hexDigit(line.at(i));
            const int lo = hexDigit(line.at(i + 1));
            if (hi < 0 || lo < 0) {
                return refuse(QStringLiteral("line %1: not a hex digit").arg(lineNo));
            }
            rec.push_back(static_cast<std::uint8_t>(hi << 4 | lo));
        }
        const std::size_t count = rec[0];
        if (rec.size() != count + 5) {
            return refuse(QStringLiteral("line %1: the record says %2 data bytes but holds %3 (a cut line?)")
                              .arg(lineNo).arg(count).arg(static_cast<int>(rec.size()) - 5));
        }
        std::uint8_t sum = 0;
        for (std::uint8_t b : rec) {
            sum = static_cast<std::uint8_t>(sum + b);
        }
        if (sum != 0) {
            return refuse(QStringLiteral("line %1: checksum error (the file is damaged)").arg(lineNo));
        }
        const std::uint32_t addr16 = static_cast<std::uint32_t>(rec[1]) << 8U | rec[2];
        const std::uint8_t type = rec[3];
        const std::uint8_t* data = rec.data() + 4;
        switch (type) {
        case 0x00: // data
            for (std::size_t i = 0; i < count; ++i) {
                const std::uint32_t a = base + addr16 + static_cast<std::uint32_t>(i);
                if (a >= mk20dx256::kFlashBytes) {
                    return refuse(QStringLiteral("data at %1, beyond the Teensy 3.2's 256 KiB of flash%2")
                                      .arg(hex32(a), a >= 0x60000000U && a < 0x70000000U
                                                         ? QStringLiteral(" (that is a Teensy 4.x image)")
                                                         : QString()));
                }
                mem.bytes[a] = data[i];
                mem.present[a] = true;
                ++img.bytes;
                img.highestAddress = a > img.highestAddress ? a : img.highestAddress;
            }
            break;
        case 0x01:
            eof = true;
            break;
        case 0x02:
        case 0x04:
            if (count != 2) {
                return refuse(QStringLiteral("line %1: a bad address record").arg(lineNo));
            }
            base = (static_cast<std::uint32_t>(data[0]) << 8U | data[1]) << (type == 0x02 ? 4U : 16U);
            break;
        case 0x03:
        case 0x05:
            break; // start address: the loader ignores it
        default:
            return refuse(QStringLiteral("line %1: unknown record type %2").arg(lineNo).arg(type));
        }
    }
    if (!eof) {
        return refuse(QStringLiteral("no end-of-file record: the file is truncated (it stops at line %1)").arg(lineNo));
    }
    if (img.bytes == 0) {
        return refuse(QStringLiteral("the image holds no data"));
    }
    // The vector table.
    if (!mem.has(0, 8)) {
        return refuse(QStringLiteral("no vector table at address 0: not a Teensy 3.x image"));
    }
    const std::uint32_t sp = mem.u32(0);
    const std::uint32_t reset = mem.u32(4);
    if (sp != mk20dx256::kStackTop) {
        const QString board = boardOfStackTop(sp);
        return refuse(board.isEmpty()
                          ? QStringLiteral("not an ARM Cortex-M image for the Teensy 3.2 (initial stack %1)").arg(hex32(sp))
                          : QStringLiteral("built for %1, not for the Teensy 3.2 (MK20DX256): initial stack %2")
                                .arg(board, hex32(sp)));
    }
    if ((reset & 1U) == 0U || !mem.has(reset & ~1U, 2)) {
        return refuse(QStringLiteral("the reset vector %1 is not a Thumb address inside the image").arg(hex32(reset)));
    }
    // The flash configuration field: FSEC (0x40C) SEC bits 0b10 = unsecured.
    if (!mem.has(mk20dx256::kFlashConfigAddress, 16)) {
        return refuse(QStringLiteral("no flash configuration field at 0x400: not a Kinetis image"));
    }
    const std::uint8_t fsec = mem.bytes[mk20dx256::kFlashConfigAddress + 12];
    if ((fsec & 0x3U) != 0x2U) {
        return refuse(QStringLiteral("the image would secure (lock) the chip (FSEC 0x%1): refused").arg(fsec, 2, 16, QLatin1Char('0')));
    }
    // The identity record.
    const std::uint32_t n = sizeof(fw::kImageIdentityMagic);
    std::uint32_t at = 0;
    bool found = false;
    for (std::uint32_t a = 0; a + sizeof(fw::ImageIdentity) <= mk20dx256::kFlashBytes && !found; a += 4) {
        if (!mem.present[a] || mem.bytes[a] != static_cast<std::uint8_t>(fw::kImageIdentityMagic[0])) {
            continue;
        }
        bool match = mem.has(a, sizeof(fw::ImageIdentity));
        for (std::uint32_t i = 1; match && i < n; ++i) {
            match = mem.bytes[a + i] == static_cast<std::uint8_t>(fw::kImageIdentityMagic[i]);
        }
        if (match) {
            at = a;
            found = true;
        }
    }
    if (!found) {
        return refuse(QStringLiteral("a Teensy 3.2 image, but not RWP Bench firmware (no identity record): refused"));
    }
    ImageIdentityInfo& id = img.identity;
    id.major = mem.bytes[at + off::kFwMajor];
    id.minor = mem.bytes[at + off::kFwMinor];
    id.patch = mem.bytes[at + off::kFwPatch];
    id.target = mem.bytes[at + off::kTarget];
    id.protocolVersion = mem.u16(at + off::kProtocolVersion);
    id.paramCount = mem.u16(at + off::kParamCount);
    id.schemaHash = mem.u32(at + off::kSchemaHash);
    if (id.target != static_cast<int>(protocol::FirmwareTarget::Teensy31)) {
        FirmwareIdentity other;
        other.target = static_cast<protocol::FirmwareTarget>(id.target);
        return refuse(QStringLiteral("RWP Bench firmware, but built for another target (%1), not the Teensy 3.2").arg(other.targetName()));
    }
    img.ok = true;
    return img;
}

FirmwareImage readTeensy32Image(const QString& path) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) {
        FirmwareImage img;
        img.path = path;
        img.error = QStringLiteral("%1: cannot read: %2").arg(path, f.errorString());
        return img;
    }
    if (f.size() > 4 * 1024 * 1024) {
        FirmwareImage img;
        img.path = path;
        img.error = QStringLiteral("%1: %2 bytes is too large for a Teensy 3.2 image").arg(path).arg(f.size());
        return img;
    }
    return parseTeensy32Image(f.readAll(), path);
}

} // namespace rwp::links
