// Parameter persistence through the device layer: SerialLink against rwp-fw-sil --storage FILE
// over a real PTY. Save, kill the firmware, restart it on the same file: the handshake's
// readback shows the saved values and the boot flag says where they came from.
#include "serial_test_common.hpp"

#include <QFile>
#include <QTemporaryDir>

#include <memory>

using namespace rwp::links;
using namespace rwp::recording;
using namespace rwp::test;
namespace proto = rwp::protocol;

namespace {

float defaultOf(proto::ParamId id) { return proto::findParam(id)->defaultValue; }

/// A SerialLink on a freshly started rwp-fw-sil with this store, connected, with its boot flag
/// and every parameter read back.
struct Board {
    explicit Board(const QString& store) : fw(binaryPath("rwp-fw-sil")) {
        ok = fw.start({QStringLiteral("--quiet"), QStringLiteral("--storage"), store});
        if (!ok) {
            return;
        }
        link = std::make_unique<SerialLink>(fw.path());
        probe = std::make_unique<LinkProbe>(*link);
        link->open();
        ok = waitUntil([&] { return link->state() == LinkState::Connected; }, 5000) &&
             waitUntil([&] { return link->identity().bootParams.has_value(); }, 3000) &&
             waitUntil([&] { return link->paramValues().complete(); }, 3000);
    }
    ~Board() {
        if (link) {
            link->close();
        }
        fw.kill9();
    }
    Board(const Board&) = delete;
    Board& operator=(const Board&) = delete;
    [[nodiscard]] std::string why() const {
        return (link ? link->stateReason() : fw.error()).toStdString();
    }
    [[nodiscard]] float value(proto::ParamId id) const {
        return link->paramValues().value(id).value_or(-1.0f);
    }
    FirmwareProcess fw;
    std::unique_ptr<SerialLink> link;
    std::unique_ptr<LinkProbe> probe;
    bool ok = false;
};

} // namespace

TEST(ParamStoreSil, SavedValuesSurviveARestartCorruptionBootsOnDefaultsArmedIsRefused) {
    {
        FirmwareProcess probeBinary(binaryPath("rwp-fw-sil"));
        RWP_REQUIRE_BINARY(probeBinary);
    }
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString store = dir.filePath(QStringLiteral("params.bin"));
    const float gamma = 12.5f;
    const float alphaMax = 0.07f;
    ASSERT_NE(gamma, defaultOf(proto::ParamId::Gamma));
    ASSERT_NE(alphaMax, defaultOf(proto::ParamId::AlphaMax));

    {
        Board b(store);
        ASSERT_TRUE(b.ok) << b.why();
        EXPECT_EQ(*b.link->identity().bootParams, proto::BootParams::NoRecord);
        EXPECT_TRUE(b.link->identity().bootParamsText().contains(QStringLiteral("no saved")));
        const ParamWriteResult w = b.probe->waitWrite(b.link->writeParams(
            {{pid(proto::ParamId::Gamma), gamma}, {pid(proto::ParamId::AlphaMax), alphaMax}}));
        ASSERT_TRUE(w.ok) << w.message.toStdString();
        const CommandOutcome saved = b.probe->waitCommand(b.link->saveParams());
        ASSERT_TRUE(saved.ok()) << saved.message.toStdString();
        EXPECT_EQ(saved.command, Command::SaveParams);
        // completed by the readback: the cache holds what the board has
        EXPECT_EQ(b.value(proto::ParamId::Gamma), gamma);
        EXPECT_EQ(b.value(proto::ParamId::AlphaMax), alphaMax);
    }

    {
        Board b(store); // killed and restarted on the same file
        ASSERT_TRUE(b.ok) << b.why();
        EXPECT_EQ(*b.link->identity().bootParams, proto::BootParams::Loaded);
        EXPECT_TRUE(b.link->identity().bootParamsText().contains(QStringLiteral("loaded")));
        EXPECT_EQ(b.value(proto::ParamId::Gamma), gamma);
        EXPECT_EQ(b.value(proto::ParamId::AlphaMax), alphaMax);
        EXPECT_EQ(b.link->identity().paramHash, b.link->paramValues().hash());

        // armed: saving and restoring are refused with a reason, nothing changes
        const CommandOutcome armed = b.probe->armWhenHealthy(*b.link);
        ASSERT_TRUE(armed.ok()) << armed.message.toStdString();
        b.link->writeParams({{pid(proto::ParamId::Gamma), 20.0f}});
        const CommandOutcome save = b.probe->waitCommand(b.link->saveParams());
        EXPECT_FALSE(save.ok());
        EXPECT_EQ(save.result, proto::CommandResult::NotAllowedInState);
        EXPECT_FALSE(save.message.isEmpty());
        EXPECT_NE(save.message, QStringLiteral("ok"));
        const CommandOutcome restore = b.probe->waitCommand(b.link->restoreDefaults());
        EXPECT_EQ(restore.result, proto::CommandResult::NotAllowedInState);
        EXPECT_TRUE(b.probe->waitCommand(b.link->disarm()).ok());
    }

    // one flipped byte inside the values: the CRC fails, the board boots on the defaults
    {
        QFile f(store);
        ASSERT_TRUE(f.open(QIODevice::ReadWrite));
        QByteArray bytes = f.readAll();
        ASSERT_GT(bytes.size(), 20);
        bytes[20] = static_cast<char>(bytes[20] ^ 0x10);
        ASSERT_TRUE(f.seek(0));
        ASSERT_EQ(f.write(bytes), bytes.size());
    }
    {
        Board b(store);
        ASSERT_TRUE(b.ok) << b.why();
        EXPECT_EQ(*b.link->identity().bootParams, proto::BootParams::BadCrc);
        EXPECT_TRUE(b.link->identity().bootParamsText().contains(QStringLiteral("CRC")));
        EXPECT_EQ(b.value(proto::ParamId::Gamma), defaultOf(proto::ParamId::Gamma));
        EXPECT_EQ(b.value(proto::ParamId::AlphaMax), defaultOf(proto::ParamId::AlphaMax));

        // a fresh save, then RESTORE_DEFAULTS: defaults in force at once and after a restart
        ASSERT_TRUE(b.probe->waitWrite(b.link->writeParams({{pid(proto::ParamId::Gamma), gamma}})).ok);
        ASSERT_TRUE(b.probe->waitCommand(b.link->saveParams()).ok());
        const CommandOutcome restored = b.probe->waitCommand(b.link->restoreDefaults());
        ASSERT_TRUE(restored.ok()) << restored.message.toStdString();
        EXPECT_EQ(restored.command, Command::RestoreDefaults);
        EXPECT_EQ(b.value(proto::ParamId::Gamma), defaultOf(proto::ParamId::Gamma));
    }
    {
        Board b(store);
        ASSERT_TRUE(b.ok) << b.why();
        EXPECT_EQ(*b.link->identity().bootParams, proto::BootParams::NoRecord);
        EXPECT_EQ(b.value(proto::ParamId::Gamma), defaultOf(proto::ParamId::Gamma));
    }
}

TEST(ParamStoreSil, WithoutAStoreTheBootFlagAndTheRefusalSayWhy) {
    FirmwareProcess fw(binaryPath("rwp-fw-sil"));
    RWP_REQUIRE_BINARY(fw);
    ASSERT_TRUE(fw.start({QStringLiteral("--quiet")})) << fw.error().toStdString();
    SerialLink link(fw.path());
    LinkProbe probe(link);
    link.open();
    ASSERT_TRUE(waitUntil([&] { return link.identity().bootParams.has_value(); }, 5000));
    EXPECT_EQ(*link.identity().bootParams, proto::BootParams::NoStorage);
    const CommandOutcome o = probe.waitCommand(link.saveParams());
    EXPECT_EQ(o.result, proto::CommandResult::Unsupported);
    EXPECT_FALSE(o.message.isEmpty());
    link.close();
}
