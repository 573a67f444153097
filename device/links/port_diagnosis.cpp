#include "device/links/port_diagnosis.hpp"

#include "core/platform/platform.hpp"

#include <QFileInfo>
#include <QSerialPortInfo>
#include <QStringList>

namespace rwp::links {

namespace {

QString portsFound() {
    QStringList names;
    for (const QSerialPortInfo& p : QSerialPortInfo::availablePorts()) {
        names << p.systemLocation();
    }
    return names.isEmpty() ? QStringLiteral("no serial ports are present") : QStringLiteral("ports present: %1").arg(names.join(QStringLiteral(", ")));
}

QString permissionAdvice(const QString& device) {
    const platform::FileAccess access = platform::fileAccess(device.toStdString());
    const QString group = QString::fromStdString(access.group);
    const QString owner = QString::fromStdString(access.owner);
    const bool rule = QFileInfo::exists(QString::fromLatin1(kUdevRulePath));
    if (access.known && !access.groupReadWrite) {
        // no group to join: only the owner may open it (a PTY of another user's program)
        return QStringLiteral("permission denied: only its owner (%1) may open %2: run the board's program (or this "
                              "one) as the same user")
            .arg(owner.isEmpty() ? QStringLiteral("?") : owner, device);
    }
    const bool member = !group.isEmpty() && platform::inGroup(group.toStdString());
    QString s = QStringLiteral("permission denied: %1 belongs to the group '%2'").arg(device, group.isEmpty() ? QStringLiteral("?") : group);
    const QString join = group.isEmpty() ? QStringLiteral("dialout") : group;
    if (member) {
        s += QStringLiteral(" and you are in it, but this session started before you were added: log out and in again");
    } else if (rule) {
        s += QStringLiteral(", you are not in it, and the rwp-bench udev rule (%1) did not give you the port: unplug and "
                            "replug the board (or run: sudo udevadm trigger), or join the group: sudo usermod -aG %2 $USER, "
                            "then log out and in")
                 .arg(QString::fromLatin1(kUdevRulePath), join);
    } else {
        s += QStringLiteral(" and you are not in it: install the rwp-bench package (its udev rule gives the logged-in user "
                            "the Teensy's port), or join the group: sudo usermod -aG %1 $USER, then log out and in")
                 .arg(join);
    }
    return s;
}

QString busyAdvice(const QString& device) {
    const auto holders = platform::processesHolding(device.toStdString());
    if (holders.empty()) {
        return QStringLiteral("%1 is in use by another program (the system does not say which: close serial monitors, "
                              "the Arduino IDE or another RWP Bench window)").arg(device);
    }
    QStringList who;
    for (const platform::FileHolder& h : holders) {
        who << QStringLiteral("%1 (PID %2)").arg(QString::fromStdString(h.name)).arg(h.pid);
    }
    return QStringLiteral("%1 is in use by %2: close it, then connect again").arg(device, who.join(QStringLiteral(", ")));
}

} // namespace

QString teensyBootloaderNote() {
    if (platform::usbDevicesPresent(kTeensyVendorId, kTeensyBootloaderProductId) == 0) {
        return {};
    }
    return QStringLiteral("a Teensy is connected in its bootloader (HalfKay), which has no serial port: it is waiting "
                          "for a program. Flash the firmware (Board > Update firmware..., or rwpctl flash)");
}

QString describeOpenFailure(const QString& path, const QString& device, QSerialPort::SerialPortError error,
                            const QString& qtText) {
    const QString dev = device.isEmpty() ? path : device;
    QString words;
    if (!QFileInfo::exists(dev)) {
        const QString boot = teensyBootloaderNote();
        words = !boot.isEmpty() ? QStringLiteral("%1 is not there: %2").arg(path, boot)
                                : QStringLiteral("%1 is not there (unplugged, or the board's program ended); %2")
                                      .arg(path, portsFound());
    } else if (error == QSerialPort::PermissionError && !platform::canReadWrite(dev.toStdString())) {
        words = permissionAdvice(dev);
    } else if (error == QSerialPort::PermissionError || error == QSerialPort::OpenError) {
        // readable and writable for us, yet refused: another program has it (or holds its lock)
        words = busyAdvice(dev);
    } else if (error == QSerialPort::DeviceNotFoundError) {
        words = QStringLiteral("%1 is not a serial port the system knows; %2").arg(path, portsFound());
    } else {
        words = QStringLiteral("%1 does not open").arg(path);
    }
    return QStringLiteral("%1 [%2]").arg(words, qtText);
}

} // namespace rwp::links
