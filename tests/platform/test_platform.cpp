/// core/platform: where the program is, how the data folder is found (RWP_DATA_DIR first, then
/// <exe>/../share/rwp-bench, never the working directory), and the durable write path the
/// recorder and reports use (write, sync, replace into place).

#include "core/platform/platform.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using namespace rwp::platform;

namespace {

void setEnv(const char* name, const std::string& value) {
#ifdef _WIN32
    ::_putenv_s(name, value.c_str());
#else
    ::setenv(name, value.c_str(), 1);
#endif
}

void unsetEnv(const char* name) {
#ifdef _WIN32
    ::_putenv_s(name, "");
#else
    ::unsetenv(name);
#endif
}

fs::path scratch() {
    std::random_device rd;
    const fs::path p = fs::temp_directory_path() / ("rwp-platform-" + std::to_string(rd()));
    fs::create_directories(p);
    return p;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

} // namespace

TEST(Platform, ExecutablePathIsThisTestProgram) {
    const std::string exe = executablePath();
    ASSERT_FALSE(exe.empty());
    EXPECT_NE(fs::path(exe).filename().string().find("test_platform"), std::string::npos) << exe;
    EXPECT_TRUE(fs::is_regular_file(exe));
    EXPECT_EQ(fs::path(executableDir()), fs::path(exe).parent_path());
}

TEST(Platform, DataFolderIsTheEnvironmentsThenNextToTheProgramNeverTheWorkingDirectory) {
    const fs::path a = scratch();
    const fs::path b = scratch();
    fs::create_directories(b / "scenarios");
    { std::ofstream(b / "scenarios" / "x.json") << "{}"; }
    setEnv("RWP_DATA_DIR", a.string() + (
#ifdef _WIN32
        ";"
#else
        ":"
#endif
        ) + b.string());
    const auto c = dataDirCandidates();
    ASSERT_GE(c.size(), 3U);
    EXPECT_EQ(fs::path(c[0]), a);
    EXPECT_EQ(fs::path(c[1]), b);
    EXPECT_EQ(fs::path(c[2]).filename().string(), kDataFolderName);
    EXPECT_EQ(fs::path(c[2]).parent_path().filename().string(), "share");
    EXPECT_EQ(fs::path(dataDir()), a); // the first that exists
    // a file is found in the first folder that has it, whatever the working directory holds
    const fs::path cwd = fs::current_path();
    const fs::path decoy = scratch();
    fs::create_directories(decoy / "scenarios");
    { std::ofstream(decoy / "scenarios" / "y.json") << "{}"; }
    fs::current_path(decoy);
    EXPECT_EQ(fs::path(findData("scenarios/x.json")), b / "scenarios" / "x.json");
    EXPECT_TRUE(findData("scenarios/y.json").empty());
    EXPECT_NE(searchedFor("scenarios/y.json").find("y.json"), std::string::npos);
    fs::current_path(cwd);
    unsetEnv("RWP_DATA_DIR");
    for (const auto& d : dataDirCandidates()) {
        EXPECT_NE(fs::path(d), a);
    }
    fs::remove_all(a);
    fs::remove_all(b);
    fs::remove_all(decoy);
}

TEST(Platform, WriteSyncReplaceLeavesExactlyTheBytes) {
    const fs::path dir = scratch();
    const std::string part = (dir / "run.csv.part").string();
    const std::string final = (dir / "run.csv").string();
    { std::ofstream(final) << "an older file\n"; }
    std::string data;
    for (int i = 0; i < 20000; ++i) {
        data += std::to_string(i) + ",0.5\r\n"; // CRLF kept as written: binary, no translation
    }
    data.push_back('\0');
    const int fd = openForWrite(part);
    ASSERT_GE(fd, 0);
    ASSERT_TRUE(writeAll(fd, data.data(), data.size()));
    EXPECT_EQ(syncFile(fd), 0);
    EXPECT_EQ(closeFile(fd), 0);
    EXPECT_EQ(replaceFile(part, final), 0);
    syncFolderOf(final);
    EXPECT_FALSE(fs::exists(part));
    EXPECT_EQ(slurp(final), data);
    removeFile(final);
    EXPECT_FALSE(fs::exists(final));
    EXPECT_LT(openForWrite((dir / "no-such-folder" / "x").string()), 0);
    fs::remove_all(dir);
}

#ifndef _WIN32
TEST(Platform, UsbDevicesAreCountedByTheirIdsAsSysfsListsThem) {
    const fs::path root = scratch();
    auto device = [&](const char* name, const char* vid, const char* pid) {
        fs::create_directories(root / name);
        std::ofstream(root / name / "idVendor") << vid << "\n";
        std::ofstream(root / name / "idProduct") << pid << "\n";
    };
    device("1-1", "16c0", "0478"); // a Teensy in HalfKay
    device("1-2", "16c0", "0483"); // a Teensy running its serial firmware
    device("1-3", "046d", "c52b"); // a receiver of another vendor
    fs::create_directories(root / "usb1");  // a hub without ids
    EXPECT_EQ(usbDevicesPresent(0x16C0, 0x0478, root.string()), 1);
    EXPECT_EQ(usbDevicesPresent(0x16C0, 0x0483, root.string()), 1);
    EXPECT_EQ(usbDevicesPresent(0x16C0, 0x0486, root.string()), 0);
    device("2-1", "16C0", "0478"); // upper-case hex reads the same
    EXPECT_EQ(usbDevicesPresent(0x16C0, 0x0478, root.string()), 2);
    EXPECT_EQ(usbDevicesPresent(0x16C0, 0x0478, (root / "missing").string()), 0);
    fs::remove_all(root);
}
#endif
