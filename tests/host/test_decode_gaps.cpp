// emu decode: the gap record (docs/formats.md) and what is not clean without being damage
// (warnings): a known gap shifts the time of every later tick in both time bases; an unknown gap
// (a restart) splits the log into segments and is a warning; a gap record is confirmed like a
// tick record; a sensor with ticks but no samples; a later, cut transfer that is not decoded; a
// CRC that never arrived.
#include <doctest/doctest.h>

#include <cmath>

#include "test_decode_builder.hpp"
#include "tools/host/log_decode.hpp"
#include "tools/host/timebase.hpp"

using namespace emu::host;
using namespace test_decode;

namespace {

std::string all_damage(const DecodedLog& log) {
    std::string s;
    for (const auto& d : log.damaged) s += d.region + "@" + std::to_string(d.offset) + ": " + d.what + "\n";
    for (const auto& w : log.warnings) s += "warning: " + w + "\n";
    return s;
}

// Ticks 0..n-1 with a gap record of `len` counts before tick `at` in both regions.
DecodedLog with_gap(std::uint32_t n, std::uint32_t at, std::uint32_t len, bool uart = false) {
    auto g = make_ticks(true, 0, n, {9});
    auto a = make_ticks(false, 0, n, {11});
    g[at].gap_before = len;
    a[at].gap_before = len;
    return uart ? decode_uart(uart_stream(region_bytes(g), region_bytes(a)))
                : decode_flash(flash_image(region_bytes(g), region_bytes(a)));
}

}  // namespace

TEST_CASE("gap record: a known gap (s, 3.5 s, r) shifts every later tick, is neither damage nor loss") {
    const std::uint32_t len = 3 * 32768 + 16384;  // 3.5 s in Timer1 counts
    for (const bool uart : {false, true}) {
        CAPTURE(uart);
        const DecodedLog log = with_gap(40, 20, len, uart);
        INFO(all_damage(log));
        CHECK(log.clean());
        CHECK(log.gyro.ticks.size() == 40);
        CHECK(log.accel.lost_ticks.empty());
        REQUIRE(log.gaps.size() == 1);
        CHECK(log.gaps[0].before_tick == 20);
        CHECK(*log.gaps[0].length_counts == len);
        CHECK(log.tick_time_s(19) == doctest::Approx(20 * kTickPeriod_s));
        CHECK(log.tick_time_s(20) == doctest::Approx(21 * kTickPeriod_s + 3.5));
        REQUIRE(log.segments.size() == 1);  // a known gap does not split the log
        const auto j = decode_report(log);
        REQUIRE(j["gaps"].size() == 1);
        CHECK(j["gaps"][0]["before_tick"] == 20);
        CHECK(j["gaps"][0]["length_s"].get<double>() == doctest::Approx(3.5));
        CHECK(j["gaps"][0]["t_s"].get<double>() == doctest::Approx(21 * kTickPeriod_s + 3.5));
        // Both time bases put the samples after the gap 3.5 s later.
        for (const Timebase tb : {Timebase::resample, Timebase::seed}) {
            CAPTURE(timebase_name(tb));
            const ImuSeries imu = to_imu(log, tb, nullptr);
            REQUIRE(!imu.samples.empty());
            double jump = 0;
            for (std::size_t i = 1; i < imu.samples.size(); ++i)
                jump = std::max(jump, imu.samples[i].t_s - imu.samples[i - 1].t_s);
            CHECK(jump == doctest::Approx(3.5).epsilon(0.05));
            CHECK(imu.samples.back().t_s == doctest::Approx(40 * kTickPeriod_s + 3.5).epsilon(0.01));
        }
    }
}

TEST_CASE("gap record: an unknown gap (a restart) is a warning, splits the log into segments, times as a lower bound") {
    const DecodedLog log = with_gap(30, 12, kUnknownGap);
    INFO(all_damage(log));
    CHECK(!log.clean());
    CHECK(log.damaged.empty());
    CHECK(log.gyro.lost_ticks.empty());
    REQUIRE(log.warnings.size() == 1);
    CHECK(log.warnings[0].find("the device restarted before tick 12") != std::string::npos);
    CHECK(log.warnings[0].find("the time between tick 11 and tick 12 is unknown") != std::string::npos);
    REQUIRE(log.segments.size() == 2);
    CHECK(log.segments[0].first_tick == 0);
    CHECK(log.segments[0].last_tick == 11);
    CHECK(log.segments[1].first_tick == 12);
    CHECK(log.segments[1].last_tick == 29);
    CHECK(log.segments[1].after_unknown_gap);
    CHECK(log.tick_time_s(12) == doctest::Approx(13 * kTickPeriod_s));  // as if zero
    const auto j = decode_report(log);
    CHECK(j["gaps"][0]["length_s"].is_null());
    CHECK(j["segments"].size() == 2);
    CHECK(j["clean"] == false);
    // The sample chain breaks at the gap: a separate resample segment per sensor.
    TimebaseReport rep;
    to_imu(log, Timebase::resample, nullptr, &rep);
    CHECK(rep.gyro_segments == 2);
    CHECK(rep.accel_segments == 2);
}

TEST_CASE("gap record: confirmed like a tick record, and one damaged in one region is still known from the other") {
    // A gap record followed by samples that do not parse is not taken: damage.
    auto g = make_ticks(true, 0, 10, {9});
    auto a = make_ticks(false, 0, 10, {11});
    g[5].gap_before = 1000;
    a[5].gap_before = 1000;
    Bytes gb = region_bytes(g);
    const std::size_t gap_at = 5 * 60;
    REQUIRE(gb[gap_at] == 0xA6);
    gb[gap_at + 2] ^= 0x10;  // the gyro's gap record checksum fails
    const DecodedLog log = decode_flash(flash_image(gb, region_bytes(a)));
    INFO(all_damage(log));
    REQUIRE(log.gaps.size() == 1);  // from the accelerometer region
    CHECK(*log.gaps[0].length_counts == 1000);
    CHECK(log.gyro.lost_ticks.empty());  // tick 5 follows the damaged gap record
    CHECK(!log.damaged.empty());
    // A gap record at the end of the data (the firmware restarted, then nothing more was recorded).
    auto g2 = make_ticks(true, 0, 4, {9});
    Bytes b2 = region_bytes(g2);
    put_gap_record(b2, kUnknownGap);
    const DecodedLog l2 = decode_flash(flash_image(b2, region_bytes(make_ticks(false, 0, 4, {11}))));
    INFO(all_damage(l2));
    CHECK(l2.gyro.ticks.size() == 4);
    CHECK(l2.gyro.lost_ticks.empty());
    REQUIRE(l2.gaps.size() == 1);
    CHECK(l2.gaps[0].before_tick == 4);
}

TEST_CASE("warning: a sensor with ticks but no samples - not clean, rate not measured, imu.csv rows with nan") {
    // A NACKing accelerometer: every accelerometer tick record counts 0 samples.
    const auto g = make_ticks(true, 0, 50, {9});
    const auto a = make_ticks(false, 0, 50, {0});
    const DecodedLog log = decode_flash(flash_image(region_bytes(g), region_bytes(a)));
    INFO(all_damage(log));
    CHECK(!log.clean());
    REQUIRE(log.warnings.size() == 1);
    CHECK(log.warnings[0].find("accel: 50 ticks but no samples") != std::string::npos);
    for (const Timebase tb : {Timebase::resample, Timebase::seed}) {
        CAPTURE(timebase_name(tb));
        TimebaseReport rep;
        const ImuSeries imu = to_imu(log, tb, nullptr, &rep);
        CHECK(std::isnan(rep.accel_rate_hz));
        CHECK(std::isfinite(rep.gyro_rate_hz));
        REQUIRE(imu.samples.size() > 400);
        for (const auto& s : imu.samples) {
            CHECK(std::isnan(s.accel_g.x()));
            CHECK(std::isfinite(s.gyro_dps.x()));
        }
    }
    const auto j = decode_report(log);
    CHECK(j["clean"] == false);
    CHECK(j["warnings"].size() == 1);
}

TEST_CASE("warning: a later, cut transfer is not decoded silently, and --transfer picks it") {
    const auto g = make_ticks(true, 0, 8, {9});
    const auto a = make_ticks(false, 0, 8, {11});
    const auto g2 = make_ticks(true, 0, 12, {9});
    const auto a2 = make_ticks(false, 0, 12, {11});
    Bytes u = uart_stream(region_bytes(g), region_bytes(a));
    const std::size_t second = u.size();
    const Bytes more = uart_stream(region_bytes(g2), region_bytes(a2), "OK r\r\n");
    u.insert(u.end(), more.begin(), more.end());
    u.resize(second + uart_accel_data(region_bytes(g2).size(), "OK r\r\n") + 5 * 72 + 20);  // cut in accel tick 5
    put_text(u, "\r\nABORT\r\nOK s\r\n");
    const DecodedLog log = decode_uart(u);
    INFO(all_damage(log));
    REQUIRE(log.transfers.size() == 2);
    CHECK(log.transfer_index == 0);
    CHECK(log.crc == CrcState::ok);
    CHECK(log.gyro.ticks.size() == 8);
    CHECK(!log.clean());
    REQUIRE(log.warnings.size() == 1);
    CHECK(log.warnings[0].find("a later transfer (2 of 2") != std::string::npos);
    CHECK(log.warnings[0].find("--transfer 2 (or --transfer last)") != std::string::npos);
    UartOptions last;
    last.pick = UartOptions::Pick::last;
    const DecodedLog l2 = decode_uart(u, last);
    INFO(all_damage(l2));
    CHECK(l2.transfer_index == 1);
    CHECK(l2.gyro.ticks.size() == 12);
    CHECK(l2.accel.ticks.size() == 5);
    CHECK(l2.warnings.empty());
    UartOptions first;
    first.pick = UartOptions::Pick::index;
    first.index = 0;
    CHECK(decode_uart(u, first).warnings.empty());
    first.index = 2;
    CHECK_THROWS_WITH_AS(decode_uart(u, first), doctest::Contains("the capture holds 2 transfers"), DecodeError);
}

TEST_CASE("CRC: not received is its own state (cut capture, ABORT, missing accelerometer section)") {
    const auto g = make_ticks(true, 0, 8, {9});
    const auto a = make_ticks(false, 0, 8, {11});
    const Bytes gb = region_bytes(g), ab = region_bytes(a);
    Bytes u = uart_stream(gb, ab);
    u.resize(uart_gyro_data() + 3 * 60 + 10);  // cut in the gyro section: no accelerometer section at all
    put_text(u, "\r\nABORT\r\n");
    const DecodedLog log = decode_uart(u);
    CHECK(log.crc == CrcState::not_received);
    CHECK(!log.gyro.crc_ok.has_value());
    const auto j = decode_report(log);
    CHECK(j["crc"] == "not received");
    CHECK(j["crc_ok"].is_null());
    CHECK(j["gyro"]["crc"] == "not received");
    CHECK(j["accel"]["crc"] == "not received");
    CHECK(j["clean"] == false);
    // The gyro CRC good, the accelerometer's cut: not received, not ok.
    Bytes v = uart_stream(gb, ab);
    v.resize(uart_accel_data(gb.size()) + ab.size() + 1);
    const DecodedLog l2 = decode_uart(v);
    CHECK(l2.crc == CrcState::not_received);
    CHECK(decode_report(l2)["gyro"]["crc"] == "ok");
    CHECK(decode_report(l2)["accel"]["crc"] == "not received");
    // A mismatch stays a mismatch.
    Bytes w = uart_stream(gb, ab);
    w[uart_gyro_data() + 7] ^= 1;
    CHECK(decode_uart(w).crc == CrcState::mismatch);
    CHECK(decode_report(decode_uart(w))["crc_ok"] == false);
    CHECK(decode_report(decode_uart(uart_stream(gb, ab)))["crc_ok"] == true);
    CHECK(decode_report(decode_flash(flash_image(gb, ab)))["crc"] == "none");
}

TEST_CASE("cut transfer: every tick whose bytes all arrived and whose step the cut confirms is kept") {
    const auto g = make_ticks(true, 0, 8, {9});
    const auto a = make_ticks(false, 0, 8, {11});
    const Bytes gb = region_bytes(g), ab = region_bytes(a);
    const std::size_t ad = uart_accel_data(gb.size());
    struct Case {
        const char* what;
        std::size_t cut;              // bytes of the capture kept
        std::uint32_t accel_ticks;    // decoded
    };
    const Case cases[] = {
        {"cut 3 bytes into tick 5's record", ad + 5 * 72 + 3, 5},
        {"cut 1 byte into tick 5's record", ad + 5 * 72 + 1, 5},
        {"cut exactly after tick 4", ad + 5 * 72, 5},
        {"cut inside the last sample of tick 7", ad + 8 * 72 - 2, 7},
        {"cut inside the accelerometer CRC, all data present", ad + 8 * 72 + 1, 8},
        {"cut after all data, before the CRC", ad + 8 * 72, 8},
    };
    for (const auto& c : cases) {
        for (const bool abort : {false, true}) {
            CAPTURE(c.what);
            CAPTURE(abort);
            Bytes u = uart_stream(gb, ab);
            u.resize(c.cut);
            if (abort) put_text(u, "\r\nABORT\r\nOK s\r\n");
            const DecodedLog log = decode_uart(u);
            INFO(all_damage(log));
            CHECK(log.gyro.ticks.size() == 8);
            CHECK(log.accel.ticks.size() == c.accel_ticks);
            for (std::size_t i = 0; i < log.accel.ticks.size(); ++i) CHECK(log.accel.ticks[i].samples == a[i].samples);
            std::vector<std::uint32_t> lost;
            for (std::uint32_t k = c.accel_ticks; k < 8; ++k) lost.push_back(k);
            CHECK(log.accel.lost_ticks == lost);
            CHECK(log.crc == CrcState::not_received);
            CHECK(!log.clean());
        }
    }
    // The same in the gyro section (cut in tick 3's record, ABORT): gyro 0..2 kept.
    Bytes u = uart_stream(gb, ab);
    u.resize(uart_gyro_data() + 3 * 60 + 4);
    put_text(u, "\r\nABORT\r\n");
    const DecodedLog log = decode_uart(u);
    INFO(all_damage(log));
    CHECK(log.gyro.ticks.size() == 3);
    CHECK(log.gyro.lost_ticks == std::vector<std::uint32_t>{3});
    // A cut whose first bytes do not match the next tick's record confirms nothing.
    Bytes w = uart_stream(gb, ab);
    w.resize(ad + 5 * 72 + 3);
    w[ad + 5 * 72 + 2] ^= 0x40;  // tick 5's number byte changed (a drop or a change before the cut)
    const DecodedLog lw = decode_uart(w);
    INFO(all_damage(lw));
    CHECK(lw.accel.ticks.size() == 4);
}
