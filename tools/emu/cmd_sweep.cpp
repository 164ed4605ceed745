// `emu sweep SWEEP.yaml`: runs every point of a sweep (docs/sweeps.md) as its own `emu run`
// child, -j at a time, each into OUT/points/<hash>/, and writes OUT/sweep.csv, sweep.json and
// plots. Done points are skipped, so an interrupted sweep resumes. --shard K/N runs a share
// (for several machines), `emu sweep merge` joins the shares, --emit slurm writes a job array.
#include "cmd_sweep.hpp"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <algorithm>
#include <cerrno>
#include <memory>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "scenario.hpp"
#include "sweep_figures.hpp"
#include "sweep_points.hpp"
#include "sweep_results.hpp"
#include "sweep_shard.hpp"
#include "tools/host/plot.hpp"
#include "tools/host/process_pool.hpp"
#include "tools/host/spawn.hpp"

namespace emu::cli {

namespace fs = std::filesystem;

namespace {

struct Options {
    std::string sweep, out, shard, emit, gnuplot = "gnuplot";
    std::vector<std::string> from;
    unsigned jobs = 1, tasks = 4, cpus = 1;
    std::size_t shard_count = 0;
    bool list = false, keep_outputs = false, no_plots = false;
};

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

// SIGINT, SIGTERM (scancel, kill) and SIGHUP end the sweep cleanly: the children are stopped,
// their half-written folders removed, and a re-run resumes. No SA_RESTART: the wait for a child
// must return when a signal comes.
void catch_stop_signals() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &sa, nullptr);
}

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = 0; !from.empty() && (at = s.find(from, at)) != std::string::npos; at += to.size())
        s.replace(at, from.size(), to);
    return s;
}

// A run's stderr as one line for sweep.csv: its last lines (where emu says what went wrong).
std::string error_text(const std::string& raw, const std::string& partial, const std::string& final_dir) {
    // Under ASan (the asan preset) an emu process may print, once, three lines about SystemC's
    // coroutine stacks with its PID in them (docs/testing.md): not emu's message, and a PID
    // would make the row differ from run to run.
    std::string err = host::without_asan_stack_warning(raw);
    err = replace_all(err, partial, final_dir);  // no machine- or process-specific path in a row
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    if (err.size() > 600) err = "..." + err.substr(err.size() - 600);
    return replace_all(err, "\n", " | ");
}

std::string host_name() {
    char h[256] = {0};
    gethostname(h, sizeof h - 1);
    return h;
}

std::string out_folder(const Options& o, const SweepSpec& spec) {
    if (!o.out.empty()) return o.out;
    if (!spec.out.empty()) return spec.out;
    return (fs::path("out") / ("sweep-" + fs::path(spec.path).stem().string())).string();
}

// Removes the half-written folders a sweep of this host left when it was killed (its pid no
// longer runs); those of other hosts' shards sharing OUT are theirs to clean.
void remove_stale_partials(const fs::path& partial_root) {
    std::error_code ec;
    if (!fs::is_directory(partial_root, ec)) return;
    const std::string prefix = host_name() + "-";
    for (const auto& e : fs::directory_iterator(partial_root, ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind(prefix, 0) != 0) continue;
        const std::string rest = name.substr(prefix.size());
        const pid_t pid = static_cast<pid_t>(std::atol(rest.c_str()));
        if (pid > 0 && (kill(pid, 0) == 0 || errno == EPERM)) continue;  // still running
        fs::remove_all(e.path(), ec);
    }
}

// Keeps what a row and a later look need; the rest (flash.bin is 8 MB) unless --keep-outputs.
void trim_outputs(const fs::path& dir) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string n = e.path().filename().string();
        if (n != "summary.json" && n != "point.json" && n != "stderr.txt") fs::remove_all(e.path(), ec);
    }
}

int run_points(const Options& o, const SweepSpec& spec, const std::vector<ResolvedPoint>& points, const std::string& out,
               std::pair<std::size_t, std::size_t> shard, bool sharded) {
    const std::string exe = host::self_exe();
    const fs::path points_dir = fs::path(out) / "points", partial_root = points_dir / ".partial";
    fs::create_directories(partial_root);
    remove_stale_partials(partial_root);
    std::vector<const ResolvedPoint*> todo;
    std::size_t mine = 0, skipped = 0, invalid = 0;
    std::vector<std::string> queued;  // hashes: two points that resolve alike run once
    for (const auto& p : points) {
        if (!in_shard(p.point.index, shard)) continue;
        ++mine;
        if (!p.error.empty()) {
            ++invalid;
            continue;
        }
        if (point_done(out, p.hash)) {
            ++skipped;
            continue;
        }
        if (std::find(queued.begin(), queued.end(), p.hash) != queued.end()) continue;
        queued.push_back(p.hash);
        todo.push_back(&p);
    }
    std::printf("emu sweep: %zu points%s; %zu already done (skipped), %zu refused by the scenario loader, %zu to run "
                "(-j %u) into %s/points\n",
                points.size(), sharded ? fmt::format(", {} in shard {}/{}", mine, shard.first, shard.second).c_str() : "",
                skipped, invalid, todo.size(), o.jobs, out.c_str());
    std::fflush(stdout);
    const std::string tag = fmt::format("{}-{}", host_name(), getpid());
    const auto partial = [&](std::size_t i) { return partial_root / (tag + "-" + todo[i]->hash); };
    const auto make = [&](std::size_t i) {
        const fs::path dir = partial(i);
        fs::create_directories(dir);
        host::PoolTask t;
        t.args = {exe, "run", spec.scenario, "-q", "--out", dir.string()};
        for (const auto& s : todo[i]->sets) t.args.insert(t.args.end(), {"--set", s});
        t.stderr_path = (dir / "stderr.txt").string();
        return t;
    };
    std::size_t errors = 0, reported = 0;
    const auto done = [&](std::size_t i, const host::PoolEnd& end) {
        const ResolvedPoint& p = *todo[i];
        const fs::path dir = partial(i), final_dir = points_dir / p.hash;
        nlohmann::ordered_json j;
        j["hash"] = p.hash;
        j["sets"] = p.sets;
        j["exit_code"] = end.exit_code;
        std::string status = "error", error;
        nlohmann::ordered_json summary;
        if (end.exit_code == 0 || end.exit_code == 1) {
            try {
                summary = nlohmann::ordered_json::parse(slurp(dir / "summary.json"));
                status = end.exit_code == 0 ? "ok" : "fail";
            } catch (const std::exception&) {
                error = "the run ended without a readable summary.json";
            }
        }
        if (status == "error" && error.empty()) {
            error = end.exit_code >= 128 ? fmt::format("emu run was ended by signal {}", end.exit_code - 128)
                                         : !end.spawn_error.empty() ? end.spawn_error
                                                                    : fmt::format("emu run exited with {}", end.exit_code);
            const std::string err = error_text(slurp(dir / "stderr.txt"), dir.string(), final_dir.string());
            if (!err.empty()) error += ": " + err;
        }
        if (status == "fail") {  // which checks failed, in a few words
            std::string failed;
            if (summary.contains("checks"))
                for (const auto& [name, c] : summary["checks"].items())
                    if (c.contains("pass") && !c["pass"].get<bool>()) failed += (failed.empty() ? "" : " ") + name;
            error = failed.empty() ? "the run found errors (see its summary.json)" : "checks failed: " + failed;
        }
        j["status"] = status;
        j["error"] = error;
        try {
            j["figures"] = status == "error" ? nlohmann::ordered_json::object() : extract_figures(summary, dir.string());
        } catch (const std::exception& e) {
            j["status"] = status = "error";
            j["error"] = error = fmt::format("reading the run's figures: {}", e.what());
            j["figures"] = nlohmann::ordered_json::object();
        }
        if (!o.keep_outputs) trim_outputs(dir);
        std::ofstream(dir / "point.json") << j.dump(2) << "\n";
        std::error_code ec;
        fs::remove_all(final_dir, ec);  // an earlier error of this point, retried
        fs::rename(dir, final_dir, ec);
        if (ec) {
            std::fprintf(stderr, "emu sweep: cannot move %s to %s: %s\n", dir.c_str(), final_dir.c_str(), ec.message().c_str());
            status = "error";
        }
        if (status == "error") ++errors;
        ++reported;
        std::string values;
        for (std::size_t k = 0; k < spec.axes.size(); ++k) values += fmt::format(" {}={}", spec.axes[k].key, p.point.values[k]);
        std::printf("  [%zu/%zu] point %zu %s %-5s%s\n", reported, todo.size(), p.point.index, p.hash.c_str(), status.c_str(),
                    values.c_str());
        std::fflush(stdout);
    };
    catch_stop_signals();
    const bool finished = host::run_pool(todo.size(), o.jobs, make, done, [] { return g_stop != 0; });
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, SIG_DFL);  // no child left to stop
    if (!finished) {
        std::error_code ec;
        for (std::size_t i = reported; i < todo.size(); ++i) fs::remove_all(partial(i), ec);
        std::fprintf(stderr, "emu sweep: interrupted: %zu of %zu points done; run the same command again to resume\n", reported,
                     todo.size());
        return 130;
    }
    return errors ? 1 : 0;
}

// sweep.csv, sweep.json and the plots from OUT/points. Exit code: 1 if a row is an error or missing.
int write_all(const Options& o, const SweepSpec& spec, const std::vector<ResolvedPoint>& points, const std::string& out) {
    const auto rows = collect_rows(spec, points, out);
    write_results(spec, rows, out);
    std::size_t ok = 0, fail = 0, bad = 0;
    for (const auto& r : rows) (r.status == "ok" ? ok : r.status == "fail" ? fail : bad)++;
    std::printf("emu sweep: %s/sweep.csv: %zu rows: %zu ok, %zu failed checks, %zu errors or missing\n", out.c_str(), rows.size(),
                ok, fail, bad);
    if (!o.no_plots) {
        try {
            const auto pngs = write_plots(spec, rows, out, o.gnuplot);
            std::printf("emu sweep: %zu plots in %s/plots/ (each figure against each axis)\n", pngs.size(), out.c_str());
        } catch (const std::exception& e) {
            std::fprintf(stderr, "emu sweep: plots not drawn: %s (--no-plots to skip them)\n", e.what());
            return 2;
        }
    }
    return bad ? 1 : 0;
}

struct Loaded {
    SweepSpec spec;
    std::vector<ResolvedPoint> points;
    std::string out;
};

Loaded load(const Options& o) {
    Loaded l;
    l.spec = load_sweep(o.sweep, sweep_figure_names());
    l.points = resolve_points(l.spec, host::self_exe());
    l.out = out_folder(o, l.spec);
    return l;
}

int run_sweep(const Options& o) {
    if (o.sweep.empty()) {
        std::fprintf(stderr, "emu sweep: give a sweep file (emu sweep SWEEP.yaml; emu sweep --help)\n");
        return 2;
    }
    Loaded l;
    std::pair<std::size_t, std::size_t> shard{1, 1};
    try {
        l = load(o);
        if (!o.shard.empty()) shard = shard_from(o.shard, o.shard_count);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    }
    if (!o.emit.empty()) return emit_slurm(std::cout, o.sweep, l.out, o.tasks, o.cpus);
    if (o.list) {
        for (const auto& p : l.points) {
            std::string sets;
            for (const auto& s : p.sets) sets += " --set " + s;
            std::printf("%zu %s%s%s%s\n", p.point.index, p.hash.c_str(), in_shard(p.point.index, shard) ? "" : " (other shard)",
                        sets.c_str(), p.error.empty() ? "" : ("  REFUSED: " + p.error).c_str());
        }
        return 0;
    }
    const int rc = run_points(o, l.spec, l.points, l.out, shard, !o.shard.empty());
    if (rc == 130) return rc;
    if (!o.shard.empty()) {
        std::printf("emu sweep: shard %zu/%zu done; once every shard is: emu sweep merge %s --out %s\n", shard.first, shard.second,
                    o.sweep.c_str(), l.out.c_str());
        return rc;
    }
    const int w = write_all(o, l.spec, l.points, l.out);
    return std::max(rc, w);
}

// Copies the points found under each --from folder into OUT/points, then writes the results.
int run_merge(const Options& o) {
    Loaded l;
    try {
        l = load(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    }
    std::size_t copied = 0;
    for (const auto& from : o.from) {
        if (!fs::is_directory(fs::path(from) / "points")) {
            std::fprintf(stderr, "emu sweep merge: --from %s: no points/ folder there (give a sweep's --out folder)\n", from.c_str());
            return 2;
        }
        for (const auto& p : l.points) {
            const fs::path src = fs::path(from) / "points" / p.hash, dst = fs::path(l.out) / "points" / p.hash;
            if (p.error.empty() && !point_done(l.out, p.hash) && point_done(from, p.hash)) {
                fs::create_directories(dst.parent_path());
                std::error_code ec;
                fs::remove_all(dst, ec);
                fs::copy(src, dst, fs::copy_options::recursive);
                ++copied;
            }
        }
    }
    if (!o.from.empty()) std::printf("emu sweep merge: %zu points copied into %s/points\n", copied, l.out.c_str());
    return write_all(o, l.spec, l.points, l.out);
}

constexpr const char* kFooter =
    "A sweep file (YAML; docs/sweeps.md), like sweeps/clock_drift.yaml:\n"
    "  scenario: ../scenarios/walk.yaml      # the base scenario, relative to this file\n"
    "  set: {duration_s: 60}                 # fixed overrides (optional)\n"
    "  axes:                                 # a full grid: every combination, first axis slowest\n"
    "    - {key: device.accel.clock_ppm, range: [-100000, 300000], steps: 9}\n"
    "    - {key: seed, values: [1, 2]}\n"
    "  # random: {samples: 20, seed: 1}      # instead: 20 seeded random points; range: [lo, hi] is\n"
    "  #                                       drawn uniformly (int: true for whole numbers), values: picked\n"
    "  figures: [fifo_accel_margin, max_isr_us] # optional: the columns wanted (default: all)\n"
    "  out: ../out/clock                     # optional, relative to this file (default out/sweep-<name>)\n"
    "Each point runs as `emu run SCENARIO --set KEY=VALUE...` into OUT/points/<hash>/ (the hash of the\n"
    "resolved scenario, firmware and emu binary); a point already there is skipped, so a re-run resumes.\n"
    "OUT/sweep.csv: index, hash, the axes, status (ok, fail = ran but a check failed, error, missing),\n"
    "error, then the figures (empty where a run has none); the same bytes for any -j and for shards merged.\n";

constexpr const char* kExamples =
    "Examples:\n"
    "  emu sweep sweeps/clock_drift.yaml -j 2          run it (then again: skips what is done)\n"
    "  emu sweep sweeps/clock_drift.yaml --list        the points, their hashes and --set values\n"
    "  emu sweep sweeps/clock_drift.yaml --shard 2/4   shard 2 of 4 (on one of four machines)\n"
    "  emu sweep merge sweeps/clock_drift.yaml --from a/ --from b/   join shards into sweep.csv\n"
    "  emu sweep sweeps/clock_drift.yaml --emit slurm --tasks 8 > clock.sbatch && bash clock.sbatch\n"
    "Exit codes: 0 every point ran, 1 a point is an error or missing, 2 bad input, 130 interrupted.";

}  // namespace

HostCommand add_sweep_command(CLI::App& app) {
    auto o = std::make_shared<Options>();
    o->jobs = std::max(1u, std::thread::hardware_concurrency());
    auto* sub = app.add_subcommand("sweep", "Run a scenario over a grid or random sample of key values; sweep.csv and plots.");
    sub->add_option("sweep", o->sweep, "Sweep file (YAML): the base scenario and the axes (docs/sweeps.md)");
    sub->add_option("--out,-o", o->out, "Output folder (default: the file's out:, else out/sweep-<file name>)");
    auto* jobs = sub->add_option("-j,--jobs", o->jobs,
                    "Points run at once, each its own emu run process (default: every core, here " + std::to_string(o->jobs) +
                        "); the results are the same for any -j")
        ->check(CLI::Range(1u, 4096u));
    auto* shard = sub->add_option("--shard", o->shard,
                    "Run only shard K of N (K/N, 1-based: the points whose index % N == K-1), or 'env': from "
                    "EMU_SHARD=K/N, SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT, or JOB_COMPLETION_INDEX (Kubernetes, "
                    "0-based) with --shard-count or EMU_SHARD_COUNT. No sweep.csv: `emu sweep merge` writes it");
    sub->add_option("--shard-count", o->shard_count, "With --shard env and JOB_COMPLETION_INDEX: how many shards")
        ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}))
        ->needs(shard);
    auto* list = sub->add_flag("--list", o->list, "Print the points (index, hash, --set values, refusals) and run nothing");
    auto* keep = sub->add_flag("--keep-outputs", o->keep_outputs,
                  "Keep every output of each run in its folder (default: summary.json, point.json, stderr.txt)");
    auto* no_plots = sub->add_flag("--no-plots", o->no_plots, "Do not draw OUT/plots/*.png (gnuplot)");
    auto* emit = sub->add_option("--emit", o->emit, "Print a Slurm job-array script for this sweep instead of running it: "
                                       "`bash` it to submit the array and a merge job after it (sbatch)")
        ->check(CLI::IsMember({"slurm"}));
    sub->add_option("--tasks", o->tasks, "With --emit slurm: array tasks (shards), default 4")
        ->check(CLI::Range(1u, 100000u))
        ->needs(emit);
    sub->add_option("--cpus", o->cpus, "With --emit slurm: CPUs per task (its -j), default 1")
        ->check(CLI::Range(1u, 4096u))
        ->needs(emit);
    // Options that would do nothing together are refused (an option without effect is a bug).
    for (auto* x : {jobs, keep, no_plots}) {
        list->excludes(x);
        emit->excludes(x);
    }
    emit->excludes(shard);
    emit->excludes(list);
    std::string figures = "Figures (sweep.csv columns, figures: names):\n";
    for (const auto& f : sweep_figures()) figures += fmt::format("  {:<24}{}\n", f.name, f.what);
    sub->footer(std::string(kFooter) + figures + kExamples);

    auto* merge = sub->add_subcommand("merge", "Join the points of shards (--shard) into OUT/sweep.csv, sweep.json and plots.");
    merge->add_option("sweep", o->sweep, "The sweep file the shards ran")->required();
    merge->add_option("--out,-o", o->out, "The sweep's output folder (as the shards had it, or a new one with --from)");
    merge->add_option("--from", o->from, "Also take points from this folder (a shard's --out copied from another machine); "
                                         "repeatable");
    merge->add_flag("--no-plots", o->no_plots, "Do not draw OUT/plots/*.png");
    merge->footer("Example: emu sweep merge sweeps/clock_drift.yaml --from shard1/ --from shard2/ --out out/clock\n"
                  "A point no folder has is a `missing` row (exit 1); sweep.csv is byte for byte what one machine writes.");
    return {sub, [o, merge] { return *merge ? run_merge(*o) : run_sweep(*o); }};
}

}  // namespace emu::cli
