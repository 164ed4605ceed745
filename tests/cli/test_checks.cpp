// Named checks (docs/checks.md): every shipped scenario passes its expect:, and each check can
// fail when the firmware or the scenario provokes it, with the right name (and time where the
// offence is a finding). Runs the real binary.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "emu/sim/checks.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;

namespace {

struct Out {
    int exit_code;
    std::string text;
};

Out sh(const std::string& args) {
    const fs::path log = emu::test::scratch_folder("checks") / "log.txt";
    const int status = std::system((std::string(EMU_BINARY) + " " + args + " > " + log.string() + " 2>&1").c_str());
    std::stringstream ss;
    ss << std::ifstream(log).rdbuf();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
}

const std::string walk = std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml";

nlohmann::json run_walk(const std::string& extra, int want_exit) {
    const fs::path out = emu::test::scratch_folder("checks") / "out";
    fs::remove_all(out);
    // Three seconds of standing: walk.yaml's inclination_beats is a claim about its whole minute
    // (its own run is checked by "every shipped scenario passes its expectations"), so it is off
    // here, where each test is about another check.
    const auto r = sh("run " + walk + " -q --set duration_s=3 --set 'expect.inclination_beats=[]' " + extra +
                      " --out " + out.string());
    CAPTURE(r.text);
    CHECK(r.exit_code == want_exit);
    nlohmann::json s;
    std::ifstream(out / "summary.json") >> s;
    return s;
}

}  // namespace

TEST_CASE("checks: every shipped scenario passes its expectations (emu check, shortened)") {
    // Cut to 8 s, a run ends a few strides or a stumble into its motion, where the gyro alone from
    // a calibrated start is the better estimate (docs/filters.md, robust's known weakness): the
    // scenarios' inclination_beats is a claim about their whole length and is left out here.
    // faulty_night's faults come after 8 s (a fault the run does not reach is an error): its own
    // test runs it whole (tests/cli/test_faulty_night.cpp).
    std::string files;
    for (const auto& e : fs::directory_iterator(std::string(EMU_SOURCE_DIR) + "/scenarios"))
        if (e.path().extension() == ".yaml" && e.path().stem() != "faulty_night") files += " " + e.path().string();
    const auto r = sh("check" + files + " --set duration_s=8 --set 'expect.inclination_beats=[]'");
    CAPTURE(r.text);
    CHECK(r.exit_code == 0);
    CHECK(r.text.find("FAIL") == std::string::npos);
    CHECK(r.text.find("PASS  ") != std::string::npos);
}

TEST_CASE("checks: a tick too long overflows the accelerometer FIFO and fifo_overflows fails with its time") {
    // sampler_slow reads the FIFOs every 0.5 s: the 32-sample FIFO at 110 Hz is full after 0.29 s.
    const auto s = run_walk("--firmware sampler_slow", 1);
    const auto& c = s["checks"]["fifo_overflows"];
    CHECK_FALSE(c["pass"].get<bool>());
    CHECK(c["value"].get<double>() > 0);
    REQUIRE(c.contains("first_t_s"));
    CHECK(c["first_t_s"].get<double>() > 0.25);
    CHECK(c["first_t_s"].get<double>() < 0.6);
    CHECK_FALSE(s["ok"].get<bool>());
    const auto r = sh("check " + walk + " --set duration_s=3 --set 'firmware=sampler_slow'");
    CHECK(r.exit_code == 1);
    CHECK(r.text.find("fifo_overflows: fifo_overflows = ") != std::string::npos);
}

TEST_CASE("checks: a faster accelerometer clock changes the samples per tick and accel_max_fill fails") {
    // The seed board's +10 % clock gives 11 per tick; +30 % gives 13, over a limit of 12.
    const auto ok = run_walk("--set expect.accel_max_fill=12", 0);
    CHECK(ok["checks"]["accel_max_fill"]["value"].get<double>() <= 12);
    const auto s = run_walk("--set device.accel.clock_ppm=300000 --set expect.accel_max_fill=12", 1);
    CHECK_FALSE(s["checks"]["accel_max_fill"]["pass"].get<bool>());
    CHECK(s["checks"]["accel_max_fill"]["value"].get<double>() >= 13);
    CHECK(s["checks"]["fifo_overflows"]["pass"].get<bool>());
}

TEST_CASE("checks: a tight ISR budget fails max_isr_us and a weak battery fails brown_outs") {
    const auto s = run_walk("--set expect.max_isr_us=1000", 1);
    CHECK_FALSE(s["checks"]["max_isr_us"]["pass"].get<bool>());
    CHECK(s["checks"]["max_isr_us"]["value"].get<double>() > 3000);
    const auto b = run_walk("--set device.battery.cells=3 --set device.battery.initial_soc=0.1", 1);
    CHECK_FALSE(b["checks"]["brown_outs"]["pass"].get<bool>());
    CHECK(b["checks"]["brown_outs"].contains("first_t_s"));
}

TEST_CASE("checks: an unknown check name in expect is an error listing the known ones") {
    const auto r = sh("run " + walk + " -q --set expect.fifo_overflow=0");
    CHECK(r.exit_code == 2);
    CHECK(r.text.find("unknown key 'expect.fifo_overflow': expected one of fifo_overflows, accel_max_fill") !=
          std::string::npos);
}

TEST_CASE("checks: the flash image gives 9 gyro and 11 accelerometer samples per tick, and a slower gyro clock fails min_samples_per_tick") {
    const auto s = run_walk("", 0);
    CHECK(s["samples"]["gyro"]["per_tick"]["mean"].get<double>() == doctest::Approx(9.0).epsilon(0.02));
    CHECK(s["samples"]["accel"]["per_tick"]["mean"].get<double>() == doctest::Approx(11.0).epsilon(0.02));
    CHECK(s["flash"]["gyro"]["records"].get<double>() > 200);
    CHECK_FALSE(s["flash"]["gyro"]["damaged"].get<bool>());
    const auto slow = run_walk("--set device.gyro.clock_ppm=-300000", 1);  // 70 Hz: 7 per tick
    CHECK_FALSE(slow["checks"]["min_samples_per_tick"]["pass"].get<bool>());
    CHECK(slow["checks"]["min_samples_per_tick"]["value"].get<double>() <= 7);
}

TEST_CASE("checks: a flash left write-protected fails flash_hazards with the time of the first refused program") {
    // logger_test_protected skips the unprotect (WRSR 00) at start-up: the part powers up with
    // BP3..0 = 1111, so the first tick's page programs (about 0.108 s) are refused.
    const auto s = run_walk("--firmware logger_test_protected", 1);
    const auto& c = s["checks"]["flash_hazards"];
    CHECK_FALSE(c["pass"].get<bool>());
    REQUIRE(c.contains("first_t_s"));
    CHECK(c["first_t_s"].get<double>() > 0.1);
    CHECK(c["first_t_s"].get<double>() < 0.2);
    CHECK(c["first_code"] == "write-protected");
    CHECK(s["flash"]["gyro"]["ticks"] == 0);  // nothing reached the array
}

TEST_CASE("checks: overlapping regions fail flash_region_overlap and a full region fails max_flash_fill") {
    // logger_test_overlap: gyro region [0x000000, 0x400100) against the accelerometer's from 0x400001.
    const auto o = run_walk("--firmware logger_test_overlap --set expect.flash_region_overlap=0", 1);
    CHECK(o["flash"]["layout_from"] == "firmware");
    CHECK(o["flash"]["overlap_bytes"] == 0x400100 - 0x400001);
    CHECK_FALSE(o["checks"]["flash_region_overlap"]["pass"].get<bool>());
    const auto d = run_walk("--set expect.flash_region_overlap=0 --set expect.max_flash_fill=0.5", 0);
    CHECK(d["checks"]["flash_region_overlap"]["value"] == 0);
    CHECK(d["checks"]["max_flash_fill"]["value"].get<double>() < 0.001);
    // logger_test_small: 2 KiB regions, full after a couple of seconds: recording stops (FULL).
    const auto f = run_walk("--firmware logger_test_small --set expect.max_flash_fill=0.9", 1);
    CHECK_FALSE(f["checks"]["max_flash_fill"]["pass"].get<bool>());
    CHECK(f["checks"]["max_flash_fill"]["value"].get<double>() > 0.95);
    CHECK(f["checks"]["max_flash_fill"]["value"].get<double>() <= 1.0);
}

TEST_CASE("checks: twelve characters in one burst during the Timer1 ISR overrun the UART, and uart_overruns fails with the time") {
    // The burst starts 0.9 ms after a tick: the ISR (about 7 ms at the same priority as U1RX)
    // keeps the UART ISR waiting while the 4-deep FIFO fills (1.04 ms per character at 9600 baud).
    const auto s = run_walk("--set 'host=[{at_s: 1.0009, send: \"\\0\\0\\0\\0\\0\\0\\0\\0\\0\\0\\0\\0\"}]' "
                            "--set expect.uart_overruns=0",
                            1);
    const auto& c = s["checks"]["uart_overruns"];
    CHECK_FALSE(c["pass"].get<bool>());
    CHECK(c["value"] == 1);
    REQUIRE(c.contains("first_t_s"));
    CHECK(c["first_t_s"].get<double>() > 1.0009 + 4 * 10 / 9600.0);
    CHECK(c["first_t_s"].get<double>() < 1.02);
    // Sent a character at a time, 20 ms apart, the same bytes arrive without an overrun.
    const auto ok = run_walk("--set 'host=[{at_s: 1.0009, send: \"\\0\"}, {at_s: 1.02, send: \"\\0\"}]' "
                             "--set expect.uart_overruns=0",
                             0);
    CHECK(ok["checks"]["uart_overruns"]["value"] == 0);
}

TEST_CASE("checks: interrupt latency and nesting are measured and can fail") {
    // The logger's Timer1 wakes the CPU from Sleep: its latency is the wake-up plus the 3-Tcy
    // entry, about 10.75 us; all its sources share priority 4, so ISRs never nest.
    const auto s = run_walk("--set expect.max_isr_latency_us=5 --set expect.max_isr_nesting=1", 1);
    const auto& l = s["checks"]["max_isr_latency_us"];
    CHECK_FALSE(l["pass"].get<bool>());
    CHECK(l["value"].get<double>() > 5);
    CHECK(l["value"].get<double>() < 100);
    CHECK(s["cpu"]["isr"]["T1"]["max_latency_us"].get<double>() > 3 * 0.25);
    CHECK(s["checks"]["max_isr_nesting"]["pass"].get<bool>());
    CHECK(s["checks"]["max_isr_nesting"]["value"] == 1);
    // fw_nesting lets a priority-5 source preempt a priority-3 ISR: nesting 2 fails a limit of 1.
    const auto n = sh("run " + std::string(EMU_SOURCE_DIR) + "/scenarios/selftest.yaml -q --firmware fw_nesting "
                      "--set duration_s=0.05 --set expect.max_isr_nesting=1 --out " +
                      (emu::test::scratch_folder("checks") / "nesting").string());
    CAPTURE(n.text);
    nlohmann::json ns;
    std::ifstream(emu::test::scratch_folder("checks") / "nesting" / "summary.json") >> ns;
    CHECK(ns["checks"]["max_isr_nesting"]["value"] == 2);
    CHECK_FALSE(ns["checks"]["max_isr_nesting"]["pass"].get<bool>());
}

namespace {

// Tick numbers of the gyro region, walked as docs/formats.md says (independently of emu); a
// gap record (A6) is stepped over and counted in *gaps, an event record (A7: the restart's
// reset-por) stepped over.
std::vector<std::uint32_t> gyro_ticks(const fs::path& flash_bin, int* gaps = nullptr) {
    std::ifstream f(flash_bin, std::ios::binary);
    std::vector<std::uint8_t> img((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::vector<std::uint32_t> ticks;
    for (std::size_t at = 0; at + 6 <= 0x400000 && at + 6 <= img.size();) {
        const std::uint8_t* b = &img[at];
        const bool sums = ((b[0] + b[1] + b[2] + b[3] + b[4] + b[5]) & 0xFF) == 0;
        if (b[0] == 0xA6 && sums) {
            if (gaps) ++*gaps;
            at += 6;
            continue;
        }
        if (b[0] == 0xA7 && sums) {
            at += 6;
            continue;
        }
        if (b[0] != 0xA5 || !sums) break;
        ticks.push_back((std::uint32_t(b[1]) << 16) | (std::uint32_t(b[2]) << 8) | b[3]);
        at += 6 * (1 + (b[4] & 0x7F));
    }
    return ticks;
}

}  // namespace

TEST_CASE("checks: a supply dropout resets the device, the seed's erase-at-start loses the recording, the default keeps it") {
    // 0.3 s without supply at 2.05 s (device.battery.dropouts): the MCU is held in reset and
    // every chip restarts from power-up, then the firmware starts again from main().
    const std::string dropout = "--set 'device.battery.dropouts=[{at_s: 2.05, duration_s: 0.3}]' --set expect.brown_outs=1 "
                                "--set expect.findings_errors=1 --set expect.min_sleep_fraction=0.5";
    const fs::path out = emu::test::scratch_folder("checks") / "out";
    const auto keep = run_walk(dropout, 0);
    CHECK(keep["cpu"]["resets"] == 1);
    CHECK(keep["checks"]["brown_outs"]["value"] == 1);
    int gaps = 0;
    const auto kept = gyro_ticks(out / "flash.bin", &gaps);
    // 20 ticks before the dropout, more after the restart, numbered on without a gap or repeat,
    // and two gap records (formats.md): walk's `r` at 0.5 s, and the restart (unknown length).
    REQUIRE(kept.size() > 22);
    for (std::size_t i = 0; i < kept.size(); ++i) CHECK(kept[i] == i);
    CHECK(gaps == 2);

    const auto lose = run_walk(dropout + " --set firmware.params.erase_at_start=true", 0);
    CHECK(lose["cpu"]["resets"] == 1);
    const auto left = gyro_ticks(out / "flash.bin");
    // The seed erases at start-up: only the ticks after the restart remain, numbered from 0 again.
    CHECK(left.size() < 10);
    CHECK(left.size() + 18 <= kept.size());
    REQUIRE_FALSE(left.empty());
    CHECK(left[0] == 0);

    // A dropout overlapping the previous one is a scenario error that names the key.
    const auto bad = sh("run " + walk + " -q --set 'device.battery.dropouts=[{at_s: 2, duration_s: 1}, {at_s: 2.5, duration_s: 1}]'");
    CHECK(bad.exit_code == 2);
    CHECK(bad.text.find("device.battery.dropouts[1].at_s") != std::string::npos);
}

TEST_CASE("checks: the PC side's checks fail when what reaches the EKF is worse than the limit") {
    // The accelerometer-only tilt during walking sees the gait's accelerations: several degrees
    // of inclination error against walk.yaml's limit of 2.
    // (15 s: walk.yaml stands still for its first 5.)
    const auto a = run_walk("--set duration_s=15 --set analysis.filter=accel", 1);
    CHECK_FALSE(a["checks"]["max_inclination_rmse_deg"]["pass"].get<bool>());
    CHECK(a["checks"]["max_inclination_rmse_deg"]["value"].get<double>() > 2.0);
    // A correlation limit above what the filter reaches.
    const auto c = run_walk("--set duration_s=15 --set expect.min_roll_corr=0.9999999", 1);
    CHECK_FALSE(c["checks"]["min_roll_corr"]["pass"].get<bool>());
    CHECK(c["checks"]["min_roll_corr"]["value"].get<double>() < 0.9999999);
    // A transfer cut short by `s` (the logger answers ABORT): decoded from the UART, ticks are missing.
    const auto t = run_walk("--set 'host=[{at_s: 2.0, send: \"\\0t\"}, {at_s: 2.3, send: \"s\"}]' "
                            "--set analysis.source=uart --set expect.min_sleep_fraction=0",
                            1);
    CHECK(t["pc"]["source"] == "uart.bin");
    CHECK_FALSE(t["checks"]["max_pc_lost_ticks"]["pass"].get<bool>());
    CHECK(t["checks"]["max_pc_lost_ticks"]["value"].get<double>() > 0);
}

TEST_CASE("checks: SPI mode 1 against the flash's modes 0 and 3 fails spi_violations with the time and code") {
    const auto ok = run_walk("--set expect.spi_violations=0", 0);
    CHECK(ok["checks"]["spi_violations"]["value"] == 0);
    const auto s = run_walk("--firmware logger_test_spi_mode1 --set expect.spi_violations=0", 1);
    const auto& c = s["checks"]["spi_violations"];
    CHECK_FALSE(c["pass"].get<bool>());
    CHECK(c["value"].get<double>() > 100);  // every byte to the flash
    CHECK(c["first_code"] == "mode");
    REQUIRE(c.contains("first_t_s"));
    CHECK(c["first_t_s"].get<double>() < 0.05);  // the JEDEC / unprotect at start-up
    CHECK(s["bus"]["spi"]["violations"][0]["what"].get<std::string>().find("SPI mode 1") != std::string::npos);
}

TEST_CASE("checks: firmware that addresses the accelerometer at 0x1C (SA0 low) fails i2c_violations with the time and code") {
    const auto s = run_walk("--firmware logger_test_sa0_low --set expect.i2c_violations=0", 1);
    const auto& c = s["checks"]["i2c_violations"];
    CHECK_FALSE(c["pass"].get<bool>());
    CHECK(c["value"].get<double>() > 10);  // every tick's FIFO read goes unanswered
    CHECK(c["first_code"] == "nack-address");
    REQUIRE(c.contains("first_t_s"));
    CHECK(c["first_t_s"].get<double>() < 0.1);  // the configuration at start-up
    CHECK(s["fifo"]["accel"]["max_fill"].get<double>() == 0);  // never configured: in standby, no samples
}

TEST_CASE("checks: gyro FIFO fill, sleep, battery life and straddling records each fail when provoked") {
    // sampler_slow reads every 0.5 s: ~45 gyro samples (270 bytes) wait in the IMU-3000 FIFO.
    const auto g = run_walk("--firmware sampler_slow --set expect.gyro_max_fill_bytes=200", 1);
    CHECK_FALSE(g["checks"]["gyro_max_fill_bytes"]["pass"].get<bool>());
    CHECK(g["checks"]["gyro_max_fill_bytes"]["value"].get<double>() > 200);
    // A 10 mAh pack at the logger's ~14 mA lasts well under an hour.
    const auto b = run_walk("--set device.battery.capacity_mAh=10 --set expect.min_battery_life_h=1", 1);
    CHECK_FALSE(b["checks"]["min_battery_life_h"]["pass"].get<bool>());
    CHECK(b["checks"]["min_battery_life_h"]["value"].get<double>() < 1);
    // 6-byte records in 256-byte pages: some always straddle (the programming never does).
    const auto st = run_walk("--set expect.flash_straddling_records=0", 1);
    CHECK_FALSE(st["checks"]["flash_straddling_records"]["pass"].get<bool>());
    CHECK(st["flash"]["hazard_count"] == 0);
    // Firmware that busy-polls the UART instead of sleeping.
    const fs::path out = emu::test::scratch_folder("checks") / "busy";
    const auto r = sh("run " + std::string(EMU_SOURCE_DIR) + "/scenarios/selftest.yaml -q --firmware selftest_busy_uart "
                      "--set duration_s=2 --set expect.min_sleep_fraction=0.9 --out " + out.string());
    CHECK(r.exit_code == 1);
    nlohmann::json s;
    std::ifstream(out / "summary.json") >> s;
    CHECK_FALSE(s["checks"]["min_sleep_fraction"]["pass"].get<bool>());
    CHECK(s["checks"]["min_sleep_fraction"]["value"].get<double>() < 0.5);
    fs::remove_all(out);
}

TEST_CASE("checks: an ankle-mounted logger clips the gyro at the firmware's 250 deg/s and max_saturated_samples fails") {
    // The shank swings at up to ~335 deg/s (truth.csv); the logger sets the IMU-3000 to +-250.
    const auto s = run_walk("--set duration_s=12 --set 'motion=[{static: {duration_s: 2}}, {walk: {duration_s: 10, "
                            "cadence_spm: 105, placement: ankle}}]' --set expect.max_saturated_samples=0",
                            1);
    const auto& c = s["checks"]["max_saturated_samples"];
    CHECK_FALSE(c["pass"].get<bool>());
    CHECK(s["pc"]["saturated"]["gyro"].get<double>() > 10);
    // At the waist nothing clips. (Twelve seconds end a few strides into the walk, where the
    // averaged accelerometer still carries the start's change of velocity and the gyro alone is
    // better: walk.yaml's inclination_beats holds for the whole minute, docs/filters.md.)
    const auto w = run_walk("--set duration_s=12 --set expect.max_saturated_samples=0", 0);
    CHECK(w["checks"]["max_saturated_samples"]["value"] == 0);
}

TEST_CASE("checks: inclination_beats passes only strictly below each named baseline, and its failure names the baseline and both figures") {
    // The rule alone, on a summary written here: 0.7 against the gyro's 0.6 and Madgwick's 0.9.
    const auto summary = nlohmann::ordered_json::parse(R"({"orientation": {"filter": "robust",
        "inclination_rmse_deg": 0.7, "baselines": {"gyro": {"inclination_rmse_deg": 0.6},
        "madgwick": {"inclination_rmse_deg": 0.9}}}})");
    const auto c = emu::sim::evaluate_checks(summary, {}, {"gyro", "madgwick"});
    const auto& g = c["inclination_beats.gyro"];
    CHECK_FALSE(g["pass"].get<bool>());
    CHECK(g["value"].get<double>() == 0.7);
    CHECK(g["threshold"].get<double>() == 0.6);
    CHECK(g["why"] == "inclination RMSE of robust = 0.7 deg, not below the gyro baseline's 0.6 deg");
    CHECK(c["inclination_beats.madgwick"]["pass"].get<bool>());
    CHECK_FALSE(c["inclination_beats.madgwick"].contains("why"));
    // Equal is not better.
    auto tie = summary;
    tie["orientation"]["baselines"]["gyro"]["inclination_rmse_deg"] = 0.7;
    CHECK_FALSE(emu::sim::evaluate_checks(tie, {}, {"gyro"})["inclination_beats.gyro"]["pass"].get<bool>());
    // Only the baselines asked for are checked; nothing measured fails and says so.
    CHECK_FALSE(emu::sim::evaluate_checks(summary, {}, {"madgwick"}).contains("inclination_beats.gyro"));
    const auto none = emu::sim::evaluate_checks(nlohmann::ordered_json::object(), {}, {"madgwick"});
    CHECK_FALSE(none["inclination_beats.madgwick"]["pass"].get<bool>());
    CHECK(none["inclination_beats.madgwick"]["value"].is_null());
    CHECK(none["inclination_beats.madgwick"]["why"].get<std::string>().find("not measured") != std::string::npos);
}

TEST_CASE("checks: every run carries the baselines' inclination, scored as the main filter, and inclination_beats uses it") {
    // Fused with a baseline itself, the main figure is the baseline's to the bit: same rows,
    // alignment and score_from_s. And equal does not beat it.
    for (const std::string b : {"gyro", "madgwick"}) {
        CAPTURE(b);
        const auto s = run_walk("--set analysis.filter=" + b + " --set analysis.score_from_s=1 --set 'expect.inclination_beats=[" + b + "]'", 1);
        const auto& o = s["orientation"];
        REQUIRE(o["baselines"].contains(b));
        CHECK(o["baselines"][b]["inclination_rmse_deg"].get<double>() == o["inclination_rmse_deg"].get<double>());
        CHECK(o["baselines"][b]["roll_rmse_deg"].get<double>() == o["roll"]["rmse_deg"].get<double>());
        CHECK_FALSE(s["checks"]["inclination_beats." + b]["pass"].get<bool>());
    }
    // The accelerometer's tilt of each sample: standing (walk.yaml's first 5 s), steadier than
    // the integrated gyro; walking, it sees the gait's accelerations and loses to both.
    const auto still = run_walk("--set analysis.filter=accel --set 'expect.inclination_beats=[gyro]'", 0);
    const auto& sb = still["orientation"]["baselines"];
    CHECK(still["checks"]["inclination_beats.gyro"]["pass"].get<bool>());
    CHECK(still["checks"]["inclination_beats.gyro"]["value"] == still["orientation"]["inclination_rmse_deg"]);
    CHECK(still["checks"]["inclination_beats.gyro"]["threshold"] == sb["gyro"]["inclination_rmse_deg"]);
    CHECK(sb["madgwick"]["inclination_rmse_deg"].get<double>() > 0);
    const auto walking = run_walk("--set duration_s=15 --set analysis.filter=accel --set 'expect.inclination_beats=[gyro, madgwick]'", 1);
    const auto& o = walking["orientation"];
    for (const std::string b : {"gyro", "madgwick"}) {
        CAPTURE(b);
        const auto& c = walking["checks"]["inclination_beats." + b];
        CHECK_FALSE(c["pass"].get<bool>());
        CHECK(o["inclination_rmse_deg"].get<double>() > o["baselines"][b]["inclination_rmse_deg"].get<double>());
        CHECK(c["why"] == fmt::format("inclination RMSE of accel = {:g} deg, not below the {} baseline's {:g} deg",
                                      o["inclination_rmse_deg"].get<double>(), b,
                                      o["baselines"][b]["inclination_rmse_deg"].get<double>()));
    }
    // emu check prints the failure with its figures.
    const auto r = sh("check " + walk + " --set duration_s=15 --set analysis.filter=accel --set 'expect.inclination_beats=[gyro]'");
    CHECK(r.exit_code == 1);
    CHECK(r.text.find("inclination_beats.gyro: inclination RMSE of accel = ") != std::string::npos);
}

TEST_CASE("checks: an unknown baseline in inclination_beats is an error naming the key, the file and line, and the valid names") {
    const fs::path dir = emu::test::scratch_folder("checks") / "beats";
    fs::create_directories(dir);
    const fs::path bad = dir / "bad.yaml";
    std::ofstream(bad) << "include: " << walk << "\nexpect:\n  inclination_beats: [gyro, kalman]\n";
    const auto r = sh("run " + bad.string() + " -q --out " + (dir / "out").string());
    CHECK(r.exit_code == 2);
    CHECK(r.text.find(bad.string() + ":3:") != std::string::npos);
    CHECK(r.text.find("key 'expect.inclination_beats[1]': 'kalman' is not a baseline: valid names are gyro, madgwick") !=
          std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out"));
    // Not a list: the same key, and what is expected.
    std::ofstream(bad) << "include: " << walk << "\nexpect:\n  inclination_beats: gyro\n";
    const auto s = sh("run " + bad.string() + " -q --out " + (dir / "out").string());
    CHECK(s.exit_code == 2);
    CHECK(s.text.find("key 'expect.inclination_beats': expected a list of baseline names from gyro, madgwick") !=
          std::string::npos);
    fs::remove_all(dir);
}
