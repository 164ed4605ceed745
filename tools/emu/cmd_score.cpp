// `emu score`: compares orientation.csv with truth.csv (tools/host/metrics.hpp,
// docs/metrics.md), or runs filters on BROAD trials and scores their inclination
// (tools/host/broad.hpp): by default the eight shipped in data/broad, in both conditions.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "broad_data.hpp"
#include "host_commands.hpp"
#include "tools/host/output_file.hpp"
#include "tools/host/broad.hpp"
#include "tools/host/metrics.hpp"
#include "tools/host/orientation.hpp"

namespace emu::cli {
namespace {

constexpr const char* kHelp =
    "Score an orientation estimate against the truth: per angle (roll, pitch) the Pearson correlation,\n"
    "the relative RMS error of the seed's Table 6.1 (100 * RMS(error) / RMS(true angle)), RMSE and\n"
    "maximum error (differences wrapped to +-180 deg), and the inclination error (angle between the\n"
    "true and estimated gravity direction, independent of heading). The truth is interpolated at the\n"
    "estimate's times. docs/metrics.md defines each number.\n\n"
    "Examples:\n"
    "  emu score out/walk/orientation.csv out/walk/truth.csv\n"
    "  emu score o.csv truth.csv --from-s 2 --json score.json      skip the first 2 s\n"
    "  emu score --broad --filter robust\n"
    "        robust (the default) on the eight BROAD trials in data/broad, at their own rate and at 100 Hz as the device\n"
    "        records them (resampled, clipped to +-2 g / +-250 deg/s, quantised)\n"
    "  emu score --broad 10 12                     every filter on trials 10 and 12 (number or name)\n"
    "  emu score --broad data/broad/10_undisturbed_slow_translation_A.cols.gz my_trial.csv\n"
    "        files: a data/broad .cols.gz or a CSV with the BROAD columns (docs/metrics.md)\n"
    "  emu score --broad 10 --filter gekf --filter madgwick --param beta=0.1 --json broad.json\n";

struct Options {
    std::string est, truth, json;
    double from_s = -1e300;
    std::vector<std::string> broad, filters, params;
};

// One file: written under a temporary name and renamed, so that a failure leaves none.
void write_json(const std::string& path, const nlohmann::ordered_json& j) {
    host::OutputSet outs;
    host::write_text_file(outs.stage(path), j.dump(2) + "\n");
    outs.commit();
}

void print_angle(const char* name, const host::AngleStats& a) {
    std::printf("  %-6s %9.4f %11.2f %10.3f %12.3f\n", name, a.corr, a.rel_rms_pct, a.rmse_deg, a.max_err_deg);
}

int run_truth(const Options& o) {
    if (o.est.empty() || o.truth.empty())
        throw std::invalid_argument("expected ORIENTATION.csv TRUTH.csv, or --broad [TRIAL...] (see emu score --help)");
    const auto est = host::read_orientation_csv(o.est);
    const auto truth = host::read_truth_csv(o.truth);
    // Rows without an attitude (nan: a gap in a recorded truth) are not scored: said, not hidden.
    const auto no_attitude = static_cast<std::size_t>(std::count(truth.valid.begin(), truth.valid.end(), false));
    if (no_attitude)
        std::fprintf(stderr, "emu score: %s: %zu of %zu rows have no attitude (nan): the estimate is not scored there\n",
                     o.truth.c_str(), no_attitude, truth.valid.size());
    const host::OrientationScore s = host::score_orientation(est, truth, o.from_s);
    std::printf("emu score: %s against %s, %zu samples\n", o.est.c_str(), o.truth.c_str(), s.samples);
    std::printf("  %-6s %9s %11s %10s %12s\n", "angle", "corr", "rel_rms_%", "rmse_deg", "max_err_deg");
    print_angle("roll", s.roll);
    print_angle("pitch", s.pitch);
    std::printf("  inclination  rmse %.3f deg  max %.3f deg\n", s.inclination_rmse_deg, s.inclination_max_deg);
    if (!o.json.empty()) {
        auto j = host::score_json(s);
        j["estimate"] = o.est;
        j["truth"] = o.truth;
        j["truth_rows_without_attitude"] = no_attitude;
        if (o.from_s > -1e299) j["from_s"] = o.from_s;
        write_json(o.json, j);
    }
    return 0;
}

int run_broad(const Options& o) {
    const std::vector<std::string> files = resolve_broad_args(o.broad);
    std::vector<std::string> filters = o.filters;
    if (filters.empty() || (filters.size() == 1 && filters[0] == "all")) {
        filters.clear();
        for (const auto& f : host::filter_registry()) filters.push_back(f.name);
    }
    host::FilterParams params;
    for (const auto& p : o.params) params.set(p);
    // Fail on a bad filter name, or a parameter no chosen filter has, before the long runs.
    for (const auto& [k, v] : params.values) {
        bool known = false;
        for (const auto& f : filters)
            for (const auto& spec : host::find_filter(f).params) known = known || spec.name == k;
        if (!known) throw std::invalid_argument(fmt::format("--param {}={}: none of the chosen filters has it", k, v));
    }
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    std::printf("emu score --broad: inclination error over the rows with moving = 1 and truth (BROAD README)\n");
    std::printf("  %-42s %-14s %10s %12s %12s\n", "trial", "filter", "rate", "rmse_deg", "max_deg");
    for (const auto& path : files) {
        const host::BroadTrial trial = host::read_broad(path);
        // The trial's name: the file's, less .cols.gz or .csv.
        std::string name = path.substr(path.find_last_of('/') + 1);
        for (const std::string ext : {".cols.gz", ".csv"})
            if (name.size() > ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0)
                name.resize(name.size() - ext.size());
        for (const bool device : {false, true})
            for (const auto& f : filters) {
                // --param applies to every filter that has a parameter of that name.
                host::FilterParams mine;
                for (const auto& [k, v] : params.values)
                    for (const auto& spec : host::find_filter(f).params)
                        if (spec.name == k) mine.values[k] = v;
                const host::BroadResult r = host::run_broad(trial, f, mine, device);
                const std::string rate = device ? "100 Hz q" : fmt::format("{:.1f} Hz", r.rate_hz);
                std::printf("  %-42s %-14s %10s %12.3f %12.3f\n", name.c_str(), f.c_str(), rate.c_str(),
                            r.score.inclination_rmse_deg, r.score.inclination_max_deg);
                nlohmann::ordered_json row;
                row["trial"] = name;
                row["filter"] = f;
                row["rate_hz"] = device ? 100.0 : r.rate_hz;
                row["device_like"] = device;
                row["samples"] = r.score.samples;
                row["inclination_rmse_deg"] = r.score.inclination_rmse_deg;
                row["inclination_max_deg"] = r.score.inclination_max_deg;
                j.push_back(row);
            }
    }
    if (!o.json.empty()) write_json(o.json, j);
    return 0;
}

}  // namespace

HostCommand add_score_command(CLI::App& app) {
    auto o = std::make_shared<Options>();
    HostCommand c;
    c.sub = app.add_subcommand("score", "score orientation.csv against truth.csv, or filters on BROAD trials");
    c.sub->footer(kHelp);
    c.sub->add_option("orientation", o->est, "orientation.csv from emu fuse");
    c.sub->add_option("truth", o->truth, "truth.csv from emu run (q_nb at 100 Hz)");
    c.sub->add_option("--json", o->json, "also write the numbers as JSON");
    c.sub->add_option("--from-s", o->from_s, "score only estimates at t_s >= this (skip convergence)")
        ->check(CLI::NonNegativeNumber);
    auto* broad = c.sub->add_option("--broad", o->broad,
                                    "BROAD trials: run filters on them and score inclination; a file, a shipped "
                                    "trial's number or name, or none for all eight in data/broad");
    broad->expected(0, -1);
    c.sub->add_option("--filter,-f", o->filters, "with --broad: filter(s) to run, repeatable; default all");
    c.sub->add_option("--param,-p", o->params, "with --broad: name=value for every filter that has it");
    c.run = [o, broad] {
        try {
            return broad->count() == 0 ? run_truth(*o) : run_broad(*o);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "emu score: %s\n", e.what());
            return 2;
        }
    };
    return c;
}

}  // namespace emu::cli
