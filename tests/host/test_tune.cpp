// emu tune (tools/host/tune.hpp): the leave-one-out logic on tables made by hand (the choice
// for a fold is the argmin over the other folds, and never sees the held-out one), the --grid
// text and its errors, and real runs of the command: two BROAD trials, an emu run folder as a
// fold, byte-identical JSON from two runs (one and two threads), and its error messages.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "test_decode_builder.hpp"
#include "tools/host/broad.hpp"
#include "tools/host/broad_reference.hpp"
#include "tools/host/tune.hpp"

using namespace emu::host;
using namespace test_decode;
namespace fs = std::filesystem;

namespace {

// One condition per fold, references all 1 unless given.
TuneTable table(const std::vector<std::vector<double>>& rmse_point_fold, std::vector<double> refs = {}) {
    TuneTable t;
    const std::size_t nf = rmse_point_fold.front().size();
    if (refs.empty()) refs.assign(nf, 1.0);
    for (std::size_t f = 0; f < nf; ++f) t.reference.push_back({refs[f]});
    for (const auto& row : rmse_point_fold) {
        std::vector<std::vector<double>> p;
        for (const double v : row) p.push_back({v});
        t.rmse.push_back(p);
    }
    return t;
}

// The choice for held-out fold k, by brute force: the point of least mean log ratio elsewhere.
std::size_t brute_force_choice(const TuneTable& t, std::size_t k) {
    std::size_t best = 0;
    double best_loss = std::numeric_limits<double>::infinity();
    for (std::size_t p = 0; p < t.rmse.size(); ++p) {
        double sum = 0;
        int n = 0;
        for (std::size_t f = 0; f < t.reference.size(); ++f)
            for (std::size_t c = 0; f != k && c < t.reference[f].size(); ++c, ++n)
                sum += std::log(t.rmse[p][f][c] / t.reference[f][c]);
        if (sum / n < best_loss) {
            best_loss = sum / n;
            best = p;
        }
    }
    return best;
}

std::string tune_cmd(const std::string& args) { return "tune " + args; }

}  // namespace

TEST_CASE("tune: the loss is the mean of ln(rmse / reference) over the folds and conditions not held out") {
    TuneTable t;
    t.reference = {{0.5, 2.0}, {10.0}};
    t.rmse = {{{1.0, 2.0}, {5.0}}};
    CHECK(tune_loss(t, 0, std::nullopt) == doctest::Approx((std::log(2.0) + 0 + std::log(0.5)) / 3));
    CHECK(tune_loss(t, 0, std::size_t{1}) == doctest::Approx(std::log(2.0) / 2));
    CHECK(tune_loss(t, 0, std::size_t{0}) == doctest::Approx(std::log(0.5)));
    // A figure that is NaN, infinite or zero (a diverged filter) makes the point lose.
    for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity(), 0.0}) {
        t.rmse[0][1][0] = bad;
        CHECK(std::isinf(tune_loss(t, 0, std::nullopt)));
        CHECK(tune_loss(t, 0, std::size_t{1}) == doctest::Approx(std::log(2.0) / 2));  // held out: not counted
    }
}

TEST_CASE("tune: each fold's choice is the argmin over the other folds, never seeing the held-out one") {
    // Point 0 is best on folds 0 and 1 and terrible on fold 2; point 1 is fair everywhere. Over
    // all folds point 1 wins; with fold 2 held out, point 0 must be chosen: a choice that saw
    // fold 2 (a leak) would pick point 1 there.
    const TuneTable t = table({{1.0, 1.0, 100.0}, {2.0, 2.0, 1.0}, {3.0, 1.5, 50.0}});
    CHECK(best_point(t, std::nullopt) == 1);
    const auto loo = leave_one_out(t);
    REQUIRE(loo.size() == 3);
    CHECK(loo[2].chosen == 0);
    CHECK(loo[2].loss_others == doctest::Approx(0.0));
    CHECK(loo[0].chosen == 1);
    CHECK(loo[1].chosen == 1);
    for (std::size_t k = 0; k < 3; ++k) CHECK(loo[k].chosen == brute_force_choice(t, k));

    // References scale the figures: on a trial whose reference is 31° an error of 40° is fair,
    // on one whose reference is 0.3° an error of 0.9° is three times the reference. The log
    // loss picks point 0; a plain mean of the RMSEs (20.15° against 17.95°) would pick point 1.
    const TuneTable s = table({{0.3, 40.0}, {0.9, 35.0}}, {0.3, 31.0});
    CHECK(tune_loss(s, 0, std::nullopt) == doctest::Approx(0.5 * std::log(40.0 / 31.0)));
    CHECK(tune_loss(s, 1, std::nullopt) == doctest::Approx(0.5 * (std::log(3.0) + std::log(35.0 / 31.0))));
    CHECK(best_point(s, std::nullopt) == 0);

    // A table where the held-out fold would flip every choice.
    const TuneTable u = table({{1.0, 1.0, 1.0, 1e6}, {1.1, 1.1, 1.1, 1.0}});
    for (std::size_t k = 0; k < 3; ++k) CHECK(leave_one_out(u)[k].chosen == 1);  // fold 3 seen: point 1
    CHECK(leave_one_out(u)[3].chosen == 0);                                     // fold 3 unseen: point 0

    // Of equal losses the first point; fewer than two folds is an error.
    CHECK(best_point(table({{2.0, 2.0}, {2.0, 2.0}}), std::nullopt) == 0);
    CHECK_THROWS_WITH_AS(leave_one_out(table({{1.0}})), doctest::Contains("at least two folds"), std::invalid_argument);
}

TEST_CASE("tune: --grid text, its errors, and the full grid in order") {
    const GridAxis a = parse_grid_axis("beta=0.02,0.041,1e-1");
    CHECK(a.name == "beta");
    CHECK(a.values == std::vector<double>{0.02, 0.041, 0.1});
    CHECK(parse_grid_axis("k_f=30").values == std::vector<double>{30});
    for (const char* bad : {"beta", "beta=", "=0.1", ""})
        CHECK_THROWS_WITH_AS(parse_grid_axis(bad), doctest::Contains("expected name=value,value"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(parse_grid_axis("beta=0.1,"), doctest::Contains("'' is not a finite number"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(parse_grid_axis("beta=0.1,x"), doctest::Contains("'x' is not a finite number"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(parse_grid_axis("beta=nan"), doctest::Contains("'nan' is not a finite number"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(parse_grid_axis("beta=0.1,,0.2"), doctest::Contains("'' is not a finite number"),
                         std::invalid_argument);

    const FilterInfo& gekf = find_filter("gekf");
    const auto pts = grid_points(gekf, {parse_grid_axis("accel_noise=0.05,0.1"), parse_grid_axis("k_f=10,20,30")});
    REQUIRE(pts.size() == 6);
    CHECK(pts[0].values == std::map<std::string, double>{{"accel_noise", 0.05}, {"k_f", 10}});
    CHECK(pts[1].values == std::map<std::string, double>{{"accel_noise", 0.05}, {"k_f", 20}});
    CHECK(pts[5].values == std::map<std::string, double>{{"accel_noise", 0.1}, {"k_f", 30}});
    // An unknown name: resolve_params' message, naming the filter's parameters.
    CHECK_THROWS_WITH_AS(grid_points(find_filter("madgwick"), {parse_grid_axis("bta=1")}),
                         "filter 'madgwick' has no parameter 'bta' (parameters: beta)", std::invalid_argument);
    CHECK_THROWS_WITH_AS(grid_points(gekf, {parse_grid_axis("k_f=1"), parse_grid_axis("k_f=2")}),
                         doctest::Contains("given twice"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(grid_points(gekf, {parse_grid_axis("k_f=1,2,1")}), doctest::Contains("the value 1 is given twice"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(grid_points(gekf, {}), doctest::Contains("no --grid"), std::invalid_argument);
}

TEST_CASE("tune: the reference table is data/broad/README.md's") {
    // The README's "Reference figures" rows, read from the file itself.
    std::ifstream f(std::string(EMU_SOURCE_DIR) + "/data/broad/README.md");
    std::string line, recorded, device;
    while (std::getline(f, line)) {
        if (line.rfind("| recording as it is |", 0) == 0) recorded = line;
        if (line.rfind("| as the device would record it |", 0) == 0) device = line;
    }
    REQUIRE(!recorded.empty());
    REQUIRE(!device.empty());
    const auto cells = [](const std::string& row) {
        std::vector<double> v;
        std::size_t at = row.find('|', 1);
        while (true) {
            const std::size_t next = row.find('|', at + 1);
            if (next == std::string::npos) break;
            v.push_back(std::stod(row.substr(at + 1, next - at - 1)));
            at = next;
        }
        return v;
    };
    const auto rec = cells(recorded), dev = cells(device);
    REQUIRE(rec.size() == 8);
    REQUIRE(dev.size() == 8);
    for (std::size_t i = 0; i < 8; ++i) {
        const auto r = broad_reference(broad_trials()[i]);
        REQUIRE(r);
        CHECK(r->recorded_deg == rec[i]);
        CHECK(r->device_deg == dev[i]);
        CHECK(broad_reference(broad_trials()[i].substr(0, 2))->device_deg == dev[i]);
    }
    CHECK_FALSE(broad_reference("11_undisturbed_fast_translation_B"));
}

TEST_CASE("tune (emu): madgwick on trials 10 and 12, the same JSON bytes twice, figures as emu score --broad gives") {
    REQUIRE_MESSAGE(emu_built(), "build the emu target first: ", EMU_BINARY);
    const std::string dir = tmp_path("tune_broad");
    fs::create_directories(dir);
    const std::string args = "--filter madgwick --grid beta=0.02,0.041 --broad 10 12 -q";
    REQUIRE(run_emu(tune_cmd(args + " -j 1 --json '" + dir + "/a.json' --markdown '" + dir + "/a.md'"), dir + "/a.log") == 0);
    REQUIRE(run_emu(tune_cmd(args + " -j 2 --json '" + dir + "/b.json'"), dir + "/b.log") == 0);
    const std::string a = read_text(dir + "/a.json");
    CHECK(a == read_text(dir + "/b.json"));
    CHECK(read_text(dir + "/a.log") == read_text(dir + "/b.log"));

    const auto j = nlohmann::json::parse(a);
    REQUIRE(j["points"].size() == 2);
    CHECK(j["defaults_point"] == 1);  // beta = 0.041 is madgwick's default
    // The defaults' figure on trial 10 as recorded is run_broad's (emu score --broad's).
    const BroadTrial t10 = read_broad(broad_trial_file(std::string(EMU_SOURCE_DIR) + "/data/broad", broad_trials()[3]));
    CHECK(j["at_defaults"]["inclination_rmse_deg"]["10"]["recorded"].get<double>() ==
          run_broad(t10, "madgwick", FilterParams{}, false).score.inclination_rmse_deg);
    CHECK(j["points"][1]["inclination_rmse_deg"]["10"]["device"].get<double>() ==
          run_broad(t10, "madgwick", FilterParams{}, true).score.inclination_rmse_deg);
    // Each fold: the held-out figures are the chosen point's, the choice the better one on the other trial.
    for (const auto& fold : j["leave_one_out"]) {
        const std::string held = fold["held_out"], other = held == "10" ? "12" : "10";
        const std::size_t c = fold["chosen_point"];
        CHECK(fold["held_out_rmse_deg"] == j["points"][c]["inclination_rmse_deg"][held]);
        const auto loss = [&](std::size_t p) {
            const auto& r = j["points"][p]["inclination_rmse_deg"][other];
            const auto ref = broad_reference(other);
            return std::log(r["recorded"].get<double>() / ref->recorded_deg) +
                   std::log(r["device"].get<double>() / ref->device_deg);
        };
        CHECK(loss(c) <= loss(1 - c));
    }
    const std::string md = read_text(dir + "/a.md");
    CHECK(md.find("| held out | chosen parameters | held out, as recorded | held out, as device | defaults, as recorded | "
                  "defaults, as device | reference, as recorded / as device |") != std::string::npos);
    CHECK(md.find("| 10 | beta=") != std::string::npos);
    CHECK(md.find("VQF 0.299 / 0.292 |") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("tune (emu): an emu run folder is a fold, its reference the run's own gyro-only figure") {
    REQUIRE_MESSAGE(emu_built(), "build the emu target first: ", EMU_BINARY);
    const std::string dir = tmp_path("tune_run");
    REQUIRE(run_emu("run '" + std::string(EMU_SOURCE_DIR) + "/scenarios/walk.yaml' --set duration_s=12 "
                    "--set analysis.filter=madgwick --out '" + dir + "/walk' -q") != 2);
    std::ifstream sf(dir + "/walk/summary.json");
    const auto s = nlohmann::json::parse(sf);
    REQUIRE(run_emu(tune_cmd("--filter madgwick --grid beta=0.02,0.041 --broad 10 --run '" + dir +
                             "/walk' -q --json '" + dir + "/t.json'"), dir + "/t.log") == 0);
    const auto j = nlohmann::json::parse(read_text(dir + "/t.json"));
    REQUIRE(j["folds"].size() == 2);
    CHECK(j["folds"][1]["kind"] == "run");
    CHECK(j["folds"][1]["reference_deg"]["run"] == s["orientation"]["baselines"]["gyro"]["inclination_rmse_deg"]);
    // At the defaults the run fold gives the run's own figure (emu run fused it with madgwick's defaults).
    CHECK(j["at_defaults"]["inclination_rmse_deg"][dir + "/walk"]["run"] == s["orientation"]["inclination_rmse_deg"]);
    // Another mount than the run's: the gyro alone no longer gives the run's figure, and tune says so.
    CHECK(run_emu(tune_cmd("--filter madgwick --grid beta=0.02 --broad 10 --run '" + dir + "/walk' --mount 0,90,0"),
                  dir + "/m.log") == 2);
    CHECK(read_text(dir + "/m.log").find("another mount or analysis.score_from_s") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("tune (emu): bad grid text, an unknown parameter, trial, folder or a stray option are refused") {
    REQUIRE_MESSAGE(emu_built(), "build the emu target first: ", EMU_BINARY);
    const std::string log = tmp_path("tune_err.log");
    const auto fails_with = [&](const std::string& args, const std::string& message) {
        INFO(args);
        CHECK(run_emu(tune_cmd(args), log) == 2);
        const std::string text = read_text(log);
        INFO(text);
        CHECK(text.find(message) != std::string::npos);
    };
    fails_with("--filter madgwick --grid beta --broad 10", "--grid 'beta': expected name=value,value");
    fails_with("--filter madgwick --grid beta=0.1,x --broad 10", "'x' is not a finite number");
    fails_with("--filter madgwick --grid bta=0.1 --broad 10", "filter 'madgwick' has no parameter 'bta' (parameters: beta)");
    fails_with("--filter madgwik --grid beta=0.1 --broad 10", "unknown filter 'madgwik'");
    fails_with("--filter madgwick --grid beta=0.1 --broad 99", "--broad 99: no such file, and not a shipped trial");
    fails_with("--filter madgwick --grid beta=0.1 --broad 10", "leave-one-out needs at least two folds");
    fails_with("--filter madgwick --grid beta=0.1 --broad 10 10", "fold '10' is given twice");
    fails_with("--filter madgwick --grid beta=0.1 --broad 10 --run /nonexistent/run", "/nonexistent/run/summary.json");
    fails_with("--filter madgwick --grid beta=0.1 --broad 10 12 --mount 0,0,0", "no --run was given");
    fs::remove(log);
}
