// Conformance: the SST25VF064C as Linux's SPI NOR core drives it (drivers/mtd/spi-nor/core.c
// with the sst.c flash_info entry "sst25vf064c": JEDEC BF 25 4B, 128 x 64 KiB, SECT_4K,
// SPI_NOR_4BIT_BP, SPI_NOR_SWP_IS_VOLATILE) and as Arduino SPIFlash-style libraries do:
//   - spi_nor_read_id(): 9Fh, then SPI_NOR_MAX_ID_LEN = 6 bytes (the part gives 3, then FFh);
//   - spi_nor_unlock_all() at probe (SWP volatile: the part powers up protected):
//     spi_nor_write_sr1_and_check(): WREN, WRSR 00h, spi_nor_wait_till_ready() (RDSR until
//     WIP = 0), RDSR again and compare;
//   - spi_nor_erase() with 4 KiB sectors: WREN, 20h + address, wait_till_ready;
//   - spi_nor_write(): page-sized chunks, WREN, 02h + address + data, wait_till_ready;
//   - spi_nor_read(): 03h + address, data (SCK <= 33 MHz for 03h, datasheet AC table);
//   - a status poll that keeps CS# low and clocks RDSR repeatedly (datasheet: RDSR may be
//     read continuously), as the logger's own firmware does.
// Correct use must raise no finding and read back what was written.
#include <doctest/doctest.h>

#include <algorithm>
#include <vector>

#include "test_sst25_host.hpp"

using emu::chips::Sst25vf064c;
using emu::conformance::Sst25Rig;
using sc_core::sc_time;

namespace {

struct SpiNor {
    Sst25Rig& r;
    int wait_polls = 0;

    std::uint8_t read_sr() {
        r.select();
        r.x(0x05);
        const std::uint8_t v = r.x(0x00);
        r.deselect();
        return v;
    }
    void write_enable() {
        r.select();
        r.x(0x06);
        r.deselect();
    }
    // spi_nor_wait_till_ready(): poll SR until WIP (BUSY) = 0.
    void wait_till_ready() {
        while (read_sr() & 0x01) {
            ++wait_polls;
            r.wait_us(10);
        }
    }
    std::vector<std::uint8_t> read_id() {
        r.select();
        r.x(0x9F);
        std::vector<std::uint8_t> id;
        for (int i = 0; i < 6; ++i) id.push_back(r.x(0x00));
        r.deselect();
        return id;
    }
    bool write_sr1_and_check(std::uint8_t sr) {
        write_enable();
        r.select();
        r.x(0x01);
        r.x(sr);
        r.deselect();
        wait_till_ready();
        return read_sr() == sr;
    }
    void addr(std::uint32_t a) {
        r.x(static_cast<std::uint8_t>(a >> 16));
        r.x(static_cast<std::uint8_t>(a >> 8));
        r.x(static_cast<std::uint8_t>(a));
    }
    void erase_4k(std::uint32_t a) {
        write_enable();
        r.select();
        r.x(0x20);
        addr(a);
        r.deselect();
        wait_till_ready();
    }
    // spi_nor_write(): split at page boundaries.
    void write(std::uint32_t a, const std::vector<std::uint8_t>& data) {
        std::size_t i = 0;
        while (i < data.size()) {
            const std::size_t in_page = 256 - ((a + i) & 255);
            const std::size_t n = std::min(in_page, data.size() - i);
            write_enable();
            r.select();
            r.x(0x02);
            addr(static_cast<std::uint32_t>(a + i));
            for (std::size_t k = 0; k < n; ++k) r.x(data[i + k]);
            r.deselect();
            wait_till_ready();
            i += n;
        }
    }
    std::vector<std::uint8_t> read(std::uint32_t a, std::size_t n) {
        r.select();
        r.x(0x03);
        addr(a);
        std::vector<std::uint8_t> out;
        for (std::size_t i = 0; i < n; ++i) out.push_back(r.x(0x00));
        r.deselect();
        return out;
    }
};

}  // namespace

TEST_CASE("sst25 spi-nor: probe (JEDEC, unlock_all by WREN + WRSR), 4K erase, page-split write, read, chip erase") {
    Sst25Rig r;
    r.clock(25e6);
    SpiNor nor{r};
    const auto id = nor.read_id();
    CHECK(id[0] == 0xBF);
    CHECK(id[1] == 0x25);
    CHECK(id[2] == 0x4B);
    REQUIRE(nor.write_sr1_and_check(0x00));  // unlock: WRSR after WREN is accepted too
    CHECK(r.flash.protected_from() == Sst25vf064c::kSize);

    // An unaligned 600-byte write across three pages, into a freshly erased sector.
    nor.erase_4k(0x7F0000);
    CHECK(nor.wait_polls > 0);
    std::vector<std::uint8_t> data(600);
    for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i * 7);
    nor.write(0x7F0080, data);
    CHECK(nor.read(0x7F0080, data.size()) == data);
    CHECK(nor.read(0x7F0000, 0x80) == std::vector<std::uint8_t>(0x80, 0xFF));

    // Chip erase (C7h, the JEDEC alternative to 60h), then the whole sector reads erased.
    nor.write_enable();
    r.select();
    r.x(0xC7);
    r.deselect();
    const sc_time started = r.t;
    nor.wait_till_ready();
    CHECK((r.t - started).to_seconds() >= r.flash.chip_erase_time().to_seconds() - 1e-6);
    CHECK(nor.read(0x7F0080, 16) == std::vector<std::uint8_t>(16, 0xFF));
    CHECK(nor.read_sr() == 0x00);

    CHECK(r.misuse().empty());
    for (const auto& m : r.misuse()) MESSAGE(m);
    CHECK(r.flash.hazard_count() == 0);
}

TEST_CASE("sst25 spi-nor: RDSR clocked continuously under one CS# follows BUSY and WEL to the end") {
    Sst25Rig r;
    r.clock(8e6);
    SpiNor nor{r};
    REQUIRE(nor.write_sr1_and_check(0x00));
    nor.write_enable();
    r.select();
    r.x(0x20);
    nor.addr(0x000000);
    r.deselect();
    const sc_time end = r.flash.busy_until();
    // One CS# frame: RDSR, then status bytes until BUSY = 0. WEL reads 1 with BUSY.
    r.select();
    r.x(0x05);
    std::uint8_t s = 0;
    int n = 0, not_03 = 0;
    while ((s = r.x(0x00)) & 0x01) {
        if (s != 0x03) ++not_03;
        ++n;
    }
    r.deselect();
    CHECK(not_03 == 0);
    CHECK(s == 0x00);
    CHECK(n > 1000);
    CHECK(r.t >= end);
    CHECK(r.misuse().empty());
    for (const auto& m : r.misuse()) MESSAGE(m);
}
