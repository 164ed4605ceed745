// `emu tune`: leave-one-out cross-validation of one filter's parameters (docs/filters.md,
// "Cross-validation"). Every point of a full grid is run once on every fold (a BROAD trial in
// both conditions, or an `emu run` folder, tune_folds.hpp); then each fold in turn is held out,
// the point of least loss over the other folds is chosen, and the held-out fold's figures at
// that choice are what the fold reports: a figure the choice never saw.
//
// Loss of a point over a set of folds: the mean, over those folds and their conditions, of
// ln(rmse / reference), the reference being the fold's own yardstick (VQF's figure for a BROAD
// trial, the gyro alone for a run). The trials' figures differ by 100× (0.3° on slow
// translation, 30° on fast rotation as the device records it): a plain mean of RMSEs would be
// the two fast-rotation trials alone, a mean of logs weighs halving any trial's error alike.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tools/host/filters/filter.hpp"

namespace emu::host {

// One --grid axis: a parameter and the values to try, in the order given.
struct GridAxis {
    std::string name;
    std::vector<double> values;
};

// "name=v1,v2,..."; throws std::invalid_argument naming the text and what is expected.
GridAxis parse_grid_axis(const std::string& text);

// Every point of the full grid (the first axis slowest, the last fastest). Throws
// std::invalid_argument for a parameter the filter does not have (resolve_params' message), a
// parameter given twice, a value given twice on one axis, or no axis.
std::vector<FilterParams> grid_points(const FilterInfo& info, const std::vector<GridAxis>& axes);

// A fold: a trial or run, held out in turn.
struct TuneFold {
    std::string name;                     // "03", or the run folder as given
    std::string kind;                     // "broad" or "run"
    std::vector<std::string> conditions;  // "recorded", "device" (BROAD) or "run"
    std::vector<double> reference_deg;    // the yardstick per condition
    std::string reference_name;           // "VQF" or "gyro only"
    // Inclination RMSE (deg) per condition of the filter with these parameters. Called from
    // several threads at once: it must not change shared state.
    std::function<std::vector<double>(const std::string& filter, const FilterParams& params)> evaluate;
};

// The fold logic, on figures already measured.
struct TuneTable {
    std::vector<std::vector<double>> reference;          // [fold][condition]
    std::vector<std::vector<std::vector<double>>> rmse;  // [point][fold][condition]
};

// The loss of `point` over every fold but `held_out` (none: over all). +inf if one of its
// figures is not a finite positive number (a filter that diverged to NaN loses).
double tune_loss(const TuneTable& table, std::size_t point, std::optional<std::size_t> held_out);
// The point of least loss over every fold but `held_out`; of equal ones the first.
std::size_t best_point(const TuneTable& table, std::optional<std::size_t> held_out);

struct FoldChoice {
    std::size_t chosen = 0;   // point index
    double loss_others = 0;   // its loss over the other folds
};
// One choice per fold (held out in turn). Throws std::invalid_argument for fewer than two folds.
std::vector<FoldChoice> leave_one_out(const TuneTable& table);

struct TuneResult {
    std::string filter;
    std::vector<GridAxis> axes;
    std::vector<FilterParams> points;
    std::map<std::string, double> defaults;  // every parameter of the filter at its default
    std::vector<TuneFold> folds;
    TuneTable table;
    std::vector<std::vector<double>> defaults_rmse;  // [fold][condition], the filter at its defaults
    double defaults_loss_all = 0;
    std::vector<double> loss_all;                    // per point, over every fold
    std::size_t best_all = 0;
    std::vector<FoldChoice> choices;                 // per fold
    std::size_t majority = 0, majority_count = 0;    // the point chosen by most folds (first of equal)
    std::optional<std::size_t> defaults_point;       // the grid point that is the defaults, if any
};

// "beta=0.041" or "accel_noise=0.1 k_f=30": a point's values on the grid's axes.
std::string point_label(const std::vector<GridAxis>& axes, const FilterParams& point);

// Runs every grid point, and the defaults, on every fold (jobs threads, each task one point on
// one fold; the figures do not depend on jobs), then the leave-one-out choices. progress(done,
// total) is called, from one thread at a time, as grid points (the defaults counted as one)
// finish. Throws std::invalid_argument for fewer than two folds, two folds of one name, or a
// bad grid (grid_points).
TuneResult run_tune(const std::string& filter, const std::vector<GridAxis>& axes, const std::vector<TuneFold>& folds,
                    int jobs, const std::function<void(std::size_t done, std::size_t total)>& progress = {});

}  // namespace emu::host
