// MMA8451Q model against its datasheet (models/chips/mma8451q.hpp; facts and sources in
// docs/research/mma8451q-facts.md). Register and bus tests call the I2C bus with explicit
// times and never start the kernel; INT-pin tests run a SystemC thread as the host. Each
// TEST_CASE runs in its own process (ctest), so each may elaborate once.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "models/chips/mma8451q.hpp"
#include "models/core/diagnostics.hpp"
#include "models/core/i2c.hpp"
#include "models/core/net.hpp"

using namespace sc_core;
using emu::chips::Mma8451q;
using Bytes = std::vector<std::uint8_t>;

namespace {

constexpr std::uint8_t kAddr = 0x1D;  // SA0 = 1

// A host on the bus: every byte takes 25 us (a 400 kHz byte with its ACK is 22.5 us).
struct Host {
    emu::I2cBus& bus;
    std::uint8_t addr = kAddr;
    sc_time t = SC_ZERO_TIME;
    sc_time byte{25, SC_US};
    const sc_time& tick() { return t += byte; }
    bool write(std::uint8_t reg, const Bytes& data) {
        bus.start(tick());
        if (!bus.address(addr, false, tick())) {
            bus.stop(tick());
            return false;
        }
        bus.write(reg, tick());
        for (auto b : data) bus.write(b, tick());
        bus.stop(tick());
        return true;
    }
    bool write(std::uint8_t reg, std::uint8_t v) { return write(reg, Bytes{v}); }
    Bytes read(std::uint8_t reg, int n) {
        Bytes out;
        bus.start(tick());
        bus.address(addr, false, tick());
        bus.write(reg, tick());
        bus.start(tick());  // repeated START
        bus.address(addr, true, tick());
        for (int i = 0; i < n; ++i) {
            out.push_back(bus.read(tick()));
            bus.master_ack(i + 1 < n, t);
        }
        bus.stop(tick());
        return out;
    }
    std::uint8_t read1(std::uint8_t reg) { return read(reg, 1)[0]; }
    void at(const sc_time& x) { t = x; }
    void at_ms(double ms) { t = sc_time(ms, SC_MS); }
};

struct Bench {
    emu::Diagnostics diag;
    emu::I2cBus bus{"i2c", diag};
    emu::ImuStimulus stim;
    Mma8451q dev;
    Host host{bus};
    explicit Bench(emu::chips::Mma8451qConfig cfg = quiet(), const char* name = "acc")
        : dev(name, cfg, &diag) {
        bus.add_target(&dev);
        dev.set_stimulus(&stim);
    }
    static emu::chips::Mma8451qConfig quiet() {
        emu::chips::Mma8451qConfig c;
        c.noise = false;
        return c;
    }
    std::uint64_t findings(const char* code) const { return diag.count("mma8451q", code); }
};

std::int16_t counts14(std::uint8_t msb, std::uint8_t lsb) {
    return static_cast<std::int16_t>(static_cast<std::int16_t>((msb << 8) | lsb) >> 2);
}

// Samples at 100 Hz (DR = 011): the first 2/ODR + 1 ms = 21 ms after ACTIVE, then every 10 ms.
constexpr std::uint8_t kActive100Hz = 0x19;
double sample_ms(int k) { return 21.0 + 10.0 * k; }

// A ramp on X: sample k (100 Hz, activated at t = 0) reads X = 8 * (k + 1) counts at ±2 g.
emu::ImuStimulus ramp() {
    emu::ImuStimulus s;
    s.specific_force_g = [](double t_s) {
        const double k = std::round((t_s - 0.021) / 0.01);
        return Eigen::Vector3d((k + 1) * 8.0 / 4096.0, -0.25, 1.0);
    };
    return s;
}

// The test body as a SystemC thread (the host), for tests that need kernel time.
struct Body : sc_module {
    std::function<void()> f;
    SC_HAS_PROCESS(Body);
    Body(sc_module_name n, std::function<void()> fn) : sc_module(n), f(std::move(fn)) { SC_THREAD(main); }
    void main() {
        f();
        sc_stop();
    }
};
void run(std::function<void()> f) {
    new Body("body", std::move(f));
    sc_start(sc_time(1000, SC_SEC));
}

struct Edge {
    int level;
    sc_time t;
};

}  // namespace

TEST_CASE("mma8451q: reset values of the whole register map and WHO_AM_I 0x1A") {
    Bench b;
    const Bytes all = b.host.read(0x09, 0x31 - 0x09 + 1);  // 0x09..0x31, then wraps to 0x0D
    for (int a = 0x09; a <= 0x31; ++a) {
        const auto& ri = Mma8451q::reg_info(static_cast<std::uint8_t>(a));
        INFO("register 0x" << std::hex << a << " " << ri.name);
        CHECK(all[a - 0x09] == ri.reset);
    }
    CHECK(b.host.read1(Mma8451q::WHO_AM_I) == 0x1A);
    CHECK(b.host.read1(Mma8451q::PL_CFG) == 0x80);
    CHECK(b.host.read1(Mma8451q::PL_BF_ZCOMP) == 0x44);
    CHECK(b.host.read1(Mma8451q::P_L_THS_REG) == 0x84);
    CHECK(b.host.read1(Mma8451q::SYSMOD) == 0x00);  // STANDBY
    CHECK(b.host.read1(Mma8451q::CTRL_REG1) == 0x00);
    CHECK(b.host.read1(Mma8451q::STATUS) == 0x00);
    // Auto-increment wraps from OFF_Z (0x31) to WHO_AM_I (0x0D).
    const Bytes wrap = b.host.read(Mma8451q::OFF_Z, 2);
    CHECK(wrap[1] == 0x1A);
}

TEST_CASE("mma8451q: SA0 selects address 0x1C or 0x1D and the other address is NACKed") {
    emu::chips::Mma8451qConfig c0;
    c0.sa0 = false;
    Bench low(c0, "acc_low");
    CHECK(low.dev.address() == 0x1C);
    low.host.addr = 0x1C;
    CHECK(low.host.read1(Mma8451q::WHO_AM_I) == 0x1A);
    low.host.addr = 0x1D;
    CHECK_FALSE(low.host.write(Mma8451q::CTRL_REG1, 0x01));
    Bench high(Bench::quiet(), "acc_high");
    CHECK(high.dev.address() == 0x1D);
    CHECK(high.host.read1(Mma8451q::WHO_AM_I) == 0x1A);
}

TEST_CASE("mma8451q: configuration writes while ACTIVE are ignored and reported, ACTIVE itself is not") {
    Bench b;
    CHECK(b.host.write(Mma8451q::XYZ_DATA_CFG, 0x01));  // STANDBY: ±4 g accepted
    CHECK(b.host.read1(Mma8451q::XYZ_DATA_CFG) == 0x01);
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
    CHECK(b.host.read1(Mma8451q::SYSMOD) == 0x01);  // WAKE
    b.host.write(Mma8451q::XYZ_DATA_CFG, 0x02);
    CHECK(b.host.read1(Mma8451q::XYZ_DATA_CFG) == 0x01);
    b.host.write(Mma8451q::OFF_X, 0x10);
    CHECK(b.host.read1(Mma8451q::OFF_X) == 0x00);
    b.host.write(Mma8451q::CTRL_REG4, 0x01);
    CHECK(b.host.read1(Mma8451q::CTRL_REG4) == 0x00);
    CHECK(b.findings("config-ignored-active") == 3);
    // A new DR while ACTIVE stays: DR is not taken, and that is reported.
    b.host.write(Mma8451q::CTRL_REG1, 0x21);
    CHECK(b.host.read1(Mma8451q::CTRL_REG1) == kActive100Hz);
    CHECK(b.findings("config-ignored-active") == 4);
    // A new DR together with ACTIVE = 0 is the STANDBY selection (CTRL_REG1 note: "except for
    // STANDBY mode selection"): taken whole, silently (Linux mma8452_standby() does this).
    b.host.write(Mma8451q::CTRL_REG1, 0x20);
    CHECK(b.host.read1(Mma8451q::CTRL_REG1) == 0x20);
    CHECK(b.host.read1(Mma8451q::SYSMOD) == 0x00);
    CHECK(b.findings("config-ignored-active") == 4);
    // And CTRL_REG1 = 0x00 (Adafruit setDataRate()/setRange()) likewise.
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz | 0x04);
    b.host.write(Mma8451q::CTRL_REG1, 0x00);
    CHECK(b.host.read1(Mma8451q::CTRL_REG1) == 0x00);
    CHECK(b.findings("config-ignored-active") == 4);
    // F_SETUP and threshold registers may be written while ACTIVE (register note 3).
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
    b.host.write(Mma8451q::F_SETUP, 0x8A);
    CHECK(b.host.read1(Mma8451q::F_SETUP) == 0x8A);
    b.host.write(Mma8451q::FF_MT_THS, 0x11);
    CHECK(b.host.read1(Mma8451q::FF_MT_THS) == 0x11);
    CHECK(b.findings("config-ignored-active") == 4);
    // Read-only registers ignore writes, and say so.
    b.host.write(Mma8451q::WHO_AM_I, 0x55);
    CHECK(b.host.read1(Mma8451q::WHO_AM_I) == 0x1A);
    CHECK(b.findings("read-only-write") == 1);
}

TEST_CASE("mma8451q: turn-on time then one sample per ODR period, STATUS DR and OW bits") {
    Bench b;
    b.host.at_ms(0);
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);  // ACTIVE at 0.1 ms (4th byte)
    CHECK(b.dev.samples_by(sc_time(21.0, SC_MS)) == 0);
    CHECK(b.dev.samples_by(sc_time(21.2, SC_MS)) == 1);  // 2/ODR + 1 ms after ACTIVE
    b.host.at_ms(15);
    CHECK(b.host.read1(Mma8451q::STATUS) == 0x00);
    b.host.at_ms(22);
    CHECK(b.host.read1(Mma8451q::STATUS) == 0x0F);  // ZYXDR and X/Y/Z DR
    b.host.at_ms(42);  // two more samples, the first never read: overwrite
    CHECK(b.host.read1(Mma8451q::STATUS) == 0xFF);
    // Reading the MSBs clears DR and OW of each axis.
    b.host.read(Mma8451q::OUT_X_MSB, 1);
    CHECK(b.host.read1(Mma8451q::STATUS) == 0xEE);
    b.host.read(Mma8451q::OUT_X_MSB, 6);
    CHECK(b.host.read1(Mma8451q::STATUS) == 0x00);
    // 7-byte burst from STATUS, then the pointer wraps to STATUS again (F_MODE = 00).
    b.host.at_ms(52);
    const Bytes s = b.host.read(Mma8451q::STATUS, 8);
    CHECK(s[0] == 0x0F);
    CHECK(s[7] == 0x00);
}

TEST_CASE("mma8451q: 14-bit left-justified big-endian output, ±2/4/8 g sensitivity and saturation") {
    Bench b;
    b.stim.specific_force_g = [](double) { return Eigen::Vector3d(0.5, -0.25, 1.0); };
    const double fs_counts[3] = {4096, 2048, 1024};
    for (int fs = 0; fs < 3; ++fs) {
        b.host.write(Mma8451q::CTRL_REG1, 0x00);
        b.host.write(Mma8451q::XYZ_DATA_CFG, static_cast<std::uint8_t>(fs));
        b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
        b.host.t += sc_time(30, SC_MS);
        const Bytes d = b.host.read(Mma8451q::OUT_X_MSB, 6);
        CHECK(counts14(d[0], d[1]) == static_cast<int>(0.5 * fs_counts[fs]));
        CHECK(counts14(d[2], d[3]) == static_cast<int>(-0.25 * fs_counts[fs]));
        CHECK(counts14(d[4], d[5]) == static_cast<int>(1.0 * fs_counts[fs]));
        CHECK((d[1] & 0x03) == 0);  // LSB bits 1:0 read 0
    }
    // ±2 g: 1 g = 4096 counts = 0x4000 left-justified -> MSB 0x40, LSB 0x00.
    b.host.write(Mma8451q::CTRL_REG1, 0x00);
    b.host.write(Mma8451q::XYZ_DATA_CFG, 0x00);
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
    b.host.t += sc_time(30, SC_MS);
    Bytes d = b.host.read(Mma8451q::OUT_Z_MSB, 2);
    CHECK(d[0] == 0x40);
    CHECK(d[1] == 0x00);
    // Saturation at full scale: 3 g and -5 g at ±2 g.
    b.stim.specific_force_g = [](double) { return Eigen::Vector3d(3.0, -5.0, 1.0); };
    b.host.t += sc_time(10, SC_MS);
    d = b.host.read(Mma8451q::OUT_X_MSB, 4);
    CHECK(counts14(d[0], d[1]) == 8191);
    CHECK(counts14(d[2], d[3]) == -8192);
    // LNOISE limits the range to ±4 g even at ±8 g.
    b.stim.specific_force_g = [](double) { return Eigen::Vector3d(5.0, 3.0, 1.0); };
    b.host.write(Mma8451q::CTRL_REG1, 0x00);
    b.host.write(Mma8451q::XYZ_DATA_CFG, 0x02);
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz | 0x04);
    b.host.t += sc_time(30, SC_MS);
    d = b.host.read(Mma8451q::OUT_X_MSB, 4);
    CHECK(counts14(d[0], d[1]) == 4 * 1024 - 1);
    CHECK(counts14(d[2], d[3]) == 3 * 1024);
}

TEST_CASE("mma8451q: F_READ gives 8-bit MSB-only data and auto-increment skips the LSB registers") {
    Bench b;
    b.stim.specific_force_g = [](double) { return Eigen::Vector3d(0.5, -0.25, 1.0); };
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz | 0x02);
    b.host.t += sc_time(30, SC_MS);
    const Bytes d = b.host.read(Mma8451q::STATUS, 5);  // STATUS, X, Y, Z, then STATUS again
    CHECK(d[0] == 0x0F);
    CHECK(static_cast<std::int8_t>(d[1]) == 32);   // 0.5 g at 64 counts/g
    CHECK(static_cast<std::int8_t>(d[2]) == -16);
    CHECK(static_cast<std::int8_t>(d[3]) == 64);
    CHECK(d[4] == 0x00);  // wrapped to STATUS, DR cleared by the MSB reads
}

TEST_CASE("mma8451q: reading an MSB latches its LSB from the same sample") {
    Bench b;
    b.stim = ramp();
    b.host.at_ms(0);
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);  // ACTIVE at 0.1 ms: samples at 21.1 + 10k ms
    b.host.byte = sc_time(8, SC_MS);  // a very slow host: a new sample between MSB and LSB
    b.host.at_ms(6);
    const Bytes d = b.host.read(Mma8451q::OUT_X_MSB, 2);
    // The MSB is read at 54 ms (after sample 3), the LSB at 62 ms (after sample 4): both
    // belong to sample 3, X = 32 counts.
    CHECK(counts14(d[0], d[1]) == 8 * 4);
    // A random access to an LSB is reported.
    b.host.byte = sc_time(25, SC_US);
    b.host.read(Mma8451q::OUT_Y_LSB, 1);
    CHECK(b.findings("lsb-random-access") == 1);
}

TEST_CASE("mma8451q: fill mode FIFO fills to 32, sets F_OVF, loses newer samples, drains by 6xN bursts") {
    Bench b;
    b.stim = ramp();
    b.host.at_ms(0);
    b.host.write(Mma8451q::F_SETUP, 0x80);  // F_MODE = 10 fill
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
    b.host.at_ms(sample_ms(9) + 1);
    CHECK(b.host.read1(Mma8451q::STATUS) == 10);  // F_STATUS: F_CNT = 10
    b.host.at_ms(sample_ms(40) + 1);              // 41 samples taken: 32 kept, 9 lost
    CHECK(b.host.read1(Mma8451q::STATUS) == (0x80 | 32));
    CHECK(b.dev.fifo_overflows() == 9);
    // One burst of 6 x 5 bytes from 0x01 drains the 5 oldest samples, in order.
    const Bytes d = b.host.read(Mma8451q::OUT_X_MSB, 6 * 5);
    for (int i = 0; i < 5; ++i) {
        CHECK(counts14(d[6 * i], d[6 * i + 1]) == 8 * (i + 1));
        CHECK(counts14(d[6 * i + 2], d[6 * i + 3]) == -1024);
        CHECK(counts14(d[6 * i + 4], d[6 * i + 5]) == 4096);
    }
    CHECK(b.host.read1(Mma8451q::STATUS) == 27);  // F_OVF cleared once no longer full
    // The rest: 27 samples, the last one is sample 31 (the 32nd), samples 32..40 were lost.
    const Bytes r = b.host.read(Mma8451q::OUT_X_MSB, 6 * 27);
    CHECK(counts14(r[6 * 26], r[6 * 26 + 1]) == 8 * 32);
    CHECK(b.host.read1(Mma8451q::STATUS) == 0);
    // Reading the empty FIFO gives 0x00 and is reported.
    CHECK(b.host.read1(Mma8451q::OUT_X_MSB) == 0x00);
    CHECK(b.findings("fifo-read-empty") == 1);
}

TEST_CASE("mma8451q: circular FIFO keeps the newest 32 samples and flags overflow") {
    Bench b;
    b.stim = ramp();
    b.host.at_ms(0);
    b.host.write(Mma8451q::F_SETUP, 0x40);  // F_MODE = 01 circular
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
    b.host.at_ms(sample_ms(49) + 1);  // 50 samples: 0..17 overwritten, 18..49 kept
    CHECK(b.host.read1(Mma8451q::STATUS) == (0x80 | 32));
    const Bytes d = b.host.read(Mma8451q::OUT_X_MSB, 6 * 32);
    CHECK(counts14(d[0], d[1]) == 8 * 19);
    CHECK(counts14(d[6 * 31], d[6 * 31 + 1]) == 8 * 50);
    CHECK(b.host.read1(Mma8451q::STATUS) == 0x00);
    CHECK(b.dev.fifo_high_water() == 32);
    // 18 samples were overwritten: all counted (they are lost to the reader), reported once,
    // at info level (circular mode's defined behaviour), with the first one's time.
    CHECK(b.dev.fifo_overflows() == 18);
    CHECK(b.findings("fifo-overflow") == 1);
    REQUIRE(b.diag.findings().size() >= 1);
    bool seen = false;
    for (const auto& f : b.diag.findings())
        if (f.code == "fifo-overflow") {
            seen = true;
            CHECK(f.severity == emu::Severity::info);
            CHECK(std::abs(f.t.to_seconds() - sample_ms(32) / 1000) < 0.5e-3);  // sample 32 overwrote sample 0
        }
    CHECK(seen);
    // A new full spell after a read is reported again, once.
    b.host.at_ms(sample_ms(49 + 40) + 1);
    CHECK(b.host.read1(Mma8451q::STATUS) == (0x80 | 32));
    CHECK(b.dev.fifo_overflows() == 18 + 8);
    CHECK(b.findings("fifo-overflow") == 2);
}

TEST_CASE("mma8451q: trigger mode FIFO holds F_WMRK samples, then 32 - F_WMRK more after the trigger") {
    Bench b;
    b.stim = ramp();
    b.host.at_ms(0);
    b.host.write(Mma8451q::F_SETUP, 0xC8);  // F_MODE = 11 trigger, F_WMRK = 8
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
    b.host.at_ms(sample_ms(19) + 1);  // 20 samples: circular over 8, holds 12..19
    CHECK(b.host.read1(Mma8451q::STATUS) == 8);  // no trigger yet: F_WMRK_FLAG clear
    b.dev.trigger_event(sc_time(sample_ms(19) + 2, SC_MS));
    b.host.at_ms(sample_ms(60) + 1);  // 24 more accepted (20..43), then it stops
    CHECK(b.host.read1(Mma8451q::STATUS) == (0x80 | 0x40 | 32));
    const Bytes d = b.host.read(Mma8451q::OUT_X_MSB, 6 * 32);
    CHECK(counts14(d[0], d[1]) == 8 * 13);
    CHECK(counts14(d[6 * 31], d[6 * 31 + 1]) == 8 * 44);
}

TEST_CASE("mma8451q: FIFO flushed on STANDBY to ACTIVE and by F_MODE 00, direct mode change refused") {
    Bench b;
    b.host.at_ms(0);
    b.host.write(Mma8451q::F_SETUP, 0x80);
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
    b.host.at_ms(200);
    CHECK((b.host.read1(Mma8451q::STATUS) & 0x3F) == 18);
    b.host.write(Mma8451q::CTRL_REG1, 0x00);
    CHECK((b.host.read1(Mma8451q::STATUS) & 0x3F) == 18);  // kept in STANDBY
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
    CHECK((b.host.read1(Mma8451q::STATUS) & 0x3F) == 0);   // flushed on STANDBY -> ACTIVE
    b.host.t += sc_time(100, SC_MS);
    CHECK((b.host.read1(Mma8451q::STATUS) & 0x3F) > 0);
    b.host.write(Mma8451q::F_SETUP, 0x40);  // 10 -> 01 directly
    CHECK(b.host.read1(Mma8451q::F_SETUP) == 0x80);
    CHECK(b.findings("fifo-mode-change") == 1);
    b.host.write(Mma8451q::F_SETUP, 0x00);  // disabling flushes; register 0 is STATUS again
    b.host.at(b.dev.sample_time(b.dev.samples_by(b.host.t)) + sc_time(1, SC_US));  // just after a sample
    b.host.write(Mma8451q::F_SETUP, 0x80);
    CHECK((b.host.read1(Mma8451q::STATUS) & 0x3F) == 0);
}

TEST_CASE("mma8451q: watermark interrupt on INT1 with IPOL active high, cleared by reading F_STATUS") {
    Bench b;
    emu::Net int1("INT1", false, &b.diag);
    std::vector<Edge> edges;
    int1.listen([&](int level, const sc_time& t) { edges.push_back({level, t}); });
    b.dev.connect_int1(&int1);
    CHECK(int1.level() == 1);  // reset: IPOL = 0, push-pull, deasserted = high
    run([&] {
        b.host.at(sc_time_stamp());
        b.host.write(Mma8451q::CTRL_REG3, 0x02);  // IPOL = 1 (active high), push-pull
        b.host.write(Mma8451q::CTRL_REG4, 0x40);  // INT_EN_FIFO
        b.host.write(Mma8451q::CTRL_REG5, 0x40);  // FIFO -> INT1
        b.host.write(Mma8451q::F_SETUP, 0x8A);    // fill mode, F_WMRK = 10
        CHECK(int1.level() == 0);
        const sc_time t_act = b.host.t;
        b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
        wait(sc_time(200, SC_MS) - sc_time_stamp());
        // Asserted by the sample that made F_CNT = 10, with no bus access in between.
        REQUIRE(edges.size() >= 3);
        CHECK(edges.back().level == 1);
        CHECK(edges.back().t == b.dev.sample_time(9));
        CHECK(b.dev.sample_time(9) > t_act + sc_time(110, SC_MS));
        CHECK(b.dev.sample_time(9) < t_act + sc_time(112, SC_MS));
        b.host.at(sc_time_stamp());
        const std::uint8_t fs = b.host.read1(Mma8451q::STATUS);
        CHECK(fs == (0x40 | 18));
        CHECK(int1.level() == 0);  // SRC_FIFO cleared by the F_STATUS read
        CHECK(edges.back().t > sc_time(200, SC_MS));
        wait(sc_time(300, SC_MS) - sc_time_stamp());
        CHECK(int1.level() == 0);  // the watermark was passed, not reached again
        // Draining below the watermark and letting it fill again raises it again.
        b.host.at(sc_time_stamp());
        b.host.read(Mma8451q::OUT_X_MSB, 6 * 28);
        const sc_time drained = b.host.t;
        wait(sc_time(500, SC_MS) - sc_time_stamp());
        CHECK(int1.level() == 1);
        CHECK(edges.back().t > drained);
        CHECK(edges.back().t < drained + sc_time(101, SC_MS));
    });
    CHECK(b.diag.errors() == 0);
}

TEST_CASE("mma8451q: DRDY interrupt on INT2 open-drain active low, released when the data is read") {
    Bench b;
    emu::Net int2("INT2", true, &b.diag);  // pull-up on the board
    std::vector<Edge> edges;
    int2.listen([&](int level, const sc_time& t) { edges.push_back({level, t}); });
    b.dev.connect_int2(&int2);
    int reads = 0;
    run([&] {
        b.host.at(sc_time_stamp());
        b.host.write(Mma8451q::CTRL_REG3, 0x01);  // PP_OD = 1, IPOL = 0
        b.host.write(Mma8451q::CTRL_REG4, 0x01);  // INT_EN_DRDY, routed to INT2 (CTRL_REG5 = 0)
        b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
        for (int i = 0; i < 10; ++i) {
            // The host waits for the pin (an ISR on the falling edge), then reads 7 bytes.
            while (int2.level() != 0) wait(sc_time(50, SC_US));
            b.host.at(sc_time_stamp());
            b.host.read(Mma8451q::STATUS, 7);
            ++reads;
            CHECK(int2.level() == 1);  // released: the pull-up wins
            wait(b.host.t - sc_time_stamp());
        }
    });
    CHECK(reads == 10);
    int falls = 0;
    for (const auto& e : edges)
        if (e.level == 0) {
            CHECK(e.t == b.dev.sample_time(static_cast<std::uint64_t>(falls)));
            ++falls;
        }
    CHECK(falls >= 10);
}

TEST_CASE("mma8451q: noise per CTRL_REG2 oversampling mode follows the datasheet density and OSR table") {
    Bench b(emu::chips::Mma8451qConfig{});
    b.stim.specific_force_g = [](double) { return Eigen::Vector3d(0.0, 0.0, 1.0); };
    struct Mode {
        std::uint8_t mods;
        bool lnoise;
        int osr;  // at 50 Hz (Linux mma8452_os_ratio)
        double density_ug;
    };
    const Mode modes[] = {{0, false, 4, 126}, {1, false, 4, 126}, {2, false, 32, 126},
                          {3, false, 2, 126}, {2, true, 32, 99}};
    for (const auto& m : modes) {
        b.host.write(Mma8451q::CTRL_REG1, 0x00);
        b.host.write(Mma8451q::CTRL_REG2, m.mods);
        b.host.write(Mma8451q::CTRL_REG1, static_cast<std::uint8_t>(0x21 | (m.lnoise ? 0x04 : 0)));  // 50 Hz
        CHECK(b.dev.oversampling_ratio() == m.osr);
        const double expect_g = m.density_ug * 1e-6 * std::sqrt(200.0) * std::sqrt(4.0 / m.osr);
        CHECK(b.dev.noise_sigma_g() == doctest::Approx(expect_g).epsilon(1e-9));
        const int n = 20000;
        double s = 0, s2 = 0;
        for (int k = 0; k < n; ++k) {
            const double x = b.dev.sample_counts(static_cast<std::uint64_t>(k))[0];
            s += x;
            s2 += x * x;
        }
        const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
        INFO("MODS " << int(m.mods) << " LNOISE " << m.lnoise << " sd " << sd << " counts");
        CHECK(std::abs(mean) < 0.1);
        CHECK(sd == doctest::Approx(expect_g * 4096.0).epsilon(0.03));
    }
}

TEST_CASE("mma8451q: samples per second follow the chip clock error clock_ppm") {
    emu::chips::Mma8451qConfig c = Bench::quiet();
    c.clock_ppm = 100000;  // 10 % fast: 11 samples per 0.1 s tick, as the seed saw
    Bench b(c);
    b.host.at_ms(0);
    b.host.write(Mma8451q::F_SETUP, 0x40);
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
    b.host.at_ms(1000);
    b.host.read(Mma8451q::OUT_X_MSB, 6 * (b.host.read1(Mma8451q::STATUS) & 0x3F));  // drain
    int total = 0;
    for (int tick = 1; tick <= 10; ++tick) {
        b.host.at_ms(1000 + 100 * tick);
        const int n = b.host.read1(Mma8451q::STATUS) & 0x3F;
        CHECK(n >= 10);
        CHECK(n <= 12);
        total += n;
        b.host.read(Mma8451q::OUT_X_MSB, 6 * n);
    }
    CHECK(total >= 109);
    CHECK(total <= 111);
    emu::chips::Mma8451qConfig s = Bench::quiet();
    s.clock_ppm = -100000;  // 10 % slow: 9 per tick
    Bench slow(s, "acc_slow");
    slow.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
    const auto a = slow.dev.samples_by(sc_time(1, SC_SEC)), z = slow.dev.samples_by(sc_time(2, SC_SEC));
    CHECK(z - a == 90);
}

TEST_CASE("mma8451q: same seed gives identical bytes, another seed different noise") {
    auto bytes = [](std::uint64_t seed, const char* name) {
        emu::chips::Mma8451qConfig c;
        c.seed = seed;
        c.bias_g = Eigen::Vector3d(0.01, -0.02, 0.03);
        Bench b(c, name);
        b.host.write(Mma8451q::F_SETUP, 0x80);
        b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
        b.host.at_ms(400);
        return b.host.read(Mma8451q::OUT_X_MSB, 6 * 32);
    };
    const Bytes a = bytes(42, "acc_a"), b = bytes(42, "acc_b"), c = bytes(43, "acc_c");
    CHECK(a == b);
    CHECK(a != c);
}

TEST_CASE("mma8451q: offset registers add 2 mg per LSB before the output registers") {
    Bench b;
    b.stim.specific_force_g = [](double) { return Eigen::Vector3d(0.0, 0.0, 1.0); };
    b.host.write(Mma8451q::OFF_X, Bytes{0x10, 0xF0, 0x7F});  // +16, -16, +127 (burst write)
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
    b.host.t += sc_time(30, SC_MS);
    Bytes d = b.host.read(Mma8451q::OUT_X_MSB, 6);
    CHECK(counts14(d[0], d[1]) == 16 * 8);        // 8 counts per LSB at ±2 g
    CHECK(counts14(d[2], d[3]) == -16 * 8);
    CHECK(counts14(d[4], d[5]) == 4096 + 127 * 8);
    b.host.write(Mma8451q::CTRL_REG1, 0x00);
    b.host.write(Mma8451q::XYZ_DATA_CFG, 0x02);  // ±8 g: 2 counts per LSB
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
    b.host.t += sc_time(30, SC_MS);
    d = b.host.read(Mma8451q::OUT_X_MSB, 2);
    CHECK(counts14(d[0], d[1]) == 16 * 2);
}

TEST_CASE("mma8451q: software reset restores reset values, RST reads 1 while it boots, writes then are lost") {
    Bench b;
    b.host.write(Mma8451q::XYZ_DATA_CFG, 0x02);
    b.host.write(Mma8451q::F_SETUP, 0x8A);
    b.host.write(Mma8451q::CTRL_REG1, kActive100Hz);
    const sc_time rst_at = b.host.t + sc_time(100, SC_US);  // START, address, register, data: 4 x 25 us
    CHECK(b.host.write(Mma8451q::CTRL_REG2, 0x40));        // RST works while ACTIVE and is ACKed
    // The part answers while it boots: CTRL_REG2 reads RST = 1 (datasheet CTRL_REG2 RST bit:
    // de-asserted at the end of the boot), the registers already read their reset values.
    CHECK(b.host.read1(Mma8451q::CTRL_REG2) == 0x40);
    CHECK(b.host.read1(Mma8451q::XYZ_DATA_CFG) == 0x00);
    // A write now is ACKed but lost, and says which register and value.
    CHECK(b.host.write(Mma8451q::CTRL_REG1, 0x01));
    CHECK(b.findings("write-during-boot") == 1);
    bool named = false;
    for (const auto& f : b.diag.findings())
        if (f.code == "write-during-boot") {
            CHECK(f.severity == emu::Severity::warning);
            named = f.message.find("0x01 to CTRL_REG1") != std::string::npos;
        }
    CHECK(named);
    CHECK_FALSE(b.dev.active());
    // boot_time_s after the RST write, RST reads 0 and writes take again.
    b.host.at(rst_at + sc_time(b.dev.config().boot_time_s, SC_SEC));
    CHECK(b.host.read1(Mma8451q::CTRL_REG2) == 0x00);
    CHECK(b.host.read1(Mma8451q::XYZ_DATA_CFG) == 0x00);
    CHECK(b.host.read1(Mma8451q::F_SETUP) == 0x00);
    CHECK(b.host.read1(Mma8451q::CTRL_REG1) == 0x00);
    CHECK(b.host.read1(Mma8451q::PL_CFG) == 0x80);
    CHECK(b.host.read1(Mma8451q::SYSMOD) == 0x00);
    CHECK(b.host.write(Mma8451q::CTRL_REG1, 0x01));
    CHECK(b.dev.active());
    CHECK(b.findings("write-during-boot") == 1);
    CHECK(b.findings("reset-busy") == 0);
}

TEST_CASE("mma8451q: bytes after RST in the same transaction are NACKed, power-up boot NACKs the address") {
    Bench b;
    b.host.bus.start(b.host.tick());
    CHECK(b.host.bus.address(kAddr, false, b.host.tick()));
    CHECK(b.host.bus.write(Mma8451q::CTRL_REG2, b.host.tick()));
    CHECK(b.host.bus.write(0x40, b.host.tick()));         // RST
    CHECK_FALSE(b.host.bus.write(0x07, b.host.tick()));   // CTRL_REG3: the interface was reset
    b.host.bus.stop(b.host.tick());
    CHECK(b.findings("write-during-boot") == 1);
    b.host.at_ms(5);
    CHECK(b.host.read1(Mma8451q::CTRL_REG3) == 0x00);
    // After a supply dropout the part does not answer until it has booted.
    b.dev.power_cycle(sc_time(10, SC_MS));
    b.host.at(sc_time(10, SC_MS));
    CHECK_FALSE(b.host.write(Mma8451q::CTRL_REG1, 0x01));
    CHECK(b.findings("reset-busy") == 1);
    b.host.at(sc_time(11, SC_MS));
    CHECK(b.host.write(Mma8451q::CTRL_REG1, 0x01));
}

TEST_CASE("mma8451q: a register read after STOP instead of a repeated START returns 0x00 and is reported") {
    Bench b;
    // Correct: pointer, repeated START, read (datasheet 5.11.1).
    CHECK(b.host.read1(Mma8451q::WHO_AM_I) == 0x1A);
    CHECK(b.findings("read-without-repeated-start") == 0);
    // Pointer written in its own transaction, STOP, then START + read: 0x00 (NXP forum answer).
    b.host.bus.start(b.host.tick());
    CHECK(b.host.bus.address(kAddr, false, b.host.tick()));
    CHECK(b.host.bus.write(Mma8451q::WHO_AM_I, b.host.tick()));
    b.host.bus.stop(b.host.tick());
    b.host.bus.start(b.host.tick());
    CHECK(b.host.bus.address(kAddr, true, b.host.tick()));
    CHECK(b.host.bus.read(b.host.tick()) == 0x00);
    b.host.bus.master_ack(false, b.host.t);
    b.host.bus.stop(b.host.tick());
    CHECK(b.findings("read-without-repeated-start") == 1);
    // The combined format works again afterwards.
    CHECK(b.host.read1(Mma8451q::WHO_AM_I) == 0x1A);
    CHECK(b.findings("read-without-repeated-start") == 1);
}

TEST_CASE("mma8451q: embedded functions read back and enabling one is reported as unmodelled") {
    Bench b;
    const std::uint8_t regs[] = {Mma8451q::PL_CFG, Mma8451q::FF_MT_CFG, Mma8451q::TRANSIENT_CFG,
                                 Mma8451q::PULSE_CFG};
    const std::uint8_t vals[] = {0xC0, 0xF8, 0x1E, 0x55};
    for (int i = 0; i < 4; ++i) {
        b.host.write(regs[i], vals[i]);
        CHECK(b.host.read1(regs[i]) == vals[i]);
    }
    b.host.write(Mma8451q::CTRL_REG2, 0x04);  // SLPE
    b.host.write(Mma8451q::ASLP_COUNT, 0x20);
    CHECK(b.host.read1(Mma8451q::ASLP_COUNT) == 0x20);
    b.host.write(Mma8451q::CTRL_REG1, 0xC0);  // ASLP_RATE = 1.56 Hz reads back
    CHECK(b.host.read1(Mma8451q::CTRL_REG1) == 0xC0);
    CHECK(b.findings("unmodelled-feature") == 5);
    CHECK(b.host.read1(Mma8451q::PL_STATUS) == 0x00);
    // Reserved registers read 0 and ignore writes, both noted.
    CHECK(b.host.read1(0x07) == 0x00);
    b.host.write(0x19, 0x12);
    CHECK(b.findings("reserved-write") == 1);
}
