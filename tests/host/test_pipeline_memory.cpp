// emu run hands the PC side its inputs in memory (uart.bin's and flash.bin's bytes, truth.csv's
// rows as the file reads back, only as far as the data needs them): the figures and files must
// be those of the pipeline run on the folder's files alone, as `emu results` and a user run it.
#include <doctest/doctest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/host/csv.hpp"
#include "tools/host/pipeline.hpp"
#include "tools/host/truth_table.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

const char* const kPcFiles[] = {"imu.csv", "ticks.csv", "orientation.csv", "orientation_gyro.csv", "motion.csv"};

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

fs::path scratch(const std::string& name) {
    const fs::path d = emu::test::scratch_folder("pipeline-mem") / name;
    fs::remove_all(d);
    fs::create_directories(d.parent_path());
    return d;
}

// The options emu run gives the pipeline for walk.yaml and full_flash.yaml (analysis:
// calibration, filter robust; no restart), the fallback offset from the run's summary.
emu::host::PipelineOptions options_of(const Json& summary) {
    emu::host::PipelineOptions o;
    o.filter = "robust";
    o.calibration_path = std::string(EMU_SOURCE_DIR) + "/scenarios/calibration/seed_board.json";
    o.calibration_label = "calibration/seed_board.json";  // as the scenarios write it (summary's pc.calibration)
    o.fallback_offset_s = summary["cpu"]["isr"]["T1"]["first_s"].get<double>();
    return o;
}

// The PC side's sections of a summary.json.
Json pc_sections(const Json& s) {
    Json j;
    for (const char* k : {"pc", "orientation", "motion"})
        if (s.contains(k)) j[k] = s[k];
    return j;
}

// Runs `emu run SCENARIO ARGS` into `a` (the PC side from memory), copies the run's own files
// to `b` and runs the pipeline there from the files: same sections, same bytes.
void check_same_as_from_files(const std::string& scenario, const std::string& args, const std::string& name) {
    const fs::path a = scratch(name + "-memory"), b = scratch(name + "-files");
    const std::string cmd = std::string(EMU_BINARY) + " run " + EMU_SOURCE_DIR + "/scenarios/" + scenario + " -q " +
                            args + " --out " + a.string() + " > " + a.string() + ".log 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    fs::create_directories(b);
    for (const char* f : {"uart.bin", "flash.bin", "truth.csv", "summary.json"}) fs::copy_file(a / f, b / f);
    std::ifstream sf(a / "summary.json");
    Json summary;
    sf >> summary;
    const Json from_files = emu::host::run_pipeline(b.string(), options_of(summary));
    CHECK(from_files.dump(2) == pc_sections(summary).dump(2));
    for (const char* f : kPcFiles) {
        CAPTURE(f);
        CHECK(slurp(a / f) == slurp(b / f));
    }
    fs::remove_all(a.parent_path());
}

}  // namespace

TEST_CASE("pipeline: emu run's PC side from memory equals the pipeline on the files (walk: flash.bin)") {
    check_same_as_from_files("walk.yaml", "", "walk");
}

TEST_CASE("pipeline: the same for a UART transfer, with the truth kept only past the data (full_flash, shortened)") {
    // Recording 300 s with the transfer asked at 200 s: the run (and truth.csv) goes on to
    // 474.5 s, the data ends near 200 s, so emu run keeps only the truth's first rows.
    check_same_as_from_files("full_flash.yaml", "--set duration_s=300 --set 'host=[{at_s: 200, send: \"\\0t\"}]'",
                             "ff300");
}

TEST_CASE("pipeline: truth rows kept short of what a step asks for: the pipeline reads truth.csv instead") {
    const fs::path a = scratch("short-memory"), b = scratch("short-files");
    const std::string cmd = std::string(EMU_BINARY) + " run " + EMU_SOURCE_DIR + "/scenarios/walk.yaml -q --out " +
                            a.string() + " > " + a.string() + ".log 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    for (const fs::path& d : {b}) {
        fs::create_directories(d);
        for (const char* f : {"flash.bin", "truth.csv"}) fs::copy_file(a / f, d / f);
    }
    std::ifstream sf(a / "summary.json");
    Json summary;
    sf >> summary;
    // A provider that keeps the first 10 s only, whatever it is asked for (the walk's data runs to 60 s).
    const emu::host::CsvTable t = emu::host::read_csv((a / "truth.csv").string());
    emu::host::TruthTable table;
    table.path = (b / "truth.csv").string();
    table.rows_in_file = t.rows.size();
    for (const auto& r : t.rows) {
        if (r[t.column("t_s")] > 10.0) break;
        emu::host::TruthRow row;
        row.t_s = r[t.column("t_s")];
        const char* q[4] = {"qw", "qx", "qy", "qz"};
        for (int i = 0; i < 4; ++i) row.q_wxyz[i] = r[t.column(q[i])];
        const char* g[3] = {"gx_dps", "gy_dps", "gz_dps"};
        const char* v[3] = {"vn_mps", "ve_mps", "vd_mps"};
        const char* p[3] = {"pn_m", "pe_m", "pd_m"};
        for (int i = 0; i < 3; ++i) {
            row.gyro_dps[i] = r[t.column(g[i])];
            row.vel_n_mps[i] = r[t.column(v[i])];
            row.pos_n_m[i] = r[t.column(p[i])];
        }
        table.add(row);
    }
    REQUIRE_FALSE(table.complete());
    int asked = 0;
    emu::host::RunInMemory mem;
    mem.truth = [&](double) -> emu::host::TruthTable& {
        ++asked;
        return table;
    };
    const Json got = emu::host::run_pipeline(b.string(), options_of(summary), &mem);
    CHECK(asked >= 1);
    CHECK(got.dump(2) == pc_sections(summary).dump(2));
    for (const char* f : kPcFiles) {
        CAPTURE(f);
        CHECK(slurp(a / f) == slurp(b / f));
    }
    fs::remove_all(a.parent_path());
}

TEST_CASE("pipeline: a score that fails leaves the files it always left (the baselines run first, streamed)") {
    // The steps run in another order than the files and errors say (docs/performance.md, "the
    // PC side, streamed"): a main score that fails must still leave orientation.csv and
    // orientation_gyro.csv written whole (no temporary), and no motion.csv.
    const fs::path a = scratch("late-memory"), b = scratch("late-files");
    const std::string cmd = std::string(EMU_BINARY) + " run " + EMU_SOURCE_DIR + "/scenarios/walk.yaml -q --out " +
                            a.string() + " > " + a.string() + ".log 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    fs::create_directories(b);
    for (const char* f : {"flash.bin", "truth.csv"}) fs::copy_file(a / f, b / f);
    std::ifstream sf(a / "summary.json");
    Json summary;
    sf >> summary;
    emu::host::PipelineOptions o = options_of(summary);
    o.score_from_s = 1e9;  // after every estimate
    CHECK_THROWS_WITH_AS(emu::host::run_pipeline(b.string(), o), doctest::Contains("no estimate overlaps the truth"),
                         std::invalid_argument);
    for (const char* f : {"imu.csv", "ticks.csv", "orientation.csv", "orientation_gyro.csv"}) {
        CAPTURE(f);
        CHECK(slurp(a / f) == slurp(b / f));
    }
    CHECK_FALSE(fs::exists(b / "orientation_gyro.csv.part"));
    CHECK_FALSE(fs::exists(b / "motion.csv"));
    // An unknown parameter of the main filter fails before any estimate is written.
    const fs::path c = scratch("late-param");
    fs::create_directories(c);
    for (const char* f : {"flash.bin", "truth.csv"}) fs::copy_file(a / f, c / f);
    emu::host::PipelineOptions p = options_of(summary);
    p.params.values["no_such"] = 1;
    CHECK_THROWS_WITH_AS(emu::host::run_pipeline(c.string(), p), doctest::Contains("has no parameter 'no_such'"),
                         std::invalid_argument);
    CHECK(fs::exists(c / "imu.csv"));
    CHECK_FALSE(fs::exists(c / "orientation.csv"));
    CHECK_FALSE(fs::exists(c / "orientation_gyro.csv"));
    CHECK_FALSE(fs::exists(c / "orientation_gyro.csv.part"));
    fs::remove_all(a.parent_path());
}
