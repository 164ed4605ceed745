// emu decode, clean input (tools/host/log_decode): hand-made flash images and UART captures
// built from docs/formats.md, with exact expected ticks and samples; the format's own example
// dump; parse by position (samples that look like tick records or erased records); several
// transfers in one capture; ticks.csv and the report.
#include <doctest/doctest.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "test_decode_builder.hpp"
#include "tools/host/log_decode.hpp"

using namespace emu::host;
using namespace test_decode;

namespace {

void check_same_ticks(const SensorLog& got, const std::vector<Tick>& want) {
    REQUIRE(got.ticks.size() == want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
        CHECK(got.ticks[i].tick == want[i].number);
        CHECK(got.ticks[i].overflow == want[i].overflow);
        REQUIRE(got.ticks[i].samples.size() == want[i].samples.size());
        for (std::size_t k = 0; k < want[i].samples.size(); ++k) CHECK(got.ticks[i].samples[k] == want[i].samples[k]);
    }
}

}  // namespace

TEST_CASE("decode: CRC-16/CCITT-FALSE check value") {
    const char* s = "123456789";
    CHECK(crc16_ccitt_false(reinterpret_cast<const std::uint8_t*>(s), 9) == 0x29B1);
    CHECK(crc16_ccitt_false(nullptr, 0) == 0xFFFF);  // an empty region: len 0, crc FFFF
}

TEST_CASE("decode: a hand-made flash image gives its ticks, samples and offsets exactly") {
    const auto g = make_ticks(true, 0, 5, {9, 10, 9, 8, 9});
    const auto a = make_ticks(false, 0, 5, {11, 11, 10, 12, 11});
    const DecodedLog log = decode_flash(flash_image(region_bytes(g), region_bytes(a)));
    CHECK(log.format == LogFormat::flash);
    CHECK(log.clean());
    CHECK(log.damaged.empty());
    CHECK(log.tick_count() == 5);
    CHECK(log.first_tick == 0);
    CHECK(log.last_tick == 4);
    check_same_ticks(log.gyro, g);
    check_same_ticks(log.accel, a);
    CHECK(log.gyro.ticks[0].offset == 0x000000);
    CHECK(log.gyro.ticks[1].offset == 6 * 10);             // tick record + 9 samples
    CHECK(log.accel.ticks[0].offset == 0x400001);          // the seed's accelerometer start
    CHECK(log.accel.ticks[1].offset == 0x400001 + 6 * 12);
    CHECK(log.gyro.bytes == 6 * (5 + 45));                 // up to the erased end marker
    CHECK(log.gyro.sample_count() == 45);
    CHECK(log.accel.sample_count() == 55);
    CHECK(log.gyro.lost_ticks.empty());
    CHECK(log.accel.overflow_ticks.empty());
}

TEST_CASE("decode: the example dump of docs/formats.md") {
    // The example there is generated from a real run (tests/app/test_formats_example.cpp); its
    // xxd dumps, read back here and decoded, must give what its listing says: ticks 0 and 1, a
    // gap record of 13 695 counts, tick 2 - in both regions.
    std::ifstream in(std::string(EMU_SOURCE_DIR) + "/docs/formats.md");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string doc = ss.str();
    Bytes image(kFlashSize, 0xFF);
    std::size_t lines = 0;
    for (std::size_t p = doc.find("<!-- BEGIN example"); p != std::string::npos && p < doc.find("<!-- END example");) {
        const std::size_t e = doc.find('\n', p);
        const std::string line = doc.substr(p, e - p);
        p = e + 1;
        if (line.size() < 10 || line[8] != ':') continue;  // "00000000: a500 0000 ..."
        const std::uint32_t at = static_cast<std::uint32_t>(std::stoul(line.substr(0, 8), nullptr, 16));
        for (std::size_t k = 0; k < 16; ++k) {  // 8 groups of 4 hex digits at columns 10, 15, ...
            const std::size_t c = 10 + (k / 2) * 5 + (k % 2) * 2;
            if (c + 2 > line.size() || line[c] == ' ') continue;  // bytes outside the dump
            image[at + k] = static_cast<std::uint8_t>(std::stoul(line.substr(c, 2), nullptr, 16));
        }
        ++lines;
    }
    REQUIRE(lines > 10);
    const DecodedLog log = decode_flash(image);
    for (const auto* s : {&log.gyro, &log.accel}) {
        REQUIRE(s->ticks.size() == 3);
        CHECK(s->ticks[0].tick == 0);
        CHECK(s->ticks[2].tick == 2);
        CHECK(s->lost_ticks.empty());
    }
    CHECK(log.gyro.ticks[1].offset == 0x42);
    CHECK(log.gyro.ticks[0].samples.size() == 10);
    CHECK(log.accel.ticks[0].samples.size() == 9);
    CHECK(log.accel.ticks[1].offset == 0x40003D);
    REQUIRE(log.gaps.size() == 1);
    CHECK(log.gaps[0].before_tick == 2);
    CHECK(log.gaps[0].length_counts == std::optional<std::uint32_t>(13692));
    CHECK(log.damaged.empty());
    // Tick 2 comes (2 + 1) periods + the gap after Timer1's start.
    CHECK(log.tick_time_s(2) == doctest::Approx(3 * kTickPeriod_s + 13692 / 32768.0));
}

TEST_CASE("decode: parse by position - samples that look like tick records or erased records are data") {
    std::vector<Tick> g = make_ticks(true, 0, 4, {3});
    // A gyro sample holding a valid tick record for tick 1 (A5 000001 03 57: sums to 0) and
    // one of all FF: both are data inside tick 0 and tick 2.
    g[0].samples[1] = {static_cast<std::int16_t>(0xA500), 0x0001, 0x0357};
    g[2].samples[0] = {-1, -1, -1};
    const auto a = make_ticks(false, 0, 4, {3});
    const DecodedLog log = decode_flash(flash_image(region_bytes(g), region_bytes(a)));
    CHECK(log.clean());
    check_same_ticks(log.gyro, g);
    const DecodedLog u = decode_uart(uart_stream(region_bytes(g), region_bytes(a)));
    CHECK(u.clean());
    check_same_ticks(u.gyro, g);
}

TEST_CASE("decode: tick numbers need not start at 0, overflow bits are kept") {
    auto g = make_ticks(true, 40, 3, {9});
    auto a = make_ticks(false, 40, 3, {11});
    a[1].overflow = true;
    const DecodedLog log = decode_flash(flash_image(region_bytes(g), region_bytes(a)));
    CHECK(log.damaged.empty());
    CHECK(log.first_tick == 40);
    CHECK(log.last_tick == 42);
    CHECK(log.accel.overflow_ticks == std::vector<std::uint32_t>{41});
    CHECK(log.accel.ticks[1].overflow);
}

TEST_CASE("decode: an erased flash is an empty log") {
    const DecodedLog log = decode_flash(Bytes(kFlash, 0xFF));
    CHECK(log.damaged.empty());
    CHECK(log.tick_count() == 0);
    CHECK(log.gyro.present);
    CHECK(log.gyro.ticks.empty());
}

TEST_CASE("decode: a UART capture decodes to the same ticks as the flash, after any text") {
    const auto g = make_ticks(true, 0, 6, {9});
    const auto a = make_ticks(false, 0, 6, {11, 10});
    const Bytes gb = region_bytes(g), ab = region_bytes(a);
    const Bytes u = uart_stream(gb, ab, "logger\r\nOK r\r\nFULL\r\n", "OK r\r\n");
    CHECK(detect_format(u) == LogFormat::uart);
    const DecodedLog log = decode_uart(u);
    CHECK(log.format == LogFormat::uart);
    CHECK(log.clean());
    CHECK(log.crc == CrcState::ok);
    CHECK(log.gyro.crc_ok == true);
    CHECK(log.accel.crc_ok == true);
    CHECK(log.gyro.declared_len == gb.size());
    CHECK(log.transfer_offset == std::string("logger\r\nOK r\r\nFULL\r\n").size());
    check_same_ticks(log.gyro, g);
    check_same_ticks(log.accel, a);
    CHECK(log.gyro.ticks[0].offset == uart_gyro_data("logger\r\nOK r\r\nFULL\r\n"));  // offsets in the file
    REQUIRE(log.transfers.size() == 1);
    CHECK(log.transfers[0].complete);
}

TEST_CASE("decode: an empty log transfers as two empty sections") {
    const Bytes u = uart_stream({}, {});
    const DecodedLog log = decode_uart(u);
    CHECK(log.damaged.empty());
    CHECK(log.crc == CrcState::ok);
    CHECK(log.tick_count() == 0);
}

TEST_CASE("decode: of several transfers the last complete one is used, an aborted one is not damage") {
    const auto g = make_ticks(true, 0, 6, {9});
    const auto a = make_ticks(false, 0, 6, {11});
    const Bytes gb = region_bytes(g), ab = region_bytes(a);
    // A first transfer cut by a command: "LOG1" 'G' len and 100 gyro bytes, then ABORT.
    Bytes u;
    put_text(u, "logger\r\n");
    put_text(u, "LOG1");
    u.push_back('G');
    put_u32(u, static_cast<std::uint32_t>(gb.size()));
    u.insert(u.end(), gb.begin(), gb.begin() + 100);
    put_text(u, "\r\nABORT\r\n");
    const std::size_t second = u.size();
    const Bytes full = uart_stream(gb, ab, "", "");
    u.insert(u.end(), full.begin(), full.end());
    const DecodedLog log = decode_uart(u);
    CHECK(log.clean());
    CHECK(log.transfer_offset == second);
    REQUIRE(log.transfers.size() == 2);
    CHECK(log.transfers[0].aborted);
    CHECK(!log.transfers[0].complete);
    CHECK(log.transfers[1].complete);
    check_same_ticks(log.gyro, g);
}

TEST_CASE("decode: format detection and unusable input") {
    CHECK(detect_format(Bytes(kFlash, 0xFF)) == LogFormat::flash);
    CHECK(detect_format(Bytes(kFlash / 2 + 100, 0xFF)) == LogFormat::flash);  // a cut image
    Bytes text;
    put_text(text, "logger\r\nOK r\r\n");
    CHECK_THROWS_AS(detect_format(text), DecodeError);
    CHECK_THROWS_WITH_AS(decode_uart(text), doctest::Contains("neither \"LOG1\" nor \"LOG2\" found"), DecodeError);
    CHECK_THROWS_AS(read_file_bytes("/nonexistent/flash.bin"), DecodeError);
}

TEST_CASE("decode: ticks.csv and the report") {
    auto g = make_ticks(true, 0, 3, {9, 8, 9});
    auto a = make_ticks(false, 0, 3, {11, 12, 10});
    g[2].overflow = true;
    const DecodedLog log = decode_flash(flash_image(region_bytes(g), region_bytes(a)));
    const std::string p = tmp_path("ticks.csv");
    write_ticks_csv(p, log);
    CHECK(read_text(p) ==
          "tick,t_s,accel_samples,gyro_samples,accel_overflow,gyro_overflow\n"
          "0,0.100006,11,9,0,0\n"
          "1,0.200012,12,8,0,0\n"
          "2,0.300018,10,9,0,1\n");
    std::remove(p.c_str());
    const auto j = decode_report(log);
    CHECK(j["format"] == "flash");
    CHECK(j["ticks"] == 3);
    CHECK(j["accel"]["samples"] == 33);
    CHECK(j["accel"]["per_tick"]["min"] == 10);
    CHECK(j["accel"]["per_tick"]["max"] == 12);
    CHECK(j["accel"]["per_tick"]["mean"] == doctest::Approx(11.0));
    CHECK(j["gyro"]["overflow_ticks"] == nlohmann::json::array({2}));
    CHECK(j["damaged"].empty());
    CHECK(j["crc_ok"].is_null());
    CHECK(tick_ranges({1, 2, 3, 7, 9, 10}) == "1-3, 7, 9-10");
}
