// No scenario key that does nothing (issue #10, section 4): every key docs/scenarios.md lists,
// given a changed value, changes an output or is refused — a device key the firmware does not
// honour is an error finding and fails the scenario_not_honoured check. Also: a host command
// due after duration_s is sent and the run goes on for it. Runs the real binary.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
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

fs::path scratch() { return emu::test::scratch_folder("keys"); }

Out sh(const std::string& args) {
    const auto r = emu::test::run_emu_in(args, scratch());
    return {r.exit_code, r.output};
}

using emu::test::read_file;

nlohmann::json summary_of(const fs::path& out) { return nlohmann::json::parse(read_file(out / "summary.json")); }

// A short walk from the first instant (so that mount and lever arm act on the truth), the
// logger started by `r`, the PC side on, no expect: (so checks do not decide the exit code).
fs::path base_scenario() {
    const fs::path p = scratch() / "keys-base.yaml";
    std::ofstream(p) << "name: keys\nduration_s: 1.2\nseed: 42\nfirmware: logger\n"
                        "motion:\n  - walk: {duration_s: 1.2, cadence_spm: 105, placement: waist}\n"
                        "host:\n  - {at_s: 0.5, send: \"\\0r\"}\n"
                        "analysis:\n  calibration: "
                     << EMU_SOURCE_DIR << "/scenarios/calibration/seed_board.json\n";
    return p;
}

Out run_with(const std::string& sets, const fs::path& out) {
    fs::remove_all(out);
    return sh("run " + base_scenario().string() + " -q " + sets + " --out " + out.string());
}

// What an output shows at "file" or "file#/json/pointer" ("<absent>" if it is not there).
std::string show(const fs::path& out, const std::string& what) {
    const auto hash = what.find('#');
    const std::string file = what.substr(0, hash);
    if (!fs::exists(out / file)) return "<absent>";
    if (hash == std::string::npos) return read_file(out / file);
    const auto j = nlohmann::json::parse(read_file(out / file));
    const nlohmann::json::json_pointer ptr(what.substr(hash + 1));
    return j.contains(ptr) ? j[ptr].dump() : "<absent>";
}

}  // namespace

TEST_CASE("keys: device.accel.odr_hz=800 with the sampler (which sets 100 Hz, no parameter) is an error and fails scenario_not_honoured") {
    const fs::path out = scratch() / "odr";
    const auto r = run_with("--set firmware=sampler --set device.accel.odr_hz=800", out);
    CAPTURE(r.text);
    CHECK(r.exit_code == 1);
    const auto s = summary_of(out);
    CHECK(s["ok"] == false);
    CHECK(s["findings"]["by_kind"].contains("mma8451q/scenario-not-honoured"));
    const auto& c = s["checks"]["scenario_not_honoured"];
    CHECK(c["pass"] == false);
    CHECK(c["value"] == 1);
    CHECK(c["threshold"] == 0);
    CHECK(c["why"].get<std::string>().find("device.accel.odr_hz: 800 intended, the firmware set 100") !=
          std::string::npos);
    REQUIRE(s["device"]["not_honoured"].size() == 1);
    CHECK(s["device"]["not_honoured"][0]["key"] == "device.accel.odr_hz");
    // The message names the key, both values, the register, and how to get a firmware that honours it.
    std::string msg, severity;
    for (const auto& f : s["findings"]["list"])
        if (f["code"] == "scenario-not-honoured") {
            msg = f["message"];
            severity = f["severity"];
        }
    CAPTURE(msg);
    CHECK(severity == "error");
    CHECK(msg.find("device.accel.odr_hz: the scenario intends 800 Hz, the firmware set 100 Hz") != std::string::npos);
    CHECK(msg.find("CTRL_REG1 = 0x19") != std::string::npos);
    CHECK(msg.find("CTRL_REG1.DR = 0") != std::string::npos);
    CHECK(msg.find("emu_add_firmware") != std::string::npos);
    CHECK(msg.find("fw_param.h") != std::string::npos);
    CHECK(msg.find("--firmware") != std::string::npos);
    CHECK(r.text.find("scenario-not-honoured") == std::string::npos);  // -q: findings only in summary.json

    // The scenario's own value: the check is on, and passes.
    const fs::path ok = scratch() / "odr-ok";
    const auto r0 = run_with("", ok);
    CAPTURE(r0.text);
    CHECK(r0.exit_code == 0);
    const auto s0 = summary_of(ok);
    CHECK(s0["checks"]["scenario_not_honoured"]["pass"] == true);
    CHECK(s0["checks"]["scenario_not_honoured"]["value"] == 0);
    CHECK(s0["device"]["not_honoured"].empty());
}

TEST_CASE("keys: no scenario key is accepted and ignored (every key of docs/scenarios.md, changed, acts or errors)") {
    // set: the --set arguments; base: more --set arguments for the baseline and the run alike;
    // then what must happen: "file" or "file#/pointer" differs from the baseline, or
    // "error:TEXT" (exit 2, TEXT in the message), or "finding:SOURCE/code" (exit 1).
    struct Case {
        std::string set, base, expect;
    };
    const std::string img = (scratch() / "image.bin").string();
    const std::string cal = std::string(EMU_SOURCE_DIR) + "/scenarios/calibration/seed_board.json";
    const std::vector<Case> cases = {
        // Top level.
        {"--set name=other", "", "summary.json#/scenario"},
        {"--set duration_s=1.3", "", "summary.json#/sim_time_s"},
        {"--set seed=7", "", "flash.bin"},
        {"--set firmware=logger_test_small", "", "flash.bin"},
        // firmware.params (the logger's: `emu fw info logger`)
        {"--set firmware.params.accel_odr_hz=200", "", "flash.bin"},
        {"--set firmware.params.gyro_dlpf_hz=98", "", "flash.bin"},
        {"--set firmware.params.tick_pr1=1637", "", "flash.bin"},
        {"--set firmware.params.flash_write=page_per_sample", "", "flash.bin"},
        {"--set firmware.params.erase_at_start=true", "--set device.flash.image=" + img, "flash.bin"},
        {"--set firmware.params.accel_bus=gyro_aux", "", "summary.json#/bus/i2c_aux/transactions"},
        {"--set firmware.params.accel_odr=200", "", "error:has no parameter 'accel_odr'; its parameters: accel_bus"},
        {"--set firmware.params.accel_range_g=3", "", "error:key 'firmware.params.accel_range_g': 3 is not a value"},
        {"--set firmware.params.gyro_rate_hz=300", "", "error:refuses it: gyro_rate_hz: the IMU-3000 samples at 1 kHz"},
        {"--set firmware.params.accel_odr_hz=200", "--set firmware=sampler", "error:declares no parameters"},
        {"--set board=selftest", "", "error:has no effect on board: selftest"},
        {"--set 'include=" + std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml'", "",
         "error:key 'include' cannot be set with --set"},  // in a file it acts: every shipped scenario test
        // device
        {"--set device.preset=ideal", "", "flash.bin"},
        // The logger reaches the accelerometer through the IMU-3000's pass-through: the same data,
        // over the aux bus.
        {"--set device.accel_bus=gyro_aux", "", "summary.json#/bus/i2c_aux/transactions"},
        // The logger declares these as parameters: the key sets it, the intent check verifies it.
        {"--set device.accel.odr_hz=200", "", "flash.bin"},
        {"--set device.accel.odr_hz=800", "", "error:refuses it: accel_odr_hz"},
        {"--set device.accel.range_g=8", "", "flash.bin"},
        {"--set device.accel.range_g=8", "--set firmware.params.accel_range_g=4", "error:one setting given twice"},
        // Firmware without the parameter: an intent the firmware does not honour is a finding.
        {"--set device.accel.odr_hz=800", "--set firmware=sampler", "finding:mma8451q/scenario-not-honoured"},
        {"--set device.accel.range_g=8", "--set firmware=sampler", "finding:mma8451q/scenario-not-honoured"},
        {"--set device.accel.clock_ppm=50000", "", "flash.bin"},
        {"--set 'device.accel.bias_g=[0.1, 0, 0]'", "", "flash.bin"},
        {"--set 'device.accel.scale=[1.1, 1, 1]'", "", "flash.bin"},
        {"--set device.accel.noise=false", "", "flash.bin"},
        {"--set device.accel.noise=true", "--set device.preset=ideal", "flash.bin"},
        {"--set 'device.accel.bias_instability_g=[0.01, 0.01, 0.01]'", "", "flash.bin"},
        {"--set device.accel.bias_corr_time_s=10", "", "error:has no effect while device.accel.bias_instability_g"},
        {"--set device.accel.bias_corr_time_s=0.01", "--set 'device.accel.bias_instability_g=[0.01, 0.01, 0.01]'",
         "flash.bin"},
        {"--set 'device.accel.random_walk_g_rts=[0.01, 0.01, 0.01]'", "", "flash.bin"},
        {"--set 'device.accel.misalignment=[[1, 0.05, 0], [0, 1, 0], [0, 0, 1]]'", "", "flash.bin"},
        {"--set device.accel.clock_jitter_s=1e-4", "", "truth_accel.csv"},
        {"--set device.gyro.rate_hz=200", "", "flash.bin"},
        {"--set device.gyro.range_dps=500", "", "flash.bin"},
        {"--set device.gyro.rate_hz=200", "--set firmware=sampler", "finding:gyro/scenario-not-honoured"},
        {"--set device.gyro.range_dps=500", "--set firmware=sampler", "finding:gyro/scenario-not-honoured"},
        {"--set device.gyro.clock_ppm=50000", "", "flash.bin"},
        {"--set 'device.gyro.bias_dps=[1, 0, 0]'", "", "flash.bin"},
        {"--set 'device.gyro.scale=[1.1, 1, 1]'", "", "flash.bin"},
        {"--set device.gyro.noise=false", "", "flash.bin"},
        {"--set device.gyro.noise=true", "--set device.preset=ideal", "flash.bin"},
        {"--set 'device.gyro.bias_instability_dps=[0.5, 0.5, 0.5]'", "", "flash.bin"},
        {"--set device.gyro.bias_corr_time_s=10", "", "error:has no effect while device.gyro.bias_instability_dps"},
        {"--set device.gyro.bias_corr_time_s=0.01", "--set 'device.gyro.bias_instability_dps=[0.5, 0.5, 0.5]'",
         "flash.bin"},
        {"--set 'device.gyro.random_walk_dps_rts=[0.5, 0.5, 0.5]'", "", "flash.bin"},
        {"--set 'device.gyro.misalignment=[[1, 0.05, 0], [0, 1, 0], [0, 0, 1]]'", "", "flash.bin"},
        {"--set device.gyro.clock_jitter_s=1e-4", "", "truth_gyro.csv"},
        {"--set device.flash.timing=max", "", "summary.json#/cpu/isr/T1/max_us"},
        {"--set device.flash.image=" + img, "", "flash.bin"},
        {"--set device.battery.capacity_mAh=100", "", "summary.json#/power/battery_life_h"},
        {"--set device.battery.initial_soc=0.5", "", "summary.json#/power/battery_v_end"},
        {"--set device.battery.cells=4", "", "summary.json#/power/battery_v_end"},
        {"--set 'device.battery.dropouts=[{at_s: 0.8, duration_s: 0.1}]'", "", "finding:power/brown-out"},
        {"--set device.pc.baud=4800", "", "uart.bin"},
        // faults (docs/scenarios.md, Faults): each key of a kind acts
        {"--set 'faults=[{kind: i2c_nack, target: gyro, from_s: 0.6, to_s: 0.8}]'", "", "summary.json#/faults/injected"},
        {"--set 'faults=[{kind: i2c_nack, target: accel, from_s: 0.6, to_s: 0.8}]'",
         "--set 'faults=[{kind: i2c_nack, target: gyro, from_s: 0.6, to_s: 0.8}]'", "summary.json#/faults/injected/0/notes"},
        {"--set 'faults=[{kind: i2c_nack, target: gyro, phase: data, from_s: 0.6, to_s: 0.8}]'",
         "--set 'faults=[{kind: i2c_nack, target: gyro, from_s: 0.6, to_s: 0.8}]'", "summary.json#/faults/injected/0/notes"},
        {"--set 'faults=[{kind: i2c_nack, target: gyro, every_nth: 3, from_s: 0.6, to_s: 0.8}]'",
         "--set 'faults=[{kind: i2c_nack, target: gyro, from_s: 0.6, to_s: 0.8}]'", "summary.json#/faults/injected/0/notes"},
        {"--set 'faults=[{kind: i2c_nack, target: gyro, at_s: 0.6, duration_s: 0.3}]'",
         "--set 'faults=[{kind: i2c_nack, target: gyro, at_s: 0.6, duration_s: 0.1}]'", "summary.json#/faults/injected/0/injections"},
        {"--set 'faults=[{kind: i2c_sda_low, from_s: 0.6, to_s: 0.8}]'", "", "summary.json#/faults/injected"},
        {"--set 'faults=[{kind: i2c_sda_low, release: clocks, from_s: 0.6, to_s: 0.8}]'",
         "--set 'faults=[{kind: i2c_sda_low, from_s: 0.6, to_s: 0.8}]'", "summary.json#/faults/injected/0/notes"},
        {"--set 'faults=[{kind: i2c_scl_low, from_s: 0.6, to_s: 0.8}]'", "", "summary.json#/faults/injected"},
        {"--set 'faults=[{kind: i2c_stretch, stretch_us: 500, from_s: 0.6, to_s: 0.8}]'",
         "--set 'faults=[{kind: i2c_stretch, stretch_us: 20, from_s: 0.6, to_s: 0.8}]'", "flash.bin"},
        {"--set 'faults=[{kind: i2c_bit_flip, rate: 0.5, from_s: 0.6, to_s: 0.8}]'",
         "--set 'faults=[{kind: i2c_bit_flip, from_s: 0.6, to_s: 0.8}]'", "summary.json#/faults/injected/0/injections"},
        {"--set 'faults=[{kind: i2c_bit_flip, rate: 0.5, seed: 1, from_s: 0.6, to_s: 0.8}]'",
         "--set 'faults=[{kind: i2c_bit_flip, rate: 0.5, seed: 2, from_s: 0.6, to_s: 0.8}]'",
         "summary.json#/faults/injected/0/notes"},
        {"--set 'faults=[{kind: i2c_stretch, stretch_us: 0, from_s: 0.6}]'", "", "error:out of range"},
        {"--set 'faults=[{kind: i2c_nack, target: gyro, from_s: 2}]'", "", "error:at or after the run's end"},
        {"--set 'faults=[{kind: i2c_nak, target: gyro}]'", "", "error:is not a fault kind: valid kinds are"},
        {"--set 'faults=[{kind: i2c_nack}]'", "", "error:key 'faults[0].target' is missing"},
        {"--set 'faults=[{kind: i2c_nack, target: gyro, every_nth: 0}]'", "", "error:out of range"},
        {"--set 'faults=[{kind: i2c_nack, target: gyro, every_nth: 1.5}]'", "", "error:expected a whole number"},
        {"--set 'faults=[{kind: i2c_nack, target: gyro, from_s: 0.5, duration_s: 1}]'", "", "error:with from_s, give to_s"},
        {"--set 'faults=[{kind: i2c_nack, target: gyro, colour: red}]'", "", "error:unknown key 'faults[0] (kind i2c_nack).colour'"},
        // mount
        {"--set mount.roll_deg=10", "", "truth.csv"},
        {"--set mount.pitch_deg=10", "", "truth.csv"},
        {"--set mount.yaw_deg=10", "", "truth.csv"},
        {"--set 'mount.lever_arm_m=[0.1, 0, 0]'", "", "truth.csv"},
        // motion (each primitive's own keys: the in-process test below)
        {"--set 'motion=[{static: {duration_s: 1.2}}]'", "", "truth.csv"},
        // host
        {"--set 'host=[{at_s: 0.3, send: \"\\0r\"}]'", "", "flash.bin"},
        // analysis
        {"--set analysis.enabled=false", "", "summary.json#/pc"},
        {"--set analysis.source=uart", "", "summary.json#/pc"},
        {"--set analysis.timebase=seed", "", "imu.csv"},
        {"--set analysis.calibration=" + cal, "--set analysis.calibration=" + img + ".cal.json", "imu.csv"},
        {"--set analysis.filter=madgwick", "", "orientation.csv"},
        {"--set 'analysis.params={beta: 0.5}'", "--set analysis.filter=madgwick", "orientation.csv"},
        {"--set analysis.motion=false", "", "motion.csv"},
        {"--set analysis.score_from_s=0.6", "", "summary.json#/orientation/roll/rmse_deg"},
        // expect: every check, given a threshold, is evaluated into summary.json
        {"--set expect.max_isr_us=1", "", "summary.json#/checks/max_isr_us"},
        {"--set 'expect.inclination_beats=[madgwick]'", "", "summary.json#/checks/inclination_beats.madgwick"},
        {"--set 'expect.inclination_beats=[gyro, kalman]'", "",
         "error:key 'expect.inclination_beats[1]': 'kalman' is not a baseline: valid names are gyro, madgwick"},
    };
    // An earlier image for device.flash.image, and a calibration with other numbers for analysis.calibration.
    {
        const fs::path out = scratch() / "key-image";
        const auto r = run_with("", out);
        REQUIRE(r.exit_code == 0);
        fs::copy_file(out / "flash.bin", img, fs::copy_options::overwrite_existing);
        std::string c = read_file(cal);
        const auto at = c.find("\"offset_g\"");
        REQUIRE(at != std::string::npos);
        const auto digit = c.find_first_of("0123456789", at);
        c.insert(digit, "1");  // the accelerometer's x offset: 0.0327 g becomes 10.0327 g
        std::ofstream(img + ".cal.json") << c;
    }
    std::map<std::string, fs::path> baselines;
    int n = 0;
    for (const auto& k : cases) {
        CAPTURE(k.set);
        CAPTURE(k.base);
        CAPTURE(k.expect);
        const fs::path out = scratch() / ("key-" + std::to_string(n++));
        const auto r = run_with(k.base + " " + k.set, out);
        CAPTURE(r.text);
        if (k.expect.rfind("error:", 0) == 0) {
            CHECK(r.exit_code == 2);
            CHECK(r.text.find(k.expect.substr(6)) != std::string::npos);
            continue;
        }
        REQUIRE(r.exit_code <= 1);
        if (k.expect.rfind("finding:", 0) == 0) {
            CHECK(r.exit_code == 1);
            CHECK(summary_of(out)["findings"]["by_kind"].contains(k.expect.substr(8)));
            continue;
        }
        if (!baselines.count(k.base)) {
            const fs::path b = scratch() / ("key-base-" + std::to_string(baselines.size()));
            const auto rb = run_with(k.base, b);
            CAPTURE(rb.text);
            REQUIRE(rb.exit_code == 0);
            baselines[k.base] = b;
        }
        CHECK(show(out, k.expect) != show(baselines[k.base], k.expect));
        fs::remove_all(out);
    }
}

TEST_CASE("keys: a host command due after duration_s is sent and the run goes on for it (t: until END)") {
    // A `t` after the recording time: the transfer runs to its END (it used to end the run at
    // duration_s and cut the transfer), as a `t` before the end does.
    const fs::path out = scratch() / "late-t";
    const auto r = run_with("--set 'host=[{at_s: 0.5, send: \"\\0r\"}, {at_s: 1.5, send: \"\\0t\"}]'", out);
    CAPTURE(r.text);
    CHECK(r.exit_code <= 1);
    const std::string uart = read_file(out / "uart.bin");
    REQUIRE(uart.size() > 5);
    CHECK(uart.find("LOG2G") != std::string::npos);
    CHECK(uart.substr(uart.size() - 5) == "END\r\n");
    const auto s = summary_of(out);
    CHECK(s["recording_s"] == 1.2);
    CHECK(s["sim_time_s"].get<double>() > 1.5);
    CHECK(s["pc"]["source"] == "uart.bin");

    // An `s` after duration_s: sent, answered, then the run ends (2 s without a byte).
    const fs::path out2 = scratch() / "late-s";
    const auto r2 = run_with("--set 'host=[{at_s: 0.5, send: \"\\0r\"}, {at_s: 1.5, send: \"\\0s\"}]'", out2);
    CAPTURE(r2.text);
    CHECK(r2.exit_code <= 1);
    const std::string uart2 = read_file(out2 / "uart.bin");
    CHECK(uart2.find("OK s") != std::string::npos);
    const double t2 = summary_of(out2)["sim_time_s"].get<double>();
    CHECK(t2 > 3.5);
    CHECK(t2 < 4.5);

    // Past what a run may go on for: refused at load time, naming the key.
    const auto r3 = run_with("--set 'host=[{at_s: 50000, send: \"\\0t\"}]'", scratch() / "late-far");
    CHECK(r3.exit_code == 2);
    CHECK(r3.text.find("host[0].at_s") != std::string::npos);
    CHECK(r3.text.find("more than 12 h after duration_s") != std::string::npos);
}

// The motion table of docs/scenarios.md is the motion library's (models/motion, primitives()):
// every key of every primitive, changed from its default, changes the trajectory — or is
// refused. In process: the library is what the scenario's motion: section feeds.
#include "models/motion/trajectory.hpp"

namespace {

using emu::motion::SegmentSpec;

// Largest difference in attitude (quaternion components), rate, specific force and position
// over the segment, sampled every 5 ms (or 4000 times).
std::string fmt_spec(const SegmentSpec& s) {
    std::string out = s.type + ":";
    for (const auto& [k, v] : s.numbers) out += " " + k + "=" + std::to_string(v);
    for (const auto& [k, v] : s.words) out += " " + k + "=" + v;
    return out;
}

double trajectory_difference(const SegmentSpec& a, const SegmentSpec& b, double duration_s) {
    const auto ta = emu::motion::make_profile({a}, emu::motion::Mount{}, 3);
    const auto tb = emu::motion::make_profile({b}, emu::motion::Mount{}, 3);
    double d = std::abs(ta->duration_s() - tb->duration_s());  // lie_s: a longer still end
    const double step = std::max(0.005, duration_s / 4000);
    for (double t = 0; t <= duration_s + 1e-9; t += step) {
        const auto sa = ta->at(t), sb = tb->at(t);
        d = std::max({d, (sa.q_nb.coeffs() - sb.q_nb.coeffs()).cwiseAbs().maxCoeff(),
                      (sa.omega_b_dps - sb.omega_b_dps).cwiseAbs().maxCoeff(),
                      (sa.f_b_g - sb.f_b_g).cwiseAbs().maxCoeff(), (sa.p_n_m - sb.p_n_m).cwiseAbs().maxCoeff()});
    }
    return d;
}

}  // namespace

TEST_CASE("keys: every motion primitive's key, changed from its default, changes the motion or is refused") {
    // A key may apply only with another's value (rotate's rate_dps with a constant or ramp
    // waveform, walk's side at the wrist or ankle, fall's lie_s instead of duration_s): each is
    // tried over the primitive's defaults, with each choice of its other words, and without
    // duration_s, and must act in one of those. (Where it cannot act the library refuses it:
    // "rate_dps does not apply to waveform sine", "side applies to placement wrist or ankle only".)
    for (const auto& p : emu::motion::primitives()) {
        if (p.type == "replay") continue;  // file and rate_hz: tests/motion/test_replay.cpp
        const double dur = p.type == "sleep" ? 4 * 3600.0 : 20.0;  // sleep's turns come a few per hour
        std::vector<SegmentSpec> contexts(1);
        contexts[0].type = p.type;
        contexts[0].numbers["duration_s"] = dur;
        for (const auto& o : p.params)
            if (o.kind == "word")
                for (const auto& c : o.choices) {
                    SegmentSpec s = contexts[0];
                    s.words[o.key] = c;
                    contexts.push_back(s);
                }
        for (const auto& k : p.params) {
            if (k.key == "duration_s") continue;
            CAPTURE(p.type);
            CAPTURE(k.key);
            std::vector<std::pair<std::string, double>> numbers;
            std::vector<std::string> words;
            if (k.kind == "word") {
                words = k.choices;
            } else {
                double d = 1.0;
                try {
                    if (!k.default_.empty()) d = std::stod(k.default_);
                } catch (const std::exception&) {
                    d = 10;  // "current" (the pose so far) and the like: any number is a change
                }
                for (double v : {d * 1.2, d * 0.8, d + 0.5, d - 0.5, d + 5, d - 5, d * 3}) numbers.push_back({k.key, v});
            }
            bool acted = false;
            std::string silent_in;  // the last change that was accepted and did nothing
            for (SegmentSpec ctx : contexts) {
                for (int drop_duration = 0; drop_duration < 2 && !acted; ++drop_duration) {
                    SegmentSpec base = ctx;
                    if (drop_duration) base.numbers.erase("duration_s");
                    std::vector<SegmentSpec> changed;
                    for (const auto& w : words)
                        if (!base.words.count(k.key) || base.words[k.key] != w) {
                            SegmentSpec s = base;
                            s.words[k.key] = w;
                            changed.push_back(s);
                        }
                    for (const auto& [key, v] : numbers) {
                        SegmentSpec s = base;
                        s.numbers[key] = v;
                        changed.push_back(s);
                    }
                    for (const auto& s : changed) {
                        try {
                            if (trajectory_difference(base, s, dur) > 1e-9) acted = true;
                            else silent_in = fmt_spec(s);
                        } catch (const std::exception&) {
                            // refused (out of range, not applicable, or the base itself invalid)
                        }
                        if (acted) break;
                    }
                }
                if (acted) break;
            }
            CAPTURE(silent_in);
            CHECK(acted);
        }
    }
}
