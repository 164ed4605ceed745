// Named checks (docs/checks.md): each turns figures of a run's summary.json into one value and
// compares it with the threshold a scenario's `expect:` gives. summary.json gets a `checks`
// section; a failed check makes the run not ok, and `emu check` exits non-zero.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace emu::sim {

struct CheckInfo {
    std::string name;     // "fifo_overflows"
    bool at_most;         // true: value <= threshold passes; false: value >= threshold
    std::string meaning;  // one line, for docs/checks.md and --help
    // On by default with this threshold when the scenario's expect: does not name the check
    // and the summary has what it reads (NaN: only when asked for).
    double default_threshold = std::numeric_limits<double>::quiet_NaN();
};

// Every check, in a fixed order.
const std::vector<CheckInfo>& checks();

// The one check whose argument is a list of names, not a threshold: `expect.inclination_beats:
// [gyro, madgwick]` passes when the fused inclination RMSE (orientation.inclination_rmse_deg)
// is strictly below each named baseline's (orientation.baselines.NAME.inclination_rmse_deg,
// host::baseline_filters()). It reports one entry per baseline, "inclination_beats.NAME", with
// the fused figure as value and the baseline's as threshold.
inline constexpr const char* kInclinationBeats = "inclination_beats";

// Evaluates `expect` (and the checks that are on by default) and `inclination_beats` (baseline
// names, checked by the caller) against a summary (which must have the sections the checks
// read) and returns the `checks` section: {name: {value, threshold, pass, first_t_s?, why}}.
nlohmann::ordered_json evaluate_checks(const nlohmann::ordered_json& summary, const std::map<std::string, double>& expect,
                                       const std::vector<std::string>& inclination_beats = {});

}  // namespace emu::sim
