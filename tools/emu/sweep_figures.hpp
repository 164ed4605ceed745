// The figures `emu sweep` puts in sweep.csv for each point, taken from the run's summary.json
// (and, for the fall peaks, its truth.csv, truth_accel.csv and imu.csv) as soon as the run ends: the
// point's folder keeps them in point.json, so a merge needs nothing else. docs/sweeps.md lists
// them with their units.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace emu::cli {

struct SweepFigure {
    const char* name;  // the sweep.csv column, a `figures:` name
    const char* what;  // one line for --help and docs/sweeps.md
};

const std::vector<SweepFigure>& sweep_figures();
std::vector<std::string> sweep_figure_names();

// Every figure of a run that ended (summary.json read), by name, in sweep_figures() order; a
// figure the run does not have (no flash on the self-test board) is null. run_dir is the run's
// --out, for the CSV files.
nlohmann::ordered_json extract_figures(const nlohmann::json& summary, const std::string& run_dir);

}  // namespace emu::cli
