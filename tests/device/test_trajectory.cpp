// SimulatedLink and SerialLink + rwp-fw-sil run the same core code: for the same ideal scenario
// (ideal plant, alpha0 = 0.069 rad, held until the first drive, mode LQR + continuous CBF, no
// reference) they give the same trajectory.
#include "device/links/simulated_link.hpp"
#include "serial_test_common.hpp"

#include <cmath>

using namespace rwp::links;
using namespace rwp::recording;
using namespace rwp::test;
namespace proto = rwp::protocol;

namespace {

/// Samples from the first one with a non-zero drive (the release of the pendulum) on.
std::vector<Sample> fromRelease(const std::vector<Sample>& all) {
    std::size_t i = 0;
    while (i < all.size() && all[i].u == 0.0f) {
        ++i;
    }
    return {all.begin() + static_cast<std::ptrdiff_t>(i), all.end()};
}

} // namespace

TEST(Trajectory, SimulatedLinkMatchesTheSilFirmware) {
    FirmwareProcess fw(binaryPath("rwp-fw-sil"));
    RWP_REQUIRE_BINARY(fw);
    ASSERT_TRUE(fw.start({QStringLiteral("--quiet"), QStringLiteral("--ideal"),
                          QStringLiteral("--seed"), QStringLiteral("3")}))
        << fw.error().toStdString();
    constexpr double kRunS = 3.0;

    // firmware side
    SerialLink serial(fw.path());
    LinkProbe sp(serial);
    serial.open();
    ASSERT_TRUE(waitUntil([&] { return serial.state() == LinkState::Connected; }, 3000));
    EXPECT_TRUE(sp.waitCommand(serial.setMode(proto::ControlMode::LqrContinuousCbf)).ok());
    spin(700);
    ASSERT_TRUE(sp.armWhenHealthy(serial).ok());
    spin(static_cast<int>(kRunS * 1000) + 300);
    serial.close();

    // in-process side
    SimulatedLinkOptions o;
    o.ideal = true;
    o.seed = 3;
    o.autoArm = false;
    o.reference = ReferenceProgram{};
    o.freeRun = true;
    SimulatedLink sim(o);
    LinkProbe mp(sim);
    sim.open();
    ASSERT_TRUE(waitUntil([&] { return sim.lastSampleTime() > 0.6; }, 3000));
    ASSERT_TRUE(mp.waitCommand(sim.arm()).ok());
    // Count the run from the arm's completion (on a loaded host the ack can take a while, and
    // the simulated clock keeps running meanwhile).
    const double armedAt = sim.lastSampleTime();
    ASSERT_TRUE(waitUntil([&] { return sim.lastSampleTime() > armedAt + kRunS + 0.5; }, 15000));
    sim.close();

    const std::vector<Sample> a = fromRelease(sp.samples);
    const std::vector<Sample> b = fromRelease(mp.samples);
    const std::size_t n = static_cast<std::size_t>(kRunS * 1000.0);
    ASSERT_GE(a.size(), n);
    ASSERT_GE(b.size(), n);
    float maxDiffAlpha = 0.0f;
    float maxDiffU = 0.0f;
    float maxAlpha = 0.0f;
    float minAlpha = 1.0f;
    for (std::size_t i = 0; i < n; ++i) {
        maxDiffAlpha = std::max(maxDiffAlpha, std::fabs(a[i].alpha - b[i].alpha));
        maxDiffU = std::max(maxDiffU, std::fabs(a[i].u - b[i].u));
        maxAlpha = std::max(maxAlpha, std::fabs(a[i].alpha));
        minAlpha = std::min(minAlpha, std::fabs(a[i].alpha));
    }
    std::printf("trajectory over %.1f s: max |alpha_fw - alpha_sim| = %.3g rad, max |u_fw - u_sim| "
                "= %.3g duty (max |alpha| %.4f rad)\n",
                kRunS, static_cast<double>(maxDiffAlpha), static_cast<double>(maxDiffU),
                static_cast<double>(maxAlpha));
    EXPECT_LT(maxDiffAlpha, 1e-4f);
    EXPECT_LT(maxDiffU, 1e-3f);
    EXPECT_GT(maxAlpha, 0.05f) << "a real trajectory, not a pendulum at rest";
    EXPECT_LT(minAlpha, 0.01f) << "the controller brought the pendulum from 0.069 rad to upright";
}
