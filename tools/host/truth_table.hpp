// truth.csv in memory, as the PC side uses it: what `emu run` keeps while it writes the file,
// so that the pipeline does not read 1.4 M rows of text back (full_flash: 286 MB). The values
// are those the file reads back as (host::CsvOut's fixed(): strtod of the printed text), so
// every figure is the one a reading of truth.csv would give.
//
// Only the first rows may be kept (to keep_to_s: the PC side's data ends where the flash
// filled, long before an 8-hour truth does); run_pipeline checks that it asked nothing of the
// rows left out and otherwise reads the file (tools/host/pipeline.hpp).
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tools/host/align.hpp"
#include "tools/host/metrics.hpp"
#include "tools/host/motion_params.hpp"

namespace emu::host {

// The columns of one truth.csv row the PC side reads: t_s, qw..qz, gx_dps..gz_dps, vn_mps..pd_m.
struct TruthRow {
    double t_s = 0;
    double q_wxyz[4] = {1, 0, 0, 0};
    Eigen::Vector3d gyro_dps = Eigen::Vector3d::Zero();
    Eigen::Vector3d vel_n_mps = Eigen::Vector3d::Zero();
    Eigen::Vector3d pos_n_m = Eigen::Vector3d::Zero();
};

struct TruthTable {
    std::string path;             // the file these rows are from, for messages and the fallback
    std::size_t rows_in_file = 0; // how many data rows the file has
    std::size_t rows_kept = 0;    // the first rows_kept of them are below
    // What rate_truth, truth_series and truth_motion would make of those rows.
    RateTruth rate;
    TruthSeries attitude;
    std::vector<TruthMotion> motion;

    bool complete() const { return rows_kept == rows_in_file; }
    // The time of the last row kept (-inf: none); it stays when the pipeline frees the columns
    // it is done with (release_rate, release_attitude).
    double kept_to_s() const { return last_t_s_; }
    // The pipeline is done with the rate (after the clock alignment) or the attitude (after the
    // orientation scores): their memory goes back before the next big allocation.
    void release_rate() { rate = RateTruth{}; }
    void release_attitude() { attitude = TruthSeries{}; }
    // Room for n rows (one allocation each, not a doubling's two at once).
    void reserve(std::size_t n);
    // Appends a row as the three readers would (truth_series throws CsvError on a non-unit
    // quaternion or a time that does not increase, naming path).
    void add(const TruthRow& row);

private:
    double last_t_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace emu::host
