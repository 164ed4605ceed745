// SST25VF064C against its datasheet facts (chips.md section 3), driven directly through the SPI
// target interface: select, bytes, deselect, each at a simulated time.
#include <doctest/doctest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <vector>

#include "models/chips/sst25vf064c.hpp"
#include "support/scratch.hpp"

using emu::chips::Sst25vf064c;
using sc_core::sc_time;
using sc_core::SC_MS;
using sc_core::SC_US;

namespace {

struct Rig {
    emu::Diagnostics diag;
    Sst25vf064c flash;
    sc_time t = sc_time(1, SC_MS);
    explicit Rig(Sst25vf064c::Config cfg = Sst25vf064c::Config{}) : flash("flash", diag, cfg) {}

    // One CS# frame: the bytes sent, the bytes read back; 1 us per byte.
    std::vector<std::uint8_t> frame(std::initializer_list<std::uint8_t> out, int extra_reads = 0) {
        std::vector<std::uint8_t> in;
        flash.spi_select(t);
        for (auto b : out) in.push_back(flash.spi_exchange(b, t += sc_time(1, SC_US)));
        for (int i = 0; i < extra_reads; ++i) in.push_back(flash.spi_exchange(0x00, t += sc_time(1, SC_US)));
        flash.spi_deselect(t += sc_time(1, SC_US));
        return in;
    }
    std::uint8_t rdsr() { return frame({0x05}, 1)[1]; }
    void wren() { frame({0x06}); }
    void unprotect() {
        frame({0x50});
        frame({0x01, 0x00});
    }
    void wait_ready() {
        while (rdsr() & Sst25vf064c::SR_BUSY) t += sc_time(100, SC_US);
    }
    std::vector<std::uint8_t> read(std::uint32_t a, int n) {
        auto in = frame({0x03, static_cast<std::uint8_t>(a >> 16), static_cast<std::uint8_t>(a >> 8),
                         static_cast<std::uint8_t>(a)},
                        n);
        return {in.begin() + 4, in.end()};
    }
    void program(std::uint32_t a, const std::vector<std::uint8_t>& data) {
        flash.spi_select(t);
        for (std::uint8_t b : {std::uint8_t{0x02}, static_cast<std::uint8_t>(a >> 16), static_cast<std::uint8_t>(a >> 8),
                               static_cast<std::uint8_t>(a)})
            flash.spi_exchange(b, t += sc_time(1, SC_US));
        for (auto b : data) flash.spi_exchange(b, t += sc_time(1, SC_US));
        flash.spi_deselect(t += sc_time(1, SC_US));
    }
};

}  // namespace

TEST_CASE("sst25vf064c: JEDEC ID BF 25 4B, Read-ID order by A0, erased array reads FF") {
    Rig r;
    const auto id = r.frame({0x9F}, 3);
    CHECK(id[1] == 0xBF);
    CHECK(id[2] == 0x25);
    CHECK(id[3] == 0x4B);
    const auto rid0 = r.frame({0x90, 0, 0, 0}, 2);
    CHECK(rid0[4] == 0xBF);
    CHECK(rid0[5] == 0x4B);
    const auto rid1 = r.frame({0xAB, 0, 0, 1}, 2);
    CHECK(rid1[4] == 0x4B);
    CHECK(rid1[5] == 0xBF);
    for (auto b : r.read(0x123456, 8)) CHECK(b == 0xFF);
}

TEST_CASE("sst25vf064c: powers up write-protected, program is ignored until BP is cleared") {
    Rig r;
    CHECK((r.rdsr() & Sst25vf064c::SR_BP_MASK) == Sst25vf064c::SR_BP_MASK);
    CHECK(r.flash.protected_from() == 0);  // BP = 1111: the whole array
    r.wren();
    r.program(0x000100, {0x12, 0x34});
    CHECK(r.read(0x000100, 2) == std::vector<std::uint8_t>{0xFF, 0xFF});
    CHECK(r.diag.count("flash", "write-protected") == 1);
    CHECK((r.rdsr() & Sst25vf064c::SR_WEL) == 0);
    r.unprotect();
    CHECK((r.rdsr() & Sst25vf064c::SR_BP_MASK) == 0);
    r.wren();
    r.program(0x000100, {0x12, 0x34});
    r.wait_ready();
    CHECK(r.read(0x000100, 2) == std::vector<std::uint8_t>{0x12, 0x34});
}

TEST_CASE("sst25vf064c: WEL is set by WREN, needed by program, and cleared after it") {
    Rig r;
    r.unprotect();
    r.program(0x1000, {0x00});  // no WREN
    CHECK(r.diag.count("flash", "no-wren") == 1);
    CHECK(r.read(0x1000, 1)[0] == 0xFF);
    r.wren();
    CHECK((r.rdsr() & Sst25vf064c::SR_WEL) != 0);
    r.frame({0x04});  // WRDI
    CHECK((r.rdsr() & Sst25vf064c::SR_WEL) == 0);
    r.wren();
    r.program(0x1000, {0x5A});
    r.wait_ready();
    CHECK((r.rdsr() & Sst25vf064c::SR_WEL) == 0);
    r.program(0x1001, {0x5A});  // WEL is gone: ignored
    CHECK(r.diag.count("flash", "no-wren") == 2);
}

TEST_CASE("sst25vf064c: WEL stays 1 while BUSY and resets when the program or erase completes") {
    // Datasheet status register table, WEL row: reset upon completion of Page-Program and
    // Sector/Block/Chip-Erase; so RDSR reads 03h (BUSY and WEL, BP = 0) until the end. SST's
    // app-note driver depends on it: Wait_Busy() loops while RDSR == 03h.
    Rig r;
    r.unprotect();
    r.wren();
    r.program(0x2000, {0x11, 0x22});
    const sc_time end = r.flash.busy_until();
    CHECK(r.rdsr() == (Sst25vf064c::SR_BUSY | Sst25vf064c::SR_WEL));
    CHECK(r.flash.status(end - sc_time(1, SC_US)) == (Sst25vf064c::SR_BUSY | Sst25vf064c::SR_WEL));
    CHECK(r.flash.status(end) == 0x00);
    r.t = end;
    CHECK(r.rdsr() == 0x00);
    r.program(0x2002, {0x33});  // WEL reset at completion: no WREN, ignored
    CHECK(r.diag.count("flash", "no-wren") == 1);
    r.wren();
    r.frame({0x20, 0x00, 0x30, 0x00});  // sector erase
    CHECK(r.rdsr() == 0x03);
    r.wait_ready();
    CHECK(r.rdsr() == 0x00);
}

TEST_CASE("sst25vf064c: EWSR arms only a WRSR that follows it at once") {
    // Datasheet, Enable-Write-Status-Register: the WRSR must be executed immediately after EWSR.
    Rig r;
    r.frame({0x50});        // EWSR
    r.rdsr();               // anything else in between disarms it
    r.frame({0x01, 0x00});  // WRSR: ignored
    CHECK((r.rdsr() & Sst25vf064c::SR_BP_MASK) == Sst25vf064c::SR_BP_MASK);
    CHECK(r.diag.count("flash", "no-wren") == 1);
    REQUIRE(r.flash.hazards().size() == 1);
    CHECK(r.flash.hazards()[0].what.find("0x05 came between") != std::string::npos);
    r.frame({0x50});
    r.frame({0x01, 0x00});  // immediately after: taken
    CHECK((r.rdsr() & Sst25vf064c::SR_BP_MASK) == 0);
    r.frame({0x01, 0x3C});  // EWSR was consumed by the WRSR before
    CHECK((r.rdsr() & Sst25vf064c::SR_BP_MASK) == 0);
    CHECK(r.diag.count("flash", "no-wren") == 2);
}

TEST_CASE("sst25vf064c: a power loss while BUSY reports the address being programmed or erased") {
    Rig r;
    r.unprotect();
    r.wren();
    r.program(0x123456, {0x00});
    r.flash.power_cycle(r.t + sc_time(100, SC_US), r.t + sc_time(10, SC_MS));
    REQUIRE(r.flash.hazards().size() == 1);
    CHECK(r.flash.hazards()[0].code == "power-lost-busy");
    CHECK(r.flash.hazards()[0].address == 0x123456);
    CHECK(r.flash.hazards()[0].what.find("page program at 0x123456") != std::string::npos);
    r.t += sc_time(20, SC_MS);
    r.unprotect();
    r.wren();
    r.frame({0x20, 0x45, 0x67, 0x89});  // sector erase of 0x456000
    r.flash.power_cycle(r.t + sc_time(1, SC_MS), r.t + sc_time(10, SC_MS));
    REQUIRE(r.flash.hazards().size() == 2);
    CHECK(r.flash.hazards()[1].address == 0x456000);
    CHECK(r.flash.hazards()[1].what.find("sector erase at 0x456000") != std::string::npos);
}

TEST_CASE("sst25vf064c: a page program past the page end wraps to the start of the same page") {
    Rig r;
    r.unprotect();
    r.wren();
    r.program(0x0000FC, {1, 2, 3, 4, 5, 6});  // 0xFC..0xFF then 0x00, 0x01 of page 0
    r.wait_ready();
    CHECK(r.read(0x0000FC, 4) == std::vector<std::uint8_t>{1, 2, 3, 4});
    CHECK(r.read(0x000000, 2) == std::vector<std::uint8_t>{5, 6});
    CHECK(r.read(0x000100, 2) == std::vector<std::uint8_t>{0xFF, 0xFF});  // the next page is untouched
    CHECK(r.diag.count("flash", "page-wrap") == 1);
    REQUIRE(r.flash.hazards().size() == 1);
    CHECK(r.flash.hazards()[0].address == 0x0000FC);
}

TEST_CASE("sst25vf064c: program only clears bits, erase sets FF and counts per sector") {
    Rig r;
    r.unprotect();
    r.wren();
    r.program(0x2000, {0xF0});
    r.wait_ready();
    r.wren();
    r.program(0x2000, {0x0F});  // 0 -> 1 impossible: F0 & 0F = 00
    r.wait_ready();
    CHECK(r.read(0x2000, 1)[0] == 0x00);
    CHECK(r.diag.count("flash", "program-unerased") == 1);
    r.wren();
    r.frame({0x20, 0x00, 0x2F, 0xFF});  // sector erase: any address inside sector 2
    r.wait_ready();
    CHECK(r.read(0x2000, 1)[0] == 0xFF);
    CHECK(r.flash.erase_count(2) == 1);
    CHECK(r.flash.erase_count(1) == 0);
    r.wren();
    r.frame({0xD8, 0x01, 0x23, 0x45});  // 64 KB block 1: sectors 16..31
    r.wait_ready();
    CHECK(r.flash.erase_count(16) == 1);
    CHECK(r.flash.erase_count(31) == 1);
    CHECK(r.flash.erase_count(32) == 0);
}

TEST_CASE("sst25vf064c: BUSY lasts the datasheet time, typical or maximum, and only RDSR is accepted meanwhile") {
    for (auto timing : {Sst25vf064c::Timing::typical, Sst25vf064c::Timing::maximum}) {
        Sst25vf064c::Config cfg;
        cfg.timing = timing;
        Rig r(cfg);
        r.unprotect();
        r.wren();
        const sc_time t_cmd = r.t;
        r.frame({0x20, 0, 0, 0});  // sector erase, executes on CS# rising
        const sc_time t_end = r.t;  // the deselect time
        const sc_time expect = sc_time(timing == Sst25vf064c::Timing::typical ? 18 : 25, SC_MS);
        CHECK(r.flash.busy_until() == t_end + expect);
        CHECK(r.flash.busy(t_end + expect - sc_time(1, SC_US)));
        CHECK_FALSE(r.flash.busy(t_end + expect));
        CHECK((r.rdsr() & Sst25vf064c::SR_BUSY) != 0);
        const auto id = r.frame({0x9F}, 3);  // ignored while busy
        CHECK(id[1] == 0xFF);
        CHECK(r.diag.count("flash", "busy") == 1);
        r.t = t_end + expect;
        CHECK((r.rdsr() & Sst25vf064c::SR_BUSY) == 0);
        (void)t_cmd;
        CHECK(r.flash.page_program_time() == sc_time(timing == Sst25vf064c::Timing::typical ? 1.5 : 2.5, SC_MS));
        CHECK(r.flash.chip_erase_time() == sc_time(timing == Sst25vf064c::Timing::typical ? 35 : 50, SC_MS));
    }
}

TEST_CASE("sst25vf064c: BP levels protect the top of the array, BPL with WP# low locks the status register") {
    Rig r;
    emu::Net wp("WP#", true);
    r.flash.connect_wp(&wp);
    r.frame({0x50});
    r.frame({0x01, 0x1C});  // BP = 0111: upper half
    CHECK(r.flash.protected_from() == 0x400000);
    r.wren();
    r.program(0x400000, {0x00});
    CHECK(r.diag.count("flash", "write-protected") == 1);
    r.wren();
    r.program(0x3FFF00, {0x00});
    r.wait_ready();
    CHECK(r.read(0x3FFF00, 1)[0] == 0x00);
    // BPL = 1 and WP# low: WRSR is refused.
    r.frame({0x50});
    r.frame({0x01, 0x80 | 0x1C});
    const int drv = wp.add_driver("mcu");
    wp.drive(drv, emu::Net::Drive::low, r.t);
    r.frame({0x50});
    r.frame({0x01, 0x00});
    CHECK(r.diag.count("flash", "status-locked") == 1);
    CHECK(r.flash.protected_from() == 0x400000);
    wp.drive(drv, emu::Net::Drive::high, r.t);
    r.frame({0x50});
    r.frame({0x01, 0x00});
    CHECK(r.flash.protected_from() == Sst25vf064c::kSize);
}

TEST_CASE("sst25vf064c: an instruction whose CS# frame is too short does nothing, dual-I/O is reported") {
    Rig r;
    r.unprotect();
    r.wren();
    r.frame({0x02, 0x00, 0x00});  // no data byte: ignored
    CHECK(r.diag.count("flash", "short-program") == 1);
    CHECK((r.rdsr() & Sst25vf064c::SR_WEL) != 0);  // not consumed
    r.frame({0xBB, 0, 0, 0}, 2);
    CHECK(r.diag.count("flash", "unsupported") == 1);
    r.frame({0x77});
    CHECK(r.diag.count("flash", "unknown-instruction") == 1);
}

TEST_CASE("sst25vf064c: the security ID has a factory part and a user part locked by 85h") {
    Sst25vf064c::Config cfg;
    cfg.unique_id = 0x0123456789ABCDEFull;
    Rig r(cfg);
    auto sid = r.frame({0x88, 0x00, 0x00}, 9);
    CHECK(sid[3] == 0x01);
    CHECK(sid[10] == 0xEF);
    CHECK(sid[11] == 0xFF);  // user area erased
    r.wren();
    r.frame({0xA5, 0x08, 0x42});
    r.wait_ready();
    CHECK(r.frame({0x88, 0x08, 0x00}, 1)[3] == 0x42);
    r.wren();
    r.frame({0x85});
    r.wait_ready();
    CHECK((r.rdsr() & Sst25vf064c::SR_SEC) != 0);
    r.wren();
    r.frame({0xA5, 0x09, 0x00});
    CHECK(r.diag.count("flash", "sid-locked") == 1);
}

TEST_CASE("sst25vf064c: the image saves and loads as an 8 MiB file, a wrong size is refused") {
    namespace fs = std::filesystem;
    const fs::path dir = emu::test::scratch_folder("flash");
    fs::create_directories(dir);
    Rig a;
    a.unprotect();
    a.wren();
    a.program(0x7FFF00, {0xAB, 0xCD});
    a.wait_ready();
    a.flash.save((dir / "f.bin").string());
    CHECK(fs::file_size(dir / "f.bin") == Sst25vf064c::kSize);
    Rig b;
    b.flash.load((dir / "f.bin").string());
    CHECK(b.read(0x7FFF00, 2) == std::vector<std::uint8_t>{0xAB, 0xCD});
    std::ofstream(dir / "short.bin") << "abc";
    CHECK_THROWS_WITH_AS(b.flash.load((dir / "short.bin").string()),
                         doctest::Contains("exactly 8388608 bytes"), std::runtime_error);
    fs::remove_all(dir);
}

TEST_CASE("sst25vf064c: supply charge follows standby, read and busy periods") {
    Rig r;
    const double q0 = r.flash.charge_mAs(r.t);
    // 1 s in standby: 5 uA -> 0.005 mA.s.
    r.t += sc_time(1, sc_core::SC_SEC);
    CHECK(r.flash.charge_mAs(r.t) - q0 == doctest::Approx(0.005).epsilon(1e-6));
    r.unprotect();
    r.wren();
    r.frame({0x60});  // chip erase: 35 ms busy at the write current
    const double q1 = r.flash.charge_mAs(r.t);
    r.t += sc_time(1, sc_core::SC_SEC);
    const double q2 = r.flash.charge_mAs(r.t);
    CHECK(q2 - q1 == doctest::Approx(0.035 * 12.0 + 0.965 * 0.005).epsilon(1e-3));
}
