// The emu command line as a user meets it (issue #2): runs the real binary in a child
// process. Determinism: two runs give byte-identical files. Bad input: exit 2, a message
// with file:line:column and the key, and nothing in --out.
#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "support/run_emu.hpp"
#include "support/scratch.hpp"
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using Result = emu::test::EmuResult;

fs::path scratch() { return emu::test::scratch_folder("cli"); }

Result run_emu(const std::string& args) { return emu::test::run_emu_in(args, scratch()); }

std::string read_file(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

fs::path write_scenario(const std::string& name, const std::string& text) {
    const fs::path p = scratch() / name;
    std::ofstream(p) << text;
    return p;
}

// Runs a bad scenario and checks the error names the place and the key.
void expect_bad(const std::string& text, const std::string& where, const std::string& mentions) {
    const fs::path sc = write_scenario("bad.yaml", text);
    const fs::path out = scratch() / "out-bad";
    fs::remove_all(out);
    const auto r = run_emu("run " + sc.string() + " --out " + out.string());
    CAPTURE(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(sc.string() + ":" + where + ": error:") != std::string::npos);
    CHECK(r.output.find(mentions) != std::string::npos);
    CHECK_FALSE(fs::exists(out));  // nothing written
    CHECK(r.output.find("emu run:") == std::string::npos);  // no run happened
}

}  // namespace

TEST_CASE("cli: two runs of walk.yaml give byte-identical output files") {
    const fs::path a = scratch() / "a", b = scratch() / "b";
    fs::remove_all(a);
    fs::remove_all(b);
    const std::string scenario = std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml";
    const auto ra = run_emu("run " + scenario + " --trace vcd,perfetto -q --out " + a.string());
    const auto rb = run_emu("run " + scenario + " --trace vcd,perfetto -q --out " + b.string());
    REQUIRE(ra.exit_code == 0);
    REQUIRE(rb.exit_code == 0);
    for (const char* f : {"summary.json", "uart.bin", "trace.vcd", "trace.json", "flash.bin", "truth.csv",
                          "truth_accel.csv", "truth_gyro.csv", "imu.csv", "ticks.csv", "orientation.csv",
                          "orientation_gyro.csv", "motion.csv"}) {
        CAPTURE(f);
        REQUIRE(fs::exists(a / f));
        const std::string x = read_file(a / f), y = read_file(b / f);
        CHECK(x.size() > 0);
        CHECK(x == y);
    }
    CHECK(fs::exists(a / "timing.json"));  // wall-clock figures live apart from the deterministic files
    // trace.json is a Chrome trace: ISR slices, sleep, I2C transactions, flash busy, counters.
    const std::string tj = read_file(a / "trace.json");
    CHECK(tj.rfind("{\"displayTimeUnit\":\"ns\",\"traceEvents\":[", 0) == 0);
    for (const char* want : {"\"name\":\"T1\"", "\"name\":\"Sleep\"", "\"name\":\"transaction\"",
                             "\"name\":\"busy\"", "\"name\":\"mma8451q.fifo\"", "\"name\":\"battery.mV\""}) {
        CAPTURE(want);
        CHECK(tj.find(want) != std::string::npos);
    }
    CHECK(read_file(a / "summary.json").find("wall_time") == std::string::npos);
    fs::remove_all(a);
    fs::remove_all(b);
}

TEST_CASE("cli: a missing scenario file is exit 2 with the path") {
    const auto r = run_emu("run /nonexistent/walk.yaml --out " + (scratch() / "o").string());
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("/nonexistent/walk.yaml: error: no such file") != std::string::npos);
    CHECK_FALSE(fs::exists(scratch() / "o"));
}

TEST_CASE("cli: a YAML syntax error names the line and column") {
    expect_bad("name: x\nduration_s: [1, 2\nseed: 3\n", "3:5", "not valid YAML");
}

TEST_CASE("cli: an unknown key is an error at its line, not ignored") {
    expect_bad("name: x\nfirmware: selftest\ndurration_s: 5\n", "3:1", "durration_s");
}

TEST_CASE("cli: a wrong type names the key and what was expected") {
    expect_bad("name: x\nfirmware: selftest\nduration_s: fast\n", "3:13", "key 'duration_s': expected a number");
}

TEST_CASE("cli: a host entry with a bad time names the key") {
    expect_bad("name: x\nfirmware: selftest\nduration_s: 1\nhost:\n  - {at_s: -1, send: r}\n", "5:12", "key 'host[0].at_s'");
}

TEST_CASE("cli: --help teaches: it shows an example and the exit codes") {
    const auto r = run_emu("run --help");
    CHECK(r.exit_code == 0);
    CHECK(r.output.find("emu run scenarios/walk.yaml") != std::string::npos);
    const auto top = run_emu("--help");
    CHECK(top.output.find("Exit codes") != std::string::npos);
}

TEST_CASE("cli: a firmware that crashes gives exit 1 and still writes its outputs") {
    const fs::path sc = write_scenario("crash.yaml", "name: crash\nduration_s: 0.1\nfirmware: " +
                                                         std::string(EMU_FIRMWARE_DIR) + "/fw_crash.so\n");
    const fs::path out = scratch() / "out-crash";
    fs::remove_all(out);
    const auto r = run_emu("run " + sc.string() + " -q --out " + out.string());
    CAPTURE(r.output);
    CHECK(r.exit_code == 1);
    CHECK(r.output.find("CRASH") != std::string::npos);
    const std::string summary = read_file(out / "summary.json");
    CHECK(summary.find("firmware crashed with SIGSEGV") != std::string::npos);
    CHECK(summary.find("\"ok\": false") != std::string::npos);
}

TEST_CASE("cli: --firmware replaces the scenario's firmware, which then need not exist") {
    const fs::path sc = write_scenario("other.yaml", "name: other\nduration_s: 0.3\nfirmware: not_built_yet\n");
    const fs::path out = scratch() / "out-override";
    fs::remove_all(out);
    const auto r = run_emu("run " + sc.string() + " -q --firmware selftest --out " + out.string());
    CAPTURE(r.output);
    CHECK(r.exit_code == 0);
    CHECK(read_file(out / "summary.json").find("\"firmware\": \"selftest\"") != std::string::npos);
    const auto bad = run_emu("run " + sc.string() + " -q --firmware /nonexistent/fw.so --out " + out.string());
    CHECK(bad.exit_code == 2);
    CHECK(bad.output.find("--firmware: firmware '/nonexistent/fw.so' not found") != std::string::npos);
}

TEST_CASE("cli: a file that is not a firmware module is exit 2 with what to do") {
    const fs::path fake = scratch() / "fake.so";
    std::ofstream(fake) << "not an ELF file";
    const std::string scenario = std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml";
    const auto r = run_emu("run " + scenario + " -q --firmware " + fake.string() + " --out " + (scratch() / "o2").string());
    CAPTURE(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("cannot load firmware module") != std::string::npos);
    CHECK(r.output.find("emu_add_firmware") != std::string::npos);
    CHECK_FALSE(fs::exists(scratch() / "o2"));
}

TEST_CASE("cli: a rerun into the same --out leaves no file from the earlier run") {
    const std::string scenario = std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml";
    const fs::path out = scratch() / "out-rerun";
    fs::remove_all(out);
    REQUIRE(run_emu("run " + scenario + " -q --trace vcd --out " + out.string()).exit_code == 0);
    REQUIRE(fs::exists(out / "trace.vcd"));
    const auto r = run_emu("run " + scenario + " --out " + out.string());
    REQUIRE(r.exit_code == 0);
    CHECK_FALSE(fs::exists(out / "trace.vcd"));
    CHECK(r.output.find("trace.vcd") == std::string::npos);
}

TEST_CASE("cli: a value the part does not have is an error that lists the valid ones") {
    const std::string scenario = std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml";
    const auto r = run_emu("run " + scenario + " -q --set device.accel.odr_hz=75 --out " + (scratch() / "o3").string());
    CAPTURE(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("--set device.accel.odr_hz=75: error: key 'device.accel.odr_hz': 75 Hz is not a value the "
                        "part has: valid values are 800, 400, 200, 100, 50, 12.5, 6.25, 1.56") != std::string::npos);
    expect_bad("name: x\nfirmware: selftest\nduration_s: 1\ndevice:\n  gyro: {range_dps: 300}\n", "5:21",
               "key 'device.gyro.range_dps'");
    expect_bad("name: x\nfirmware: selftest\nduration_s: 1\nmotion:\n  - jog: {duration_s: 3}\n", "5:5",
               "unknown motion 'jog'");
    expect_bad("name: x\nfirmware: selftest\nduration_s: 1\nmotion:\n  - walk: {duration_s: 3, speed: 2}\n", "5:27",
               "unknown key 'motion[0].walk.speed'");
    // The PC side's keys: a filter that does not exist, a parameter the filter does not have,
    // a calibration file that is not there.
    expect_bad("name: x\nfirmware: logger\nduration_s: 1\nanalysis:\n  filter: kalman\n", "5:11",
               "'kalman' is not one of seed_ekf, gekf");
    expect_bad("name: x\nfirmware: logger\nduration_s: 1\nanalysis:\n  filter: madgwick\n  params: {gain: 2}\n",
               "6:12", "unknown key 'analysis.params (of filter madgwick).gain': expected one of beta");
    expect_bad("name: x\nfirmware: logger\nduration_s: 1\nanalysis:\n  calibration: none.json\n", "5:16",
               "key 'analysis.calibration': no such file");
}

TEST_CASE("cli: include takes another scenario's keys and the including file overrides them") {
    const fs::path base = write_scenario("base.yaml", "name: base\nduration_s: 0.3\nseed: 5\nfirmware: sampler\n"
                                                      "device: {preset: ideal, accel: {clock_ppm: 1000}}\n");
    const fs::path top = write_scenario("top.yaml", "include: base.yaml\nname: top\ndevice:\n  accel: {clock_ppm: 2000}\n");
    const fs::path out = scratch() / "out-include";
    fs::remove_all(out);
    const auto r = run_emu("run " + top.string() + " -q --out " + out.string());
    CAPTURE(r.output);
    REQUIRE(r.exit_code == 0);
    const std::string summary = read_file(out / "summary.json");
    CHECK(summary.find("\"scenario\": \"top\"") != std::string::npos);
    CHECK(summary.find("\"seed\": 5") != std::string::npos);       // from base.yaml
    CHECK(summary.find("\"preset\": \"ideal\"") != std::string::npos);  // merged map kept base's preset
    // An error inside the included file names that file.
    write_scenario("bad_base.yaml", "name: b\nduration_s: fast\nfirmware: sampler\n");
    const fs::path top2 = write_scenario("top2.yaml", "include: bad_base.yaml\nname: top2\n");
    const auto bad = run_emu("run " + top2.string() + " -q --out " + out.string());
    CHECK(bad.exit_code == 2);
    CHECK(bad.output.find("bad_base.yaml:2:13: error: key 'duration_s'") != std::string::npos);
}

TEST_CASE("cli: every shipped scenario parses and runs, writing truth.csv and flash.bin") {
    for (const auto& entry : fs::directory_iterator(std::string(EMU_SOURCE_DIR) + "/scenarios")) {
        if (entry.path().extension() != ".yaml") continue;
        // Its faults start after half a second (an error: a fault the run does not reach would do
        // nothing); tests/cli/test_faulty_night.cpp runs it whole.
        if (entry.path().stem() == "faulty_night") continue;
        const fs::path out = scratch() / ("ship-" + entry.path().stem().string());
        fs::remove_all(out);
        // Half a second of each: parsing, the board, the motion and the outputs, not the whole story.
        const auto r = run_emu("run " + entry.path().string() + " -q --set duration_s=0.5 --out " + out.string());
        CAPTURE(entry.path().string());
        CAPTURE(r.output);
        // 0, or 1 for a check that half a second cannot pass (cmg_roll's correlation of a roll
        // that has not started yet): never a scenario error (2), never a crash.
        CHECK(r.exit_code <= 1);
        CHECK(read_file(out / "summary.json").find("\"crashed\": false") != std::string::npos);
        const bool imu = read_file(out / "summary.json").find("\"board\": \"imu\"") != std::string::npos;
        if (imu) {
            CHECK(fs::exists(out / "truth.csv"));
            CHECK(fs::file_size(out / "flash.bin") == 8u * 1024 * 1024);
            CHECK(read_file(out / "truth.csv").rfind("t_s,qw,qx,qy,qz,roll_deg", 0) == 0);
        }
    }
}

TEST_CASE("cli: a transfer the PC asks for near the end runs on until its END, past duration_s") {
    const fs::path sc = write_scenario("xfer.yaml", "include: " + std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml\n"
                                                    "name: xfer\nduration_s: 3\nhost:\n  - {at_s: 2, send: \"\\0t\"}\n");
    const fs::path out = scratch() / "out-xfer";
    fs::remove_all(out);
    const auto r = run_emu("run " + sc.string() + " -q --out " + out.string());
    CAPTURE(r.output);
    CHECK(r.exit_code <= 1);  // the checks may object (the CPU is awake sending, not asleep)
    const std::string uart = read_file(out / "uart.bin");
    CHECK(uart.rfind("logger\r\n", 0) == 0);
    CHECK(uart.find("LOG2G") != std::string::npos);
    CHECK(uart.size() > 1000);
    CHECK(uart.substr(uart.size() - 5) == "END\r\n");  // the whole transfer arrived
    const std::string summary = read_file(out / "summary.json");
    CHECK(summary.find("\"recording_s\": 3.0") != std::string::npos);
    CHECK(summary.find("U1STA/poll-forever") == std::string::npos);
    CHECK(summary.find("fifo-overflow") == std::string::npos);  // the logger put the sensors in standby
    // The PC side took the data from the transfer, not the flash image, and all of it: the
    // same ticks as the image holds, every CRC good.
    const auto s = nlohmann::json::parse(summary);
    CHECK(s["pc"]["source"] == "uart.bin");
    CHECK(s["pc"]["clean"] == true);
    CHECK(s["pc"]["crc_ok"] == true);
    CHECK(s["pc"]["ticks"] == s["flash"]["gyro"]["ticks"]);
    CHECK(s["orientation"]["inclination_rmse_deg"].get<double>() < 2.0);
}

TEST_CASE("cli: walk.yaml's PC side decodes every tick, finds the clock offset and scores the orientation") {
    const fs::path out = scratch() / "out-pc";
    fs::remove_all(out);
    const auto r = run_emu("run " + std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml -q --set duration_s=30 --out " +
                           out.string());
    CAPTURE(r.output);
    REQUIRE(r.exit_code == 0);
    const auto s = nlohmann::json::parse(read_file(out / "summary.json"));
    CHECK(s["pc"]["source"] == "flash.bin");
    CHECK(s["pc"]["ticks"] == s["flash"]["gyro"]["ticks"]);
    CHECK(s["pc"]["clean"] == true);
    // The seed_board clocks: +10 % / -10 % of 100 Hz, estimated from the counts per tick.
    CHECK(s["pc"]["accel_rate_hz"].get<double>() == doctest::Approx(110.0).epsilon(0.001));
    CHECK(s["pc"]["gyro_rate_hz"].get<double>() == doctest::Approx(90.0).epsilon(0.001));
    // walk.yaml's `r` at 0.5 s restarts Timer1; its gap record (formats.md) holds the 0.1 s
    // it cut off, so what the rate correlation finds left is the ISR's few ms.
    CHECK(s["pc"]["time_offset_from"] == "gyro correlation");
    CHECK(std::abs(s["pc"]["time_offset_s"].get<double>()) < 0.01);
    REQUIRE(s["pc"]["gaps"].size() == 1);
    CHECK(s["pc"]["gaps"][0]["length_s"].get<double>() == doctest::Approx(0.1).epsilon(0.05));
    CHECK(s["orientation"]["filter"] == "robust");
    CHECK(s["orientation"]["inclination_rmse_deg"].get<double>() < 2.0);
    CHECK(s["orientation"]["inclination_rmse_deg"].get<double>() > 0.0);
    CHECK(s["motion"]["velocity_rmse_mps"].is_number());
    CHECK(read_file(out / "imu.csv").rfind("t_s,ax_g,ay_g,az_g,gx_dps,gy_dps,gz_dps,accel_clipped,gyro_clipped\n", 0) == 0);
    CHECK(read_file(out / "orientation.csv").rfind("t_s,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,p_trace\n", 0) == 0);
    // The table shows the PC side.
    CHECK(r.output.find("PC decoded") != std::string::npos);
    CHECK(r.output.find("inclination") != std::string::npos);
}

TEST_CASE("cli: emu results regenerates docs/results.md and the seed_board calibration exactly as committed") {
    // docs/results.md is measured, not written by hand: running the command again must give the
    // same bytes (else the committed report is stale: run `emu results` and commit).
    const fs::path dir = scratch() / "results";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const auto r = run_emu("results --root " + std::string(EMU_SOURCE_DIR) + " --out " + (dir / "results.md").string() +
                           " --calibration-out " + (dir / "cal.json").string());
    CAPTURE(r.output);
    REQUIRE(r.exit_code == 0);
    const fs::path src = EMU_SOURCE_DIR;
    CHECK(read_file(dir / "results.md") == read_file(src / "docs" / "results.md"));
    CHECK(read_file(dir / "cal.json") == read_file(src / "scenarios" / "calibration" / "seed_board.json"));
    for (const char* png : {"cmg_roll_orientation.png", "cmg_roll_p_trace.png", "cmg_pitch_orientation.png"})
        CHECK(read_file(dir / "results" / png) == read_file(src / "docs" / "results" / png));
    fs::remove_all(dir);
}

TEST_CASE("cli: emu design-space regenerates docs/design-space.md and its plots exactly as committed") {
    // The study's numbers and the conclusions computed from them: a run must give the same bytes
    // (else the committed report is stale: run `emu design-space` and commit). -j 2 here, the
    // committed file's own -j may differ: the sweeps' rows do not depend on it.
    const fs::path dir = scratch() / "design-space";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const auto r = run_emu("design-space -j 2 --root " + std::string(EMU_SOURCE_DIR) + " --out " +
                           (dir / "design-space.md").string());
    CAPTURE(r.output);
    REQUIRE(r.exit_code == 0);
    const fs::path src = EMU_SOURCE_DIR;
    const std::string md = read_file(dir / "design-space.md");
    CHECK(md == read_file(src / "docs" / "design-space.md"));
    for (const char* png : {"gyro_range.png", "odr_tick.png", "flash_write.png", "accel_bus.png"}) {
        CAPTURE(png);
        CHECK(read_file(dir / "design-space" / png) == read_file(src / "docs" / "design-space" / png));
    }
    // The report names no folder of the run (it would differ between machines).
    CHECK(md.find(dir.string()) == std::string::npos);
    CHECK(md.find("/tmp") == std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("cli: emu design-space without its sweep files fails before any run and writes no report") {
    const fs::path root = scratch() / "root-without-design";
    fs::remove_all(root);
    fs::create_directories(root / "sweeps");
    const auto r = run_emu("design-space --root " + root.string() + " --out " + (root / "d.md").string());
    CAPTURE(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("sweeps/design/broad07_replay.yaml is missing") != std::string::npos);
    CHECK(r.output.find("sweep ") == std::string::npos);  // no sweep started
    CHECK_FALSE(fs::exists(root / "d.md"));
    fs::remove_all(root);
}

TEST_CASE("cli: emu results without data/broad fails before any run and writes no report") {
    // A report with "(not run: ...)" holes is no report: the missing input is named, exit 2.
    const fs::path root = scratch() / "root-without-data";
    fs::remove_all(root);
    fs::create_directories(root / "scenarios");
    std::ofstream(root / "scenarios" / "cmg_roll.yaml") << "name: cmg_roll\n";
    const auto r = run_emu("results --root " + root.string() + " --out " + (root / "results.md").string() +
                           " --calibration-out " + (root / "cal.json").string());
    CAPTURE(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("data/broad/03_undisturbed_slow_rotation_C.cols.gz is missing") != std::string::npos);
    CHECK(r.output.find("git checkout -- data/broad") != std::string::npos);
    CHECK(r.output.find("running") == std::string::npos);  // failed before the minute of runs
    CHECK_FALSE(fs::exists(root / "results.md"));
    CHECK_FALSE(fs::exists(root / "cal.json"));
    fs::remove_all(root);
}

TEST_CASE("cli: emu score --broad runs the shipped trials: by number, all eight by default, both conditions") {
    const fs::path dir = scratch() / "score-broad";
    fs::remove_all(dir);
    fs::create_directories(dir);
    // The binary finds data/broad from its own place in the clone, whatever the working folder.
    auto rows_of = [&](const std::string& args) {
        const auto r = run_emu("score " + args + " --filter accel --json " + (dir / "b.json").string());
        CAPTURE(r.output);
        REQUIRE(r.exit_code == 0);
        std::ifstream f(dir / "b.json");
        return nlohmann::json::parse(f);
    };
    const auto one = rows_of("--broad 10");
    REQUIRE(one.size() == 2);
    CHECK(one[0]["trial"] == "10_undisturbed_slow_translation_A");
    CHECK(one[0]["device_like"] == false);
    CHECK(one[1]["device_like"] == true);
    CHECK(one[1]["rate_hz"] == 100.0);
    // A file is still accepted, and gives the same numbers as the trial's number.
    const auto file = rows_of("--broad " + std::string(EMU_SOURCE_DIR) + "/data/broad/10_undisturbed_slow_translation_A.cols.gz");
    CHECK(file == one);
    const auto all = rows_of("--broad");
    REQUIRE(all.size() == 16);
    const char* expected[] = {"03", "07", "09", "10", "12", "15", "25", "27"};
    for (std::size_t k = 0; k < 16; ++k) {
        CAPTURE(k);
        CHECK(all[k]["trial"].get<std::string>().rfind(expected[k / 2], 0) == 0);
        CHECK(all[k]["device_like"] == (k % 2 == 1));
        CHECK(all[k]["inclination_rmse_deg"].get<double>() > 0);
    }
    const auto bad = run_emu("score --broad 99");
    CAPTURE(bad.output);
    CHECK(bad.exit_code == 2);
    CHECK(bad.output.find("--broad 99: no such file, and not a shipped trial") != std::string::npos);
    CHECK(bad.output.find("27_disturbed_phone_vibration_B") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("cli: a mistyped command, option or firmware gets a 'did you mean' and the list to choose from") {
    auto r = run_emu("rn scenarios/walk.yaml");
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("'rn' is not a command. Did you mean 'run'?") != std::string::npos);
    CHECK(r.output.find("Commands: run, check") != std::string::npos);
    r = run_emu("run " + std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml --firmwre logger");
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("no option --firmwre. Did you mean --firmware?") != std::string::npos);
    r = run_emu("run " + std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml -q --firmware loger --out " + (scratch() / "t").string());
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("Did you mean 'logger'?") != std::string::npos);
    CHECK(r.output.find("Modules there: ") != std::string::npos);
    r = run_emu("run " + std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml -q --firmware nope.so --out " + (scratch() / "t").string());
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("emu's own modules (give the name alone):") != std::string::npos);
    CHECK(r.output.find("selftest") != std::string::npos);
    // Far from every command: no guess, only the list.
    r = run_emu("xyzzy");
    CHECK(r.output.find("Did you mean") == std::string::npos);
    CHECK(r.output.find("'xyzzy' is not a command") != std::string::npos);
}
