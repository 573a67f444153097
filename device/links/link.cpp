#include "device/links/link.hpp"

#include "core/protocol/version.hpp"
#include "device/links/texts.hpp"

#include <QMetaObject>
#include <QMutexLocker>
#include <QSerialPortInfo>
#include <QThread>

#include <algorithm>
#include <cstring>
#include <cmath>

namespace rwp::links {

const char* toString(LinkState s) {
    switch (s) {
    case LinkState::Disconnected:
        return "disconnected";
    case LinkState::Connecting:
        return "connecting";
    case LinkState::Handshaking:
        return "handshaking";
    case LinkState::Connected:
        return "connected";
    case LinkState::VersionMismatch:
        return "version mismatch";
    case LinkState::Lost:
        return "lost";
    }
    return "?";
}

const char* toString(LinkKind k) {
    switch (k) {
    case LinkKind::Serial:
        return "serial";
    case LinkKind::Simulated:
        return "simulated";
    case LinkKind::Replay:
        return "replay";
    }
    return "?";
}

const char* toString(Command c) {
    switch (c) {
    case Command::SetMode:
        return "set mode";
    case Command::SetReference:
        return "set reference";
    case Command::Arm:
        return "arm";
    case Command::Disarm:
        return "disarm";
    case Command::ClearFault:
        return "clear fault";
    case Command::SaveParams:
        return "save parameters";
    case Command::RestoreDefaults:
        return "restore defaults";
    case Command::PlantReset:
        return "stand the pendulum up";
    }
    return "?";
}

QString FirmwareIdentity::versionString() const {
    return QStringLiteral("%1.%2.%3").arg(major).arg(minor).arg(patch);
}

QString FirmwareIdentity::targetName() const {
    switch (target) {
    case protocol::FirmwareTarget::Teensy31:
        return QStringLiteral("teensy31");
    case protocol::FirmwareTarget::QemuMps2:
        return QStringLiteral("qemu-mps2-an386");
    case protocol::FirmwareTarget::HostSil:
        return QStringLiteral("host-sil");
    case protocol::FirmwareTarget::Simulated:
        return QStringLiteral("simulated");
    case protocol::FirmwareTarget::Unknown:
        break;
    }
    return QStringLiteral("unknown");
}

QString FirmwareIdentity::bootParamsText() const {
    return bootParams ? links::bootParamsText(*bootParams) : QStringLiteral("not known");
}

QString FirmwareIdentity::summary() const {
    if (!valid) {
        return QStringLiteral("no firmware");
    }
    return QStringLiteral("%1 %2 (%3), protocol v%4")
        .arg(name, versionString(), targetName())
        .arg(protocolVersion);
}

protocol::ReferenceProgramMsg ReferenceProgram::toMessage() const {
    protocol::ReferenceProgramMsg m;
    const auto n = std::min<qsizetype>(pulses.size(), protocol::kMaxPulses);
    m.pulseCount = static_cast<std::uint8_t>(n);
    for (qsizetype i = 0; i < n; ++i) {
        m.pulses[static_cast<std::size_t>(i)] = pulses[i];
    }
    if (!periodicEnabled) {
        return m; // a train or zero: the periodic fields stay 0 (the firmware refuses others)
    }
    m.flags = protocol::reference_flag::kPeriodic;
    if (periodicAlternate) {
        m.flags = static_cast<std::uint8_t>(m.flags | protocol::reference_flag::kAlternate);
    }
    m.periodicCount = periodicCount;
    m.periodicStart = periodicStart;
    m.periodicPeriod = periodicPeriod;
    m.periodicWidth = periodicWidth;
    m.periodicAmplitude = periodicAmplitude;
    return m;
}

ReferenceProgram ReferenceProgram::fromMessage(const protocol::ReferenceProgramMsg& m) {
    ReferenceProgram p;
    const std::size_t n = std::min<std::size_t>(m.pulseCount, protocol::kMaxPulses);
    for (std::size_t i = 0; i < n; ++i) {
        p.pulses.push_back(m.pulses[i]);
    }
    p.periodicEnabled = (m.flags & protocol::reference_flag::kPeriodic) != 0;
    if (p.periodicEnabled) {
        p.periodicAlternate = (m.flags & protocol::reference_flag::kAlternate) != 0;
        p.periodicCount = m.periodicCount;
        p.periodicStart = m.periodicStart;
        p.periodicPeriod = m.periodicPeriod;
        p.periodicWidth = m.periodicWidth;
        p.periodicAmplitude = m.periodicAmplitude;
    }
    return p;
}

ReferenceProgram ReferenceProgram::paperPeriodic(float amplitude, float period, float width,
                                                 float start) {
    ReferenceProgram p;
    p.periodicEnabled = true;
    p.periodicAlternate = true;
    p.periodicCount = 0;
    p.periodicStart = start;
    p.periodicPeriod = period;
    p.periodicWidth = width;
    p.periodicAmplitude = amplitude;
    return p;
}

ReferenceProgram ReferenceProgram::paperPulses() {
    ReferenceProgram p;
    const float amps[4] = {0.14f, -0.14f, 0.14f, -0.14f};
    for (int i = 0; i < 4; ++i) {
        protocol::Pulse pulse;
        pulse.start = 2.0f * static_cast<float>(i + 1);
        pulse.width = 0.2f;
        pulse.amplitude = amps[i];
        p.pulses.push_back(pulse);
    }
    return p;
}

Link::Link(QObject* parent) : QObject(parent) {
    registerMetaTypes();
    for (std::size_t i = 0; i < protocol::kParamCount; ++i) {
        m_params.values[i] = protocol::kParamTable[i].defaultValue;
    }
}

Link::~Link() = default;

LinkState Link::state() const {
    const QMutexLocker lock(&m_mutex);
    return m_state;
}

QString Link::stateReason() const {
    const QMutexLocker lock(&m_mutex);
    return m_reason;
}

FirmwareIdentity Link::identity() const {
    const QMutexLocker lock(&m_mutex);
    return m_identity;
}

LinkStats Link::stats() const {
    const QMutexLocker lock(&m_mutex);
    return m_stats;
}

recording::ParamTable Link::paramValues() const {
    const QMutexLocker lock(&m_mutex);
    return m_params;
}

double Link::lastSampleTime() const {
    const QMutexLocker lock(&m_mutex);
    return m_lastSampleTime;
}

void Link::setState(LinkState s, const QString& reason) {
    {
        const QMutexLocker lock(&m_mutex);
        if (m_state == s && m_reason == reason) {
            return;
        }
        m_state = s;
        m_reason = reason;
    }
    if (QThread::currentThread() == thread()) {
        emit stateChanged(s, reason);
    }
}

void Link::setIdentity(const FirmwareIdentity& id) {
    {
        const QMutexLocker lock(&m_mutex);
        m_identity = id;
    }
    if (QThread::currentThread() == thread()) {
        emit identityChanged(id);
    }
}

void Link::setStats(const LinkStats& s) {
    const QMutexLocker lock(&m_mutex);
    m_stats = s;
}

void Link::setParamValue(std::uint16_t id, float value, std::uint16_t epoch, double t_s) {
    const int i = protocol::paramIndex(id);
    if (i < 0) {
        return;
    }
    const auto idx = static_cast<std::size_t>(i);
    bool changed = false;
    {
        const QMutexLocker lock(&m_mutex);
        // bit-exact comparison: a readback of the same value is not a change
        changed = !m_params.known[idx] || std::memcmp(&m_params.values[idx], &value,
                                                      sizeof(float)) != 0;
        m_params.values[idx] = value;
        m_params.known[idx] = true;
        m_params.epoch = epoch;
    }
    if (changed && QThread::currentThread() == thread()) {
        emit paramValueChanged(id, value, t_s);
    }
}

void Link::setLastSampleTime(double t_s) {
    const QMutexLocker lock(&m_mutex);
    m_lastSampleTime = t_s;
}

std::uint32_t Link::nextRequestId() {
    const QMutexLocker lock(&m_mutex);
    const std::uint32_t id = m_nextRequest++;
    if (m_nextRequest == 0) {
        m_nextRequest = 1;
    }
    return id;
}

void Link::refuseCommandLater(std::uint32_t id, Command c, protocol::CommandResult result,
                              const QString& why) {
    CommandOutcome o;
    o.requestId = id;
    o.command = c;
    o.result = result;
    o.message = why;
    QMetaObject::invokeMethod(this, [this, id, o] { emit commandFinished(id, o); },
                              Qt::QueuedConnection);
}

std::uint32_t Link::saveParams() {
    const std::uint32_t id = nextRequestId();
    refuseCommandLater(id, Command::SaveParams, protocol::CommandResult::Unsupported,
                       QStringLiteral("refused: this source has no board to store parameters on"));
    return id;
}

std::uint32_t Link::plantReset() {
    const std::uint32_t id = nextRequestId();
    refuseCommandLater(id, Command::PlantReset, protocol::CommandResult::Unsupported,
                       QStringLiteral("refused: this source has no pendulum to stand up"));
    return id;
}

std::uint32_t Link::restoreDefaults() {
    const std::uint32_t id = nextRequestId();
    refuseCommandLater(id, Command::RestoreDefaults, protocol::CommandResult::Unsupported,
                       QStringLiteral("refused: this source has no board to restore"));
    return id;
}

void Link::refuseWriteLater(std::uint32_t id, const QString& why) {
    ParamWriteResult r;
    r.requestId = id;
    r.message = why;
    QMetaObject::invokeMethod(this, [this, id, r] { emit paramWriteFinished(id, r); },
                              Qt::QueuedConnection);
}

QVector<PortInfo> discoverPorts() {
    QVector<PortInfo> out;
    const QList<QSerialPortInfo> ports = QSerialPortInfo::availablePorts();
    for (const QSerialPortInfo& p : ports) {
        PortInfo i;
        i.path = p.systemLocation();
        if (p.hasVendorIdentifier()) {
            i.vendorId = p.vendorIdentifier();
        }
        if (p.hasProductIdentifier()) {
            i.productId = p.productIdentifier();
        }
        i.serialNumber = p.serialNumber();
        i.isTeensy = p.hasVendorIdentifier() && p.vendorIdentifier() == kTeensyVendorId;
        QString desc = i.isTeensy ? QStringLiteral("Teensy") : p.description();
        if (desc.isEmpty()) {
            desc = p.manufacturer();
        }
        if (!i.serialNumber.isEmpty()) {
            desc += QStringLiteral(" (USB serial %1)").arg(i.serialNumber);
        }
        i.description = desc.trimmed();
        out.push_back(i);
    }
    auto rank = [](const PortInfo& p) { return p.isTeensy ? 0 : (p.vendorId != 0 ? 1 : 2); };
    std::stable_sort(out.begin(), out.end(), [&](const PortInfo& a, const PortInfo& b) {
        if (rank(a) != rank(b)) {
            return rank(a) < rank(b);
        }
        return a.path < b.path;
    });
    return out;
}

void registerMetaTypes() {
    static const bool once = [] {
        recording::registerMetaTypes();
        qRegisterMetaType<rwp::links::LinkState>("rwp::links::LinkState");
        qRegisterMetaType<rwp::links::FirmwareIdentity>("rwp::links::FirmwareIdentity");
        qRegisterMetaType<rwp::links::LinkStats>("rwp::links::LinkStats");
        qRegisterMetaType<rwp::links::ParamWriteResult>("rwp::links::ParamWriteResult");
        qRegisterMetaType<rwp::links::CommandOutcome>("rwp::links::CommandOutcome");
        qRegisterMetaType<rwp::links::ReferenceProgram>("rwp::links::ReferenceProgram");
        qRegisterMetaType<rwp::links::ParamGroupWrite>("rwp::links::ParamGroupWrite");
        qRegisterMetaType<std::uint16_t>("std::uint16_t");
        qRegisterMetaType<std::uint32_t>("std::uint32_t");
        return true;
    }();
    (void)once;
}

} // namespace rwp::links
