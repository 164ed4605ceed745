// IMU-3000 model against its datasheet facts (docs/research/imu3000-facts.md). Each TEST_CASE
// runs in its own process (SystemC elaborates once); the test body plays the host MCU.
#include <doctest/doctest.h>

#include <bitset>
#include <cmath>
#include <vector>

#include "emu/board/test_devices.hpp"
#include "models/chips/imu3000.hpp"
#include "support/i2c_test_target.hpp"
#include "support/imu3000_rig.hpp"
#include "support/imu3000_stimulus.hpp"
#include "support/mcu_harness.hpp"

using namespace sc_core;
using emu::chips::Imu3000;
using namespace emu::chips::imu3000_reg;
using emu::test::constant_rate;
using emu::test::quiet;

namespace {

constexpr std::uint8_t RAW_RDY_EN = 0x01, I2C_MST_ERR_EN = 0x08, LATCH = 0x20, ANYRD = 0x10, ACTL = 0x80,
                       OPEN = 0x40;
constexpr std::uint8_t UC_FIFO_EN = 0x40, UC_AUX_IF_EN = 0x20, UC_FIFO_RST = 0x02;

// A host on the main bus at 400 kHz: each byte + ACK 9 bit times (as the aux master does).
struct Host {
    emu::I2cBus& bus;
    sc_time bit{2.5, SC_US};
    sc_time t;
    void begin() { t = sc_time_stamp(); }
    void end() {
        if (t > sc_time_stamp()) wait(t - sc_time_stamp());
    }
    bool write(std::uint8_t a, std::uint8_t reg, const std::vector<std::uint8_t>& data) {
        begin();
        bus.start(t);
        t += bit * 9.0;
        bool ok = bus.address(a, false, t);
        if (ok) {
            t += bit * 9.0;
            ok = bus.write(reg, t);
            for (auto b : data) {
                t += bit * 9.0;
                ok = bus.write(b, t) && ok;
            }
        }
        t += bit;
        bus.stop(t);
        end();
        return ok;
    }
    std::vector<std::uint8_t> read(std::uint8_t a, std::uint8_t reg, int n, bool* ack = nullptr) {
        std::vector<std::uint8_t> out;
        begin();
        bus.start(t);
        t += bit * 9.0;
        bool ok = bus.address(a, false, t);
        if (ok) {
            t += bit * 9.0;
            bus.write(reg, t);
            t += bit;
            bus.start(t);
            t += bit * 9.0;
            ok = bus.address(a, true, t);
            for (int i = 0; ok && i < n; ++i) {
                t += bit * 8.0;
                out.push_back(bus.read(t));
                t += bit;
                bus.master_ack(i + 1 < n, t);
            }
        }
        t += bit;
        bus.stop(t);
        end();
        if (ack) *ack = ok;
        return out;
    }
};

// DLPF 42 Hz (1 kHz internal rate), SMPLRT_DIV 9 -> 100 Hz, FIFO_EN = `fifo_en`, then USER_CTRL
// FIFO_EN | FIFO_RST: the FIFO starts empty and takes one record every 10 ms.
void start_fifo_100hz(Host& host, std::uint8_t fifo_en) {
    host.write(0x68, DLPF_FS, {0x03});
    host.write(0x68, SMPLRT_DIV, {9});
    host.write(0x68, FIFO_EN, {fifo_en});
    host.write(0x68, USER_CTRL, {UC_FIFO_EN | UC_FIFO_RST});
}

std::int16_t word(std::uint8_t h, std::uint8_t l) { return static_cast<std::int16_t>((h << 8) | l); }

// Two reads in this order (function arguments have no evaluation order).
std::int16_t read16(Imu3000& g, std::uint8_t reg_h, std::uint8_t reg_l, const sc_time& t) {
    const std::uint8_t hi = g.read_register(reg_h, t);
    const std::uint8_t lo = g.read_register(reg_l, t);
    return word(hi, lo);
}

struct Edge {
    int level;
    sc_time t;
};

}  // namespace

TEST_CASE("imu3000: reset values, WHO_AM_I and the AD0 address") {
    emu::test::McuHarness h;
    auto stim = constant_rate(0, 0, 0);
    Imu3000::Config c0 = quiet(), c1 = quiet();
    c1.ad0 = true;
    Imu3000 g0("gyro0", h.diag, stim, c0), g1("gyro1", h.diag, stim, c1);
    h.run([&] {
        CHECK(g0.address() == 0x68);
        CHECK(g1.address() == 0x69);
        CHECK(g0.responds_to(0x68));
        CHECK_FALSE(g0.responds_to(0x69));
        const sc_time t = h.now();
        CHECK(g0.peek(WHO_AM_I, t) == 0x68);
        CHECK((g1.peek(WHO_AM_I, t) & 0x7E) == 0x68);  // linux: CHIP_ID 0x68 under mask 0x7E
        for (std::uint8_t r : {0x0C, 0x0D, 0x0E, 0x0F, 0x10, 0x11, 0x12, 0x13, 0x14, 0x15, 0x16, 0x17, 0x18, 0x1A,
                               0x3A, 0x3B, 0x3D, 0x3E})
            CHECK_MESSAGE(g0.peek(r, t) == 0x00, "register 0x" << std::hex << int(r));
        // Default: DLPF_CFG 0 -> 8 kHz internal, SMPLRT_DIV 0 -> 8 kHz output.
        CHECK(g0.internal_rate_hz() == 8000.0);
        CHECK(g0.nominal_sample_rate_hz() == 8000.0);
        // Read-only registers ignore writes, and say so.
        g0.write_register(GYRO_XOUT_H, 0x55, t);
        CHECK(h.diag.count("gyro0", "read-only-write") == 1);
        // H_RESET puts every register back.
        g0.write_register(SMPLRT_DIV, 9, t);
        g0.write_register(DLPF_FS, 0x1B, t);
        CHECK(g0.peek(SMPLRT_DIV, t) == 9);
        g0.write_register(PWR_MGM, 0x80, t);
        CHECK(g0.peek(SMPLRT_DIV, t) == 0);
        CHECK(g0.peek(DLPF_FS, t) == 0);
        CHECK(g0.peek(PWR_MGM, t) == 0);  // H_RESET self-clears
    });
}

TEST_CASE("imu3000: sample rate is the internal rate over SMPLRT_DIV+1 on the selected clock's ppm") {
    emu::test::McuHarness h;
    auto stim = constant_rate(0, 0, 0);
    Imu3000::Config c = quiet();
    c.clock_ppm_internal = 20000;  // +2 %
    c.clock_ppm_pll = -1000;       // -0.1 %
    Imu3000 g("gyro", h.diag, stim, c);
    h.run([&] {
        sc_time t0 = h.now();
        g.write_register(DLPF_FS, 0x03, t0);     // 42 Hz, 1 kHz internal
        g.write_register(SMPLRT_DIV, 9, t0);     // 100 Hz
        CHECK(g.nominal_sample_rate_hz() == doctest::Approx(100.0));
        const std::uint64_t s0 = g.samples();
        // Sample n (n >= 1) at t0 + n * 10 ms / 1.02 (ChipClock, exact ps rounding).
        const emu::ChipClock fast(20000);
        CHECK(g.next_sample_after(h.now()) == fast.tick_time(t0, 1e-3, 10));
        h.wait_until(t0 + sc_time(1, SC_SEC));
        (void)g.peek(INT_STATUS, h.now());
        CHECK(g.samples() - s0 == 102);  // floor(100 * 1.02)
        // 8 kHz internal with SMPLRT_DIV 79 is also 100 Hz.
        t0 = h.now();
        g.write_register(DLPF_FS, 0x00, t0);
        g.write_register(SMPLRT_DIV, 79, t0);
        CHECK(g.internal_rate_hz() == 8000.0);
        CHECK(g.nominal_sample_rate_hz() == doctest::Approx(100.0));
        // Switch to the PLL (CLK_SEL 1): the accurate clock.
        g.write_register(PWR_MGM, 0x01, t0);
        const std::uint64_t s1 = g.samples();
        h.wait_until(t0 + sc_time(10, SC_SEC));
        (void)g.peek(INT_STATUS, h.now());
        CHECK(g.samples() - s1 == 999);  // floor(1000 * 0.999)
        const emu::ChipClock pll(-1000);
        CHECK(g.next_sample_after(h.now()) == pll.tick_time(t0, 1.0 / 8000, 80 * 1000));
        // SLEEP stops sampling.
        g.write_register(PWR_MGM, 0x41, h.now());
        const std::uint64_t s2 = g.samples();
        h.wait_for(1, SC_SEC);
        (void)g.peek(INT_STATUS, h.now());
        CHECK(g.samples() == s2);
    });
}

TEST_CASE("imu3000: FS_SEL sensitivities, saturation, user offsets and temperature") {
    emu::test::McuHarness h;
    auto stim = constant_rate(100.0, -50.0, 300.0, 35.0);
    Imu3000 g("gyro", h.diag, stim, quiet());
    h.run([&] {
        const double sens[4] = {131.0, 65.5, 32.8, 16.4};
        for (int fs = 0; fs < 4; ++fs) {
            g.write_register(DLPF_FS, static_cast<std::uint8_t>(0x03 | (fs << 3)), h.now());
            h.wait_for(20, SC_MS);
            const sc_time t = h.now();
            const auto x = word(g.peek(0x1D, t), g.peek(0x1E, t));
            const auto y = word(g.peek(0x1F, t), g.peek(0x20, t));
            const auto z = word(g.peek(0x21, t), g.peek(0x22, t));
            CHECK(x == std::lround(100.0 * sens[fs]));
            CHECK(y == std::lround(-50.0 * sens[fs]));
            if (fs == 0) CHECK(z == 32767);  // 300 deg/s saturates at +-250
            else CHECK(z == std::lround(300.0 * sens[fs]));
            // 35 C -> -13200 (linux: T = (raw + 23000) / 280)
            CHECK(word(g.peek(0x1B, t), g.peek(0x1C, t)) == -13200);
        }
        // User offsets are added to the output, one offset LSB = 1/32.8 deg/s whatever FS_SEL:
        // 4 output counts at FS_SEL 0 (4 / 2^FS_SEL; MPL inv_set_offset, imu3000-facts.md 10).
        g.write_register(DLPF_FS, 0x03, h.now());
        g.write_register(X_OFFS_USRH, 0x00, h.now());
        g.write_register(X_OFFS_USRH + 1, 100, h.now());
        g.write_register(X_OFFS_USRH + 2, 0xFF, h.now());  // Y offset -100
        g.write_register(X_OFFS_USRH + 3, 0x9C, h.now());
        h.wait_for(20, SC_MS);
        const sc_time t = h.now();
        CHECK(word(g.peek(0x1D, t), g.peek(0x1E, t)) == 13100 + 400);
        CHECK(word(g.peek(0x1F, t), g.peek(0x20, t)) == -6550 - 400);
        // The same offsets at FS_SEL 2 (32.8 LSB per deg/s): one count per offset LSB.
        g.write_register(DLPF_FS, 0x13, h.now());
        h.wait_for(20, SC_MS);
        CHECK(word(g.peek(0x1D, h.now()), g.peek(0x1E, h.now())) == 3280 + 100);
        CHECK(word(g.peek(0x1F, h.now()), g.peek(0x20, h.now())) == -1640 - 100);
        g.write_register(DLPF_FS, 0x03, h.now());
        h.wait_for(20, SC_MS);
        // Standby Y: holds its last value while the stimulus changes nothing here, but so does X;
        // the check is that STBY_YG does not stop the other axes.
        g.write_register(PWR_MGM, 0x10, h.now());
        g.write_register(X_OFFS_USRH + 1, 0, h.now());
        g.write_register(X_OFFS_USRH + 3, 0, h.now());
        h.wait_for(20, SC_MS);
        CHECK(word(g.peek(0x1D, h.now()), g.peek(0x1E, h.now())) == 13100);
        CHECK(word(g.peek(0x1F, h.now()), g.peek(0x20, h.now())) == -6550 - 400);  // frozen
    });
}

TEST_CASE("imu3000: the DLPF passes a tone below its bandwidth and attenuates one above") {
    emu::test::McuHarness h;
    double f = 5.0;
    emu::ImuStimulus stim;
    stim.angular_rate_dps = [&](double t) { return Eigen::Vector3d(100.0 * std::sin(2 * M_PI * f * t), 0, 0); };
    Imu3000 g("gyro", h.diag, stim, quiet());
    auto amplitude = [&](double freq) {
        f = freq;
        g.write_register(USER_CTRL, 0x01, h.now());  // GYRO_RST: filter starts over
        h.wait_for(500, SC_MS);                        // settle
        double peak = 0;
        for (int i = 0; i < 1000; ++i) {               // 1 s at 1 kHz
            const sc_time t = g.next_sample_after(h.now());
            h.wait_until(t);
            peak = std::max(peak, std::abs(word(g.peek(0x1D, t), g.peek(0x1E, t)) / 131.0));
        }
        return peak / 100.0;
    };
    h.run([&] {
        g.write_register(DLPF_FS, 0x03, h.now());  // DLPF_CFG 3: 42 Hz at 1 kHz, SMPLRT_DIV 0
        const double below = amplitude(5.0), at = amplitude(42.0), above = amplitude(150.0);
        CHECK(below == doctest::Approx(1.0).epsilon(0.01));
        CHECK(at == doctest::Approx(std::sqrt(0.5)).epsilon(0.03));  // -3 dB at the table bandwidth
        CHECK(above < 0.1);
        g.write_register(DLPF_FS, 0x06, h.now());  // 5 Hz
        CHECK(amplitude(40.0) < 0.03);
    });
}

TEST_CASE("imu3000: FIFO record order for every FIFO_EN combination") {
    emu::test::McuHarness h;
    auto stim = constant_rate(10.0, -20.0, 30.0, 35.0);
    emu::I2cBus aux("aux", h.diag);
    emu::board::RegisterI2cTarget accel(0x1C);
    for (int i = 0; i < 6; ++i) accel.mem[1 + i] = static_cast<std::uint8_t>(0x11 * (i + 1));
    Imu3000 g("gyro", h.diag, stim, quiet());
    g.connect_aux_bus(aux);
    g.add_aux_target(accel);
    h.run([&] {
        sc_time t = h.now();
        g.write_register(DLPF_FS, 0x03, t);
        g.write_register(SMPLRT_DIV, 9, t);  // 100 Hz
        g.write_register(AUX_SLV_ADDR, 0x1C, t);
        g.write_register(AUX_BURST_ADDR, 0x01, t);
        g.write_register(USER_CTRL, UC_AUX_IF_EN, t);
        h.wait_for(30, SC_MS);  // a few bursts: AUX_*OUT now hold the slave's bytes
        const std::int16_t expect[8] = {-13200, 1310, -2620, 3930, 0x1122, 0x3344, 0x5566, 0x0000};
        for (int en = 0; en < 256; ++en) {
            t = h.now();
            g.write_register(FIFO_EN, static_cast<std::uint8_t>(en), t);
            g.write_register(USER_CTRL, UC_AUX_IF_EN | UC_FIFO_EN | UC_FIFO_RST, t);
            h.wait_until(g.next_sample_after(h.now()));  // exactly one sample
            t = h.now();
            const int words = static_cast<int>(std::bitset<8>(en).count());
            const int n = read16(g, FIFO_COUNTH, FIFO_COUNTL, t);
            REQUIRE_MESSAGE(n == 2 * words, "FIFO_EN 0x" << std::hex << en);
            int item = 0;
            for (int bit = 7; bit >= 0; --bit, ++item) {
                if (!(en & (1 << bit))) continue;
                const auto hi = g.read_register(FIFO_R, t), lo = g.read_register(FIFO_R, t);
                CHECK_MESSAGE(word(hi, lo) == expect[item], "FIFO_EN 0x" << std::hex << en << " item " << item);
            }
            g.write_register(USER_CTRL, UC_AUX_IF_EN, t);  // FIFO off before the next combination
        }
    });
}

TEST_CASE("imu3000: the footer rule - leave one word, the footer comes out first on the next read") {
    emu::test::Imu3000Rig rig(constant_rate(10.0, -20.0, 30.0));
    auto& h = rig.h;
    Host host{rig.bus, sc_time(2.5, SC_US), SC_ZERO_TIME};
    h.run([&] {
        start_fifo_100hz(host, 0x71);  // GYRO X/Y/Z + FIFO_FOOTER: 8 bytes a sample
        const sc_time t0 = h.now();
        h.wait_until(t0 + sc_time(35, SC_MS));  // 3 samples
        auto c = host.read(0x68, FIFO_COUNTH, 2);
        REQUIRE(word(c[0], c[1]) == 24);
        // First read: everything but the last footer word (the burst address stays at FIFO_R).
        auto d = host.read(0x68, FIFO_R, 22);
        REQUIRE(d.size() == 22);
        CHECK(word(d[0], d[1]) == 1310);
        CHECK(word(d[2], d[3]) == -2620);
        CHECK(word(d[4], d[5]) == 3930);
        CHECK(word(d[6], d[7]) == 0);  // footer of sample 1
        CHECK(word(d[14], d[15]) == 0);
        CHECK(word(d[16], d[17]) == 1310);
        CHECK(h.diag.count("gyro", "fifo-leave-one-word") == 0);
        c = host.read(0x68, FIFO_COUNTH, 2);
        CHECK(word(c[0], c[1]) == 2);
        h.wait_until(t0 + sc_time(45, SC_MS));  // one more sample
        c = host.read(0x68, FIFO_COUNTH, 2);
        REQUIRE(word(c[0], c[1]) == 10);
        // Linux's pattern: footer + datum, leaving the new footer.
        d = host.read(0x68, FIFO_R, 8);
        CHECK(word(d[0], d[1]) == 0);  // the footer left last time comes out first
        CHECK(word(d[2], d[3]) == 1310);
        CHECK(word(d[6], d[7]) == 3930);
        CHECK(h.diag.count("gyro", "fifo-leave-one-word") == 0);
        // Reading the last word too breaks the rule: reported.
        (void)host.read(0x68, FIFO_R, 2);
        CHECK(h.diag.count("gyro", "fifo-leave-one-word") == 1);
        // Reading an empty FIFO is an error, and returns the stale prefetch byte.
        (void)host.read(0x68, FIFO_R, 1);
        CHECK(h.diag.count("gyro", "fifo-read-empty") == 1);
    });
}

TEST_CASE("imu3000: FIFO overflow at 512 bytes sets FIFO_FULL, overwrite-oldest vs drop-new") {
    emu::test::McuHarness h;
    // A ramp on X so records are distinguishable: sample n carries n*10 counts.
    emu::ImuStimulus stim;
    stim.angular_rate_dps = [](double t) { return Eigen::Vector3d(std::floor(t * 1000.0 + 0.5) * 10.0 / 131.0, 0, 0); };
    Imu3000::Config ow = quiet(), dn = quiet();
    dn.fifo_overflow = Imu3000::FifoOverflow::drop_new;
    Imu3000 a("gyro_ow", h.diag, stim, ow), b("gyro_dn", h.diag, stim, dn);
    h.run([&] {
        for (Imu3000* g : {&a, &b}) {
            const sc_time t = h.now();
            g->write_register(DLPF_FS, 0x07, t);  // no LPF (8 kHz), so the ramp is exact
            g->write_register(SMPLRT_DIV, 7, t);  // 1 kHz
            g->write_register(FIFO_EN, 0x40, t);  // GYRO_X only: 2 bytes a sample
            g->write_register(USER_CTRL, UC_FIFO_EN, t);
        }
        const sc_time t0 = h.now();
        h.wait_until(t0 + sc_time(255.5, SC_MS));  // 255 samples = 510 bytes
        CHECK(a.fifo_count(h.now()) == 510);
        CHECK((a.peek(INT_STATUS, h.now()) & 0x80) == 0);
        h.wait_until(t0 + sc_time(256.5, SC_MS));  // 256 samples = 512 bytes: full, no loss yet
        CHECK(a.fifo_count(h.now()) == 512);
        CHECK(read16(a, FIFO_COUNTH, FIFO_COUNTL, h.now()) == 512);
        CHECK((a.read_register(INT_STATUS, h.now()) & 0x80) == 0x80);
        CHECK(a.fifo_overflows() == 0);
        h.wait_until(t0 + sc_time(260.5, SC_MS));  // 4 more samples
        CHECK(a.fifo_count(h.now()) == 512);
        CHECK(b.fifo_count(h.now()) == 512);
        CHECK(a.fifo_overflows() == 4);
        CHECK(b.fifo_overflows() == 4);
        CHECK(h.diag.count("gyro_ow", "fifo-overflow") == 4);
        // Overwrite-oldest: the first 4 samples are gone; drop-new: the newest 4 are gone.
        const std::int16_t first_a = read16(a, FIFO_R, FIFO_R, h.now());
        const std::int16_t first_b = read16(b, FIFO_R, FIFO_R, h.now());
        CHECK(first_b - first_a == -40);
        // FIFO_RST empties it.
        a.write_register(USER_CTRL, UC_FIFO_EN | UC_FIFO_RST, h.now());
        CHECK(a.fifo_count(h.now()) == 0);
        CHECK(a.peek(USER_CTRL, h.now()) == UC_FIFO_EN);  // reset bit self-clears
    });
}

TEST_CASE("imu3000: INT pin latch, clear on INT_STATUS read or any read, pulse, ACTL and OPEN") {
    emu::test::McuHarness h;
    auto stim = constant_rate(0, 0, 0);
    emu::Net int_net("GYRO_INT", false, &h.diag);
    std::vector<Edge> edges;
    int_net.listen([&](int level, const sc_time& t) { edges.push_back({level, t}); });
    Imu3000 g("gyro", h.diag, stim, quiet());
    g.connect_int(int_net);
    h.run([&] {
        CHECK(int_net.level() == 0);  // push-pull, active high, deasserted
        sc_time t0 = h.now();
        g.write_register(DLPF_FS, 0x03, t0);
        g.write_register(SMPLRT_DIV, 9, t0);
        g.write_register(INT_CFG, LATCH | RAW_RDY_EN, t0);
        edges.clear();
        // Nobody reads: the pin rises at the first sample (a kernel event) and stays up.
        h.wait_until(t0 + sc_time(35, SC_MS));
        REQUIRE(edges.size() == 1);
        CHECK(edges[0].level == 1);
        CHECK(edges[0].t == t0 + sc_time(10, SC_MS));
        // Reading INT_STATUS clears it.
        CHECK((g.read_register(INT_STATUS, h.now()) & 0x01) == 0x01);
        REQUIRE(edges.size() == 2);
        CHECK(edges[1].level == 0);
        CHECK(edges[1].t == h.now());
        // A read of another register does not clear it (INT_ANYRD_2CLEAR = 0)...
        h.wait_until(t0 + sc_time(45, SC_MS));
        CHECK(int_net.level() == 1);
        CHECK(edges.back().t == t0 + sc_time(40, SC_MS));
        (void)g.read_register(GYRO_XOUT_H, h.now());
        CHECK(int_net.level() == 1);
        // ...but with INT_ANYRD_2CLEAR = 1 it does.
        g.write_register(INT_CFG, LATCH | ANYRD | RAW_RDY_EN, h.now());
        (void)g.read_register(GYRO_XOUT_H, h.now());
        CHECK(int_net.level() == 0);
        CHECK(g.peek(INT_STATUS, h.now()) == 0);
        // Unlatched: a 50 us pulse per sample.
        g.write_register(INT_CFG, RAW_RDY_EN, h.now());
        edges.clear();
        h.wait_until(t0 + sc_time(75, SC_MS));
        REQUIRE(edges.size() >= 4);
        CHECK(edges[0].level == 1);
        CHECK(edges[0].t == t0 + sc_time(50, SC_MS));
        CHECK(edges[1].level == 0);
        CHECK(edges[1].t == t0 + sc_time(50.05, SC_MS));
        CHECK(edges[2].t == t0 + sc_time(60, SC_MS));
        // Active low, open drain, latched: idle released (pull-up needed), asserted pulls low.
        g.write_register(INT_CFG, ACTL | OPEN | LATCH | RAW_RDY_EN, h.now());
        (void)g.read_register(INT_STATUS, h.now());
        CHECK(int_net.level() == -1);  // released, no pull-up on this net: floating
        h.wait_until(t0 + sc_time(85, SC_MS));
        CHECK(int_net.level() == 0);
    });
}

TEST_CASE("imu3000: aux master bursts on the aux bus at the sample rate with their times") {
    emu::test::McuHarness h;
    auto stim = constant_rate(0, 0, 0);
    emu::I2cBus aux("aux", h.diag);
    emu::test::I2cTestTarget accel(0x1D, "accel");
    for (int i = 0; i < 6; ++i) accel.mem[1 + i] = static_cast<std::uint8_t>(0xA0 + i);
    Imu3000::Config c = quiet();
    c.clock_ppm_internal = 10000;  // +1 %
    Imu3000 g("gyro", h.diag, stim, c);
    g.keep_aux_log = true;
    g.connect_aux_bus(aux);
    g.add_aux_target(accel);
    h.run([&] {
        const sc_time t0 = h.now();
        g.write_register(DLPF_FS, 0x03, t0);
        g.write_register(SMPLRT_DIV, 9, t0);  // 100 Hz
        g.write_register(AUX_SLV_ADDR, 0x1D, t0);
        g.write_register(AUX_BURST_ADDR, 0x01, t0);
        g.write_register(USER_CTRL, UC_AUX_IF_EN, t0);
        // No host access for 50 ms: the bursts happen anyway (kernel events).
        h.wait_until(t0 + sc_time(50, SC_MS));
        const emu::ChipClock clk(10000);
        const sc_time bit(2.5, SC_US);
        REQUIRE(g.aux_bursts().size() == 5);  // at 9.9, 19.8, 29.7, 39.6, 49.5 ms
        std::size_t per = 0;
        for (std::size_t n = 0; n < 5; ++n) {
            const sc_time ts = clk.tick_time(t0, 1e-3, 10 * (n + 1));
            CHECK(g.aux_bursts()[n].start == ts);
            CHECK(g.aux_bursts()[n].end == ts + bit * 83.0);
            CHECK(g.aux_bursts()[n].ok);
        }
        // The slave saw each transaction: S, A1DW, W01, S, A1DR, 6 x (R, ACK/NACK), P.
        using K = emu::test::I2cTestTarget::Kind;
        per = accel.log.size() / 5;
        REQUIRE(per == 18);
        const sc_time ts = clk.tick_time(t0, 1e-3, 10);
        const auto& L = accel.log;
        CHECK((L[0].kind == K::start && L[0].t == ts));
        CHECK((L[1].kind == K::address && L[1].value == 0x1D && !L[1].flag && L[1].t == ts + bit * 9.0));
        CHECK((L[2].kind == K::write && L[2].value == 0x01 && L[2].t == ts + bit * 18.0));
        CHECK((L[3].kind == K::start && L[3].t == ts + bit * 19.0));
        CHECK((L[4].kind == K::address && L[4].flag && L[4].t == ts + bit * 28.0));
        CHECK((L[5].kind == K::read && L[5].value == 0xA0 && L[5].t == ts + bit * 36.0));
        CHECK((L[6].kind == K::master_ack && L[6].flag));
        CHECK((L[16].kind == K::master_ack && !L[16].flag));  // NACK after the 6th byte
        CHECK((L[17].kind == K::stop && L[17].t == ts + bit * 83.0));
        // The bytes land in AUX_XOUT_H..AUX_ZOUT_L unswapped, once the burst has ended.
        for (int i = 0; i < 6; ++i) CHECK(g.peek(static_cast<std::uint8_t>(AUX_XOUT_H + i), h.now()) == 0xA0 + i);
        accel.mem[1] = 0x77;
        const sc_time t6 = clk.tick_time(t0, 1e-3, 60);
        h.wait_until(t6 + bit * 40.0);  // mid-burst: old value still
        CHECK(g.peek(AUX_XOUT_H, h.now()) == 0xA0);
        h.wait_until(t6 + bit * 83.0);
        CHECK(g.peek(AUX_XOUT_H, h.now()) == 0x77);
        CHECK(aux.violation_count() == 0);
        // A slave that does not answer: I2C_MST_ERR, and INT if enabled.
        g.write_register(AUX_SLV_ADDR, 0x1C, h.now());
        h.wait_for(20, SC_MS);
        CHECK((g.read_register(INT_STATUS, h.now()) & 0x08) == 0x08);
        CHECK(h.diag.count("gyro", "aux-nack") >= 1);
        // AUX_IF_EN = 0: no more bursts.
        g.write_register(USER_CTRL, 0, h.now());
        const auto nb = g.aux_bursts().size();
        h.wait_for(50, SC_MS);
        (void)g.peek(INT_STATUS, h.now());
        CHECK(g.aux_bursts().size() == nb);
    });
}

TEST_CASE("imu3000: pass-through with AUX_IF_EN = 0, NACK while the master owns the aux bus") {
    emu::test::McuHarness h;
    auto stim = constant_rate(0, 0, 0);
    emu::I2cBus main_bus("i2c2", h.diag), aux("aux", h.diag);
    emu::board::RegisterI2cTarget accel(0x1C);
    accel.keep_log = true;
    Imu3000 g("gyro", h.diag, stim, quiet());
    main_bus.add_target(&g);
    main_bus.add_target(&g.bypass());
    g.connect_aux_bus(aux);
    g.add_aux_target(accel);
    Host host{main_bus, sc_time(2.5, SC_US), SC_ZERO_TIME};
    h.run([&] {
        // The host configures the accelerometer through the IMU-3000 (pass-through).
        CHECK(host.write(0x1C, 0x2A, {0x00, 0x05}));
        CHECK(accel.mem[0x2A] == 0x00);
        CHECK(accel.mem[0x2B] == 0x05);
        accel.mem[0x0D] = 0x1A;
        bool ack = false;
        auto who = host.read(0x1C, 0x0D, 1, &ack);
        CHECK(ack);
        REQUIRE(who.size() == 1);
        CHECK(who[0] == 0x1A);
        CHECK(g.bypass().forwarded() == 2);
        // The accelerometer saw the forwarded events with the host's times.
        CHECK(accel.log.front().what == "S");
        CHECK(accel.log[1].what == "A1CW");
        // Transactions to the IMU-3000 itself are not forwarded.
        const auto before = accel.log.size();
        host.write(0x68, SMPLRT_DIV, {9});
        CHECK(accel.log.size() == before);
        // Master on: the switch is open, the host's address gets no ACK.
        host.write(0x68, AUX_SLV_ADDR, {0x1C});
        host.write(0x68, USER_CTRL, {UC_AUX_IF_EN});
        CHECK_FALSE(host.write(0x1C, 0x2A, {0x01}));
        CHECK(accel.mem[0x2A] == 0x00);
        CHECK(main_bus.violation_count() == 1);
        // And back.
        host.write(0x68, USER_CTRL, {0});
        CHECK(host.write(0x1C, 0x2A, {0x01}));
        CHECK(accel.mem[0x2A] == 0x01);
        CHECK(aux.violation_count() == 0);
    });
}

TEST_CASE("imu3000: same seed gives the same bytes, another seed other bytes") {
    emu::test::McuHarness h;
    auto stim = constant_rate(1.0, 2.0, 3.0);
    Imu3000::Config c;
    c.noise_density_dps_rthz = 0.03;
    c.bias_dps = Eigen::Vector3d(0.5, -0.5, 1.0);
    c.seed = 42;
    Imu3000::Config other = c;
    other.seed = 43;
    Imu3000 a("gyro_a", h.diag, stim, c), b("gyro_b", h.diag, stim, c), d("gyro_d", h.diag, stim, other);
    h.run([&] {
        for (Imu3000* g : {&a, &b, &d}) {
            g->write_register(DLPF_FS, 0x03, h.now());
            g->write_register(SMPLRT_DIV, 9, h.now());
            g->write_register(FIFO_EN, 0x70, h.now());
            g->write_register(USER_CTRL, UC_FIFO_EN, h.now());
        }
        h.wait_for(500, SC_MS);
        std::vector<std::uint8_t> ba, bb, bd;
        while (a.fifo_count(h.now()) > 2) ba.push_back(a.read_register(FIFO_R, h.now()));
        while (b.fifo_count(h.now()) > 2) bb.push_back(b.read_register(FIFO_R, h.now()));
        while (d.fifo_count(h.now()) > 2) bd.push_back(d.read_register(FIFO_R, h.now()));
        REQUIRE(ba.size() == 298);
        CHECK(ba == bb);
        CHECK(ba != bd);
        // The noise is there, and about right: 0.03 deg/s/rtHz through a 42 Hz Butterworth
        // (noise bandwidth about 1.11 * 42 Hz) is about 0.2 deg/s rms = 26 LSB.
        double sum = 0, sum2 = 0;
        const int n = static_cast<int>(ba.size() / 6);
        for (int i = 0; i < n; ++i) {
            const double x = word(ba[6 * i], ba[6 * i + 1]) / 131.0 - 1.5;
            sum += x;
            sum2 += x * x;
        }
        const double mean = sum / n, rms = std::sqrt(sum2 / n - mean * mean);
        CHECK(mean == doctest::Approx(0.0).epsilon(0.1).scale(1.0));
        CHECK(rms > 0.12);
        CHECK(rms < 0.32);
    });
}

// MEM_R_W (0x39) is a data port like FIFO_R: a burst stays at 0x39 and walks the DMP memory
// address inside the bank BANK_SEL selects (linux mpu3050_read_mem: BANK_SEL, MEM_START_ADDR,
// bulk read at MEM_R_W; InvenSense mlsl.c inv_serial_read_mem refuses to cross a 256-byte bank).
TEST_CASE("imu3000: MEM_R_W is a fixed-address port into the DMP memory banks and the OTP") {
    emu::test::Imu3000Rig rig(constant_rate(10.0, -20.0, 30.0));
    auto& h = rig.h;
    auto& g = rig.gyro;
    Host host{rig.bus, sc_time(2.5, SC_US), SC_ZERO_TIME};
    h.run([&] {
        start_fifo_100hz(host, 0xF1);  // TEMP + GYRO + FOOTER: 10 bytes a sample
        const sc_time t0 = h.now();
        h.wait_until(t0 + sc_time(25, SC_MS));  // 2 samples
        REQUIRE(g.fifo_count(h.now()) == 20);
        // Linux hw_init's OTP read: 8 bytes of OTP bank 0 (PRFTCH | USER_BANK | 4).
        host.write(0x68, 0x37, {0x34});
        host.write(0x68, 0x38, {0x00});
        const auto otp = host.read(0x68, MEM_R_W, 8);
        REQUIRE(otp.size() == 8);
        for (int i = 0; i < 8; ++i) CHECK(otp[i] == g.config().otp[i]);
        CHECK(g.fifo_count(h.now()) == 20);  // no byte popped from FIFO_R
        CHECK(h.diag.findings().empty());
        // A write burst lands in RAM bank 1 from address 0x10, not in FIFO_COUNT/FIFO_R/USER_CTRL.
        std::vector<std::uint8_t> data;
        for (int i = 0; i < 12; ++i) data.push_back(static_cast<std::uint8_t>(0xA0 + i));
        host.write(0x68, 0x37, {0x01});
        host.write(0x68, 0x38, {0x10});
        host.write(0x68, MEM_R_W, data);
        CHECK(h.diag.findings().empty());
        CHECK(g.peek(USER_CTRL, h.now()) == UC_FIFO_EN);
        CHECK(g.peek(0x38, h.now()) == 0x10 + 12);  // the running address (assumed readable)
        host.write(0x68, 0x38, {0x10});
        auto back = host.read(0x68, MEM_R_W, 12);
        CHECK(back == data);
        // Bank 0 is separate memory.
        host.write(0x68, 0x37, {0x00});
        host.write(0x68, 0x38, {0x10});
        CHECK(host.read(0x68, MEM_R_W, 1)[0] == 0x00);
        // Crossing the end of a bank wraps inside it, and is reported (the MPL refuses it).
        host.write(0x68, 0x37, {0x02});
        host.write(0x68, 0x38, {0xFE});
        host.write(0x68, MEM_R_W, {1, 2, 3, 4});
        CHECK(h.diag.count("gyro", "mem-bank-wrap") == 1);
        host.write(0x68, 0x38, {0x00});
        back = host.read(0x68, MEM_R_W, 2);
        CHECK(back == std::vector<std::uint8_t>{3, 4});
        // The OTP is read-only; banks past 4 are not modelled: both reported.
        host.write(0x68, 0x37, {0x34});
        host.write(0x68, 0x38, {0x00});
        host.write(0x68, MEM_R_W, {0x55});
        CHECK(h.diag.count("gyro", "otp-write") == 1);
        host.write(0x68, 0x38, {0x00});
        CHECK(host.read(0x68, MEM_R_W, 1)[0] == g.config().otp[0]);  // unchanged
        host.write(0x68, 0x37, {0x09});
        (void)host.read(0x68, MEM_R_W, 1);
        CHECK(h.diag.count("gyro", "mem-bank-unmodelled") == 1);
        CHECK(g.fifo_count(h.now()) >= 20);
        CHECK(h.diag.errors() == 0);
    });
}

// PRODUCT_ID (0x01): read-only, the part/revision byte the Linux probe prints (val >> 4, val &
// 0xF). The IMU-3000's value is not published: Config::product_id (imu3000-facts.md item 38).
TEST_CASE("imu3000: PRODUCT_ID reads the configured value and is read-only") {
    emu::test::McuHarness h;
    auto stim = constant_rate(0, 0, 0);
    Imu3000::Config c = quiet();
    c.product_id = 0x3E;
    Imu3000 g("gyro", h.diag, stim, c);
    h.run([&] {
        CHECK(g.read_register(PRODUCT_ID, h.now()) == 0x3E);
        CHECK(h.diag.findings().empty());
        g.write_register(PRODUCT_ID, 0x00, h.now());
        CHECK(h.diag.count("gyro", "read-only-write") == 1);
        CHECK(g.peek(PRODUCT_ID, h.now()) == 0x3E);
        g.write_register(PWR_MGM, 0x80, h.now());  // H_RESET keeps it
        CHECK(g.peek(PRODUCT_ID, h.now()) == 0x3E);
    });
}

// DLPF_CFG written while running (the Arduino MPU3050lib setLowPassFilterBw(), Linux
// start_sampling): the filter is reinitialised to the current input (a simplification: the
// datasheet does not say what the filter does; docs/model-status.md), so a constant rate reads
// the same before and after; no transient from the old filter state with new coefficients.
TEST_CASE("imu3000: changing DLPF_CFG while running does not disturb a constant rate") {
    emu::test::McuHarness h;
    auto stim = constant_rate(30.0, -30.0, 0.0);
    Imu3000 g("gyro", h.diag, stim, quiet());
    h.run([&] {
        g.write_register(DLPF_FS, 0x03, h.now());  // 42 Hz at 1 kHz, FS 250
        h.wait_for(100, SC_MS);
        const std::int16_t want = static_cast<std::int16_t>(std::lround(30.0 * 131.0));
        CHECK(word(g.peek(0x1D, h.now()), g.peek(0x1E, h.now())) == want);
        for (std::uint8_t cfg : {0x01, 0x06, 0x04, 0x00, 0x02}) {
            g.write_register(DLPF_FS, cfg, h.now());
            int worst = 0;
            for (int i = 0; i < 40; ++i) {  // 40 samples after the change
                const sc_time t = g.next_sample_after(h.now());
                h.wait_until(t);
                worst = std::max(worst, std::abs(word(g.peek(0x1D, t), g.peek(0x1E, t)) - want));
            }
            CHECK_MESSAGE(worst <= 1, "DLPF_CFG " << int(cfg) << ": off by " << worst << " counts");
        }
    });
}

// USER_CTRL b4 is AUX_RD_LENG on this register block (MPL mpu3050.h BIT_AUX_RD_LENG 0x10; the
// MPL clears it with a read-modify-write): a writable bit, stored, not "reserved". Its effect
// (the aux burst length) is not modelled, which is said once at info level.
TEST_CASE("imu3000: USER_CTRL.AUX_RD_LENG is a stored bit, not a reserved one") {
    emu::test::McuHarness h;
    auto stim = constant_rate(0, 0, 0);
    Imu3000 g("gyro", h.diag, stim, quiet());
    h.run([&] {
        g.write_register(USER_CTRL, 0x10 | UC_FIFO_EN, h.now());
        CHECK(h.diag.count("gyro", "read-only-bits") == 0);
        CHECK(h.diag.count("gyro", "unmodelled-feature") == 1);
        CHECK(g.peek(USER_CTRL, h.now()) == (0x10 | UC_FIFO_EN));
        // The MPL's mpu_set_slave(): read, clear AUX_RD_LENG, write back.
        const std::uint8_t v = g.read_register(USER_CTRL, h.now());
        g.write_register(USER_CTRL, static_cast<std::uint8_t>(v & ~0x10), h.now());
        CHECK(g.peek(USER_CTRL, h.now()) == UC_FIFO_EN);
        CHECK(h.diag.errors() == 0);
        CHECK(h.diag.findings().size() == 1);
    });
}
