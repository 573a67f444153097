// SerialLink over the PTY of QEMU's mps2-an386 running the firmware image (label qemu).
#include "core/protocol/version.hpp"
#include "serial_test_common.hpp"

using namespace rwp::links;
using namespace rwp::recording;
using namespace rwp::test;
namespace proto = rwp::protocol;

TEST(SerialLinkQemu, HandshakeTelemetryAndParameterReadback) {
    FirmwareProcess fw(binaryPath("rwp-fw-qemu"));
    RWP_REQUIRE_BINARY(fw);
    ASSERT_TRUE(fw.start({}, 30000)) << fw.error().toStdString();
    SerialLink link(fw.path());
    LinkProbe probe(link);
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 15000))
        << link.stateReason().toStdString();
    EXPECT_EQ(link.identity().target, proto::FirmwareTarget::QemuMps2);
    EXPECT_EQ(link.identity().protocolVersion, proto::kProtocolVersion);
    spin(2000);
    EXPECT_GT(probe.samples.size(), 500u);
    for (std::size_t i = 1; i < probe.samples.size(); ++i) {
        ASSERT_GT(probe.samples[i].t_s, probe.samples[i - 1].t_s);
    }
    const ParamWriteResult r = probe.waitWrite(
        link.writeParams({{static_cast<std::uint16_t>(proto::ParamId::Gamma), 7.5f}}), 10000);
    EXPECT_TRUE(r.ok) << r.message.toStdString();
    EXPECT_EQ(r.results.value(0).inForce, 7.5f);
    const ParamWriteResult bad = probe.waitWrite(
        link.writeParams({{static_cast<std::uint16_t>(proto::ParamId::Gamma), -1.0f}}), 10000);
    EXPECT_EQ(bad.results.value(0).status, proto::ParamStatus::OutOfRange);
    EXPECT_EQ(bad.results.value(0).inForce, 7.5f);
    link.close();
}
