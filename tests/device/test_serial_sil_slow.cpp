// 30 s of 1 kHz telemetry from rwp-fw-sil over a real PTY: zero sequence gaps (label slow).
#include "serial_test_common.hpp"

using namespace rwp::links;
using namespace rwp::recording;
using namespace rwp::test;

TEST(SerialLinkSilSlow, ThirtySecondsAt1kHzWithZeroGaps) {
    FirmwareProcess fw(binaryPath("rwp-fw-sil"));
    RWP_REQUIRE_BINARY(fw);
    ASSERT_TRUE(fw.start({QStringLiteral("--quiet")})) << fw.error().toStdString();
    SerialLink link(fw.path());
    LinkProbe probe(link);
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.state() == LinkState::Connected; }, 3000));
    spin(30000);
    const LinkStats st = link.stats();
    link.close();
    std::size_t tickGaps = 0;
    for (std::size_t i = 1; i < probe.samples.size(); ++i) {
        tickGaps += probe.samples[i].tick - probe.samples[i - 1].tick - 1;
    }
    std::printf("30 s: %zu samples, %llu frames, seq gaps %llu, tick gaps %zu, bad %llu, fw tx "
                "dropped %llu, rtt %.3f ms (max %.3f)\n",
                probe.samples.size(), static_cast<unsigned long long>(st.framesReceived),
                static_cast<unsigned long long>(st.lostBySeqGap), tickGaps,
                static_cast<unsigned long long>(st.badFrames),
                static_cast<unsigned long long>(st.firmwareTxDropped), st.rttMs, st.rttMaxMs);
    EXPECT_GT(probe.samples.size(), 29000u);
    EXPECT_EQ(st.lostBySeqGap, 0u);
    EXPECT_EQ(tickGaps, 0u);
    EXPECT_EQ(st.badFrames, 0u);
    EXPECT_EQ(st.firmwareTxDropped, 0u);
    EXPECT_EQ(link.state(), LinkState::Disconnected);
}
