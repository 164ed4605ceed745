// Conformance: a Linux user-space MMA8451 library on i2c-dev, as such libraries are written
// (open("/dev/i2c-N"), ioctl(I2C_SLAVE, 0x1D); a register write is one write() of {reg, val};
// a register read is one ioctl(I2C_RDWR) with two messages, {reg} then a read of n bytes, which
// the adapter joins with a repeated START: the random-read form the datasheet asks for, I2C
// section "The MMA8451Q expects repeated STARTs to be used to randomly read from specific
// registers"). Sequence: WHO_AM_I, standby, ±4 g, high resolution, 100 Hz + LNOISE, active;
// poll STATUS.ZYXDR and read 7 bytes from STATUS (status + X/Y/Z, auto-increment); then
// F_READ (8-bit) mode: 4 bytes from STATUS, the LSB registers skipped. No finding expected.
#include <doctest/doctest.h>

#include <cmath>

#include "test_mma8451q_host.hpp"

using emu::chips::Mma8451q;
using emu::conformance::Mma8451qRig;
using emu::conformance::counts14;
using sc_core::sc_time;
using sc_core::SC_MS;

namespace {

constexpr std::uint8_t kAddr = 0x1D;

struct I2cDevMma8451 {
    emu::conformance::I2cHost& i2c;
    // write(fd, {reg, val}, 2): one message, STOP at the end.
    bool reg_write(std::uint8_t reg, std::uint8_t val) { return i2c.busio_write(kAddr, {reg, val}); }
    // ioctl(fd, I2C_RDWR, {{addr, 0, 1, &reg}, {addr, I2C_M_RD, n, buf}}).
    bool reg_read(std::uint8_t reg, std::uint8_t* buf, int n) { return i2c.write_read(kAddr, {reg}, buf, n) == 0; }
    std::uint8_t reg_read1(std::uint8_t reg) {
        std::uint8_t v = 0xEE;
        reg_read(reg, &v, 1);
        return v;
    }
};

}  // namespace

TEST_CASE("mma8451q i2c-dev: write() for registers, I2C_RDWR with repeated START for reads, STATUS + XYZ burst") {
    Mma8451qRig rig;
    rig.host.t = sc_time(1, SC_MS);
    I2cDevMma8451 lib{rig.host};
    REQUIRE(lib.reg_read1(0x0D) == 0x1A);
    REQUIRE(lib.reg_write(0x2A, 0x00));  // standby
    REQUIRE(lib.reg_write(0x0E, 0x01));  // ±4 g
    REQUIRE(lib.reg_write(0x2B, 0x02));  // MODS = high resolution
    REQUIRE(lib.reg_write(0x2A, 0x18 | 0x04 | 0x01));  // 100 Hz, LNOISE, ACTIVE
    CHECK(rig.dev.odr_hz() == 100.0);
    CHECK(rig.dev.oversampling_ratio() == 16);  // high resolution at 100 Hz
    int samples = 0;
    for (int poll = 0; poll < 400 && samples < 20; ++poll) {
        rig.host.sleep_us(2000);
        if (!(lib.reg_read1(0x00) & 0x08)) continue;  // ZYXDR
        std::uint8_t b[7];
        REQUIRE(lib.reg_read(0x00, b, 7));
        CHECK((b[0] & 0x08) != 0);  // still set: the burst's STATUS byte comes before the data
        CHECK(std::abs(counts14(b[5], b[6]) - 2048) < 30);
        ++samples;
    }
    CHECK(samples == 20);
    // F_READ: 8-bit data, one byte per axis (datasheet F_READ: the LSB registers are skipped).
    REQUIRE(lib.reg_write(0x2A, 0x00));
    REQUIRE(lib.reg_write(0x2A, 0x18 | 0x02 | 0x01));
    rig.host.sleep_us(40000);
    std::uint8_t b[4];
    REQUIRE(lib.reg_read(0x00, b, 4));
    CHECK(std::abs(static_cast<std::int8_t>(b[3]) - 32) <= 1);  // 1 g = 32 counts (8-bit, ±4 g)
    CHECK(rig.misuse().empty());
    for (const auto& m : rig.misuse()) MESSAGE(m);
    CHECK(rig.count("read-without-repeated-start") == 0);
}
