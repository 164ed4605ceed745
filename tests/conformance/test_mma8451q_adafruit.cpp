// Conformance: the access sequences of the Adafruit MMA8451 Arduino library
// (github.com/adafruit/Adafruit_MMA8451_Library, Adafruit_MMA8451.cpp: begin(), read(),
// setDataRate(), setRange(); register I/O through Adafruit_BusIO write() and
// write_then_read(), the latter with a repeated START). Replayed in our own code on the
// model; each step names the library line it stands for and the datasheet section it relies on.
// Correct use must configure the part, read plausible data, and raise no finding.
#include <doctest/doctest.h>

#include <cmath>

#include "test_mma8451q_host.hpp"

using emu::chips::Mma8451q;
using emu::conformance::Mma8451qRig;
using emu::conformance::counts14;
using sc_core::sc_time;
using sc_core::SC_MS;
using sc_core::SC_US;

namespace {

constexpr std::uint8_t kAddr = 0x1D;  // MMA8451_DEFAULT_ADDRESS (SA0 high)

// Adafruit_MMA8451 as a struct: its two register helpers and the calls under test.
struct AdafruitMma8451 {
    emu::conformance::I2cHost& bus;
    int rst_polls = 0;  // how often begin() read CTRL_REG2 waiting for RST to clear
    sc_time rst_written{}, rst_clear{};  // after the RST write, after the poll loop

    void writeRegister8(std::uint8_t reg, std::uint8_t value) { bus.busio_write(kAddr, {reg, value}); }
    // buffer[0] holds reg and is overwritten by the byte read; a failed transfer returns reg.
    std::uint8_t readRegister8(std::uint8_t reg) {
        std::uint8_t buffer[1] = {reg};
        bus.busio_write_then_read(kAddr, {reg}, buffer, 1);
        return buffer[0];
    }

    bool begin() {
        if (readRegister8(0x0D) != 0x1A) return false;  // WHO_AM_I (datasheet register map)
        writeRegister8(0x2B, 0x40);                     // CTRL_REG2.RST: software reset
        rst_written = bus.t;
        while (readRegister8(0x2B) & 0x40) ++rst_polls;  // RST self-clears at the end of boot
        rst_clear = bus.t;
        writeRegister8(0x0E, 0x01);                     // XYZ_DATA_CFG: MMA8451_RANGE_4_G
        writeRegister8(0x2B, 0x02);                     // CTRL_REG2: MODS = high resolution
        writeRegister8(0x2D, 0x01);                     // CTRL_REG4: INT_EN_DRDY
        writeRegister8(0x2E, 0x01);                     // CTRL_REG5: DRDY on INT1
        writeRegister8(0x11, 0x40);                     // PL_CFG: PL_EN (orientation)
        writeRegister8(0x2A, 0x01 | 0x04);              // CTRL_REG1: ACTIVE | LNOISE, DR = 800 Hz
        return true;
    }
    // read(): one 6-byte burst from OUT_X_MSB, 14-bit left-justified.
    std::array<std::int16_t, 3> read() {
        std::uint8_t b[6] = {0x01, 0, 0, 0, 0, 0};
        bus.busio_write_then_read(kAddr, {0x01}, b, 6);
        return {counts14(b[0], b[1]), counts14(b[2], b[3]), counts14(b[4], b[5])};
    }
    std::uint8_t getRange() { return readRegister8(0x0E) & 0x03; }
    void setRange(std::uint8_t range) {
        const std::uint8_t reg1 = readRegister8(0x2A);
        writeRegister8(0x2A, 0x00);  // deactivate
        writeRegister8(0x0E, range & 0x3);
        writeRegister8(0x2A, reg1 | 0x01);  // activate
    }
    void setDataRate(std::uint8_t rate) {
        std::uint8_t ctl1 = readRegister8(0x2A);
        writeRegister8(0x2A, 0x00);  // deactivate
        ctl1 &= static_cast<std::uint8_t>(~(0x07 << 3));
        ctl1 |= static_cast<std::uint8_t>(rate << 3);
        writeRegister8(0x2A, ctl1 | 0x01);  // activate
    }
};

void begin_configures_the_part(double scl_hz) {
    Mma8451qRig rig;
    rig.host.scl_hz = scl_hz;
    rig.host.t = sc_time(1, SC_MS);
    AdafruitMma8451 lib{rig.host};
    REQUIRE(lib.begin());
    // The RST poll saw the boot (RST = 1) and ended with the first poll after it: one
    // write_then_read is 39 SCL periods (START, 4 bytes of 9, Sr, STOP).
    CHECK(lib.rst_polls >= 1);
    const double boot = rig.dev.config().boot_time_s, poll_s = 39 / scl_hz;
    CHECK((lib.rst_clear - lib.rst_written).to_seconds() >= boot - 1e-12);
    CHECK((lib.rst_clear - lib.rst_written).to_seconds() < boot + 2 * poll_s);
    // Every configuration write took (issue #10: before, all were NACKed at 400 kHz).
    CHECK(rig.dev.peek(Mma8451q::XYZ_DATA_CFG) == 0x01);
    CHECK(rig.dev.peek(Mma8451q::CTRL_REG2) == 0x02);
    CHECK(rig.dev.peek(Mma8451q::CTRL_REG4) == 0x01);
    CHECK(rig.dev.peek(Mma8451q::CTRL_REG5) == 0x01);
    CHECK(rig.dev.peek(Mma8451q::PL_CFG) == 0x40);
    CHECK(rig.dev.peek(Mma8451q::CTRL_REG1) == 0x05);
    CHECK(rig.dev.active());
    CHECK(rig.dev.odr_hz() == 800.0);
    CHECK(rig.dev.oversampling_ratio() == 2);  // high resolution at 800 Hz (datasheet MODS table)
    // Data after the turn-on time: lying flat, +1 g on Z = 2048 counts at ±4 g.
    rig.host.sleep_us(10000);
    const auto xyz = lib.read();
    CHECK(std::abs(xyz[0]) < 60);
    CHECK(std::abs(xyz[2] - 2048) < 60);
    CHECK(lib.getRange() == 0x01);
    // Correct use: no finding but the orientation function the model does not implement.
    CHECK(rig.misuse().empty());
    for (const auto& m : rig.misuse()) MESSAGE(m);
    CHECK(rig.count("unmodelled-feature") == 1);  // PL_CFG.PL_EN
    CHECK(rig.count("write-during-boot") == 0);
    CHECK(rig.count("reset-busy") == 0);
}

}  // namespace

TEST_CASE("mma8451q adafruit: begin() resets, polls RST and configures at 400 kHz with no finding") {
    begin_configures_the_part(400e3);
}

TEST_CASE("mma8451q adafruit: begin() at the Arduino default 100 kHz") { begin_configures_the_part(100e3); }

TEST_CASE("mma8451q adafruit: setDataRate() and setRange() through CTRL_REG1 = 0 raise no finding") {
    Mma8451qRig rig;
    rig.host.t = sc_time(1, SC_MS);
    AdafruitMma8451 lib{rig.host};
    REQUIRE(lib.begin());
    rig.host.sleep_us(5000);
    lib.setDataRate(0x03);  // MMA8451_DATARATE_100_HZ
    CHECK(rig.dev.peek(Mma8451q::CTRL_REG1) == (0x18 | 0x04 | 0x01));
    CHECK(rig.dev.odr_hz() == 100.0);
    lib.setRange(0x02);  // MMA8451_RANGE_8_G
    CHECK(lib.getRange() == 0x02);
    CHECK(rig.dev.active());
    // The new rate holds: after 100 ms at 100 Hz, data at ±8 g (1024 counts per g).
    rig.host.sleep_us(100000);
    const auto xyz = lib.read();
    CHECK(std::abs(xyz[2] - 1024) < 30);
    CHECK(rig.count("config-ignored-active") == 0);
    CHECK(rig.misuse().empty());
    for (const auto& m : rig.misuse()) MESSAGE(m);
}
