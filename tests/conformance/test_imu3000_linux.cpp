// Conformance: the access sequences of the Linux kernel's mpu3050 driver
// (drivers/iio/gyro/mpu3050-core.c, torvalds/linux; regmap over I2C, mpu3050-i2c.c) replayed
// against the IMU-3000 model, in our own code. The IMU-3000 shares the MPU-3050 register block
// (docs/research/imu3000-facts.md S2, S8). Each TEST_CASE names the driver function it follows
// and the datasheet section; each asserts the registers, the timing and that correct use leaves
// the diagnostics sink empty.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "imu3000_i2c_shim.hpp"
#include "support/imu3000_rig.hpp"

using namespace sc_core;
using emu::conformance::I2cShim;
using emu::test::constant_rate;
using emu::test::Imu3000Rig;
using emu::test::require_no_findings;
namespace r = emu::chips::imu3000_reg;

namespace {

// mpu3050-core.c register and bit names (values only; RM-IMU-3000A-00 section 2 map). The memory
// port registers BANK_SEL, MEM_START_ADDR and MEM_R_W are the model's (r::), same names and values.
constexpr std::uint8_t MEM_PRFTCH = 0x20, MEM_USER_BANK = 0x10, MEM_OTP_BANK_0 = 4;
constexpr std::uint8_t PWR_RESET = 0x80, PWR_SLEEP = 0x40, CLKSEL_MASK = 0x07, PLL_Z = 0x03;
constexpr std::uint8_t USR_FIFO_EN = 0x40, USR_FIFO_RST = 0x02;
constexpr std::uint8_t FIFO_TEMP = 0x80, FIFO_GX = 0x40, FIFO_GY = 0x20, FIFO_GZ = 0x10, FIFO_FOOTER = 0x01;
constexpr std::uint8_t INT_RAW_RDY_EN = 0x01, INT_LATCH_EN = 0x20;

std::int16_t be16(const std::vector<std::uint8_t>& b, std::size_t i) {
    return static_cast<std::int16_t>((b[i] << 8) | b[i + 1]);
}

// mpu3050_power_up(): regulators on, msleep(200), clear SLEEP, usleep 10-20 ms.
void power_up(I2cShim& i2c) {
    I2cShim::sleep_ms(200);
    i2c.update_bits(r::PWR_MGM, PWR_SLEEP, 0);
    I2cShim::sleep_ms(10);
}

// mpu3050_read_mem(): BANK_SEL, MEM_START_ADDR, then regmap_bulk_read() at MEM_R_W.
std::vector<std::uint8_t> read_mem(I2cShim& i2c, std::uint8_t bank, std::uint8_t addr, int len) {
    i2c.reg_write(r::BANK_SEL, bank);
    i2c.reg_write(r::MEM_START_ADDR, addr);
    return i2c.bulk_read(r::MEM_R_W, len);
}

// mpu3050_hw_init(): H_RESET, PLL on gyro Z, INT_CFG = 0, the 8 OTP bytes of bank 0.
std::vector<std::uint8_t> hw_init(I2cShim& i2c) {
    i2c.update_bits(r::PWR_MGM, PWR_RESET, PWR_RESET);
    i2c.update_bits(r::PWR_MGM, CLKSEL_MASK, PLL_Z);
    i2c.reg_write(r::INT_CFG, 0);
    return read_mem(i2c, MEM_PRFTCH | MEM_USER_BANK | MEM_OTP_BANK_0, 0, 8);
}

}  // namespace

// mpu3050_common_probe(): power up, WHO_AM_I under mask 0x7E, PRODUCT_ID (printed as part
// number and version), then mpu3050_hw_init(), whose OTP read is a burst at MEM_R_W (RM section
// 2: BANK_SEL 0x37, MEM_START_ADDR 0x38, MEM_R_W 0x39; MEM_R_W is a data port that does not
// advance the register pointer, as FIFO_R, PS 10.14).
TEST_CASE("conformance: imu3000 linux mpu3050 probe and hw_init (WHO_AM_I, PRODUCT_ID, OTP via MEM_R_W)") {
    Imu3000Rig rig(constant_rate(0, 0, 0));
    auto& h = rig.h;
    auto& gyro = rig.gyro;
    h.run([&] {
        I2cShim i2c(rig.bus, 0x68);
        power_up(i2c);
        const std::uint8_t id = i2c.reg_read(r::WHO_AM_I);
        CHECK((id & 0x7E) == 0x68);
        const std::uint8_t product = i2c.reg_read(r::PRODUCT_ID);
        CHECK(product == gyro.config().product_id);
        const sc_time t0 = h.now();
        const auto otp = hw_init(i2c);
        REQUIRE(otp.size() == 8);
        for (int i = 0; i < 8; ++i) CHECK(otp[i] == gyro.config().otp[i]);
        // The driver's decoding (FIELD_GET on the little-endian u64): the rev ID in bits 50-55.
        std::uint64_t v = 0;
        for (int i = 7; i >= 0; --i) v = (v << 8) | otp[i];
        CHECK(((v >> 50) & 0x3F) == 0x1A);
        // Registers after hw_init: PLL on gyro Z, interrupts off, the FIFO untouched and empty
        // (the burst at MEM_R_W did not walk into FIFO_COUNTH/L and FIFO_R).
        CHECK(gyro.peek(r::PWR_MGM, h.now()) == PLL_Z);
        CHECK(gyro.peek(r::INT_CFG, h.now()) == 0);
        CHECK(gyro.peek(r::BANK_SEL, h.now()) == (MEM_PRFTCH | MEM_USER_BANK | MEM_OTP_BANK_0));
        CHECK(gyro.fifo_count(h.now()) == 0);
        // Timing: 2 update_bits (read 2 msgs + write) + 3 writes + one 8-byte read, at 400 kHz.
        // read: S ad reg Sr ad data.. P = (1 + 1 + 1) * 9 + n * 9 + 1 bits; write: 3 * 9 + 1.
        const double bits = 2 * ((3 + 1) * 9 + 1 + (3 * 9 + 1)) + 3 * (3 * 9 + 1) + ((3 + 8) * 9 + 1);
        CHECK((h.now() - t0).to_seconds() == doctest::Approx(bits / 400e3).epsilon(1e-9));
        require_no_findings(h.diag);
    });
}

// mpu3050_start_sampling() then mpu3050_read_raw(IIO_CHAN_INFO_RAW): H_RESET, PLL Z, the three
// calibration offsets as one 6-byte bulk write at X_OFFS_USR_H (RM section 3.2 registers 12 to
// 17), DLPF_FS_SYNC, SMPLRT_DIV, msleep(50 + 1000/f), then 2-byte reads of TEMP_H and the axis.
// The probe's defaults: FS 2000 dps (16.4 LSB per deg/s), DLPF 188 Hz, divisor 99 -> 10 Hz;
// read_raw runs at 8 kHz (mpu3050_set_8khz_samplerate).
TEST_CASE("conformance: imu3000 linux mpu3050 start_sampling and read_raw (offsets, DLPF_FS_SYNC, SMPLRT_DIV)") {
    Imu3000Rig rig(constant_rate(30.0, -12.5, 100.0, 35.0));
    auto& h = rig.h;
    auto& gyro = rig.gyro;
    h.run([&] {
        I2cShim i2c(rig.bus, 0x68);
        power_up(i2c);
        (void)i2c.reg_read(r::WHO_AM_I);
        (void)i2c.reg_read(r::PRODUCT_ID);
        (void)hw_init(i2c);
        // IIO calibbias written by the user: X -20 offset LSB (1/32.8 deg/s each, whatever FS).
        const std::int16_t calib[3] = {-20, 0, 40};
        auto start_sampling = [&](std::uint8_t lpf, std::uint8_t divisor) {
            i2c.update_bits(r::PWR_MGM, PWR_RESET, PWR_RESET);
            i2c.update_bits(r::PWR_MGM, CLKSEL_MASK, PLL_Z);
            std::vector<std::uint8_t> raw;
            for (auto c : calib) {
                raw.push_back(static_cast<std::uint8_t>(static_cast<std::uint16_t>(c) >> 8));
                raw.push_back(static_cast<std::uint8_t>(c & 0xFF));
            }
            i2c.bulk_write(r::X_OFFS_USRH, raw);
            i2c.reg_write(r::DLPF_FS, static_cast<std::uint8_t>((3 << 3) | lpf));  // FS_2000_DPS
            i2c.reg_write(r::SMPLRT_DIV, divisor);
            const double f = (lpf == 0 ? 8000.0 : 1000.0) / (divisor + 1);
            I2cShim::sleep_ms(50 + 1000 / f);
        };
        // 10 Hz (the probe's default): samples every 100 ms after SMPLRT_DIV was written.
        start_sampling(1, 99);
        CHECK(gyro.nominal_sample_rate_hz() == doctest::Approx(10.0));
        // read_raw: mpu3050_set_8khz_samplerate() (DLPF 256 Hz "NOLPF2", divisor 0).
        start_sampling(0, 0);
        CHECK(gyro.internal_rate_hz() == 8000.0);
        const auto temp = i2c.bulk_read(r::TEMP_OUT_H, 2);
        CHECK(be16(temp, 0) == -13200);  // 35 C: (raw + 23000) / 280
        const auto x = i2c.bulk_read(r::GYRO_XOUT_H, 2);
        const auto y = i2c.bulk_read(r::GYRO_XOUT_H + 2, 2);
        const auto z = i2c.bulk_read(r::GYRO_XOUT_H + 4, 2);
        // raw + offset: 1 offset LSB = 0.5 output LSB at FS_SEL 3 (4 / 2^FS_SEL).
        CHECK(be16(x, 0) == std::lround(30.0 * 16.4 - 20 * 0.5));
        CHECK(be16(y, 0) == std::lround(-12.5 * 16.4));
        CHECK(be16(z, 0) == std::lround(100.0 * 16.4 + 40 * 0.5));
        require_no_findings(h.diag);
    });
}

// The FIFO drain of mpu3050_trigger_handler() (hardware trigger): FIFO_COUNT_H as a 2-byte bulk
// read, reset on 512, and the footer algorithm: the first read takes 8 bytes (TEMP, X, Y, Z) and
// leaves the FOOTER word in the FIFO; every later read takes FOOTER + 8 and leaves the next
// footer (PS 10.14: at least one word must be left in the FIFO during any read). The FIFO is
// configured as mpu3050_drdy_trigger_set_state(true) does (FIFO_EN = 0, USR_CTRL FIFO_EN |
// FIFO_RST, FIFO_EN = TEMP|X|Y|Z|FOOTER, INT_CFG RAW_RDY_EN | LATCH) after one H_RESET
// (start_sampling's own H_RESET would clear FIFO_EN again; the driver then falls back to the
// data registers). 100 Hz: DLPF 188 Hz, divisor 9.
TEST_CASE("conformance: imu3000 linux mpu3050 FIFO drain with the footer rule at 100 Hz") {
    Imu3000Rig rig(constant_rate(30.0, -12.5, 100.0, 30.0));
    auto& h = rig.h;
    auto& gyro = rig.gyro;
    h.run([&] {
        I2cShim i2c(rig.bus, 0x68);
        power_up(i2c);
        (void)hw_init(i2c);
        i2c.reg_write(r::DLPF_FS, (3 << 3) | 1);
        // The data byte is taken one bit time before the STOP. A new internal rate (8 kHz ->
        // 1 kHz) restarts the timing generator there; SMPLRT_DIV then divides from that tick.
        const sc_time t_grid = h.now() - sc_time(2.5, SC_US);
        i2c.reg_write(r::SMPLRT_DIV, 9);
        i2c.reg_write(r::FIFO_EN, 0);
        i2c.update_bits(r::USER_CTRL, USR_FIFO_EN | USR_FIFO_RST, USR_FIFO_EN | USR_FIFO_RST);
        i2c.reg_write(r::FIFO_EN, FIFO_TEMP | FIFO_GX | FIFO_GY | FIFO_GZ | FIFO_FOOTER);
        const sc_time t_fifo = h.now();
        (void)i2c.reg_read(r::INT_STATUS);
        i2c.reg_write(r::INT_CFG, INT_RAW_RDY_EN | INT_LATCH_EN);
        // Timing: samples on the 10 ms grid since the SMPLRT_DIV write.
        CHECK(gyro.sample_time(0) == t_grid + sc_time(10, SC_MS));
        CHECK(gyro.sample_time(1) - gyro.sample_time(0) == sc_time(10, SC_MS));
        bool pending_footer = false;
        int datums = 0;
        const auto drain = [&] {
            auto c = i2c.bulk_read(r::FIFO_COUNTH, 2);
            unsigned cnt = static_cast<unsigned>((c[0] << 8) | c[1]);
            CHECK(cnt != 512);
            while (cnt > 8) {
                const int toread = pending_footer ? 10 : 8;
                const auto b = i2c.bulk_read(r::FIFO_R, toread);
                const std::size_t o = pending_footer ? 2 : 0;
                if (pending_footer) CHECK(be16(b, 0) == 0);  // "in practice just two zero bytes"
                CHECK(be16(b, o) == std::lround(280.0 * 30.0 - 23000.0));
                CHECK(be16(b, o + 2) == std::lround(30.0 * 16.4));
                CHECK(be16(b, o + 4) == std::lround(-12.5 * 16.4));
                CHECK(be16(b, o + 6) == std::lround(100.0 * 16.4));
                cnt -= static_cast<unsigned>(toread);
                ++datums;
                pending_footer = true;
                if (cnt < 8) {
                    c = i2c.bulk_read(r::FIFO_COUNTH, 2);
                    cnt = static_cast<unsigned>((c[0] << 8) | c[1]);
                }
            }
        };
        // Each record is 10 bytes; the samples due after the FIFO was enabled are in the FIFO.
        I2cShim::wait_until(t_grid + sc_time(105, SC_MS));
        const std::uint64_t due = gyro.samples_by(h.now()) - gyro.samples_by(t_fifo);
        CHECK(gyro.fifo_count(h.now()) == 10 * due);
        CHECK((gyro.peek(r::INT_STATUS, h.now()) & 0x01) != 0);  // RAW_RDY latched
        drain();
        const int first = datums;
        CHECK(first == static_cast<int>(due));
        CHECK(gyro.fifo_count(h.now()) == 2);  // the footer of the last record stays
        I2cShim::sleep_ms(50);
        drain();
        CHECK(datums - first == 5);
        require_no_findings(h.diag);
    });
}
