// `emu tune`: leave-one-out cross-validation of one filter's parameters over the BROAD trials
// (both conditions) and, as extra folds, `emu run` folders (tools/host/tune.hpp, docs/filters.md
// "Cross-validation").
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "broad_data.hpp"
#include "host_commands.hpp"
#include "tools/host/output_file.hpp"
#include "tools/host/filters/filter.hpp"
#include "tools/host/tune.hpp"
#include "tools/host/tune_folds.hpp"
#include "tools/host/tune_report.hpp"

namespace emu::cli {
namespace {

constexpr const char* kHelp =
    "Cross-validates one filter's parameters, leaving one trial out at a time. Every point of the full\n"
    "grid (every combination of the --grid values), and the filter's defaults, run once on every fold:\n"
    "each BROAD trial (data/broad) as recorded and as the device records it (100 Hz, clipped to\n"
    "+-2 g / +-250 deg/s, quantised), and each --run folder. Then each fold is held out in turn: the\n"
    "point of least loss over the other folds is chosen, and the held-out fold's inclination RMSE at\n"
    "that choice is reported, next to its figure at the defaults and its reference.\n\n"
    "Loss of a point: the mean over folds and their conditions of ln(inclination RMSE / reference); the\n"
    "reference is VQF's figure (data/broad/README.md) for a trial, the gyro alone on the same run for a\n"
    "run folder. Logs, because the trials' figures differ by 100x (0.3 deg to 30 deg): every trial\n"
    "counts alike, and halving any one's error lowers the loss by the same ln 2 / n.\n\n"
    "A run folder (--run DIR, written by emu run) is decoded again from its uart.bin or flash.bin with\n"
    "the time base, calibration and clock offsets its summary.json names, and fused and scored as emu\n"
    "run does; the gyro alone must give the run's own figure there, or emu tune stops (another\n"
    "--mount or --score-from-s than the run's). Run it from where emu run was run (the calibration's\n"
    "path is relative to it). Output is deterministic: the same command gives the same bytes, whatever\n"
    "--jobs. docs/filters.md, \"Cross-validation\".\n\n"
    "Examples (from a clone, after cmake --build --preset release):\n"
    "  emu tune --filter madgwick --grid beta=0.02,0.041,0.1 --broad 10 12\n"
    "        three values of beta, trials 10 and 12 only (two folds: a few seconds)\n"
    "  emu tune --filter gekf --grid accel_noise=0.05,0.1,0.2 --grid k_f=10,30 --markdown folds.md\n"
    "        six points on all eight trials; folds.md: the fold table for docs/filters.md\n"
    "  emu run scenarios/walk.yaml --out out/walk -q\n"
    "  emu tune --filter madgwick --grid beta=0.02,0.041 --run out/walk --json tune.json\n"
    "        the walk run as a ninth fold; tune.json: every figure\n";

struct Options {
    std::string filter = host::kDefaultFilter, json, markdown, mount;
    std::vector<std::string> grid, broad, runs;
    double score_from_s = 0;
    int jobs = 2;
    bool quiet = false;
};

// The command as a user would type it, for the markdown's caption.
std::string command_line(const Options& o) {
    std::string s = "emu tune --filter " + o.filter;
    for (const auto& g : o.grid) s += " --grid " + g;
    std::string broad;
    for (const auto& b : o.broad)
        if (!b.empty()) broad += " " + b;
    if (!broad.empty()) s += " --broad" + broad;
    for (const auto& r : o.runs) s += " --run " + r;
    if (!o.mount.empty()) s += " --mount " + o.mount;
    if (o.score_from_s != 0) s += fmt::format(" --score-from-s {}", o.score_from_s);
    return s;
}

int run(const Options& o, bool score_from_given) {
    const host::FilterInfo& info = host::find_filter(o.filter);
    std::vector<host::GridAxis> axes;
    for (const auto& g : o.grid) axes.push_back(host::parse_grid_axis(g));
    (void)host::grid_points(info, axes);  // bad names and values fail before the trials are read
    if (o.runs.empty() && (!o.mount.empty() || score_from_given))
        throw std::invalid_argument("--mount and --score-from-s apply to --run folders; no --run was given");
    const host::Mount mount = host::parse_mount(o.mount.empty() ? "0,0,0" : o.mount);

    std::vector<host::TuneFold> folds;
    for (const auto& path : resolve_broad_args(o.broad)) folds.push_back(host::broad_fold(path));
    for (const auto& dir : o.runs) folds.push_back(host::run_fold(dir, mount, o.score_from_s));

    const bool progress = !o.quiet && isatty(2);
    const host::TuneResult r = host::run_tune(o.filter, axes, folds, o.jobs, [&](std::size_t done, std::size_t total) {
        if (progress) std::fprintf(stderr, "\remu tune: %zu/%zu grid points (with the defaults) done", done, total);
    });
    if (progress) std::fprintf(stderr, "\n");
    std::fputs(host::tune_text(r).c_str(), stdout);
    host::OutputSet outs;
    if (!o.json.empty()) host::write_text_file(outs.stage(o.json), host::tune_json(r).dump(2) + "\n");
    if (!o.markdown.empty()) host::write_text_file(outs.stage(o.markdown), host::tune_markdown(r, command_line(o)));
    outs.commit();
    return 0;
}

}  // namespace

HostCommand add_tune_command(CLI::App& app) {
    auto o = std::make_shared<Options>();
    HostCommand c;
    c.sub = app.add_subcommand("tune", "cross-validate a filter's parameters: leave one BROAD trial (or run) out");
    c.sub->footer(kHelp);
    c.sub->add_option("--filter,-f", o->filter, "filter to tune (emu fuse --list)")->capture_default_str();
    c.sub->add_option("--grid,-g", o->grid,
                      "name=v1,v2,...: a parameter and the values to try, repeatable (one per parameter); the grid is "
                      "every combination")
        ->required();
    c.sub->add_option("--broad", o->broad,
                      "BROAD trials to use as folds: a shipped trial's number or name, or its file; default all eight")
        ->expected(0, -1);
    c.sub->add_option("--run", o->runs, "an emu run output folder, as one more fold; repeatable");
    c.sub->add_option("--mount", o->mount, "with --run: the runs' mount (scenario mount:), roll,pitch,yaw deg; "
                                           "default 0,0,0 (every shipped scenario)");
    auto* from = c.sub->add_option("--score-from-s", o->score_from_s,
                                   "with --run: the runs' analysis.score_from_s; default 0 (every shipped scenario)");
    c.sub->add_option("--json", o->json, "write every figure as JSON");
    c.sub->add_option("--markdown", o->markdown, "write the fold table for docs/filters.md");
    c.sub->add_option("--jobs,-j", o->jobs, "threads (each runs one grid point on one fold at a time)")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    c.sub->add_flag("--quiet,-q", o->quiet, "no progress line on stderr");
    c.run = [o, from] {
        try {
            return run(*o, from->count() > 0);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "emu tune: %s\n", e.what());
            return 2;
        }
    };
    return c;
}

}  // namespace emu::cli
