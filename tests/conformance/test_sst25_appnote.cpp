// Conformance: the sequences of SST's application-note C driver for its 25VF serial flashes
// ("Software Drivers ... 25VFxxx Serial Flash", SST, A. Forward; the SST25VF064C edition adds
// Jedec_ID_Read(), Page_Program() and HighSpeed_Read_Cont()): every instruction in its own
// CE# frame; Flash_EWSR() then Flash_WRSR() to unprotect or protect; WREN() then WREN_Check()
// (RDSR must read 02h) before each program/erase; Wait_Busy() polls RDSR *while it reads 03h*
// (BUSY and WEL: datasheet status register table, WEL reset at the completion of the
// operation). Replayed in our own code; correct use must raise no finding and meet the
// datasheet busy times.
#include <doctest/doctest.h>

#include <vector>

#include "test_sst25_host.hpp"

using emu::chips::Sst25vf064c;
using emu::conformance::Sst25Rig;
using sc_core::sc_time;
using sc_core::SC_MS;
using sc_core::SC_US;

namespace {

struct SstAppNote {
    Sst25Rig& r;
    int busy_polls = 0;

    std::uint8_t Read_Status_Register() {
        r.select();
        r.x(0x05);
        const std::uint8_t b = r.x(0x00);
        r.deselect();
        return b;
    }
    void one(std::uint8_t op) {
        r.select();
        r.x(op);
        r.deselect();
    }
    void Flash_EWSR() { one(0x50); }
    void Flash_WRSR(std::uint8_t b) {
        r.select();
        r.x(0x01);
        r.x(b);
        r.deselect();
    }
    void WREN() { one(0x06); }
    void WRDI() { one(0x04); }
    bool WREN_Check() { return Read_Status_Register() == 0x02; }  // the driver halts otherwise
    void Wait_Busy() {
        while (Read_Status_Register() == 0x03) ++busy_polls;
    }
    std::vector<std::uint8_t> Jedec_ID_Read() {
        r.select();
        r.x(0x9F);
        std::vector<std::uint8_t> id;
        for (int i = 0; i < 3; ++i) id.push_back(r.x(0x00));
        r.deselect();
        return id;
    }
    std::uint8_t Read_ID(std::uint8_t id_addr) {
        r.select();
        r.x(0x90);
        r.x(0x00);
        r.x(0x00);
        r.x(id_addr);
        const std::uint8_t b = r.x(0x00);
        r.deselect();
        return b;
    }
    void addr(std::uint32_t a) {
        r.x(static_cast<std::uint8_t>(a >> 16));
        r.x(static_cast<std::uint8_t>(a >> 8));
        r.x(static_cast<std::uint8_t>(a));
    }
    std::vector<std::uint8_t> Read_Cont(std::uint32_t a, int n) {
        r.select();
        r.x(0x03);
        addr(a);
        std::vector<std::uint8_t> out;
        for (int i = 0; i < n; ++i) out.push_back(r.x(0x00));
        r.deselect();
        return out;
    }
    std::vector<std::uint8_t> HighSpeed_Read_Cont(std::uint32_t a, int n) {
        r.select();
        r.x(0x0B);
        addr(a);
        r.x(0xFF);  // dummy byte
        std::vector<std::uint8_t> out;
        for (int i = 0; i < n; ++i) out.push_back(r.x(0x00));
        r.deselect();
        return out;
    }
    void Page_Program(std::uint32_t a, const std::vector<std::uint8_t>& data) {
        r.select();
        r.x(0x02);
        addr(a);
        for (auto b : data) r.x(b);
        r.deselect();
    }
    void Sector_Erase(std::uint32_t a) {
        r.select();
        r.x(0x20);
        addr(a);
        r.deselect();
    }
    void Block_Erase_64K(std::uint32_t a) {
        r.select();
        r.x(0xD8);
        addr(a);
        r.deselect();
    }
    void Chip_Erase() { one(0x60); }
};

// How long Wait_Busy() ran after the instruction, against the datasheet busy time: it ends
// with the first RDSR after BUSY cleared.
void check_wait(Sst25Rig& r, SstAppNote& drv, const sc_time& busy_time, const char* what) {
    INFO(what);
    const sc_time started = r.t;  // just after the CE# rise that started the operation
    drv.Wait_Busy();
    const double waited = (r.t - started).to_seconds(), expect = busy_time.to_seconds();
    CHECK(waited >= expect - 1e-6);
    CHECK(waited <= expect + 5e-6);  // one RDSR frame at 20 MHz is under 1.5 us
    CHECK(drv.busy_polls > 0);
    drv.busy_polls = 0;
}

}  // namespace

TEST_CASE("sst25 appnote: JEDEC and Read-ID, EWSR + WRSR unprotect, erase, page program, read, fast read") {
    Sst25Rig r;
    r.clock(20e6);
    SstAppNote drv{r};
    CHECK(drv.Jedec_ID_Read() == std::vector<std::uint8_t>{0xBF, 0x25, 0x4B});
    CHECK(drv.Read_ID(0x00) == 0xBF);
    CHECK(drv.Read_ID(0x01) == 0x4B);
    // Powers up protected (BP3..0 = 1111); the driver unprotects with EWSR then WRSR 00h.
    CHECK(drv.Read_Status_Register() == 0x3C);
    drv.Flash_EWSR();
    drv.Flash_WRSR(0x00);
    CHECK(drv.Read_Status_Register() == 0x00);

    drv.WREN();
    REQUIRE(drv.WREN_Check());
    drv.Chip_Erase();
    check_wait(r, drv, r.flash.chip_erase_time(), "chip erase");

    drv.WREN();
    REQUIRE(drv.WREN_Check());
    drv.Sector_Erase(0x001000);
    check_wait(r, drv, r.flash.sector_erase_time(), "sector erase");

    std::vector<std::uint8_t> page(256);
    for (int i = 0; i < 256; ++i) page[i] = static_cast<std::uint8_t>(i ^ 0x5A);
    drv.WREN();
    REQUIRE(drv.WREN_Check());
    drv.Page_Program(0x001000, page);
    check_wait(r, drv, r.flash.page_program_time(), "page program");
    CHECK(drv.Read_Status_Register() == 0x00);  // WEL reset at completion
    CHECK(drv.Read_Cont(0x001000, 256) == page);
    r.clock(50e6);  // High-Speed-Read: up to 80 MHz
    CHECK(drv.HighSpeed_Read_Cont(0x001000, 256) == page);
    r.clock(20e6);

    drv.WREN();
    REQUIRE(drv.WREN_Check());
    drv.Block_Erase_64K(0x010000);
    check_wait(r, drv, r.flash.block_erase_time(), "64 KB block erase");
    CHECK(r.flash.erase_count(0x010000 / 4096) == 2);  // chip erase + block erase

    CHECK(r.misuse().empty());
    for (const auto& m : r.misuse()) MESSAGE(m);
    CHECK(r.flash.hazard_count() == 0);
}

TEST_CASE("sst25 appnote: block protection through EWSR + WRSR, BPL lock with WP# high, WRDI") {
    // Note: the driver's WREN_Check() (RDSR == 02h) and Wait_Busy() (RDSR == 03h) compare the
    // whole status byte, so they only work with BP3..0 = 0: the app note unprotects before it
    // programs, and so does this replay.
    Sst25Rig r;
    SstAppNote drv{r};
    drv.Flash_EWSR();
    drv.Flash_WRSR(0x1C);  // BP2..0 = 111: the upper half protected (datasheet block-protection table)
    CHECK(drv.Read_Status_Register() == 0x1C);
    CHECK(r.flash.protected_from() == Sst25vf064c::kSize / 2);
    // BPL = 1 with WP# not driven low: the status register stays writable.
    drv.Flash_EWSR();
    drv.Flash_WRSR(0x80 | 0x1C);
    CHECK(drv.Read_Status_Register() == 0x9C);
    drv.Flash_EWSR();
    drv.Flash_WRSR(0x00);
    CHECK(drv.Read_Status_Register() == 0x00);
    CHECK(r.flash.protected_from() == Sst25vf064c::kSize);
    // WREN then WRDI: WEL back to 0.
    drv.WREN();
    REQUIRE(drv.WREN_Check());
    drv.WRDI();
    CHECK(drv.Read_Status_Register() == 0x00);
    // Programs after unprotecting, with the driver's own checks.
    drv.WREN();
    REQUIRE(drv.WREN_Check());
    drv.Page_Program(0x7FFF00, {0x12, 0x34});  // the top page: protected a moment ago
    drv.Wait_Busy();
    CHECK(drv.Read_Cont(0x7FFF00, 2) == std::vector<std::uint8_t>{0x12, 0x34});
    CHECK(r.misuse().empty());
    for (const auto& m : r.misuse()) MESSAGE(m);
}
