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

// Evaluates `expect` (and the checks that are on by default) against a summary (which must have the sections the checks read) and
// returns the `checks` section: {name: {value, threshold, pass, first_t_s?, why}}.
nlohmann::ordered_json evaluate_checks(const nlohmann::ordered_json& summary, const std::map<std::string, double>& expect);

}  // namespace emu::sim
