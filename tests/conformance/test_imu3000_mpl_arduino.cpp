// Conformance: the InvenSense MPL's DMP-memory and offset access (mlsl.c inv_serial_read_mem /
// inv_serial_write_mem / mpu_memory_read / mpu_memory_write, mldl_cfg.c MLDLGetSiliconRev,
// ml.c inv_set_offset; the GPL copies in Android kernels' drivers/misc/inv_mpu) and the Arduino
// MPU3050 library of Blaise Jarrett / OSEPP (blaisejarrett/Arduino-Lib.MPU3050, MPU3050lib.cpp
// and examples/Calibrate/Calibrate.ino), replayed against the IMU-3000 model in our own code.
// Each asserts registers, timing and that correct use raises no finding.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "imu3000_i2c_shim.hpp"
#include "support/imu3000_rig.hpp"

using namespace sc_core;
using emu::chips::Imu3000;
using emu::conformance::I2cMsg;
using emu::conformance::I2cShim;
using emu::test::constant_rate;
using emu::test::Imu3000Rig;
using emu::test::require_no_findings;
using emu::test::quiet;
namespace r = emu::chips::imu3000_reg;

namespace {

// mlsl.c / mpu.h names (values only); BANK_SEL, MEM_START_ADDR, MEM_R_W are the model's (r::).
constexpr std::uint8_t BIT_PRFTCH_EN = 0x20, BIT_CFG_USER_BANK = 0x10, MPU_MEM_OTP_BANK_0 = 4;
constexpr int MPU_MEM_BANK_SIZE = 256;

// mpu_memory_write(): one i2c_transfer of three write messages joined by repeated STARTs:
// [BANK_SEL, addr >> 8], [MEM_START_ADDR, addr & 0xFF], [MEM_R_W, data...].
bool mpl_mem_write(I2cShim& i2c, std::uint16_t mem_addr, const std::vector<std::uint8_t>& data) {
    std::vector<std::uint8_t> w{r::MEM_R_W};
    w.insert(w.end(), data.begin(), data.end());
    std::vector<I2cMsg> m{I2cMsg::w({r::BANK_SEL, static_cast<std::uint8_t>(mem_addr >> 8)}),
                          I2cMsg::w({r::MEM_START_ADDR, static_cast<std::uint8_t>(mem_addr & 0xFF)}),
                          I2cMsg::w(w)};
    return i2c.transfer(m) == 3;
}

// mpu_memory_read(): four messages: bank, start address, [MEM_R_W], then a read of len bytes.
std::vector<std::uint8_t> mpl_mem_read(I2cShim& i2c, std::uint16_t mem_addr, int len) {
    std::vector<I2cMsg> m{I2cMsg::w({r::BANK_SEL, static_cast<std::uint8_t>(mem_addr >> 8)}),
                          I2cMsg::w({r::MEM_START_ADDR, static_cast<std::uint8_t>(mem_addr & 0xFF)}),
                          I2cMsg::w({r::MEM_R_W}), I2cMsg::r(len)};
    i2c.transfer(m);
    return m[3].data;
}

// inv_serial_write_mem()/inv_serial_read_mem(): refuse an access that would cross the 256-byte
// bank, then split into chunks of SERIAL_MAX_TRANSFER_SIZE, each with its own start address.
constexpr int kChunk = 128;
void serial_write_mem(I2cShim& i2c, std::uint16_t mem_addr, const std::vector<std::uint8_t>& data) {
    REQUIRE((mem_addr & 0xFF) + data.size() <= static_cast<std::size_t>(MPU_MEM_BANK_SIZE));
    for (std::size_t done = 0; done < data.size(); done += kChunk) {
        const std::size_t n = std::min<std::size_t>(kChunk, data.size() - done);
        REQUIRE(mpl_mem_write(i2c, static_cast<std::uint16_t>(mem_addr + done),
                              std::vector<std::uint8_t>(data.begin() + done, data.begin() + done + n)));
    }
}
std::vector<std::uint8_t> serial_read_mem(I2cShim& i2c, std::uint16_t mem_addr, int len) {
    REQUIRE((mem_addr & 0xFF) + len <= MPU_MEM_BANK_SIZE);
    std::vector<std::uint8_t> out;
    for (int done = 0; done < len; done += kChunk) {
        const auto part = mpl_mem_read(i2c, static_cast<std::uint16_t>(mem_addr + done), std::min(kChunk, len - done));
        out.insert(out.end(), part.begin(), part.end());
    }
    return out;
}

}  // namespace

// inv_load_dmp()-style: write a DMP image bank by bank through MEM_R_W and read it back to
// verify, then MLDLGetSiliconRev(): one byte of OTP bank 0 at address 6, rev = byte >> 2, then
// BANK_SEL = 0 ("clean the prefetch and cfg user bank bits"). RM section 2: BANK_SEL 0x37
// (PRFTCH b5, CFG_USER_BANK b4, bank b3:0), MEM_START_ADDR 0x38, MEM_R_W 0x39. The DMP itself
// (DMP_CFG1/2, USER_CTRL.DMP_EN) is not modelled, so the replay stops before starting it.
TEST_CASE("conformance: imu3000 MPL DMP memory load, verify and silicon revision read") {
    Imu3000Rig rig(constant_rate(0, 0, 0));
    auto& h = rig.h;
    auto& gyro = rig.gyro;
    h.run([&] {
        I2cShim i2c(rig.bus, 0x68, 200e3);  // MPU_I2C_RATE 200 kHz in that mlsl.c
        // A 1000-byte image across RAM banks 0..3 (bytes vary so that a shift is seen).
        std::vector<std::uint8_t> image(1000);
        for (std::size_t i = 0; i < image.size(); ++i) image[i] = static_cast<std::uint8_t>((i * 37 + 11) & 0xFF);
        const sc_time t0 = h.now();
        for (std::size_t a = 0; a < image.size(); a += MPU_MEM_BANK_SIZE) {
            const std::size_t n = std::min<std::size_t>(MPU_MEM_BANK_SIZE, image.size() - a);
            serial_write_mem(i2c, static_cast<std::uint16_t>(a),
                             std::vector<std::uint8_t>(image.begin() + a, image.begin() + a + n));
        }
        // Timing at 200 kHz: per chunk 3 + 3 + (2 + n) bytes of 9 bits, + 1 bit for the STOP.
        double bits = 0;
        for (std::size_t a = 0; a < image.size(); a += MPU_MEM_BANK_SIZE) {
            const std::size_t bank_n = std::min<std::size_t>(MPU_MEM_BANK_SIZE, image.size() - a);
            for (std::size_t d = 0; d < bank_n; d += kChunk)
                bits += (8 + static_cast<double>(std::min<std::size_t>(kChunk, bank_n - d))) * 9 + 1;
        }
        CHECK((h.now() - t0).to_seconds() == doctest::Approx(bits / 200e3).epsilon(1e-9));
        for (std::size_t a = 0; a < image.size(); a += MPU_MEM_BANK_SIZE) {
            const int n = static_cast<int>(std::min<std::size_t>(MPU_MEM_BANK_SIZE, image.size() - a));
            const auto back = serial_read_mem(i2c, static_cast<std::uint16_t>(a), n);
            REQUIRE(back.size() == static_cast<std::size_t>(n));
            for (int i = 0; i < n; ++i) CHECK(back[i] == image[a + i]);
        }
        // The register file around MEM_R_W is untouched by the bursts.
        CHECK(gyro.peek(r::FIFO_COUNTH, h.now()) == 0);
        CHECK(gyro.peek(r::USER_CTRL, h.now()) == 0);
        CHECK(gyro.peek(r::PWR_MGM, h.now()) == 0);
        // Silicon revision from OTP bank 0, address 6, bits 7:2.
        const std::uint16_t otp6 =
            static_cast<std::uint16_t>(((BIT_PRFTCH_EN | BIT_CFG_USER_BANK | MPU_MEM_OTP_BANK_0) << 8) | 0x06);
        const auto idx = serial_read_mem(i2c, otp6, 1);
        REQUIRE(idx.size() == 1);
        CHECK((idx[0] >> 2) == 26);  // prodRevsMap[26]: MPU_SILICON_REV_B6, trim 131
        i2c.reg_write(r::BANK_SEL, 0);
        CHECK(gyro.peek(r::BANK_SEL, h.now()) == 0);
        require_no_findings(h.diag);
    });
}

// ml.c inv_set_gyro_bias() / inv_set_offset(): bias in deg/s * 2^16, sf = 2000 * 131 / trim
// (trim 131), offset = -bias / sf, written as one 6-byte burst at X_OFFS_USRH (inv_serial_write,
// register auto-increment). The MPL's own bias then is -offset * sf: the part adds the offset,
// one offset LSB being 2000 / 65536 deg/s = 1 / 32.768 deg/s whatever FS_SEL (RM section 3.2
// registers 12 to 17; imu3000-facts.md item 10). The MPL runs the gyro at 2000 deg/s.
TEST_CASE("conformance: imu3000 MPL inv_set_offset removes the bias at FS 2000 and FS 250") {
    Imu3000::Config c = quiet();
    c.bias_dps = Eigen::Vector3d(1.5, -0.75, 3.0);
    Imu3000Rig rig(constant_rate(0, 0, 0), c);
    auto& h = rig.h;
    h.run([&] {
        I2cShim i2c(rig.bus, 0x68, 200e3);
        const long sf = 2000L * 131 / 131;
        std::vector<std::uint8_t> regs;
        for (int a = 0; a < 3; ++a) {
            const long bias = std::lround(c.bias_dps[a] * 65536.0);
            const auto off = static_cast<std::int16_t>(-bias / sf);
            regs.push_back(static_cast<std::uint8_t>(static_cast<std::uint16_t>(off) >> 8));
            regs.push_back(static_cast<std::uint8_t>(off & 0xFF));
        }
        CHECK(i2c.bulk_write(r::X_OFFS_USRH, regs));
        for (int fs : {3, 0}) {
            i2c.reg_write(r::DLPF_FS, static_cast<std::uint8_t>((fs << 3) | 3));  // 42 Hz
            I2cShim::sleep_ms(20);
            const auto d = i2c.bulk_read(r::GYRO_XOUT_H, 6);
            for (int a = 0; a < 3; ++a) {
                const auto v = static_cast<std::int16_t>((d[2 * a] << 8) | d[2 * a + 1]);
                // Residual: the offset's rounding to 1/32.768 deg/s, in output counts.
                CHECK(std::abs(v) <= (fs == 0 ? 2 : 1));
            }
        }
        require_no_findings(h.diag);
    });
}

// MPU3050lib.cpp begin() (WHO_AM_I & 0x7E == 0x68, setDLPFReg(188 Hz, +-250) and a readRaw "to
// apply"), then examples/Calibrate/Calibrate.ino: setOffsets(0, 0, 0), 300 readRaw() at 10 ms,
// the running mean divided by 4 (offsets are in +-1000 deg/s units: 4 counts at +-250) and
// negated; written back with setOffsets() (H then L, one write each), the mean reads ~0.
// Wire: every register read is pointer write + STOP, then START + read (endTransmission()
// sends STOP): the IMU-3000 keeps its register pointer across the STOP.
TEST_CASE("conformance: imu3000 Arduino MPU3050lib begin and the Calibrate example's user offsets") {
    Imu3000::Config c = quiet();
    c.bias_dps = Eigen::Vector3d(196.0 / 131.0, -60.0 / 131.0, 1000.0 / 131.0);
    Imu3000Rig rig(constant_rate(0, 0, 0), c);
    auto& h = rig.h;
    auto& gyro = rig.gyro;
    h.run([&] {
        I2cShim i2c(rig.bus, 0x68, 100e3);  // Wire's default clock
        const auto id = i2c.wire_read(r::WHO_AM_I, 1);
        REQUIRE(id.size() == 1);
        CHECK((id[0] & 0x7E) == 0x68);
        i2c.wire_write(r::DLPF_FS, static_cast<std::uint8_t>((1 | (0 << 3)) & 0x1F));
        (void)i2c.wire_read(r::GYRO_XOUT_H, 6);
        CHECK(gyro.peek(r::DLPF_FS, h.now()) == 0x01);
        CHECK(gyro.nominal_sample_rate_hz() == doctest::Approx(1000.0));
        auto set_offsets = [&](std::int16_t x, std::int16_t y, std::int16_t z) {
            for (auto [reg, v] : {std::pair<std::uint8_t, std::int16_t>{r::X_OFFS_USRH, x},
                                  {static_cast<std::uint8_t>(r::X_OFFS_USRH + 2), y},
                                  {static_cast<std::uint8_t>(r::X_OFFS_USRH + 4), z}}) {
                i2c.wire_write(reg, static_cast<std::uint8_t>(static_cast<std::uint16_t>(v) >> 8));
                i2c.wire_write(static_cast<std::uint8_t>(reg + 1), static_cast<std::uint8_t>(v & 0xFF));
            }
        };
        auto average = [&] {
            std::array<double, 3> avg{0, 0, 0};
            for (int i = 0; i < 300; ++i) {
                const auto d = i2c.wire_read(r::GYRO_XOUT_H, 6);
                for (int a = 0; a < 3; ++a) {
                    const auto v = static_cast<std::int16_t>((d[2 * a] << 8) | d[2 * a + 1]);
                    avg[a] += (v - avg[a]) / (i + 1.0);
                }
                I2cShim::sleep_ms(10);
            }
            return avg;
        };
        set_offsets(0, 0, 0);
        const auto before = average();
        CHECK(before[0] == doctest::Approx(196.0).epsilon(0.01));
        std::int16_t off[3];
        for (int a = 0; a < 3; ++a) off[a] = static_cast<std::int16_t>(-std::lround(before[a] / 4));
        CHECK(off[0] == -49);
        set_offsets(off[0], off[1], off[2]);
        CHECK(gyro.peek(r::X_OFFS_USRH, h.now()) == 0xFF);
        CHECK(gyro.peek(r::X_OFFS_USRH + 1, h.now()) == 0xCF);  // -49
        const auto after = average();
        for (int a = 0; a < 3; ++a) CHECK(std::abs(after[a]) <= 2.0);
        require_no_findings(h.diag);
    });
}
