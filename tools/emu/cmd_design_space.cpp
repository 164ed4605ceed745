// `emu design-space`: regenerates docs/design-space.md (issue #14 §4). Runs each sweep of
// ROOT/sweeps/design/ with `emu sweep` (its points in parallel, -j), reads the rows and every
// point's summary.json, and hands them to the report (design_space_report.cpp). The BROAD
// replay's CSV is written from data/broad into the work folder, next to copies of its sweep and
// scenario. No wall time or path of the work folder reaches the report: two runs give the same
// bytes (tests/cli/test_cli.cpp compares a run with the committed file).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "design_space.hpp"
#include "host_commands.hpp"
#include "tools/host/broad.hpp"
#include "tools/host/broad_columns.hpp"
#include "tools/host/spawn.hpp"

namespace emu::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kHelp =
    "Regenerates docs/design-space.md: the seed board's choices (gyro range, accelerometer ODR and\n"
    "tick period, page-per-sample flash writes, the accelerometer on the MCU's bus) against the\n"
    "alternatives, from the sweeps in ROOT/sweeps/design/, with a plot per question under\n"
    "docs/design-space/ and conclusions computed from the numbers. About a minute with -j 2.\n\n"
    "Examples:\n"
    "  emu design-space -j 2                                   from the repository's root\n"
    "  emu design-space --root . --out /tmp/design-space.md   somewhere else\n";

constexpr const char* kBroadTrial = "07_undisturbed_fast_rotation_B";

struct Options {
    std::string root = ".", out, work;
    int jobs = 2;
};

Json read_json(const fs::path& p) {
    std::ifstream f(p);
    if (!f) throw std::runtime_error("cannot read " + p.string());
    return Json::parse(f);
}

// The BROAD trial's optical truth as a replay CSV (docs/conventions.md "Replay CSV"): t_s and
// the sensor's attitude in ENU; nan where the markers were occluded (the replay drops those rows).
void write_broad_replay(const fs::path& trial, const fs::path& csv) {
    const host::CsvTable t = host::read_broad_columns(trial.string());
    const std::size_t it = t.column("t_s"), iw = t.column("qw"), ix = t.column("qx"), iy = t.column("qy"),
                      iz = t.column("qz");
    std::ofstream o(csv);
    o << "t_s,qw,qx,qy,qz\n";
    for (const auto& r : t.rows)
        o << fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", r[it], r[iw], r[ix], r[iy], r[iz]);
    if (!o) throw std::runtime_error("cannot write " + csv.string());
}

// Copies the BROAD sweep and its scenario into `dir` with the trial's CSV, the calibration
// named by an absolute path (the copy no longer sits in sweeps/design).
fs::path stage_broad(const fs::path& design, const fs::path& root, const fs::path& dir) {
    fs::create_directories(dir);
    fs::copy_file(design / "gyro_range_broad07.yaml", dir / "gyro_range_broad07.yaml", fs::copy_options::overwrite_existing);
    YAML::Node scen = YAML::LoadFile((design / "broad07_replay.yaml").string());
    scen["analysis"]["calibration"] = fs::absolute(root / "scenarios" / "calibration" / "seed_board.json").string();
    std::ofstream(dir / "broad07_replay.yaml") << YAML::Dump(scen) << "\n";
    write_broad_replay(host::broad_trial_file((root / "data" / "broad").string(), kBroadTrial), dir / "broad07.csv");
    return dir / "gyro_range_broad07.yaml";
}

design::Sweep run_sweep(const std::string& exe, const std::string& name, const fs::path& file, const fs::path& out,
                        int jobs) {
    std::fprintf(stderr, "emu design-space: sweep %s\n", name.c_str());
    const std::string log = out.string() + ".log";
    std::string error;
    const int rc = host::run_process(
        {exe, "sweep", file.string(), "--out", out.string(), "-j", std::to_string(jobs), "--no-plots"}, log, log, error);
    if (rc < 0) throw std::runtime_error(fmt::format("{}: {}", file.string(), error));
    // Exit 1: some point did not run. A point the logger's parameter check refuses is a finding
    // (the firmware will not build that way: the report says so); any other is a hole.
    if (rc != 0 && rc != 1) throw std::runtime_error(fmt::format("emu sweep {} exited {} (see {})", file.string(), rc, log));
    design::Sweep s;
    s.name = name;
    const Json j = read_json(out / "sweep.json");
    for (const auto& p : j["points"]) {
        design::Point pt;
        for (const auto& [k, v] : p["values"].items()) pt.values[k] = v.get<std::string>();
        pt.status = p["status"].get<std::string>();
        const std::string err = p["error"].get<std::string>();
        if (pt.status == "error" && err.find("firmware 'logger' refuses it") != std::string::npos) {
            pt.status = "refused";
        } else if (pt.status != "ok" && pt.status != "fail") {
            throw std::runtime_error(fmt::format("{}: point {} did not run: {} (see {})", file.string(),
                                                 p["index"].get<int>(), err, log));
        } else {
            pt.summary = read_json(out / "points" / p["hash"].get<std::string>() / "summary.json");
        }
        pt.figures = p["figures"];
        s.points.push_back(std::move(pt));
    }
    return s;
}

}  // namespace

HostCommand add_design_space_command(CLI::App& app) {
    auto opt = std::make_shared<Options>();
    HostCommand c;
    c.sub = app.add_subcommand("design-space",
                               "regenerate docs/design-space.md: the seed's design choices against the alternatives");
    c.sub->footer(kHelp);
    c.sub->add_option("--root", opt->root, "The repository (sweeps/design, scenarios/, data/broad in it; default: .)");
    c.sub->add_option("--out", opt->out,
                      "Where to write the report (default: ROOT/docs/design-space.md; the plots go to design-space/ "
                      "next to it)");
    c.sub->add_option("--work", opt->work, "Folder for the sweeps (default: a temporary folder, removed at the end)");
    c.sub->add_option("-j,--jobs", opt->jobs, "Points run at once by each sweep (default 2)")->check(CLI::Range(1, 256));
    c.run = [opt]() -> int {
        try {
            const fs::path root = opt->root;
            const fs::path design = root / "sweeps" / "design";
            // Every input is checked before the runs.
            std::vector<fs::path> inputs = {design / "broad07_replay.yaml",
                                            host::broad_trial_file((root / "data" / "broad").string(), kBroadTrial)};
            for (const auto& n : design::sweep_names()) inputs.push_back(design / (n + ".yaml"));
            for (const auto& p : inputs)
                if (!fs::exists(p)) {
                    std::fprintf(stderr, "emu design-space: %s is missing: run it from the repository's root or give "
                                         "--root\n", p.c_str());
                    return 2;
                }
            const fs::path out = opt->out.empty() ? root / "docs" / "design-space.md" : fs::path(opt->out);
            const bool temp = opt->work.empty();
            const fs::path work =
                temp ? fs::temp_directory_path() / fmt::format("emu-design-space-{}", getpid()) : fs::path(opt->work);
            fs::create_directories(work);
            const std::string exe = host::self_exe();
            std::map<std::string, design::Sweep> sweeps;
            for (const auto& n : design::sweep_names()) {
                const fs::path file = n == "gyro_range_broad07" ? stage_broad(design, root, work / "broad07")
                                                                : design / (n + ".yaml");
                sweeps[n] = run_sweep(exe, n, file, work / n, opt->jobs);
            }
            const fs::path fig_dir = out.parent_path() / "design-space";
            fs::create_directories(fig_dir);
            const std::string md = design::write_report(sweeps, fig_dir.string(), "gnuplot");
            std::ofstream o(out);
            o << md;
            if (!o) throw std::runtime_error("cannot write " + out.string());
            std::printf("emu design-space: wrote %s and its plots in %s\n", out.c_str(), fig_dir.c_str());
            if (temp) fs::remove_all(work);
            return 0;
        } catch (const std::exception& e) {
            std::fprintf(stderr, "emu design-space: %s\n", e.what());
            return 2;
        }
    };
    return c;
}

}  // namespace emu::cli
