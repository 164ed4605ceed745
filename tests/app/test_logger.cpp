// The logger firmware (firmware/app, issue #5) on the IMU board: flash layout decoded here,
// independently of the firmware, against docs/formats.md; the UART commands r, e, s, t; the
// transfer's lengths and CRCs; a full region; a software reset with and without the seed's
// erase-at-start; the seed's page-per-sample write scheme (page wraps); the aux jumper; clock
// errors; determinism.
#include <doctest/doctest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "emu/board/imu_board.hpp"
#include "support/fw_harness.hpp"
#include "support/scratch.hpp"

using emu::board::AccelBus;
using emu::board::ImuBoard;
using emu::board::ImuBoardConfig;
using emu::test::FwHarness;

namespace {

constexpr std::uint32_t kGyroStart = 0x000000, kGyroEnd = 0x400000, kAccelStart = 0x400001, kAccelEnd = 0x800000;

struct Tick {
    std::uint32_t number;
    int count;
    bool lost;
    std::uint32_t at;  // address of the tick record
};
using Sample = std::array<std::uint8_t, 6>;

struct Gap {
    std::uint32_t counts;      // Timer1 counts not recorded; 0xFFFFFFFF = unknown (a reset)
    std::uint32_t before_tick; // index into ticks of the tick it precedes
};

struct Event {
    std::uint8_t cause;
    std::uint32_t detail;       // 24 bits
    std::uint32_t before_tick;  // index into ticks of the tick it precedes
};

struct Region {
    std::vector<Tick> ticks;
    std::vector<Gap> gaps;
    std::vector<Event> events;
    std::vector<std::vector<Sample>> samples;  // per tick
    std::uint32_t end = 0;                     // first erased tick position (or the region end)
    bool ok = true;                            // every tick record valid
};

// docs/formats.md: tick record A5, tick (24-bit BE), count (b5..0) | open (b6, 0 once
// committed) | lost (b7), checksum (all six bytes sum to 0 mod 256); then count 6-byte
// samples. Gap record A6, 32-bit BE Timer1 counts, checksum. Event record A7, cause, 24-bit BE
// detail, checksum. 6 x FF at a step position ends.
Region decode(const std::vector<std::uint8_t>& img, std::uint32_t start, std::uint32_t end) {
    Region r;
    std::uint32_t p = start;
    while (p + 6 <= end) {
        bool erased = true;
        unsigned sum = 0;
        for (int i = 0; i < 6; ++i) {
            erased = erased && img[p + i] == 0xFF;
            sum += img[p + i];
        }
        if (erased) break;
        if (img[p] == 0xA6 && (sum & 0xFF) == 0) {
            r.gaps.push_back({static_cast<std::uint32_t>(img[p + 1]) << 24 | static_cast<std::uint32_t>(img[p + 2]) << 16 |
                                  static_cast<std::uint32_t>(img[p + 3]) << 8 | img[p + 4],
                              static_cast<std::uint32_t>(r.ticks.size())});
            p += 6;
            continue;
        }
        if (img[p] == 0xA7 && (sum & 0xFF) == 0) {
            r.events.push_back({img[p + 1],
                                static_cast<std::uint32_t>(img[p + 2]) << 16 | static_cast<std::uint32_t>(img[p + 3]) << 8 | img[p + 4],
                                static_cast<std::uint32_t>(r.ticks.size())});
            p += 6;
            continue;
        }
        if (img[p] != 0xA5 || (sum & 0xFF) != 0 || (img[p + 4] & 0x40) != 0) {
            r.ok = false;
            break;
        }
        Tick t{static_cast<std::uint32_t>(img[p + 1] << 16 | img[p + 2] << 8 | img[p + 3]), img[p + 4] & 0x3F,
               (img[p + 4] & 0x80) != 0, p};
        p += 6;
        std::vector<Sample> s;
        for (int k = 0; k < t.count && p + 6 <= end; ++k, p += 6) {
            Sample x{};
            for (int i = 0; i < 6; ++i) x[i] = img[p + i];
            s.push_back(x);
        }
        r.ticks.push_back(t);
        r.samples.push_back(s);
    }
    r.end = p;
    return r;
}

std::int16_t axis(const Sample& s, int a) { return static_cast<std::int16_t>(s[2 * a] << 8 | s[2 * a + 1]); }

std::uint64_t findings(const FwHarness& h, const std::string& code) {
    std::uint64_t n = 0;
    for (const auto& f : h.diag.findings()) n += f.code == code;
    return n;
}

std::string uart_text(const ImuBoard& b) {
    std::string s;
    for (const auto& byte : b.pc->received()) s.push_back(static_cast<char>(byte.data));
    return s;
}

void send(ImuBoard& b, double t, const std::string& cmd) {
    b.pc->send_at(sc_core::sc_time(t, sc_core::SC_SEC), std::string("\0", 1) + cmd);
}

// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, MSB first, no final XOR ("123456789" -> 29B1).
std::uint16_t crc16(const std::uint8_t* d, std::size_t n) {
    std::uint16_t c = 0xFFFF;
    for (std::size_t i = 0; i < n; ++i) {
        c = static_cast<std::uint16_t>(c ^ (d[i] << 8));
        for (int k = 0; k < 8; ++k) c = static_cast<std::uint16_t>(c & 0x8000 ? (c << 1) ^ 0x1021 : c << 1);
    }
    return c;
}

struct Section {
    bool ok = false;
    std::vector<std::uint8_t> data;
    std::uint16_t crc = 0;
};

std::uint32_t be32(const std::string& s, std::size_t p) {
    const auto u = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[i])); };
    return u(p) << 24 | u(p + 1) << 16 | u(p + 2) << 8 | u(p + 3);
}
std::uint16_t be16(const std::string& s, std::size_t p) {
    return static_cast<std::uint16_t>(static_cast<std::uint8_t>(s[p]) << 8 | static_cast<std::uint8_t>(s[p + 1]));
}
std::uint16_t crc16(const std::string& s, std::size_t p, std::size_t n) {
    return crc16(reinterpret_cast<const std::uint8_t*>(s.data()) + p, n);
}

// LOG1 (logger_norecovery): 'G' len data crc.
std::size_t parse_section1(const std::string& s, std::size_t p, char tag, Section& out) {
    if (p + 5 > s.size() || s[p] != tag) return std::string::npos;
    const std::uint32_t len = be32(s, p + 1);
    p += 5;
    if (p + len + 2 > s.size()) return std::string::npos;
    out.data.assign(s.begin() + static_cast<long>(p), s.begin() + static_cast<long>(p + len));
    p += len;
    out.crc = be16(s, p);
    out.ok = out.crc == crc16(out.data.data(), out.data.size());
    return p + 2;
}

// LOG2 (docs/formats.md): header tag, start, len, CRC over those 9 bytes; then blocks 5A C3 tag
// addr(4) n(2) data CRC (over tag..data), each ending at a 256-byte page boundary or the end.
std::size_t parse_section2(const std::string& s, std::size_t p, char tag, Section& out) {
    if (p + 11 > s.size() || s[p] != tag) return std::string::npos;
    const std::uint32_t start = be32(s, p + 1), len = be32(s, p + 5);
    out.ok = crc16(s, p, 9) == be16(s, p + 9);
    p += 11;
    for (std::uint32_t addr = start; addr < start + len;) {
        const std::uint32_t n = std::min(256 - addr % 256, start + len - addr);
        if (p + 11 + n > s.size()) return std::string::npos;
        const bool head = static_cast<std::uint8_t>(s[p]) == 0x5A && static_cast<std::uint8_t>(s[p + 1]) == 0xC3 &&
                          s[p + 2] == tag && be32(s, p + 3) == addr && be16(s, p + 7) == n;
        out.ok = out.ok && head && crc16(s, p + 2, 7 + n) == be16(s, p + 9 + n);
        out.data.insert(out.data.end(), s.begin() + static_cast<long>(p + 9), s.begin() + static_cast<long>(p + 9 + n));
        p += 11 + n;
        addr += n;
    }
    return p;
}

struct Transfer {
    bool complete = false;
    bool log2 = false;
    Section gyro, accel;
};

// "LOG1"|"LOG2" section('G') "ACCEL\n" section('A') "END\r\n", the first from text[from].
Transfer parse_transfer(const std::string& s, std::size_t from = 0) {
    Transfer t;
    std::size_t p = std::min(s.find("LOG1", from), s.find("LOG2", from));
    if (p == std::string::npos) return t;
    t.log2 = s[p + 3] == '2';
    const auto section = t.log2 ? parse_section2 : parse_section1;
    p = section(s, p + 4, 'G', t.gyro);
    if (p == std::string::npos || s.compare(p, 6, "ACCEL\n") != 0) return t;
    p = section(s, p + 6, 'A', t.accel);
    if (p == std::string::npos) return t;
    t.complete = s.compare(p, 5, "END\r\n") == 0;
    return t;
}

std::vector<std::uint8_t> slice(const std::vector<std::uint8_t>& img, std::uint32_t a, std::uint32_t b) {
    return {img.begin() + a, img.begin() + b};
}

// Common checks of a healthy recording: both regions parse, the same tick numbers in order,
// about 10 samples per tick, accelerometer +1 g on Z, no flash hazards, no errors.
// `restart`: a tick that, like the first, holds a sensor restart (after `s` then `r`, the
// sensors come out of standby and the MMA8451Q's turn-on time costs it a sample or two).
void check_recording(const FwHarness& h, const ImuBoard& board, const Region& g, const Region& a,
                     std::size_t restart = 0) {
    CHECK(g.ok);
    CHECK(a.ok);
    REQUIRE(g.ticks.size() == a.ticks.size());
    for (std::size_t i = 0; i < g.ticks.size(); ++i) {
        CHECK(g.ticks[i].number == a.ticks[i].number);
        if (i) CHECK(g.ticks[i].number == g.ticks[i - 1].number + 1);
    }
    for (std::size_t i = 1; i < a.ticks.size(); ++i) {  // the first tick holds the sensors' start
        if (restart && i == restart) continue;
        CHECK(a.ticks[i].count >= 9);
        CHECK(a.ticks[i].count <= 11);
        CHECK(g.ticks[i].count >= 9);
        CHECK(g.ticks[i].count <= 11);
        for (const auto& s : a.samples[i]) CHECK(std::abs(axis(s, 2) / 4 - 4096) < 100);  // +1 g = 4096 counts at +-2 g
        for (const auto& s : g.samples[i]) CHECK(std::abs(axis(s, 2)) < 200);  // at rest: a few LSB
    }
    CHECK(board.flash.hazard_count() == 0);
    CHECK(findings(h, "page-wrap") == 0);
    CHECK(findings(h, "fifo-leave-one-word") == 0);
    CHECK(findings(h, "prescale-1-1") == 0);
    CHECK(h.diag.errors() == 0);
}

}  // namespace

TEST_CASE("logger: 2 s at rest - one tick record and about 10 samples per sensor per 0.1 s, no flash hazard") {
    FwHarness h("logger");
    emu::ImuStimulus at_rest;
    ImuBoard board(*h.mcu, h.diag, h.trace, at_rest, ImuBoardConfig{});
    h.run_for(2.05);
    const auto& img = board.flash.image();
    const Region g = decode(img, kGyroStart, kGyroEnd), a = decode(img, kAccelStart, kAccelEnd);
    CHECK(g.ticks.size() == 20);
    check_recording(h, board, g, a);
    CHECK(g.ticks.at(0).number == 0);
    CHECK(g.ticks.at(0).at == kGyroStart);
    CHECK(a.ticks.at(0).at == kAccelStart);
    // Accelerometer samples: 14-bit left-justified, the two low bits of each LSB are 0.
    for (const auto& t : a.samples)
        for (const auto& s : t) CHECK((s[1] & 3) + (s[3] & 3) + (s[5] & 3) == 0);
    CHECK(h.global<std::uint32_t>("logger_ticks_written") == 20);
    CHECK(uart_text(board).find("logger\r\n") == 0);
    CHECK(h.mcu->cpu.stats().sleep.to_seconds() > 1.5);  // sleeps between ticks
}

TEST_CASE("logger: clock errors give 11 accelerometer and 9 gyro samples per tick") {
    FwHarness h("logger");
    emu::ImuStimulus at_rest;
    ImuBoardConfig cfg;
    cfg.accel.clock_ppm = 100000;     // 10 % fast: 110 Hz
    cfg.gyro.clock_ppm_pll = -100000; // 10 % slow: 90 Hz
    ImuBoard board(*h.mcu, h.diag, h.trace, at_rest, cfg);
    h.run_for(2.05);
    const Region g = decode(board.flash.image(), kGyroStart, kGyroEnd);
    const Region a = decode(board.flash.image(), kAccelStart, kAccelEnd);
    REQUIRE(g.ticks.size() == 20);
    int sa = 0, sg = 0;
    for (std::size_t i = 1; i < g.ticks.size(); ++i) {
        sa += a.ticks[i].count;
        sg += g.ticks[i].count;
        CHECK(a.ticks[i].count >= 10);
        CHECK(a.ticks[i].count <= 12);
        CHECK(g.ticks[i].count >= 8);
        CHECK(g.ticks[i].count <= 10);
    }
    CHECK(sa == doctest::Approx(19 * 11).epsilon(0.03));
    CHECK(sg == doctest::Approx(19 * 9).epsilon(0.03));
    CHECK(board.flash.hazard_count() == 0);
}

TEST_CASE("logger: the log survives a software reset and recording continues after it") {
    FwHarness h("logger_test_reset");  // RESET() at tick 20 of the first boot
    emu::ImuStimulus at_rest;
    ImuBoard board(*h.mcu, h.diag, h.trace, at_rest, ImuBoardConfig{});
    h.run_for(4.05);
    const Region g = decode(board.flash.image(), kGyroStart, kGyroEnd);
    const Region a = decode(board.flash.image(), kAccelStart, kAccelEnd);
    CHECK(g.ok);
    CHECK(a.ok);
    REQUIRE(g.ticks.size() >= 38);  // ~40 ticks minus the restart's
    CHECK(g.ticks.front().number == 0);
    for (std::size_t i = 1; i < g.ticks.size(); ++i) CHECK(g.ticks[i].number == g.ticks[i - 1].number + 1);
    CHECK(a.ticks.size() == g.ticks.size());
    CHECK(h.global<std::uint32_t>("logger_ticks_written") + 20 == g.ticks.size());  // this boot's + the first's
    // The reboot is a gap of unknown length before tick 20, in both regions (formats.md).
    for (const Region* r : {&g, &a}) {
        REQUIRE(r->gaps.size() == 1);
        CHECK(r->gaps[0].counts == 0xFFFFFFFFu);
        CHECK(r->gaps[0].before_tick == 20);
    }
    CHECK(board.flash.hazard_count() == 0);
    CHECK(h.diag.errors() == 0);
}

TEST_CASE("logger: events queued in a tick are written before its tick record in both regions, the excess as one count") {
    FwHarness h("logger_test_events");  // six events queued at tick 5, and a software reset at tick 8
    emu::ImuStimulus at_rest;
    ImuBoard board(*h.mcu, h.diag, h.trace, at_rest, ImuBoardConfig{});
    h.run_for(1.55);
    const Region g = decode(board.flash.image(), kGyroStart, kGyroEnd);
    const Region a = decode(board.flash.image(), kAccelStart, kAccelEnd);
    CHECK(g.ok);
    CHECK(a.ok);
    REQUIRE(g.ticks.size() >= 12);
    for (std::size_t i = 1; i < g.ticks.size(); ++i) CHECK(g.ticks[i].number == g.ticks[i - 1].number + 1);
    for (const Region* r : {&g, &a}) {
        // Four events (LOGGER_EVENTS_PER_TICK), then EV_DROPPED (0x01) counting the other two.
        REQUIRE(r->events.size() == 5);
        for (std::uint32_t k = 0; k < 4; ++k) {
            CHECK(r->events[k].cause == 0x0F);
            CHECK(r->events[k].detail == 0x100000 + k);
            CHECK(r->events[k].before_tick == 5);
        }
        CHECK(r->events[4].cause == 0x01);
        CHECK(r->events[4].detail == 2);
        CHECK(r->events[4].before_tick == 5);
        // The samples after them are whole: about 9 / 11 per tick.
        CHECK(r->ticks[5].count >= 8);
        // The reset: a gap of unknown length before tick 8, and nothing queued is carried over.
        REQUIRE(r->gaps.size() == 1);
        CHECK(r->gaps[0].before_tick == 8);
    }
    CHECK(board.flash.hazard_count() == 0);
    CHECK(h.diag.errors() == 0);
}

TEST_CASE("logger: with the seed's erase at start the log before a software reset is lost") {
    FwHarness h("logger_test_reset", {{"erase_at_start", 1}});
    emu::ImuStimulus at_rest;
    ImuBoard board(*h.mcu, h.diag, h.trace, at_rest, ImuBoardConfig{});
    h.run_for(4.05);
    const Region g = decode(board.flash.image(), kGyroStart, kGyroEnd);
    CHECK(g.ok);
    REQUIRE(!g.ticks.empty());
    CHECK(g.ticks.front().number == 0);
    CHECK(g.ticks.size() == h.global<std::uint32_t>("logger_ticks_written"));  // only the second boot's
    CHECK(g.ticks.size() < 22);
}

TEST_CASE("logger: t transfers both sections whose lengths and CRCs match the flash") {
    FwHarness h("logger");
    emu::ImuStimulus at_rest;
    ImuBoard board(*h.mcu, h.diag, h.trace, at_rest, ImuBoardConfig{});
    send(board, 1.02, "t");
    h.run_for(4.0);
    const auto& img = board.flash.image();
    const Region g = decode(img, kGyroStart, kGyroEnd), a = decode(img, kAccelStart, kAccelEnd);
    check_recording(h, board, g, a);
    CHECK(g.ticks.size() == 10);  // t stops recording
    const Transfer t = parse_transfer(uart_text(board));
    REQUIRE(t.complete);
    CHECK(t.log2);  // docs/formats.md: the logger's transfer is LOG2, a CRC per block
    CHECK(t.gyro.ok);
    CHECK(t.accel.ok);
    CHECK(t.gyro.data == slice(img, kGyroStart, g.end));
    CHECK(t.accel.data == slice(img, kAccelStart, a.end));
    CHECK(h.global<std::uint32_t>("logger_transfers") == 1);
    CHECK(board.pc->framing_errors() == 0);
    CHECK(findings(h, "rx-lost-asleep") == 0);
}

TEST_CASE("logger: s stops recording, r restarts it, e erases the flash") {
    FwHarness h("logger");
    emu::ImuStimulus at_rest;
    ImuBoard board(*h.mcu, h.diag, h.trace, at_rest, ImuBoardConfig{});
    send(board, 1.02, "s");
    send(board, 2.02, "r");
    h.run_for(2.55);
    {
        const Region g = decode(board.flash.image(), kGyroStart, kGyroEnd);
        const Region a = decode(board.flash.image(), kAccelStart, kAccelEnd);
        check_recording(h, board, g, a, 10);
        CHECK(g.ticks.size() == 15);  // 10 before s, 5 after r; numbers continue
        CHECK(a.ticks[10].count >= 7);  // the restart tick: the accelerometer's turn-on time
        CHECK(g.ticks.back().number == 14);
        // The 1 s stop is a gap record before tick 10, in both regions: the r at ~2.02 s
        // restarts Timer1, tick 10 comes one period after it, and tick 9 was at ~1.0 s.
        for (const Region* r : {&g, &a}) {
            REQUIRE(r->gaps.size() == 1);
            CHECK(r->gaps[0].before_tick == 10);
            CHECK(r->gaps[0].counts / 32768.0 > 0.95);
            CHECK(r->gaps[0].counts / 32768.0 < 1.10);
        }
        CHECK(g.gaps[0].counts == a.gaps[0].counts);
    }
    send(board, 2.6, "e");
    h.run_for(0.5);  // to 3.05 s
    const Region g = decode(board.flash.image(), kGyroStart, kGyroEnd);
    const Region a = decode(board.flash.image(), kAccelStart, kAccelEnd);
    REQUIRE(!g.ticks.empty());
    CHECK(g.ticks.front().number == 0);  // erased, numbering restarts, still recording
    CHECK(g.ticks.size() >= 3);
    CHECK(g.ticks.size() <= 5);
    CHECK(a.ticks.size() == g.ticks.size());
    const std::string u = uart_text(board);
    CHECK(u.find("OK s\r\n") != std::string::npos);
    CHECK(u.find("OK r\r\n") != std::string::npos);
    CHECK(u.find("OK e\r\n") != std::string::npos);
    CHECK(board.flash.hazard_count() == 0);
    CHECK(h.diag.errors() == 0);
}

TEST_CASE("logger: commands arriving mid-transfer abort it and run - s stops, t restarts a complete transfer") {
    FwHarness h("logger");
    emu::ImuStimulus at_rest;
    ImuBoard board(*h.mcu, h.diag, h.trace, at_rest, ImuBoardConfig{});
    send(board, 1.02, "t");
    send(board, 1.5, "t");  // the first transfer (~1.4 kB at 9600 baud, 1.5 s) is still running
    send(board, 6.0, "t");
    send(board, 6.5, "s");
    h.run_for(8.0);
    const std::string u = uart_text(board);
    const auto first_abort = u.find("\r\nABORT\r\n");
    REQUIRE(first_abort != std::string::npos);
    const Transfer t = parse_transfer(u, first_abort);  // the restarted one
    REQUIRE(t.complete);
    CHECK(t.gyro.ok);
    CHECK(t.accel.ok);
    const auto& img = board.flash.image();
    const Region g = decode(img, kGyroStart, kGyroEnd);
    CHECK(t.gyro.data == slice(img, kGyroStart, g.end));
    CHECK(h.global<std::uint32_t>("logger_aborts") == 2);
    CHECK(h.global<std::uint32_t>("logger_transfers") == 1);
    CHECK(u.rfind("\r\nABORT\r\nOK s\r\n") != std::string::npos);
    CHECK(h.diag.errors() == 0);
}

TEST_CASE("logger: a full region stops recording cleanly and says so") {
    FwHarness h("logger_test_small");  // gyro [0, 0x800), accel [0x1001, 0x1801)
    emu::ImuStimulus at_rest;
    ImuBoard board(*h.mcu, h.diag, h.trace, at_rest, ImuBoardConfig{});
    h.run_for(4.5);
    const auto& img = board.flash.image();
    const Region g = decode(img, 0x0, 0x800), a = decode(img, 0x1001, 0x1801);
    check_recording(h, board, g, a);
    CHECK(g.ticks.size() >= 25);
    CHECK(g.ticks.size() <= 32);
    CHECK(g.end <= 0x800);
    CHECK(a.end <= 0x1801);
    CHECK(0x800 - g.end < 6 * 12);  // stopped because the next tick would not fit
    for (std::uint32_t p = 0x800; p < 0x1001; ++p) REQUIRE(img[p] == 0xFF);  // nothing outside the regions
    for (std::uint32_t p = 0x1801; p < 0x2000; ++p) REQUIRE(img[p] == 0xFF);
    CHECK(h.global<std::uint8_t>("logger_state") == 2);
    CHECK(uart_text(board).find("FULL\r\n") != std::string::npos);
}

TEST_CASE("logger: the seed's page program per sample wraps records inside pages") {
    FwHarness h("logger", {{"flash_write", 1}});  // page_per_sample
    emu::ImuStimulus at_rest;
    ImuBoard board(*h.mcu, h.diag, h.trace, at_rest, ImuBoardConfig{});
    h.run_for(2.05);
    CHECK(findings(h, "page-wrap") > 0);
    bool wrap = false;
    for (const auto& z : board.flash.hazards()) wrap = wrap || z.code == "page-wrap";
    CHECK(wrap);
}

TEST_CASE("logger: accelerometer through the gyro's aux master (J2/J3 2-3)") {
    FwHarness h("logger", {{"accel_bus", 1}});  // gyro_aux
    emu::ImuStimulus at_rest;
    ImuBoardConfig cfg;
    cfg.accel_bus = AccelBus::gyro_aux;
    ImuBoard board(*h.mcu, h.diag, h.trace, at_rest, cfg);
    h.run_for(2.05);
    const auto& img = board.flash.image();
    const Region g = decode(img, kGyroStart, kGyroEnd), a = decode(img, kAccelStart, kAccelEnd);
    REQUIRE(g.ticks.size() == 20);
    for (std::size_t i = 0; i < g.ticks.size(); ++i) CHECK(a.ticks[i].count == g.ticks[i].count);
    check_recording(h, board, g, a);
    // The aux words lag (formats.md): the records before the aux master has read a converted
    // MMA8451Q sample are zeros - one for the lag, two more for the MMA8451Q's turn-on (the
    // first conversion 2/ODR + 1 ms after ACTIVE) - then none: every later record is +1 g.
    std::size_t zeros = 0;
    while (zeros < a.samples[0].size() && a.samples[0][zeros] == Sample{}) ++zeros;
    CHECK(zeros == 3);
    for (std::size_t i = zeros; i < a.samples[0].size(); ++i)
        CHECK(std::abs(axis(a.samples[0][i], 2) / 4 - 4096) < 100);
}

// Determinism: the test runs itself twice as a child process (the helper case below does the
// run when LOGGER_DET_OUT is set) and compares flash image and UART bytes.
TEST_CASE("logger: determinism helper - records flash and UART to LOGGER_DET_OUT") {
    const char* out = std::getenv("LOGGER_DET_OUT");
    if (!out) return;
    FwHarness h("logger");
    emu::ImuStimulus moving;
    moving.angular_rate_dps = [](double t) { return Eigen::Vector3d(30.0 * std::sin(3.0 * t), 10.0, -5.0 * t); };
    ImuBoard board(*h.mcu, h.diag, h.trace, moving, ImuBoardConfig{});
    send(board, 1.02, "t");
    h.run_for(3.0);
    std::ofstream f(out, std::ios::binary);
    const auto& img = board.flash.image();
    f.write(reinterpret_cast<const char*>(img.data()), 0x10000);
    f.write(reinterpret_cast<const char*>(img.data() + kAccelStart - 1), 0x10000);
    const std::string u = uart_text(board);
    f << u;
}

TEST_CASE("logger: two runs give identical flash and UART output") {
    std::ifstream self("/proc/self/cmdline", std::ios::binary);
    std::string exe;
    std::getline(self, exe, '\0');
    const std::string dir = (emu::test::scratch_folder("logger-det")).string();
    std::vector<std::string> files;
    for (int i = 0; i < 2; ++i) {
        const std::string f = dir + "_" + std::to_string(i) + ".bin";
        const std::string cmd = "LOGGER_DET_OUT=" + f + " '" + exe +
                                "' '-tc=logger: determinism helper*' > /dev/null 2>&1";
        REQUIRE(std::system(cmd.c_str()) == 0);
        files.push_back(f);
    }
    auto read = [](const std::string& f) {
        std::ifstream in(f, std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    };
    const std::string a = read(files[0]), b = read(files[1]);
    CHECK(a.size() > 0x20000);
    CHECK(a == b);
    for (const auto& f : files) std::remove(f.c_str());
}
