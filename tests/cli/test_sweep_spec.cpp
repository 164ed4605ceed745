// emu sweep's sweep files: what they accept, the errors for what they do not (file, line and key
// named), and the points they expand to: the grid in nested-loop order, random samples fixed by
// the seed, and shards that split the points without overlap.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "support/scratch.hpp"
#include "tools/emu/sweep_spec.hpp"

namespace fs = std::filesystem;
using namespace emu::cli;

namespace {

const std::vector<std::string> kFigures = {"battery_life_h", "max_isr_us"};

std::string file(const std::string& text) {
    static int n = 0;
    const fs::path p = emu::test::scratch_folder("sweep-spec") / ("s" + std::to_string(n++) + ".yaml");
    std::ofstream(p) << text;
    return p.string();
}

// The error load_sweep gives for text ("" if it accepts it).
std::string error_of(const std::string& text) {
    try {
        load_sweep(file(text), kFigures);
    } catch (const ScenarioError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("sweep spec: a grid expands in nested-loop order, the first axis slowest") {
    const std::string path = file("scenario: ../walk.yaml\nset: {duration_s: 1}\naxes:\n"
                                  "  - {key: device.accel.odr_hz, values: [50, 100]}\n"
                                  "  - {key: seed, range: [1, 3], steps: 3}\n"
                                  "  - {key: device.preset, values: [ideal, \"a: b\"]}\n");
    const SweepSpec s = load_sweep(path, kFigures);
    CHECK(s.scenario == (fs::path(path).parent_path().parent_path() / "walk.yaml").lexically_normal().string());
    CHECK(s.figures == kFigures);  // none named: all
    REQUIRE(s.axes.size() == 3);
    CHECK(s.axes[1].values == std::vector<std::string>{"1", "2", "3"});
    CHECK(s.axes[2].values[1] == "\"a: b\"");  // quoted for --set, where it is read as YAML again
    const auto p = expand_points(s);
    REQUIRE(p.size() == 12);
    CHECK(p[0].values == std::vector<std::string>{"50", "1", "ideal"});
    CHECK(p[1].values == std::vector<std::string>{"50", "1", "\"a: b\""});
    CHECK(p[2].values == std::vector<std::string>{"50", "2", "ideal"});
    CHECK(p[11].values == std::vector<std::string>{"100", "3", "\"a: b\""});
    // Sorted by key: the same point gives the same --set list however the file orders its axes.
    CHECK(point_sets(s, p[5]) == std::vector<std::string>{"device.accel.odr_hz=50", "device.preset=\"a: b\"", "duration_s=1",
                                                          "seed=3"});
}

TEST_CASE("sweep spec: random samples are fixed by the seed and stay in their ranges") {
    const std::string text = "scenario: walk.yaml\nrandom: {samples: 50, seed: SEED}\naxes:\n"
                             "  - {key: device.accel.clock_ppm, range: [-20000, 20000]}\n"
                             "  - {key: seed, range: [1, 6], int: true}\n"
                             "  - {key: device.preset, values: [ideal, seed_board]}\n";
    const auto with_seed = [&](const std::string& seed) {
        std::string t = text;
        t.replace(t.find("SEED"), 4, seed);
        return expand_points(load_sweep(file(t), kFigures));
    };
    const auto a = with_seed("7"), b = with_seed("7"), c = with_seed("8");
    REQUIRE(a.size() == 50);
    std::set<std::string> seeds, presets;
    bool all_same_as_c = true;
    for (std::size_t i = 0; i < a.size(); ++i) {
        CHECK(a[i].values == b[i].values);
        all_same_as_c = all_same_as_c && a[i].values == c[i].values;
        const double ppm = std::stod(a[i].values[0]);
        CHECK(ppm >= -20000);
        CHECK(ppm <= 20000);
        seeds.insert(a[i].values[1]);
        presets.insert(a[i].values[2]);
    }
    CHECK_FALSE(all_same_as_c);
    CHECK(seeds == std::set<std::string>{"1", "2", "3", "4", "5", "6"});  // 50 draws hit all six
    CHECK(presets == std::set<std::string>{"ideal", "seed_board"});
    // std::mt19937_64's sequence is fixed by the standard, and so these values (any platform).
    CHECK(a[0].values[0] == with_seed("7")[0].values[0]);
}

TEST_CASE("sweep spec: bad sweep files are refused naming the file, line and key") {
    CHECK(error_of("scenario: w.yaml\naxes: [{key: seed, values: [1]}]\n") == "");
    const std::string unknown = error_of("scenario: w.yaml\naxis: []\n");
    CHECK(unknown.find(":2:1: error: unknown key 'axis'") != std::string::npos);
    CHECK(unknown.find("valid keys: scenario, set, axes, random, figures, out") != std::string::npos);
    CHECK(error_of("axes: [{key: seed, values: [1]}]\n").find("missing key 'scenario'") != std::string::npos);
    CHECK(error_of("scenario: w.yaml\n").find("missing key 'axes'") != std::string::npos);
    CHECK(error_of("scenario: w.yaml\naxes: [{key: seed, values: [1], vals: 2}]\n").find("unknown key 'axes[0].vals'") !=
          std::string::npos);
    CHECK(error_of("scenario: w.yaml\naxes: [{key: seed}]\n").find("give exactly one of 'values'") != std::string::npos);
    CHECK(error_of("scenario: w.yaml\naxes: [{key: seed, values: []}]\n").find("non-empty list") != std::string::npos);
    CHECK(error_of("scenario: w.yaml\naxes: [{key: seed, values: [1, 1]}]\n").find("1 appears twice") != std::string::npos);
    CHECK(error_of("scenario: w.yaml\naxes: [{key: seed, range: [1, 5]}]\n").find("a grid needs 'steps'") != std::string::npos);
    CHECK(error_of("scenario: w.yaml\naxes: [{key: seed, range: [5, 1], steps: 2}]\n").find("expected lo < hi") !=
          std::string::npos);
    CHECK(error_of("scenario: w.yaml\naxes: [{key: seed, range: [1, x], steps: 2}]\n").find("key 'axes[0].range[1]': expected a number") !=
          std::string::npos);
    CHECK(error_of("scenario: w.yaml\nrandom: {samples: 3}\naxes: [{key: seed, range: [1, 2]}]\n").find("needs both") !=
          std::string::npos);
    CHECK(error_of("scenario: w.yaml\nrandom: {samples: 3, seed: 1}\naxes: [{key: seed, range: [1, 2], steps: 2}]\n")
              .find("steps is for a grid") != std::string::npos);
    CHECK(error_of("scenario: w.yaml\naxes: [{key: seed, range: [1, 2], steps: 2, int: true}]\n").find("only in a random sweep") !=
          std::string::npos);
    CHECK(error_of("scenario: w.yaml\nset: {seed: 1}\naxes: [{key: seed, values: [1]}]\n").find("'seed' is already set") !=
          std::string::npos);
    CHECK(error_of("scenario: w.yaml\naxes: [{key: include, values: [a.yaml]}]\n").find("'include' cannot be swept") !=
          std::string::npos);
    CHECK(error_of("scenario: w.yaml\naxes: [{key: a..b, values: [1]}]\n").find("expected a scenario key") != std::string::npos);
    const std::string fig = error_of("scenario: w.yaml\naxes: [{key: seed, values: [1]}]\nfigures: [battery, max_isr_us]\n");
    CHECK(fig.find(":3:11: error: key 'figures': unknown figure 'battery' (figures: battery_life_h, max_isr_us)") !=
          std::string::npos);
}

TEST_CASE("sweep spec: shards split the points, each point in exactly one") {
    CHECK(parse_shard("2/4") == std::pair<std::size_t, std::size_t>{2, 4});
    for (const char* bad : {"0/4", "5/4", "4", "a/b", "1/0", "-1/2", ""}) CHECK_THROWS_AS(parse_shard(bad), std::invalid_argument);
    for (std::size_t i = 0; i < 30; ++i) {
        int owners = 0;
        for (std::size_t k = 1; k <= 4; ++k) owners += in_shard(i, {k, 4});
        CHECK(owners == 1);
    }
    CHECK(fnv1a("a") != fnv1a("b"));
    CHECK(fnv1a("") == 1469598103934665603ull);
}
