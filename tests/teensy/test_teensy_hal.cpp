// The Teensy 3.2 HAL (firmware/teensy/src/hal_teensy.cpp) compiled for the host against a
// recording fake of the Teensyduino calls it makes (fake_arduino/): VNH5019 drive, encoder
// signs, USB serial in and out, the MK20 watchdog sequences and the EEPROM parameter store.

#include <Arduino.h> // the fake (tests/teensy/fake_arduino)

#include "firmware/teensy/src/hal_teensy.hpp"
#include "firmware/teensy/src/pins.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <vector>

namespace {

using rwp::fw::teensy31::TeensyHal;
namespace pins = rwp::fw::teensy31::pins;

constexpr int kPwmFull = (1 << pins::kPwmResolutionBits) - 1;

class TeensyHalTest : public ::testing::Test {
protected:
    void SetUp() override {
        fake::reset();
        // The transmit ring is per board (a static of the HAL): empty it through a wide port.
        fake::board().serial.room = 1 << 20;
        fake::board().serial.acceptPerWrite = 1 << 20;
        hal.drainTx();
        fake::reset();
    }

    int pwm() { return fake::board().pwm[pins::kMotorPwm]; }
    int inA() { return fake::board().pinLevels[pins::kMotorInA]; }
    int inB() { return fake::board().pinLevels[pins::kMotorInB]; }

    TeensyHal hal;
};

// ---- motor: duty -> PWM magnitude + direction pins ------------------------------------------

TEST_F(TeensyHalTest, BeginConfiguresTheDriverPinsAndLeavesTheMotorOff) {
    hal.begin();
    auto& b = fake::board();
    EXPECT_EQ(b.pinModes[pins::kMotorInA], OUTPUT);
    EXPECT_EQ(b.pinModes[pins::kMotorInB], OUTPUT);
    EXPECT_EQ(b.pinModes[pins::kMotorPwm], OUTPUT);
    EXPECT_EQ(b.pinModes[pins::kMotorEnDiag], INPUT_PULLUP);
    EXPECT_EQ(b.pwmResolutionBits, pins::kPwmResolutionBits);
    EXPECT_FLOAT_EQ(b.pwmFrequency[pins::kMotorPwm], static_cast<float>(pins::kPwmFrequencyHz));
    EXPECT_EQ(pwm(), 0);
    EXPECT_EQ(inA(), LOW);
    EXPECT_EQ(inB(), LOW);
}

TEST_F(TeensyHalTest, PositiveAndNegativeDutyDriveOppositeDirectionsWithTheSameMagnitude) {
    for (const float duty : {0.1f, 0.25f, 0.5f, 0.9f, 1.0f}) {
        hal.writeMotor(duty);
        const int fwdA = inA();
        const int fwdB = inB();
        const int fwdPwm = pwm();
        hal.writeMotor(-duty);
        EXPECT_NE(fwdA, fwdB) << duty;  // driving: exactly one side high
        EXPECT_EQ(inA(), fwdB) << duty; // reversed
        EXPECT_EQ(inB(), fwdA) << duty;
        EXPECT_EQ(pwm(), fwdPwm) << duty; // same magnitude
        EXPECT_NEAR(fwdPwm, duty * static_cast<float>(kPwmFull), 1.0f) << duty;
    }
}

TEST_F(TeensyHalTest, DirectionFollowsTheMotorSignOfThePinMap) {
    hal.writeMotor(0.5f);
    // u > 0 with kMotorSign = +1 -> INA high (docs/firmware.md); a flipped sign swaps them.
    EXPECT_EQ(inA(), pins::kMotorSign > 0 ? HIGH : LOW);
    EXPECT_EQ(inB(), pins::kMotorSign > 0 ? LOW : HIGH);
    EXPECT_EQ(fake::board().pinLevels[pins::kLed], HIGH);
}

TEST_F(TeensyHalTest, PwmGrowsMonotonicallyWithTheDutyMagnitudeUpToFullScale) {
    int last = -1;
    for (int i = 0; i <= 1000; ++i) {
        const float duty = static_cast<float>(i) / 1000.0f;
        hal.writeMotor(duty);
        EXPECT_GE(pwm(), last) << duty;
        EXPECT_LE(pwm(), kPwmFull) << duty;
        last = pwm();
    }
    EXPECT_EQ(last, kPwmFull);
}

TEST_F(TeensyHalTest, DutyBeyondPlusMinusOneIsClampedToFullScale) {
    hal.writeMotor(1.0f);
    const int fullA = inA();
    for (const float duty : {1.0001f, 2.0f, 1e9f, std::numeric_limits<float>::infinity()}) {
        hal.writeMotor(duty);
        EXPECT_EQ(pwm(), kPwmFull) << duty;
        EXPECT_EQ(inA(), fullA) << duty;
        hal.writeMotor(-duty);
        EXPECT_EQ(pwm(), kPwmFull) << -duty;
        EXPECT_NE(inA(), fullA) << -duty;
    }
}

TEST_F(TeensyHalTest, ZeroAndNaNDutyMeanNoDriveWithBothDirectionPinsLow) {
    for (const float duty : {0.0f, -0.0f, std::numeric_limits<float>::quiet_NaN(),
                             -std::numeric_limits<float>::quiet_NaN()}) {
        hal.writeMotor(0.7f); // driving before
        ASSERT_GT(pwm(), 0);
        hal.writeMotor(duty);
        EXPECT_EQ(pwm(), 0) << duty;
        EXPECT_EQ(inA(), LOW) << duty; // VNH5019: INA = INB = 0 -> brake to GND
        EXPECT_EQ(inB(), LOW) << duty;
        EXPECT_EQ(fake::board().pinLevels[pins::kLed], LOW) << duty;
    }
}

// ---- encoders ---------------------------------------------------------------------------------

TEST_F(TeensyHalTest, EncodersAreOnThePinsOfThePinMap) {
    const auto& constructed = fake::board().encoderPins;
    ASSERT_EQ(constructed.size(), 2U);
    EXPECT_EQ(constructed[0], std::make_pair(int{pins::kPendulumEncA}, int{pins::kPendulumEncB}));
    EXPECT_EQ(constructed[1], std::make_pair(int{pins::kWheelEncA}, int{pins::kWheelEncB}));
}

TEST_F(TeensyHalTest, EncoderCountsCarryTheSignsOfThePinMap) {
    for (const std::int32_t counts :
         {0, 1, -1, 1234, -98765, std::numeric_limits<std::int32_t>::max()}) {
        fake::board().encoderCounts[pins::kPendulumEncA] = counts;
        fake::board().encoderCounts[pins::kWheelEncA] = -counts / 3;
        const auto s = hal.readEncoders();
        EXPECT_TRUE(s.valid);
        EXPECT_EQ(s.pendulum, pins::kPendulumSign * counts);
        EXPECT_EQ(s.wheel, pins::kWheelSign * (-counts / 3));
    }
}

TEST_F(TeensyHalTest, BeginZeroesBothEncoders) {
    fake::board().encoderCounts[pins::kPendulumEncA] = 500;
    fake::board().encoderCounts[pins::kWheelEncA] = -20;
    hal.begin();
    const auto s = hal.readEncoders();
    EXPECT_EQ(s.pendulum, 0);
    EXPECT_EQ(s.wheel, 0);
}

// ---- USB serial ------------------------------------------------------------------------------

std::vector<std::uint8_t> pattern(std::size_t n, std::uint8_t seed) {
    std::vector<std::uint8_t> v(n);
    for (std::size_t i = 0; i < n; ++i) {
        v[i] = static_cast<std::uint8_t>(seed + i * 7U + (i >> 8));
    }
    return v;
}

TEST_F(TeensyHalTest, SerialReadReturnsPendingBytesInOrderUpToMax) {
    const auto sent = pattern(100, 3);
    fake::board().serial.rx.assign(sent.begin(), sent.end());
    std::vector<std::uint8_t> got;
    std::uint8_t buf[17];
    for (;;) {
        const std::size_t n = hal.serialRead(buf, sizeof buf);
        ASSERT_LE(n, sizeof buf);
        if (n == 0) {
            break;
        }
        got.insert(got.end(), buf, buf + n);
    }
    EXPECT_EQ(got, sent);
    EXPECT_EQ(hal.serialRead(buf, sizeof buf), 0U);
}

TEST_F(TeensyHalTest, SerialReadStopsWhenReadFailsDespiteAvailable) {
    fake::board().serial.rx = {1, 2, 3};
    fake::board().serial.overstateAvailable = 5;
    std::uint8_t buf[16];
    EXPECT_EQ(hal.serialRead(buf, sizeof buf), 3U);
    EXPECT_EQ(buf[0], 1);
    EXPECT_EQ(buf[2], 3);
}

TEST_F(TeensyHalTest, DrainTxLosesAndDuplicatesNothingWhenUsbTakesPartOfAWrite) {
    // More than the 4 KB ring in total, so the ring wraps, queued in frame-sized pieces while a
    // USB buffer with little room and short writes takes them.
    const auto all = pattern(3 * TeensyHal::kTxRingSize + 123, 11);
    std::size_t queued = 0;
    auto& usb = fake::board().serial;
    int round = 0;
    while (usb.tx.size() < all.size()) {
        const std::size_t frame =
            std::min<std::size_t>(37 + static_cast<std::size_t>(round % 50), all.size() - queued);
        if (frame > 0 && hal.serialTxSpace() >= frame) {
            ASSERT_TRUE(hal.serialWrite(all.data() + queued, frame));
            queued += frame;
        }
        usb.room = round % 5 == 0 ? 0 : 1 + round % 64; // sometimes full, often small
        usb.acceptPerWrite = 1 + static_cast<std::size_t>(round % 23); // shorter than offered
        hal.drainTx();
        ASSERT_LT(++round, 100000) << "drain makes no progress";
    }
    EXPECT_EQ(queued, all.size());
    EXPECT_EQ(usb.tx, all);
}

TEST_F(TeensyHalTest, DrainTxDoesNotWriteWhenTheUsbBufferIsFull) {
    const auto frame = pattern(50, 1);
    ASSERT_TRUE(hal.serialWrite(frame.data(), frame.size()));
    fake::board().serial.room = 0;
    hal.drainTx();
    EXPECT_EQ(fake::board().serial.writeCalls, 0U);
    EXPECT_TRUE(fake::board().serial.tx.empty());
    fake::board().serial.room = 1000;
    hal.drainTx();
    EXPECT_EQ(fake::board().serial.tx, frame);
}

TEST_F(TeensyHalTest, SerialWriteQueuesAllOrNothing) {
    const auto big = pattern(TeensyHal::kTxRingSize, 5);
    fake::board().serial.room = 0;
    EXPECT_FALSE(hal.serialWrite(big.data(), big.size())); // capacity is N - 1
    EXPECT_EQ(hal.serialTxSpace(), TeensyHal::kTxRingSize - 1);
    EXPECT_TRUE(hal.serialWrite(big.data(), big.size() - 1));
    EXPECT_EQ(hal.serialTxSpace(), 0U);
    EXPECT_FALSE(hal.serialWrite(big.data(), 1));
}

TEST_F(TeensyHalTest, MicrosIsTheCoreClock) {
    fake::board().microsNow = 0xFFFFFFF0U;
    EXPECT_EQ(hal.micros(), 0xFFFFFFF0U);
}

// ---- watchdog (MK20DX256 reference manual, WDOG chapter) -------------------------------------

/// Register writes, critical-section edges and waits, in order.
std::vector<fake::Event> watchdogTrace() {
    std::vector<fake::Event> out;
    for (const auto& e : fake::board().events) {
        if (e.what == "reg" || e.what == "critical" || e.what == "wait") {
            out.push_back(e);
        }
    }
    return out;
}

bool is(const fake::Event& e, const char* what, const char* target, long value) {
    return e.what == what && e.target == target && e.value == value;
}

TEST_F(TeensyHalTest, KickBeforeEnableTouchesNoRegister) {
    hal.kickWatchdog();
    EXPECT_TRUE(watchdogTrace().empty());
}

TEST_F(TeensyHalTest, EnableUnlocksThenConfiguresInsideOneCriticalSection) {
    hal.enableWatchdog();
    const auto t = watchdogTrace();
    ASSERT_GE(t.size(), 5U);
    EXPECT_TRUE(is(t[0], "critical", "enter", 0));
    EXPECT_TRUE(is(t[1], "reg", "WDOG_UNLOCK", 0xC520));
    EXPECT_TRUE(is(t[2], "reg", "WDOG_UNLOCK", 0xD928));
    EXPECT_TRUE(is(t[3], "wait", "unlock", 0));
    EXPECT_TRUE(is(t.back(), "critical", "exit", 0));
    long tovalh = -1, tovall = -1, stctrlh = -1;
    for (std::size_t i = 4; i + 1 < t.size(); ++i) {
        ASSERT_EQ(t[i].what, "reg") << "nothing but configuration inside the unlock window";
        if (t[i].target == "WDOG_TOVALH")
            tovalh = t[i].value;
        if (t[i].target == "WDOG_TOVALL")
            tovall = t[i].value;
        if (t[i].target == "WDOG_STCTRLH")
            stctrlh = t[i].value;
    }
    // Timeout in LPO (1 kHz) ticks = the HAL's timeout in ms; enabled, still updatable.
    EXPECT_EQ((tovalh << 16) | tovall, static_cast<long>(TeensyHal::kWatchdogTimeoutMs));
    EXPECT_NE(stctrlh & 0x0001, 0) << "WDOGEN";
    EXPECT_NE(stctrlh & 0x0010, 0) << "ALLOWUPDATE";
    EXPECT_EQ(stctrlh & 0x0002, 0) << "CLKSRC = LPO";
}

TEST_F(TeensyHalTest, KickWritesTheRefreshPairBackToBackWithInterruptsMasked) {
    hal.enableWatchdog();
    for (int k = 0; k < 3; ++k) {
        fake::board().events.clear();
        hal.kickWatchdog();
        const auto t = watchdogTrace();
        ASSERT_EQ(t.size(), 4U);
        EXPECT_EQ(t[0].what, "critical");
        EXPECT_EQ(t[0].target, "enter");
        EXPECT_TRUE(is(t[1], "reg", "WDOG_REFRESH", 0xA602));
        EXPECT_TRUE(is(t[2], "reg", "WDOG_REFRESH", 0xB480));
        EXPECT_EQ(t[3].target, "exit");
        EXPECT_EQ(t[3].value, t[0].value) << "PRIMASK restored";
    }
}

TEST_F(TeensyHalTest, ResetCauseIsTheWatchdogBitOfRcmSrs0) {
    fake::reg::rcmSrs0.set(0x20);
    EXPECT_TRUE(TeensyHal::resetByWatchdog());
    fake::reg::rcmSrs0.set(0x40 | 0x02); // pin reset + low-voltage
    EXPECT_FALSE(TeensyHal::resetByWatchdog());
    fake::reg::rcmSrs0.set(0);
    EXPECT_FALSE(TeensyHal::resetByWatchdog());
}

// ---- parameter store: the EEPROM emulation ----------------------------------------------------

TEST_F(TeensyHalTest, StorageIsTheWholeEepromEmulation) {
    EXPECT_EQ(hal.storageSize(), 2048U); // MK20DX256: 2 KB EEPROM emulation (FlexRAM)
}

TEST_F(TeensyHalTest, StorageRoundTripsAtBothEndsAndTouchesOnlyItsRange) {
    const auto a = pattern(64, 9);
    const auto z = pattern(16, 200);
    ASSERT_TRUE(hal.storageWrite(0, a.data(), a.size()));
    ASSERT_TRUE(hal.storageWrite(hal.storageSize() - z.size(), z.data(), z.size()));
    const auto& ee = fake::board().eeprom;
    EXPECT_TRUE(std::equal(a.begin(), a.end(), ee.begin()));
    EXPECT_TRUE(std::equal(z.begin(), z.end(), ee.end() - static_cast<long>(z.size())));
    EXPECT_EQ(ee[a.size()], 0xFF) << "bytes after the record stay erased";
    std::vector<std::uint8_t> back(a.size());
    ASSERT_TRUE(hal.storageRead(0, back.data(), back.size()));
    EXPECT_EQ(back, a);
    back.assign(z.size(), 0);
    ASSERT_TRUE(hal.storageRead(hal.storageSize() - z.size(), back.data(), back.size()));
    EXPECT_EQ(back, z);
    EXPECT_EQ(fake::board().eepromOutOfRange, 0U);
}

TEST_F(TeensyHalTest, LongStorageWriteKicksTheWatchdogBetweenPieces) {
    // loop() is blocked in the write, so the tick does not kick: the HAL must, often enough.
    hal.enableWatchdog();
    fake::board().events.clear();
    const auto record = pattern(300, 42);
    ASSERT_TRUE(hal.storageWrite(100, record.data(), record.size()));
    EXPECT_TRUE(std::equal(record.begin(), record.end(), fake::board().eeprom.begin() + 100));
    std::size_t sinceKick = 0;
    std::size_t written = 0;
    const auto& ev = fake::board().events;
    for (std::size_t i = 0; i < ev.size(); ++i) {
        if (ev[i].what == "eepromWrite") {
            sinceKick += static_cast<std::size_t>(ev[i].value);
            written += static_cast<std::size_t>(ev[i].value);
            EXPECT_LE(sinceKick, TeensyHal::kStorageWritePiece) << "bytes written without a kick";
        } else if (is(ev[i], "reg", "WDOG_REFRESH", 0xB480)) {
            ASSERT_GT(i, 0U);
            EXPECT_TRUE(is(ev[i - 1], "reg", "WDOG_REFRESH", 0xA602));
            sinceKick = 0;
        }
    }
    EXPECT_EQ(written, record.size());
}

TEST_F(TeensyHalTest, StorageWriteBeforeTheWatchdogIsEnabledTouchesNoRegister) {
    const auto record = pattern(40, 1);
    ASSERT_TRUE(hal.storageWrite(0, record.data(), record.size()));
    EXPECT_TRUE(watchdogTrace().empty());
    EXPECT_TRUE(std::equal(record.begin(), record.end(), fake::board().eeprom.begin()));
}

TEST_F(TeensyHalTest, StorageRefusesRangesOutsideTheEepromWithoutTouchingIt) {
    std::uint8_t buf[8] = {};
    const std::size_t size = hal.storageSize();
    const std::size_t huge = std::numeric_limits<std::size_t>::max();
    struct Range {
        std::size_t offset, n;
    };
    for (const Range r :
         {Range{size, 1}, Range{size - 3, 4}, Range{size + 1, 0}, Range{huge, 2}, Range{1, huge}}) {
        EXPECT_FALSE(hal.storageRead(r.offset, buf, r.n)) << r.offset << "+" << r.n;
        EXPECT_FALSE(hal.storageWrite(r.offset, buf, r.n)) << r.offset << "+" << r.n;
    }
    EXPECT_FALSE(hal.storageRead(0, nullptr, 4));
    EXPECT_FALSE(hal.storageWrite(0, nullptr, 4));
    EXPECT_TRUE(fake::eventsOf("eepromRead").empty());
    EXPECT_TRUE(fake::eventsOf("eepromWrite").empty());
    EXPECT_TRUE(std::all_of(fake::board().eeprom.begin(), fake::board().eeprom.end(),
                            [](std::uint8_t b) { return b == 0xFF; }));
    // Empty ranges inside (or at the end of) the store are valid no-ops.
    EXPECT_TRUE(hal.storageRead(size, buf, 0));
    EXPECT_TRUE(hal.storageWrite(0, buf, 0));
}

} // namespace
