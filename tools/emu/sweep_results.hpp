// A sweep's results: one row per point, in point order, from the points' folders; written as
// OUT/sweep.csv and OUT/sweep.json, and drawn as OUT/plots/<figure>.png (one panel per axis).
// The same folders give the same bytes, whichever machine, shard or -j ran them.
#pragma once

#include <string>
#include <vector>

#include "sweep_points.hpp"
#include "sweep_spec.hpp"

namespace emu::cli {

struct SweepRow {
    const ResolvedPoint* point = nullptr;
    std::string status;  // ok, fail (ran; a check or the run found errors), error (did not run), missing
    std::string error;
    nlohmann::ordered_json figures;  // name -> number or null
};

// The rows of every point, in order, from OUT/points (a point not there is `missing`).
std::vector<SweepRow> collect_rows(const SweepSpec& spec, const std::vector<ResolvedPoint>& points, const std::string& out);

// Writes OUT/sweep.csv and OUT/sweep.json (each to a temporary name, then renamed).
void write_results(const SweepSpec& spec, const std::vector<SweepRow>& rows, const std::string& out);

// Draws OUT/plots/<figure>.png for every figure some row has a number for; returns the PNGs'
// paths. Throws PlotError (gnuplot missing or failing).
std::vector<std::string> write_plots(const SweepSpec& spec, const std::vector<SweepRow>& rows, const std::string& out,
                                     const std::string& gnuplot);

}  // namespace emu::cli
