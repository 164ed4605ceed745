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

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/host/filters/filter.hpp"
#include "tools/host/log_decode.hpp"
#include "tools/host/timebase.hpp"

namespace emu::host {

struct PipelineOptions {
    std::string source = "auto";        // auto | uart | flash
    Timebase timebase = Timebase::resample;
    std::string calibration_path;       // "" = none (cal.json of `emu calibrate`)
    // What summary.json's pc.calibration says: the path as the scenario wrote it (relative to
    // the scenario's file), so that a run from another folder gives the same bytes; "" = the path.
    std::string calibration_label;
    std::string filter = kDefaultFilter; // `emu fuse --list`
    FilterParams params;
    Mount mount;                        // the scenario's mount
    bool motion = true;                 // motion.csv and its score
    // Truth time of the first Timer1 interrupt (the emulator knows it): the alignment when the
    // rate correlation cannot tell (a still run), by offset_from_interrupt.
    double fallback_offset_s = 0;
    // Truth time of the first Timer1 interrupt after each restart of the firmware (the emulator
    // knows them): where the segment after an unknown gap begins, so that its alignment is a
    // small search there, not a guess between the strides of a periodic motion. Empty: search.
    std::vector<double> restart_first_tick_s;
    double score_from_s = 0;            // score estimates from this truth time on
    // The firmware's tick period (a run of the logger with firmware parameter tick_pr1 sets it:
    // (PR1 + 1) / 32768 s); the flash log does not record it.
    double tick_period_s = kTickPeriod_s;
    // The firmware's full scales (the logger's accel_range_g, gyro_range_dps): the counts' units.
    // The flash log does not record them either.
    double accel_range_g = 2, gyro_range_dps = 250;
};

// The pieces of run_pipeline that `emu tune` re-uses to fuse a run folder again with other
// parameters and get the same figures:
//
// The log the PC side decodes in DIR: source "uart" (DIR/uart.bin), "flash" (DIR/flash.bin) or
// "auto" (the UART transfer when there is a complete one, else the flash image). `used` gets
// the file's name (summary.json's pc.source). Throws DecodeError naming the file. uart_bytes,
// flash_bytes: those files' bytes when the caller has them in memory (emu run); null: read.
DecodedLog decode_run_source(const std::string& dir, const std::string& source, std::string& used,
                             const std::vector<std::uint8_t>* uart_bytes = nullptr,
                             const std::vector<std::uint8_t>* flash_bytes = nullptr);
// The offset onto the truth's clock (truth t = decoded t + offset) from the truth time of the
// Timer1 interrupt that recorded `tick`: that ISR is at decoded time log.tick_time_s(tick)
// (timebase.hpp: a tick's samples fill the period before its ISR). Used where the gyro
// correlation cannot tell; it leaves the gyro's filter delay (a few ms) in the time base.
double offset_from_interrupt(double interrupt_truth_s, const DecodedLog& log, std::uint32_t tick);
// The rows of each segment of the log (split at unknown gaps), on the decoded clock: a
// segment's rows start where its first tick's samples may start, one period before that tick's
// ISR. One series per segment (one if the log has none).
std::vector<ImuSeries> split_segments(const ImuSeries& imu, const DecodedLog& log);
// Each segment moved onto the truth's clock by its offset (summary.json's
// pc.segments[i].time_offset_s); a later segment loses the rows not later than those kept
// before it, so that the rows stay in time order. Throws std::invalid_argument if the counts
// differ.
std::vector<ImuSeries> place_segments(const std::vector<ImuSeries>& parts, const std::vector<double>& offsets_s);
// Each segment fused on its own (across a restart nothing is known of the motion, so a filter
// starts again from the accelerometer's tilt), the estimates one after the other; a segment
// of fewer than two rows gives none. The alignment on the gyro has taken the gyro's delay out of
// the time base, so a filter's gyro_delay_s is 0 here unless `params` sets it.
std::vector<OrientationSample> fuse_segments(const std::vector<ImuSeries>& segments, const std::string& filter,
                                             const FilterParams& params, const Mount& mount);
// The baseline filters every run is scored against, in the order of orientation.baselines:
// "gyro" (integration alone; its estimate is orientation_gyro.csv) and "madgwick". The names
// expect.inclination_beats accepts.
const std::vector<std::string>& baseline_filters();

struct TruthTable;
// truth.csv's rows from memory (emu run, which writes the file as it keeps them): called with
// the time up to which the pipeline needs them (at least), it writes DIR/truth.csv if that is
// not done yet and returns the rows it kept (host::TruthTable); called again, the same table.
// The pipeline frees the table's columns as it is done with them (TruthTable::release_rate,
// release_attitude).
using TruthRows = std::function<TruthTable&(double keep_to_s)>;

// What emu run hands the pipeline in memory instead of files it has just written in DIR (no
// reading back, no text parsed): the files' bytes, and truth.csv's rows.
struct RunInMemory {
    const std::vector<std::uint8_t>* uart = nullptr;   // uart.bin's bytes
    const std::vector<std::uint8_t>* flash = nullptr;  // flash.bin's bytes
    TruthRows truth;                                   // empty: DIR/truth.csv if it exists
};

// Throws DecodeError / CsvError / std::invalid_argument with a message naming the file.
// Returns {"pc": {...decode, time base, alignment...}, "orientation": {...}, "motion": {...}}.
// mem null: everything from DIR's files (truth.csv read as text). Given: the same figures,
// from memory; if a step needed more truth rows than were kept, the pipeline runs again with
// truth.csv read from the file.
nlohmann::ordered_json run_pipeline(const std::string& dir, const PipelineOptions& options,
                                    const RunInMemory* mem = nullptr);

}  // namespace emu::host
