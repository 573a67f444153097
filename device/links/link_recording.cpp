#include "device/links/link_recording.hpp"

#include "core/control/types.hpp"
#include "core/protocol/version.hpp"

namespace rwp::links {

recording::RecordingMetadata recordingMetadata(const Link& link) {
    recording::RecordingMetadata m;
    const FirmwareIdentity id = link.identity();
    m.firmware = id.summary();
    m.firmwareVersion = id.valid ? id.versionString() : QString();
    m.protocolVersion = id.valid ? id.protocolVersion : protocol::kProtocolVersion;
    m.schemaHash = id.valid ? id.schemaHash : protocol::kSchemaHash;
    m.params = link.paramValues();
    m.paramHash = m.params.hash();
    const std::optional<float> mode = m.params.value(protocol::ParamId::Mode);
    const auto wireMode = static_cast<protocol::ControlMode>(static_cast<std::uint8_t>(mode.value_or(0.0f)));
    m.mode = QString::fromLatin1(control::toString(static_cast<control::Mode>(wireMode)));
    m.linkKind = QString::fromLatin1(toString(link.kind()));
    m.linkDescription = link.description();
    return m;
}

void followLink(recording::Recorder& recorder, Link& link) {
    recording::Recorder* rec = &recorder;
    QVector<QMetaObject::Connection> c;
    c.push_back(QObject::connect(&link, &Link::samplesReady, rec,
                                 [rec](const recording::SampleBatch& b) { rec->append(b); }));
    c.push_back(QObject::connect(&link, &Link::paramValueChanged, rec,
                                 [rec](std::uint16_t paramId, float v, double t) {
                                     if (t >= 0.0) {
                                         rec->noteParam(t, paramId, v);
                                     }
                                 }));
    c.push_back(QObject::connect(&link, &Link::stateChanged, rec, [rec](LinkState st, const QString& why) {
        rec->noteLinkState(st == LinkState::Connected, why);
    }));
    c.push_back(QObject::connect(&link, &Link::boardReplaced, rec,
                                 [rec](const QString& why) { rec->noteSourceReplaced(why); }));
    recorder.follow(c);
}

} // namespace rwp::links
