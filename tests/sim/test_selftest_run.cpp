// The self-test firmware end to end (issue #2): a whole run through emu::sim::run, checked
// at every device the firmware talks to. Figures follow from the firmware's settings:
// Timer1 on SOSC with PR1 = 3276 ticks every 3277 / 32768 Hz = 0.100006 s, so 19 ticks fit
// in 2 s; each tick writes one I2C register and clocks 4 SPI bytes (0x9F + 3 ID bytes).
#include <doctest/doctest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "emu/sim/run.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;

TEST_CASE("selftest: banner and echo reach the PC, I2C and SPI targets see every tick, the CPU sleeps") {
    const fs::path dir = emu::test::scratch_folder("selftest");
    fs::create_directories(dir);
    emu::sim::RunSpec spec;
    spec.name = "selftest_e2e";
    spec.board = emu::sim::BoardKind::selftest;
    spec.duration_s = 2.0;
    spec.firmware_path = std::string(EMU_FIRMWARE_DIR) + "/selftest.so";
    spec.firmware_label = "selftest";
    // 0x00 wakes the sleeping UART (U1MODE.WAKE) and is not received; "ab" is echoed.
    spec.host.push_back({0.35, {0x00, 'a', 'b'}});
    const auto r = emu::sim::run(spec, dir.string());
    const auto& s = r.summary;

    CHECK(std::string(r.uart.begin(), r.uart.end()) == "selftest\r\nab");
    CHECK(s["uart"]["pc_framing_errors"] == 0);
    CHECK(s["cpu"]["isr"]["T1"]["count"] == 19);
    CHECK(s["cpu"]["isr"]["U1RX"]["count"] == 3);  // the wake-up edge, then 'a' and 'b'
    CHECK(s["devices"]["led_toggles"] == 19);
    CHECK(s["devices"]["i2c_target"]["writes"] == 19);
    CHECK(s["devices"]["i2c_target"]["reg0"] == 19);  // the tick count the firmware wrote last
    CHECK(s["bus"]["i2c"]["transactions"] == 19);
    CHECK(s["bus"]["i2c"]["violation_count"] == 0);
    CHECK(s["devices"]["spi_target"]["commands"] == 19);
    CHECK(s["bus"]["spi"]["bytes"] == 19 * 4);
    // Asleep except for 19 ISRs of ~118 us and the start-up: well above 99 %.
    CHECK(s["cpu"]["sleep_fraction"].get<double>() > 0.99);
    CHECK(s["cpu"]["isr"]["T1"]["max_us"].get<double>() < 200.0);
    CHECK(s["findings"]["list"].size() == 0);  // no warnings at all: the firmware follows the rules
    CHECK(r.ok);
    fs::remove_all(dir);
}
