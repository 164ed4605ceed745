// `emu design-space` (cmd_design_space.cpp): the seed board's choices against the alternatives
// (issue #14 §4). The command runs the sweeps of sweeps/design/ and hands their rows to the
// report (design_space_report.cpp), which writes docs/design-space.md: a table, a plot and a
// conclusion computed from the numbers for each question.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace emu::cli::design {

// One point of a sweep as emu sweep left it: its axis values (as passed to --set), how it
// ended, its figures (sweep.json) and its summary.json.
struct Point {
    std::map<std::string, std::string> values;
    std::string status;
    nlohmann::ordered_json figures, summary;

    // A figure, or a summary value at a dotted path ("cpu.isr.T1.mean_us"); NaN if it has none.
    double figure(const std::string& name) const;
    double summary_at(const std::string& dotted) const;
};

struct Sweep {
    std::string name;  // the sweep file's name without .yaml
    std::vector<Point> points;

    // The point whose axes have these values; throws naming the sweep if there is none.
    const Point& at(const std::map<std::string, std::string>& values) const;
};

// The sweeps the study runs, by name (sweeps/design/NAME.yaml), in the report's order.
const std::vector<std::string>& sweep_names();

// docs/design-space.md's text; draws the plots into fig_dir (named in the text as
// design-space/NAME.png) with gnuplot. Throws on a missing point or figure.
std::string write_report(const std::map<std::string, Sweep>& sweeps, const std::string& fig_dir,
                         const std::string& gnuplot);

}  // namespace emu::cli::design
