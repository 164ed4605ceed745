// Firmware parameters from the scenario (issue #14 §1), through the real binary: firmware:
// {name, params}, --set firmware.params.X=V, the device keys mapped onto the parameters (the
// intent check then verifies the firmware configured the part), errors that name the file,
// line and key, summary.json's firmware_params, and `emu fw info`.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/run_emu.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;

namespace {

struct Out {
    int exit_code;
    std::string text;
};

fs::path scratch() { return emu::test::scratch_folder("fwparams"); }

Out emu_cmd(const std::string& args) {
    const auto r = emu::test::run_emu_in(args, scratch());
    return {r.exit_code, r.output};
}

using emu::test::read_file;

nlohmann::json summary_of(const fs::path& out) { return nlohmann::json::parse(read_file(out / "summary.json")); }

// A 2.05 s run of the logger at rest, started at 0.05 s; `firmware` and `device` as given.
fs::path scenario(const std::string& name, const std::string& firmware, const std::string& device = "") {
    const fs::path p = scratch() / (name + ".yaml");
    std::ofstream(p) << "name: " << name << "\nduration_s: 2.05\nseed: 3\nfirmware: " << firmware << "\n"
                     << (device.empty() ? "" : "device:\n" + device) << "host:\n  - {at_s: 0.05, send: \"\\0r\"}\n"
                     << "analysis: {enabled: false}\n";
    return p;
}

Out run(const fs::path& sc, const fs::path& out, const std::string& extra = "") {
    fs::remove_all(out);
    return emu_cmd("run " + sc.string() + " -q --out " + out.string() + " " + extra);
}

}  // namespace

TEST_CASE("fw params cli: device.accel.odr_hz 200 sets the logger's parameter - about 20 samples a tick, intent check passes") {
    const fs::path out = scratch() / "odr200";
    const auto r = run(scenario("odr200", "logger", "  accel: {odr_hz: 200}\n"), out);
    CAPTURE(r.text);
    REQUIRE(r.exit_code == 0);
    const auto s = summary_of(out);
    CHECK(s["firmware_params"]["accel_odr_hz"] == 200.0);
    CHECK(s["device"]["configured"]["accel_odr_hz"] == 200.0);
    CHECK(s["device"]["not_honoured"].empty());
    CHECK(s["fifo"]["accel"]["max_fill"].get<int>() >= 20);
    CHECK(s["fifo"]["accel"]["max_fill"].get<int>() <= 24);  // 22 at the seed board's +10 %
    // The same through firmware.params, and through --set: the same run.
    const fs::path out2 = scratch() / "odr200-params";
    REQUIRE(run(scenario("odr200", "{name: logger, params: {accel_odr_hz: 200}}"), out2).exit_code == 0);
    CHECK(read_file(out / "flash.bin") == read_file(out2 / "flash.bin"));
    const fs::path out3 = scratch() / "odr200-set";
    REQUIRE(run(scenario("odr200", "logger"), out3, "--set firmware.params.accel_odr_hz=200").exit_code == 0);
    CHECK(read_file(out / "flash.bin") == read_file(out3 / "flash.bin"));
    CHECK(summary_of(out3)["firmware_params"]["accel_odr_hz"] == 200.0);
    // And the default differs.
    const fs::path out4 = scratch() / "odr100";
    REQUIRE(run(scenario("odr200", "logger"), out4).exit_code == 0);
    CHECK(read_file(out / "flash.bin") != read_file(out4 / "flash.bin"));
    CHECK(summary_of(out4)["firmware_params"]["accel_odr_hz"] == 100.0);
}

TEST_CASE("fw params cli: the aux jumper as device.accel_bus or as firmware.params.accel_bus is one setting") {
    const fs::path a = scratch() / "aux-device", b = scratch() / "aux-param";
    REQUIRE(run(scenario("aux", "logger", "  accel_bus: gyro_aux\n"), a).exit_code == 0);
    REQUIRE(run(scenario("aux", "{name: logger, params: {accel_bus: gyro_aux}}"), b).exit_code == 0);
    CHECK(read_file(a / "flash.bin") == read_file(b / "flash.bin"));
    const auto s = summary_of(b);
    CHECK(s["firmware_params"]["accel_bus"] == "gyro_aux");
    CHECK(s["device"]["accel_bus"] == "gyro_aux");  // the board's jumper follows the parameter
    CHECK(s["bus"]["i2c_aux"]["transactions"].get<int>() > 0);
    // Both, disagreeing: refused.
    const auto r = run(scenario("aux", "{name: logger, params: {accel_bus: mcu}}", "  accel_bus: gyro_aux\n"),
                       scratch() / "aux-both");
    CHECK(r.exit_code == 2);
    CHECK(r.text.find("one setting given twice") != std::string::npos);
}

TEST_CASE("fw params cli: scenario errors name the file, line and key - unknown, out of range, refused by the firmware") {
    const fs::path sc = scenario("bad", "{name: logger, params: {accel_odr: 200}}");
    const auto r = run(sc, scratch() / "bad");
    CAPTURE(r.text);
    CHECK(r.exit_code == 2);
    CHECK(r.text.find(sc.string() + ":4:") != std::string::npos);
    CHECK(r.text.find("key 'firmware.params.accel_odr': firmware 'logger' has no parameter 'accel_odr'; its "
                      "parameters: accel_bus, accel_odr_hz") != std::string::npos);

    const auto r2 = run(scenario("bad2", "{name: logger, params: {flash_write: pages}}"), scratch() / "bad2");
    CHECK(r2.exit_code == 2);
    CHECK(r2.text.find("key 'firmware.params.flash_write': 'pages' is not one of buffered, page_per_sample") !=
          std::string::npos);

    // The firmware's own check: the key that set it, and why. 2 kHz is a rate the part makes
    // (8 kHz / 4), but only with DLPF_CFG 0, which the logger's default gyro_dlpf_hz 42 is not.
    const fs::path sc3 = scenario("bad3", "logger", "  gyro: {rate_hz: 2000}\n");
    const auto r3 = run(sc3, scratch() / "bad3");
    CAPTURE(r3.text);
    CHECK(r3.exit_code == 2);
    CHECK(r3.text.find(sc3.string() + ":6:") != std::string::npos);
    CHECK(r3.text.find("key 'device.gyro.rate_hz': firmware 'logger' refuses it: gyro_rate_hz: the IMU-3000 samples "
                       "at 1 kHz / (SMPLRT_DIV + 1)") != std::string::npos);

    const auto r4 = run(scenario("bad4", "{name: sampler, params: {accel_odr_hz: 200}}"), scratch() / "bad4");
    CHECK(r4.exit_code == 2);
    CHECK(r4.text.find("firmware 'sampler' declares no parameters") != std::string::npos);

    const auto r5 = run(scenario("bad5", "logger"), scratch() / "bad5", "--set firmware.params.tick_pr1=10");
    CHECK(r5.exit_code == 2);
    CHECK(r5.text.find("--set firmware.params.tick_pr1=10") != std::string::npos);
    CHECK(r5.text.find("expected a whole number from 327 to 65535") != std::string::npos);
}

TEST_CASE("fw params cli: tick_pr1 1637 ticks every 0.05 s and the PC side times the ticks by it") {
    const fs::path sc = scratch() / "tick.yaml";
    std::ofstream(sc) << "name: tick\nduration_s: 4\nseed: 3\nfirmware: {name: logger, params: {tick_pr1: 1637}}\n"
                      << "host:\n  - {at_s: 0.05, send: \"\\0r\"}\n";
    const fs::path out = scratch() / "tick";
    const auto r = run(sc, out);
    CAPTURE(r.text);
    REQUIRE(r.exit_code <= 1);
    const auto s = summary_of(out);
    CHECK(s["firmware_params"]["tick_pr1"] == 1637);
    CHECK(s["cpu"]["isr"]["T1"]["count"].get<int>() >= 78);  // 4 s / 0.05 s
    // The seed board's clocks: accelerometer +10 %, gyro -10 % of 100 Hz, whatever the tick.
    CHECK(s["pc"]["accel_rate_hz"].get<double>() == doctest::Approx(110).epsilon(0.01));
    CHECK(s["pc"]["gyro_rate_hz"].get<double>() == doctest::Approx(90).epsilon(0.01));
}

TEST_CASE("fw params cli: emu fw info lists the parameters with defaults, limits, units and meaning") {
    const auto r = emu_cmd("fw info logger");
    CAPTURE(r.text);
    CHECK(r.exit_code == 0);
    CHECK(r.text.find("11 parameters") != std::string::npos);
    CHECK(r.text.find("accel_odr_hz           real default 100        one of 800, 400, 200, 100, 50, 12.5, 6.25, "
                      "1.56 Hz; also set by device.accel.odr_hz") != std::string::npos);
    CHECK(r.text.find("erase_at_start         bool default false") != std::string::npos);
    CHECK(r.text.find("MMA8451Q output data rate (CTRL_REG1.DR)") != std::string::npos);
    const auto none = emu_cmd("fw info sampler");
    CHECK(none.exit_code == 0);
    CHECK(none.text.find("declares no parameters") != std::string::npos);
    const auto missing = emu_cmd("fw info no_such_firmware");
    CHECK(missing.exit_code == 2);
    CHECK(missing.text.find("no_such_firmware") != std::string::npos);
}

TEST_CASE("fw params cli: the PC side reads the counts at the firmware's ranges - a 2000 deg/s, 8 g run scores as well as the default") {
    // The log records counts, not units: at +-2000 deg/s a count is 1/16.4 deg/s, at +-8 g
    // 1/1024 g. Read at the defaults' 131 and 4096, the rates come out 8x too small and gravity
    // 4x too small, and the fused inclination is off by degrees (2.1 deg on walk.yaml).
    const std::string walk = std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml";
    double incl[2];
    int k = 0;
    for (const char* set : {"", "--set device.gyro.range_dps=2000 --set device.accel.range_g=8"}) {
        const fs::path out = scratch() / (k ? "wide" : "default");
        const auto r = emu_cmd("run " + walk + " -q --out " + out.string() + " --set duration_s=20 " + set);
        CAPTURE(r.text);
        REQUIRE(r.exit_code <= 1);
        const auto s = summary_of(out);
        incl[k++] = s["orientation"]["inclination_rmse_deg"].get<double>();
        if (k == 2) {
            CHECK(s["firmware_params"]["gyro_range_dps"] == 2000);
            CHECK(s["firmware_params"]["accel_range_g"] == 8);
        }
    }
    CHECK(incl[0] < 0.6);
    CHECK(incl[1] < 0.6);
    CHECK(std::abs(incl[1] - incl[0]) < 0.1);
}
