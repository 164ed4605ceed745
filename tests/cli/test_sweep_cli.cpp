// emu sweep on the real binary: a 24-point sweep of one-second walks gives the same sweep.csv
// and sweep.json byte for byte with -j 1 and -j 2, with two shards merged (from separate folders
// or one shared folder), and after being killed part way and run again (which skips the points
// already done). A point the loader refuses is an error row with the loader's message.
#include <doctest/doctest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/scratch.hpp"

namespace fs = std::filesystem;

namespace {

struct Out {
    int exit_code;
    std::string out, err;
};

fs::path scratch() { return emu::test::scratch_folder("sweep-cli"); }

std::string slurp(const fs::path& p) {
    std::stringstream ss;
    ss << std::ifstream(p, std::ios::binary).rdbuf();
    return ss.str();
}

Out run_emu(const std::string& args, const std::string& env = "") {
    const fs::path o = scratch() / "stdout.txt", e = scratch() / "stderr.txt";
    const int status = std::system((env + " " + std::string(EMU_BINARY) + " " + args + " > " + o.string() + " 2> " + e.string()).c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(o), slurp(e)};
}

// 4 clock errors (the last one out of the loader's range: 6 error rows) x 3 seeds x 2 states
// of charge = 24 points of 2 s walks.
fs::path sweep_file() {
    const fs::path p = scratch() / "sweeps" / "drift.yaml";
    if (fs::exists(p)) return p;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << "scenario: " << EMU_SOURCE_DIR << "/scenarios/walk.yaml\n"
                     << "set: {duration_s: 2}\n"
                        "axes:\n"
                        "  - {key: device.accel.clock_ppm, values: [0, 100000, 300000, 999999]}\n"
                        "  - {key: seed, range: [1, 3], steps: 3}\n"
                        "  - {key: device.battery.initial_soc, values: [1, 0.5]}\n";
    return p;
}

std::string sweep(const std::string& out, const std::string& extra) {
    return "sweep " + sweep_file().string() + " --out " + (scratch() / out).string() + " " + extra;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = 0; (at = s.find(from, at)) != std::string::npos; at += to.size()) s.replace(at, from.size(), to);
    return s;
}

std::size_t points_done(const fs::path& out) {
    std::size_t n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out / "points", ec))
        if (e.path().filename() != ".partial" && fs::exists(e.path() / "point.json")) ++n;
    return n;
}

}  // namespace

TEST_CASE("sweep: -j 1, -j 2, shards merged and a killed-then-resumed run give the same sweep.csv") {
    static const Out serial = run_emu(sweep("j1", "-j 1"));  // once: doctest runs this body again for each SUBCASE
    CAPTURE(serial.out);
    CAPTURE(serial.err);
    CHECK(serial.exit_code == 1);  // six error rows
    CHECK(serial.out.find("24 points; 0 already done (skipped), 6 refused by the scenario loader, 18 to run") != std::string::npos);
    static const std::string csv = slurp(scratch() / "j1" / "sweep.csv"), json = slurp(scratch() / "j1" / "sweep.json");
    // A header and 24 rows, in point order.
    CHECK(std::count(csv.begin(), csv.end(), '\n') == 25);
    CHECK(csv.rfind("index,hash,device.accel.clock_ppm,seed,device.battery.initial_soc,status,error,battery_life_h,", 0) == 0);
    CHECK(csv.find("\n0,") != std::string::npos);
    CHECK(csv.find("\n23,") != std::string::npos);
    CHECK(csv.find("\n1,") < csv.find("\n2,"));
    // The refused points: an error row with the loader's message, no figures.
    CHECK(csv.find(",999999,1,1,error,") != std::string::npos);
    CHECK(csv.find("999999 is out of range: expected -300000 to 300000") != std::string::npos);
    // The others ran and have their figures (walk: the IMU board, so a battery life).
    CHECK(csv.find(",0,1,1,ok,,") != std::string::npos);
    CHECK(json.find("\"battery_life_h\": 20.") != std::string::npos);
    {  // Every figure of a walk on the IMU board, with values a walk has.
        const auto j = nlohmann::json::parse(json);
        const auto& p0 = j["points"][0];
        CHECK(p0["values"]["device.accel.clock_ppm"] == "0");
        const auto& f = p0["figures"];
        CHECK(f.size() == 17);
        for (const auto& [name, v] : f.items()) CHECK_MESSAGE(v.is_number(), name);
        CHECK(f["fifo_accel_margin"].get<int>() > 0);
        CHECK(f["fifo_accel_margin"].get<int>() < 32);
        CHECK(f["flash_page_programs"].get<int>() > 0);
        CHECK(f["max_isr_us"].get<double>() > 1000);  // the Timer1 tick's ISR
        CHECK(f["fall_peak_true_g"].get<double>() > 0.99);  // the walk's first 2 s: standing, gravity
        CHECK(f["fall_peak_seen_g"].get<double>() > 0.9);
        CHECK(f["sleep_fraction"].get<double>() > 0.5);
    }
    CHECK(fs::exists(scratch() / "j1" / "plots" / "battery_life_h.png"));
    CHECK(fs::exists(scratch() / "j1" / "plots" / "gnuplot" / "sweep.gp"));
    CHECK(points_done(scratch() / "j1") == 18);
    // Only the small outputs are kept by default (flash.bin is 8 MB a point).
    for (const auto& e : fs::directory_iterator(scratch() / "j1" / "points"))
        if (e.path().filename() != ".partial") CHECK_FALSE(fs::exists(e.path() / "flash.bin"));

    SUBCASE("-j 2") {
        const Out p = run_emu(sweep("j2", "-j 2"));
        CHECK(p.exit_code == 1);
        // The same lines, in the same order, but for the folder and -j named.
        CHECK(replace_all(replace_all(p.out, (scratch() / "j2").string(), (scratch() / "j1").string()), "(-j 2)", "(-j 1)") ==
              serial.out);
        CHECK(slurp(scratch() / "j2" / "sweep.csv") == csv);
        CHECK(slurp(scratch() / "j2" / "sweep.json") == json);
        // Run again: every point is skipped, the results are the same.
        const Out again = run_emu(sweep("j2", "-j 2"));
        CHECK(again.out.find("18 already done (skipped), 6 refused by the scenario loader, 0 to run") != std::string::npos);
        CHECK(slurp(scratch() / "j2" / "sweep.csv") == csv);
    }
    SUBCASE("two shards, each in its own folder, merged") {
        const Out a = run_emu(sweep("s1", "-j 2 --shard 1/2"));
        const Out b = run_emu(sweep("s2", "-j 2 --shard 2/2"));
        CAPTURE(a.out);
        CHECK(a.out.find("24 points, 12 in shard 1/2;") != std::string::npos);
        CHECK_FALSE(fs::exists(scratch() / "s1" / "sweep.csv"));  // a shard writes no sweep.csv
        CHECK(points_done(scratch() / "s1") + points_done(scratch() / "s2") == 18);
        // Merged into a folder of its own: the points missing from one shard are a missing row.
        const Out half = run_emu("sweep merge " + sweep_file().string() + " --out " + (scratch() / "half").string() + " --from " +
                             (scratch() / "s1").string() + " --no-plots");
        CHECK(half.exit_code == 1);
        CHECK(slurp(scratch() / "half" / "sweep.csv").find(",missing,not run: no ") != std::string::npos);
        const Out m = run_emu("sweep merge " + sweep_file().string() + " --out " + (scratch() / "half").string() + " --from " +
                          (scratch() / "s2").string());
        CAPTURE(m.err);
        CHECK(m.exit_code == 1);
        CHECK(m.out.find("points copied into") != std::string::npos);
        // sweep.json names the output folder nowhere: merged is serial, byte for byte.
        CHECK(slurp(scratch() / "half" / "sweep.json") == json);
    }
    SUBCASE("two shards sharing one folder (a cluster file system), merged there; --shard env from Slurm's variables") {
        const Out a = run_emu(sweep("one_folder", "-j 1 --shard env"), "SLURM_ARRAY_TASK_ID=3 SLURM_ARRAY_TASK_MIN=2 SLURM_ARRAY_TASK_COUNT=2");
        CHECK(a.out.find("12 in shard 2/2") != std::string::npos);
        const Out b = run_emu(sweep("one_folder", "-j 1 --shard env --shard-count 2"), "JOB_COMPLETION_INDEX=0");
        CHECK(b.out.find("12 in shard 1/2") != std::string::npos);
        const Out m = run_emu("sweep merge " + sweep_file().string() + " --out " + (scratch() / "one_folder").string());
        CHECK(m.exit_code == 1);
        CHECK(slurp(scratch() / "one_folder" / "sweep.csv") == csv);
        CHECK(slurp(scratch() / "one_folder" / "sweep.json") == json);
    }
    SUBCASE("killed part way, then run again: skips what was done, ends with the same results") {
        // Every path before fork(): the scratch folder is named by the pid.
        const fs::path out = scratch() / "killed", err = scratch() / "killed.stderr", file = sweep_file();
        const pid_t pid = fork();
        REQUIRE(pid >= 0);
        if (pid == 0) {
            freopen("/dev/null", "w", stdout);
            freopen(err.c_str(), "w", stderr);
            execl(EMU_BINARY, EMU_BINARY, "sweep", file.c_str(), "--out", out.c_str(), "-j", "1", "--no-plots", nullptr);
            _exit(127);
        }
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        while (points_done(out) < 3 && std::chrono::steady_clock::now() < until)
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        kill(pid, SIGTERM);
        int status = 0;
        waitpid(pid, &status, 0);
        const std::size_t done = points_done(out);
        CAPTURE(done);
        REQUIRE(WIFEXITED(status));
        CHECK(WEXITSTATUS(status) == 130);
        CHECK(slurp(err).find("interrupted: ") != std::string::npos);
        CHECK(done >= 3);
        CHECK(done < 18);
        CHECK(fs::is_empty(out / "points" / ".partial"));  // no half-written point left
        const Out resumed = run_emu(sweep("killed", "-j 2"));
        CHECK(resumed.out.find(std::to_string(done) + " already done (skipped), 6 refused by the scenario loader, " +
                               std::to_string(18 - done) + " to run") != std::string::npos);
        CHECK(slurp(out / "sweep.csv") == csv);
        CHECK(slurp(out / "sweep.json") == json);
    }
}

TEST_CASE("sweep: --list, bad sweep files and bad options are refused with exit 2") {
    const Out list = run_emu(sweep("list", "--list --shard 1/4"));
    CHECK(list.exit_code == 0);
    CHECK(std::count(list.out.begin(), list.out.end(), '\n') == 24);
    CHECK(list.out.find("0 ") == 0);
    CHECK(list.out.find("1 ") != std::string::npos);
    CHECK(list.out.find("(other shard) --set device.accel.clock_ppm=0 --set device.battery.initial_soc=0.5 --set duration_s=2 "
                        "--set seed=1") != std::string::npos);
    CHECK(list.out.find("REFUSED: ") != std::string::npos);
    CHECK_FALSE(fs::exists(scratch() / "list"));

    const fs::path bad = scratch() / "bad.yaml";
    std::ofstream(bad) << "scenario: nowhere.yaml\naxes: [{key: seed, values: [1]}]\n";
    const Out r = run_emu("sweep " + bad.string());
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("nowhere.yaml") != std::string::npos);
    CHECK(run_emu(sweep("x", "--shard 3/2")).err.find("expected K/N with 1 <= K <= N") != std::string::npos);
    CHECK(run_emu(sweep("x", "--shard env")).err.find("none of EMU_SHARD, SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX") !=
          std::string::npos);
    CHECK(run_emu(sweep("x", "--shard env"), "JOB_COMPLETION_INDEX=1").err.find("--shard-count N or EMU_SHARD_COUNT") !=
          std::string::npos);
    CHECK(run_emu(sweep("x", "--tasks 3")).exit_code == 2);  // --tasks only with --emit
    CHECK_FALSE(fs::exists(scratch() / "x"));
}

TEST_CASE("sweep: --emit slurm writes a job-array script with the shard and merge commands") {
    const Out r = run_emu(sweep("slurm", "--emit slurm --tasks 4 --cpus 2"));
    CHECK(r.exit_code == 0);
    CHECK(r.out.rfind("#!/bin/bash\n", 0) == 0);
    CHECK(r.out.find("#SBATCH --array=1-4\n") != std::string::npos);
    CHECK(r.out.find("#SBATCH --cpus-per-task=2\n") != std::string::npos);
    CHECK(r.out.find("sweep \"$SWEEP\" --out \"$OUT\" --shard env") != std::string::npos);
    CHECK(r.out.find("--dependency=afterany:") != std::string::npos);
    CHECK(r.out.find("sweep merge") != std::string::npos);
    // bash can read it.
    const fs::path script = scratch() / "s.sbatch";
    std::ofstream(script) << r.out;
    CHECK(std::system(("bash -n " + script.string()).c_str()) == 0);
}

TEST_CASE("sweep: a run that fails after the loader accepted its point is an error row with its message, retried on a re-run") {
    // A flash image of the wrong size passes the loader (a path) and stops the run (exit 2). The
    // message has a comma: its cell is quoted.
    const fs::path image = scratch() / "short.bin";
    std::ofstream(image) << std::string(100, '\0');
    const fs::path file = scratch() / "image.yaml";
    std::ofstream(file) << "scenario: " << EMU_SOURCE_DIR << "/scenarios/walk.yaml\nset: {duration_s: 0.5}\n"
                        << "axes: [{key: device.flash.image, values: [" << image.string() << "]}, {key: seed, values: [1, 2]}]\n";
    const std::string cmd = "sweep " + file.string() + " --out " + (scratch() / "image").string() + " --no-plots -j 2";
    const Out r = run_emu(cmd);
    CHECK(r.exit_code == 1);
    const std::string csv = slurp(scratch() / "image" / "sweep.csv");
    CAPTURE(csv);
    CHECK(csv.find(",1,error,\"emu run exited with 2: emu run: " + image.string() + ": a flash image is exactly 8388608 bytes") !=
          std::string::npos);
    CHECK(csv.find(",2,error,") != std::string::npos);
    const Out again = run_emu(cmd);
    CHECK(again.out.find("0 already done (skipped), 0 refused by the scenario loader, 2 to run") != std::string::npos);
    CHECK(slurp(scratch() / "image" / "sweep.csv") == csv);
}

TEST_CASE("sweep: the shipped example sweeps (sweeps/*.yaml, docs/sweeps.md) load, and every point is accepted") {
    std::size_t files = 0;
    for (const auto& e : fs::directory_iterator(fs::path(EMU_SOURCE_DIR) / "sweeps")) {
        if (e.path().extension() != ".yaml") continue;
        ++files;
        const Out r = run_emu("sweep " + e.path().string() + " --list");
        CAPTURE(e.path());
        CAPTURE(r.err);
        CHECK(r.exit_code == 0);
        CHECK(r.out.find("REFUSED") == std::string::npos);
        CHECK(std::count(r.out.begin(), r.out.end(), '\n') >= 16);
    }
    CHECK(files >= 2);
}
