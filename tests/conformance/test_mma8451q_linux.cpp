// Conformance: the access sequences of the Linux kernel's MMA845x IIO driver
// (drivers/iio/accel/mma8452.c: mma8452_probe(), mma8452_reset(), mma8452_change_config(),
// mma8452_standby()/mma8452_active(), mma8452_drdy() + mma8452_read(), write_raw() for the
// sample rate and calibbias, mma8452_set_freefall_mode(), runtime suspend/resume), and a
// FIFO drain as a Linux driver makes it with i2c_transfer() (F_STATUS, then one burst of
// 6 x F_CNT bytes from OUT_X_MSB after a repeated START; AN4073, datasheet F_STATUS and the
// auto-increment wrap). Replayed in our own code; correct use must raise no finding.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "test_mma8451q_host.hpp"

using emu::chips::Mma8451q;
using emu::conformance::Mma8451qRig;
using emu::conformance::counts14;
using emu::conformance::kEio;
using sc_core::sc_time;
using sc_core::SC_MS;

namespace {

constexpr std::uint8_t kAddr = 0x1D;
// mma8452.c register and bit names, as the driver spells them.
constexpr std::uint8_t STATUS = 0x00, OUT_X = 0x01, WHO_AM_I = 0x0D, DATA_CFG = 0x0E, FF_MT_CFG = 0x15,
                       TRANSIENT_THS = 0x1F, CTRL_REG1 = 0x2A, CTRL_REG2 = 0x2B, OFF_X = 0x2F;
constexpr std::uint8_t CTRL_ACTIVE = 0x01, CTRL_REG2_RST = 0x40, FF_MT_CFG_OAE = 0x40;
constexpr int DR_SHIFT = 3, DR_DEFAULT = 4;  // 50 Hz

struct LinuxMma8452 {
    emu::conformance::I2cHost& i2c;
    std::uint8_t ctrl_reg1 = 0;
    int sleep_val = 0;
    int reset_tries = 0;

    int read(std::uint8_t reg) { return i2c.smbus_read_byte_data(kAddr, reg); }
    int write(std::uint8_t reg, std::uint8_t v) { return i2c.smbus_write_byte_data(kAddr, reg, v); }

    int calculate_sleep() {
        static const int freq[8] = {800, 400, 200, 100, 50, 12, 6, 1};
        const int r = 1000 / freq[(ctrl_reg1 >> DR_SHIFT) & 7];
        return r == 0 ? 1 : r;
    }
    // mma8452_reset(): write RST without checking the ACK, then up to 10 polls of CTRL_REG2
    // 100-200 us apart, tolerating -EIO while the I2C interface restarts.
    int reset() {
        write(CTRL_REG2, CTRL_REG2_RST);
        for (int i = 0; i < 10; ++i) {
            ++reset_tries;
            i2c.sleep_us(150);  // usleep_range(100, 200)
            const int ret = read(CTRL_REG2);
            if (ret == kEio) continue;
            if (ret < 0) return ret;
            if (!(ret & CTRL_REG2_RST)) return 0;
        }
        return -110;  // -ETIMEDOUT
    }
    int standby() { return write(CTRL_REG1, static_cast<std::uint8_t>(ctrl_reg1 & ~CTRL_ACTIVE)); }
    int active() { return write(CTRL_REG1, ctrl_reg1); }
    // mma8452_change_config(): "config can only be changed when in standby".
    int change_config(std::uint8_t reg, std::uint8_t val) {
        const int is_active = read(CTRL_REG1);
        if (is_active < 0) return is_active;
        if (is_active & CTRL_ACTIVE)
            if (standby() < 0) return -1;
        if (write(reg, val) < 0) return -1;
        if (is_active & CTRL_ACTIVE)
            if (active() < 0) return -1;
        return 0;
    }
    int set_freefall_mode(bool state) {
        int val = read(FF_MT_CFG);
        const bool enabled = !(val & FF_MT_CFG_OAE);
        if (state == enabled) return 0;
        val = read(FF_MT_CFG);
        if (state) val = (val | (7 << 3)) & ~FF_MT_CFG_OAE;
        else val = (val & ~(7 << 3)) | FF_MT_CFG_OAE;
        return change_config(FF_MT_CFG, static_cast<std::uint8_t>(val));
    }
    // mma8452_probe() on a board without the interrupt line (client->irq == 0).
    int probe() {
        if (read(WHO_AM_I) != 0x1A) return -19;  // MMA8451_DEVICE_ID, else -ENODEV
        if (const int r = reset(); r < 0) return r;
        if (write(DATA_CFG, 0x00) < 0) return -1;         // MMA8452_DATA_CFG_FS_2G
        if (write(TRANSIENT_THS, 0x7F) < 0) return -1;    // threshold max
        ctrl_reg1 = static_cast<std::uint8_t>(CTRL_ACTIVE | (DR_DEFAULT << DR_SHIFT));
        sleep_val = calculate_sleep();
        if (write(CTRL_REG1, ctrl_reg1) < 0) return -1;
        return set_freefall_mode(false);
    }
    // mma8452_drdy() + mma8452_read(): poll STATUS for XDR|YDR|ZDR, then a 6-byte block read.
    int read_xyz(std::int16_t xyz[3]) {
        int tries = 150;
        for (;;) {
            const int ret = read(STATUS);
            if (ret < 0) return ret;
            if ((ret & 0x07) == 0x07) break;
            if (--tries <= 0) return -5;
            if (sleep_val <= 20) i2c.sleep_us(sleep_val * 375.0);  // usleep_range(250 x, 500 x)
            else i2c.sleep_us(20000);
        }
        std::uint8_t b[6];
        if (i2c.smbus_read_i2c_block_data(kAddr, OUT_X, 6, b) != 6) return -5;
        for (int i = 0; i < 3; ++i) xyz[i] = counts14(b[2 * i], b[2 * i + 1]);
        return 0;
    }
    // write_raw(IIO_CHAN_INFO_SAMP_FREQ): the new DR goes into ctrl_reg1 *before*
    // change_config(), so mma8452_standby() writes the new DR with ACTIVE = 0.
    int set_samp_freq_index(int i) {
        ctrl_reg1 = static_cast<std::uint8_t>((ctrl_reg1 & ~(7 << DR_SHIFT)) | (i << DR_SHIFT));
        sleep_val = calculate_sleep();
        return change_config(CTRL_REG1, ctrl_reg1);
    }
};

}  // namespace

TEST_CASE("mma8451q linux: probe, reset poll, configuration, reads, rate and offset changes, suspend and resume") {
    Mma8451qRig rig;
    rig.host.t = sc_time(1, SC_MS);
    LinuxMma8452 drv{rig.host};
    REQUIRE(drv.probe() == 0);
    // mma8452_reset() saw RST = 1 at least once, and the boot ended inside its 10 tries.
    CHECK(drv.reset_tries >= 2);
    CHECK(drv.reset_tries <= 10);
    CHECK(rig.dev.peek(Mma8451q::CTRL_REG1) == 0x21);
    CHECK(rig.dev.peek(Mma8451q::FF_MT_CFG) == FF_MT_CFG_OAE);
    CHECK(rig.dev.peek(Mma8451q::TRANSIENT_THS) == 0x7F);
    CHECK(rig.dev.active());
    CHECK(rig.dev.odr_hz() == 50.0);

    // First sample after the turn-on time 2/ODR + 1 ms: read_raw() waits for DRDY.
    std::int16_t xyz[3];
    const sc_time before = rig.host.t;
    REQUIRE(drv.read_xyz(xyz) == 0);
    CHECK(rig.host.t - before > sc_time(20, SC_MS));
    CHECK(std::abs(xyz[2] - 4096) < 40);  // +1 g at ±2 g

    // in_accel_sampling_frequency = 100 Hz: standby with the new DR, write, active again.
    REQUIRE(drv.set_samp_freq_index(3) == 0);
    CHECK(rig.dev.peek(Mma8451q::CTRL_REG1) == 0x19);
    CHECK(rig.dev.odr_hz() == 100.0);
    REQUIRE(drv.read_xyz(xyz) == 0);
    // in_accel_z_calibbias = 64: OFF_Z (1/512 g per LSB: 0.125 g = 512 counts at ±2 g).
    REQUIRE(drv.change_config(OFF_X + 2, 64) == 0);
    rig.host.sleep_us(30000);
    REQUIRE(drv.read_xyz(xyz) == 0);
    CHECK(std::abs(xyz[2] - (4096 + 512)) < 40);

    // Runtime suspend and resume (mma8452_runtime_suspend()/resume()).
    REQUIRE(drv.standby() == 0);
    CHECK_FALSE(rig.dev.active());
    CHECK(rig.dev.peek(Mma8451q::CTRL_REG1) == 0x18);
    rig.host.sleep_us(500000);
    REQUIRE(drv.active() == 0);
    CHECK(rig.dev.active());
    rig.host.sleep_us(10000);  // usleep_range(sleep_val * 1000, 20000)
    REQUIRE(drv.read_xyz(xyz) == 0);

    CHECK(rig.count("config-ignored-active") == 0);
    CHECK(rig.count("write-during-boot") == 0);
    CHECK(rig.misuse().empty());
    for (const auto& m : rig.misuse()) MESSAGE(m);
}

TEST_CASE("mma8451q linux: circular FIFO drained by F_STATUS then one 6 x F_CNT burst keeps every sample") {
    Mma8451qRig rig;
    rig.host.t = sc_time(1, SC_MS);
    LinuxMma8452 drv{rig.host};
    REQUIRE(drv.probe() == 0);
    // Configure in standby (change_config): F_SETUP circular, watermark 16; 100 Hz.
    REQUIRE(drv.standby() == 0);
    REQUIRE(drv.write(0x09, 0x40 | 16) == 0);  // F_SETUP: F_MODE = 01, F_WMRK = 16
    drv.ctrl_reg1 = 0x19;
    REQUIRE(drv.active() == 0);
    const sc_time activated = rig.host.t;
    // Drain every 100 ms for 2 s: 10 samples each time, never 32.
    std::uint64_t drained = 0;
    bool overflow_seen = false;
    int max_cnt = 0;
    std::vector<std::uint8_t> buf(6 * 32);
    for (int i = 0; i < 20; ++i) {
        rig.host.sleep_us(100000);
        const int st = drv.read(STATUS);  // F_STATUS
        REQUIRE(st >= 0);
        overflow_seen |= (st & 0x80) != 0;
        const int n = st & 0x3F;
        max_cnt = std::max(max_cnt, n);
        if (n == 0) continue;
        REQUIRE(rig.host.write_read(kAddr, {OUT_X}, buf.data(), 6 * n) == 0);
        for (int k = 0; k < n; ++k) CHECK(std::abs(counts14(buf[6 * k + 4], buf[6 * k + 5]) - 4096) < 40);
        drained += static_cast<std::uint64_t>(n);
    }
    CHECK_FALSE(overflow_seen);
    CHECK(max_cnt >= 9);
    CHECK(max_cnt <= 11);
    // Every sample the part took was drained (none overwritten, none read twice).
    CHECK(drained == rig.dev.samples_by(rig.host.t) - static_cast<std::uint64_t>(rig.dev.fifo_count()));
    CHECK(rig.dev.fifo_overflows() == 0);
    CHECK(drained > 190);
    (void)activated;
    CHECK(rig.count("fifo-overflow") == 0);
    CHECK(rig.count("fifo-read-empty") == 0);
    CHECK(rig.misuse().empty());
    for (const auto& m : rig.misuse()) MESSAGE(m);
}
