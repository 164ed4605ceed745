// The PC side of `emu run`, end to end, on a run folder: decode what reached the PC (the UART
// transfer when there is a complete one, else the flash image — as if read out over SPI),
// put it on one 100 Hz grid, calibrate if asked, align it with the truth's clock, fuse it into
// orientation, derive the motion parameters, and score both against truth.csv. It is the same
// code as `emu decode`, `emu fuse` and `emu score` (tools/host), so a user can repeat any step
// by hand. Writes imu.csv, ticks.csv, orientation.csv, orientation_gyro.csv (gyro-only, for
// the plots) and motion.csv into the folder; returns the summary.json sections. Every run is
// also fused with the baselines (baseline_filters(), at their defaults) and each is scored as
// the main filter is (same rows, alignment and score_from_s): orientation.baselines.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/host/filters/filter.hpp"
#include "tools/host/timebase.hpp"

namespace emu::host {

struct PipelineOptions {
    std::string source = "auto";        // auto | uart | flash
    Timebase timebase = Timebase::resample;
    std::string calibration_path;       // "" = none (cal.json of `emu calibrate`)
    std::string filter = kDefaultFilter; // `emu fuse --list`
    FilterParams params;
    Mount mount;                        // the scenario's mount
    bool motion = true;                 // motion.csv and its score
    // Truth time of the decoded time 0 when the rate correlation cannot tell (a still run):
    // the first Timer1 interrupt minus one tick period (the emulator knows when that was).
    double fallback_offset_s = 0;
    // Truth time of the first Timer1 interrupt after each restart of the firmware (the emulator
    // knows them): where the segment after an unknown gap begins, so that its alignment is a
    // small search there, not a guess between the strides of a periodic motion. Empty: search.
    std::vector<double> restart_first_tick_s;
    double score_from_s = 0;            // score estimates from this truth time on
};

// The baseline filters every run is scored against, in the order of orientation.baselines:
// "gyro" (integration alone; its estimate is orientation_gyro.csv) and "madgwick". The names
// expect.inclination_beats accepts.
const std::vector<std::string>& baseline_filters();

// Throws DecodeError / CsvError / std::invalid_argument with a message naming the file.
// Returns {"pc": {...decode, time base, alignment...}, "orientation": {...}, "motion": {...}}.
nlohmann::ordered_json run_pipeline(const std::string& dir, const PipelineOptions& options);

}  // namespace emu::host
