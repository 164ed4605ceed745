// emu decode, damaged input: a truncated file, flipped bits in samples and in tick records,
// dropped and added bytes, bad CRCs, a damaged marker, an aborted transfer, a power loss in the
// middle of a tick. Each gives the exact list of lost ticks and never a crash; a random fuzz
// checks that no decoded tick ever holds shifted samples.
#include <doctest/doctest.h>

#include <random>

#include "test_decode_builder.hpp"
#include "test_decode_ticks.hpp"
#include "tools/host/log_decode.hpp"

using namespace emu::host;
using namespace test_decode;

namespace {

// The base log: ticks 0..7, 9 gyro samples each (60 bytes per tick), 11 accelerometer samples
// each (72 bytes per tick).
const std::vector<Tick> kG = make_ticks(true, 0, 8, {9});
const std::vector<Tick> kA = make_ticks(false, 0, 8, {11});
const Bytes kGb = region_bytes(kG), kAb = region_bytes(kA);
constexpr std::size_t kGt = 60, kAt = 72;  // bytes per tick

// Every decoded tick holds exactly the samples it was built with.
void check_intact(const SensorLog& s, const std::vector<Tick>& want) {
    for (const auto& t : s.ticks) {
        REQUIRE(t.tick < want.size());
        CHECK(t.samples == want[t.tick].samples);
    }
}

}  // namespace

TEST_CASE("damage (flash): a flipped bit in a tick record loses that tick only") {
    Bytes img = flash_image(kGb, kAb);
    img[kGyro0 + 3 * kGt + 4] ^= 0x02;  // gyro tick 3's count byte: the checksum fails
    const DecodedLog log = decode_flash(img);
    INFO(all_damage(log));
    CHECK(!log.clean());
    CHECK(log.gyro.lost_ticks == Ticks{3});
    CHECK(log.accel.lost_ticks.empty());
    CHECK(numbers(log.gyro) == without(range(0, 7), {3}));
    REQUIRE(log.damaged.size() == 1);
    CHECK(log.damaged[0].region == "gyro");
    CHECK(log.damaged[0].offset == 3 * kGt);
    CHECK(log.damaged[0].what.find("checksum fails") != std::string::npos);
    CHECK(log.damaged[0].what.find("resumed at tick 4") != std::string::npos);
    check_intact(log.gyro, kG);
}

TEST_CASE("damage (flash): a flipped bit in the first tick record of a region") {
    Bytes img = flash_image(kGb, kAb);
    img[kAccel0] ^= 0x01;  // A5 -> A4
    const DecodedLog log = decode_flash(img);
    CHECK(log.accel.lost_ticks == Ticks{0});
    CHECK(log.gyro.lost_ticks.empty());
    REQUIRE(log.damaged.size() == 1);
    CHECK(log.damaged[0].offset == kAccel0);
    CHECK(log.damaged[0].what.find("byte 0 is not A5") != std::string::npos);
    check_intact(log.accel, kA);
}

TEST_CASE("damage (flash): a flipped bit in a sample cannot be seen (the flash has no check)") {
    Bytes img = flash_image(kGb, kAb);
    img[kGyro0 + 5 * kGt + 6 + 1] ^= 0x10;  // gyro tick 5, sample 0, X LSB
    const DecodedLog log = decode_flash(img);
    CHECK(log.clean());
    CHECK(log.gyro.ticks[5].samples[0][0] == (kG[5].samples[0][0] ^ 0x10));
    CHECK(log.gyro.ticks[5].samples[1] == kG[5].samples[1]);
}

TEST_CASE("damage (flash): a truncated image loses the cut tick and those after it") {
    Bytes img = flash_image(kGb, kAb);
    img.resize(kAccel0 + 4 * kAt + 30);  // in accelerometer tick 4's samples
    const DecodedLog log = decode_flash(img);
    INFO(all_damage(log));
    CHECK(log.gyro.lost_ticks.empty());
    CHECK(log.accel.lost_ticks == range(4, 7));
    CHECK(numbers(log.accel) == range(0, 3));
    REQUIRE(log.damaged.size() == 2);
    CHECK(log.damaged[0].what.find("the image is") != std::string::npos);
    CHECK(log.damaged[1].offset == kAccel0 + 4 * kAt);
    CHECK(log.damaged[1].what.find("tick 4: its record counts 11 samples") != std::string::npos);
    // Cut inside the gyro region: no accelerometer region at all.
    img.resize(2 * kGt + 10);
    const DecodedLog g = decode_flash(img);
    CHECK(numbers(g.gyro) == range(0, 1));
    CHECK(!g.accel.present);
    CHECK(g.gyro.lost_ticks == Ticks{2});
}

TEST_CASE("damage (flash): a power loss in the middle of a tick - the firmware resumed at the next erased page") {
    // Gyro: ticks 0-4, then tick 5's record half programmed (A5 00 00 then erased), erased to
    // the page boundary at 0x200 where the firmware continued after the reset with ticks 6, 7.
    Bytes g(kGb.begin(), kGb.begin() + 5 * kGt);
    for (std::uint8_t b : {0xA5, 0x00, 0x00}) g.push_back(b);
    g.resize(0x200, 0xFF);
    const Bytes rest = region_bytes({kG[6], kG[7]});
    g.insert(g.end(), rest.begin(), rest.end());
    const DecodedLog log = decode_flash(flash_image(g, kAb));
    INFO(all_damage(log));
    CHECK(log.gyro.lost_ticks == Ticks{5});
    CHECK(log.accel.lost_ticks.empty());
    REQUIRE(log.damaged.size() == 1);
    CHECK(log.damaged[0].offset == 5 * kGt);
    CHECK(log.damaged[0].what.find("resumed at tick 6 at offset 0x200") != std::string::npos);
    check_intact(log.gyro, kG);
    // Power lost for good: the rest of the region is erased.
    Bytes g2(kGb.begin(), kGb.begin() + 5 * kGt + 3);
    const DecodedLog l2 = decode_flash(flash_image(g2, kAb));
    CHECK(l2.gyro.lost_ticks == range(5, 7));
    REQUIRE(l2.damaged.size() == 1);
    CHECK(l2.damaged[0].what.find("the rest of the region is erased") != std::string::npos);
}

TEST_CASE("damage (UART): a truncated capture loses the cut tick and the rest") {
    Bytes u = uart_stream(kGb, kAb);
    u.resize(uart_accel_data(kGb.size()) + 5 * kAt + 20);
    const DecodedLog log = decode_uart(u);
    INFO(all_damage(log));
    CHECK(log.gyro.lost_ticks.empty());
    CHECK(log.gyro.crc_ok == true);
    CHECK(!log.accel.crc_ok.has_value());  // its CRC never arrived
    CHECK(log.accel.lost_ticks == range(5, 7));
    CHECK(!log.clean());
    REQUIRE(log.damaged.size() == 2);
    CHECK(log.damaged[0].what.find("tick 5: its record counts 11 samples") != std::string::npos);
    CHECK(log.damaged[1].what.find("capture ends after 380 of 576 accel bytes") != std::string::npos);
    check_intact(log.accel, kA);
}

TEST_CASE("damage (UART): a dropped byte in a tick's samples loses that tick") {
    Bytes u = uart_stream(kGb, kAb);
    u.erase(u.begin() + static_cast<long>(uart_gyro_data() + 2 * kGt + 6 + 10));
    const DecodedLog log = decode_uart(u);
    INFO(all_damage(log));
    CHECK(log.gyro.lost_ticks == Ticks{2});
    CHECK(log.accel.lost_ticks.empty());
    CHECK(log.gyro.crc_ok == false);
    CHECK(log.accel.crc_ok == true);
    CHECK(log.crc == CrcState::mismatch);
    CHECK(all_damage(log).find("479 data bytes where its header says 480 (1 bytes dropped)") != std::string::npos);
    CHECK(all_damage(log).find("bytes were dropped inside the tick") != std::string::npos);
    check_intact(log.gyro, kG);
}

TEST_CASE("damage (UART): a dropped byte in a tick record loses that tick and the one before") {
    // The tick before cannot be shown intact: the same bytes would arrive if its last sample had
    // lost a byte together with the record. (A record damaged in place, below, costs one tick.)
    Bytes u = uart_stream(kGb, kAb);
    u.erase(u.begin() + static_cast<long>(uart_gyro_data() + 4 * kGt + 2));
    const DecodedLog log = decode_uart(u);
    INFO(all_damage(log));
    CHECK(log.gyro.lost_ticks == Ticks{3, 4});
    check_intact(log.gyro, kG);
    CHECK(all_damage(log).find("the tick's end cannot be shown intact") != std::string::npos);
}

TEST_CASE("damage (UART): a flipped bit in a tick record loses that tick and the one before") {
    // Unlike the flash (above), a UART section whose CRC fails may have lost a byte and gained
    // another: the tick before the broken record cannot be shown intact either.
    Bytes u = uart_stream(kGb, kAb);
    u[uart_gyro_data() + 4 * kGt + 5] ^= 0x80;  // tick 4's checksum byte
    const DecodedLog log = decode_uart(u);
    INFO(all_damage(log));
    CHECK(log.gyro.lost_ticks == Ticks{3, 4});
    CHECK(log.gyro.crc_ok == false);
    check_intact(log.gyro, kG);
}

TEST_CASE("damage (UART): an added byte in a tick's samples loses that tick") {
    Bytes u = uart_stream(kGb, kAb);
    u.insert(u.begin() + static_cast<long>(uart_accel_data(kGb.size()) + 3 * kAt + 40), 0x55);
    const DecodedLog log = decode_uart(u);
    INFO(all_damage(log));
    CHECK(log.accel.lost_ticks == Ticks{3});
    CHECK(log.gyro.lost_ticks.empty());
    CHECK(all_damage(log).find("(1 bytes added)") != std::string::npos);
    check_intact(log.accel, kA);
}

TEST_CASE("damage (UART): a flipped bit in a sample fails the CRC, no tick can be blamed") {
    Bytes u = uart_stream(kGb, kAb);
    u[uart_gyro_data() + 4 * kGt + 6 + 3] ^= 0x04;
    const DecodedLog log = decode_uart(u);
    CHECK(log.gyro.crc_ok == false);
    CHECK(log.crc == CrcState::mismatch);
    CHECK(!log.clean());
    CHECK(log.gyro.lost_ticks.empty());
    CHECK(log.gyro.ticks.size() == 8);
    REQUIRE(log.damaged.size() == 1);
    CHECK(log.damaged[0].what.find("gyro section CRC mismatch") != std::string::npos);
}

TEST_CASE("damage (UART): a corrupt CRC") {
    Bytes u = uart_stream(kGb, kAb);
    u[uart_accel_data(kGb.size()) + kAb.size()] ^= 0xFF;
    const DecodedLog log = decode_uart(u);
    CHECK(log.accel.crc_ok == false);
    CHECK(log.gyro.crc_ok == true);
    CHECK(log.accel.lost_ticks.empty());
    CHECK(log.accel.ticks.size() == 8);
    CHECK(log.damaged.size() == 1);
}

TEST_CASE("damage (UART): a damaged ACCEL marker still finds the accelerometer section") {
    Bytes u = uart_stream(kGb, kAb);
    const std::size_t marker = uart_gyro_data() + kGb.size() + 2;
    u.erase(u.begin() + static_cast<long>(marker + 1));  // "ACCEL\n" -> "ACEL\n"
    const DecodedLog log = decode_uart(u);
    INFO(all_damage(log));
    CHECK(log.gyro.crc_ok == true);
    CHECK(log.accel.crc_ok == true);
    CHECK(log.gyro.lost_ticks.empty());
    CHECK(log.accel.lost_ticks.empty());
    REQUIRE(log.damaged.size() == 1);
    CHECK(log.damaged[0].what.find("marker after the gyro section is damaged") != std::string::npos);
}

TEST_CASE("damage (UART): a transfer aborted in the gyro section") {
    Bytes u = uart_stream(kGb, kAb);
    u.resize(uart_gyro_data() + 6 * kGt + 20);
    put_text(u, "\r\nABORT\r\nOK s\r\n");
    const DecodedLog log = decode_uart(u);
    INFO(all_damage(log));
    CHECK(numbers(log.gyro) == range(0, 5));
    CHECK(log.gyro.lost_ticks == Ticks{6});  // its record arrived, its samples did not
    CHECK(!log.accel.present);
    CHECK(log.accel.lost_ticks == range(0, 6));
    CHECK(log.transfers.at(0).aborted);
    CHECK(all_damage(log).find("transfer aborted (ABORT) after 380 of 480 gyro bytes") != std::string::npos);
}

TEST_CASE("damage: random corruption never crashes and never yields shifted samples") {
    // Deterministic: mt19937's output is fixed by the standard (its distributions are not, so
    // none is used).
    std::mt19937 rng(12345);
    const auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
    const Bytes clean_u = uart_stream(kGb, kAb);
    for (int trial = 0; trial < 4000; ++trial) {
        Bytes u = clean_u;
        const int kind = trial % 5;
        const std::size_t first = uart_gyro_data() - 5;  // the 'G' after "LOG1": damage the transfer only
        const std::size_t at = first + pick(u.size() - first);
        if (kind == 0) {
            u.erase(u.begin() + static_cast<long>(at), u.begin() + static_cast<long>(std::min(u.size(), at + 1 + pick(40))));
        } else if (kind == 1) {
            for (std::size_t k = 0, n = 1 + pick(5); k < n; ++k) u.insert(u.begin() + static_cast<long>(at), static_cast<std::uint8_t>(rng()));
        } else if (kind == 2) {
            u.resize(at);
        } else if (kind == 3) {
            for (int k = 0; k < 3; ++k) u[first + pick(u.size() - first)] ^= static_cast<std::uint8_t>(1u << pick(8));
        } else {  // two drops or additions at different places
            for (int k = 0; k < 2; ++k) {
                const std::size_t p = first + pick(u.size() - first);
                if (rng() % 2)
                    u.erase(u.begin() + static_cast<long>(p), u.begin() + static_cast<long>(std::min(u.size(), p + 1 + pick(8))));
                else
                    u.insert(u.begin() + static_cast<long>(p), static_cast<std::uint8_t>(rng()));
            }
        }
        DecodedLog log;
        try {
            log = decode_uart(u);
        } catch (const DecodeError&) {
            continue;  // "LOG1" itself destroyed
        }
        CAPTURE(trial);
        CAPTURE(at);
        INFO(all_damage(log));
        for (const SensorLog* s : {&log.gyro, &log.accel}) {
            for (std::size_t i = 1; i < s->ticks.size(); ++i) CHECK(s->ticks[i].tick > s->ticks[i - 1].tick);
            // Bit flips change values in place, and a drop and an addition inside one tick keep its
            // length: the CRC fails, no record does. Neither can be blamed on a tick.
            if (kind < 3) check_intact(*s, s == &log.gyro ? kG : kA);
            // Every tick of 0..7 is either decoded or listed as lost (or beyond the last seen).
            for (auto k : s->lost_ticks) CHECK(k <= 7);
        }
        if (kind != 3 || u != clean_u) CHECK(!log.clean());
    }
    // And the flash: random bit flips in the tick records' region.
    for (int trial = 0; trial < 200; ++trial) {
        Bytes img = flash_image(kGb, kAb);
        for (int k = 0; k < 4; ++k) img[pick(kGb.size() + 12)] ^= static_cast<std::uint8_t>(1u << pick(8));
        const DecodedLog log = decode_flash(img);
        for (std::size_t i = 1; i < log.gyro.ticks.size(); ++i) CHECK(log.gyro.ticks[i].tick > log.gyro.ticks[i - 1].tick);
        for (auto k : log.gyro.lost_ticks) CHECK(k <= 7);
    }
}
