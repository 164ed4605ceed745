// Scoring an orientation estimate against ground truth (docs/metrics.md defines every number).
//
// Time alignment: the truth is interpolated at each estimate's t_s (normalised linear
// interpolation of the quaternion between the two bracketing truth rows; both must be valid);
// estimates before the first or after the last truth row, or before from_s, are not counted.
// Roll and pitch are the ZYX angles of q_nb, inclination the angle between the true and
// estimated gravity direction in the body frame (independent of heading and of the frame the
// estimate's yaw is referred to).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "tools/host/csv.hpp"
#include "tools/host/orientation.hpp"

namespace emu::host {

struct AngleStats {
    double corr = 0;         // Pearson correlation coefficient of estimate and truth
    double rel_rms_pct = 0;  // 100 · RMS(wrapped error) / RMS(true angle)  (seed Table 6.1)
    double rmse_deg = 0;     // RMS of the error wrapped to ±180°
    double max_err_deg = 0;  // largest |wrapped error|
};

struct OrientationScore {
    std::size_t samples = 0;  // estimates that were scored
    AngleStats roll, pitch;
    double inclination_rmse_deg = 0, inclination_max_deg = 0;
};

// Truth attitudes on their own time grid; valid[k] is false where the truth is unknown
// (BROAD's occluded markers).
struct TruthSeries {
    std::vector<double> t_s;
    std::vector<Eigen::Quaterniond> q_nb;
    std::vector<bool> valid;
};

// truth.csv of `emu run` (t_s, qw, qx, qy, qz by name; other columns ignored). A row with a NaN
// quaternion is kept as invalid. Throws CsvError naming the file on a bad file or column, or a
// t_s that does not increase.
TruthSeries read_truth_csv(const std::string& path);
// The same from a table already read (the pipeline reads truth.csv once for every use).
TruthSeries truth_series(const CsvTable& table);
// One truth row appended as truth_series reads it (row k of `path`, for its messages): throws
// CsvError on a time that is not a number or does not increase, or a finite quaternion that is
// not unit; a NaN quaternion is kept as invalid. host::TruthTable uses it too.
void append_truth_row(TruthSeries& s, const std::string& path, std::size_t k, double t_s, const double q_wxyz[4]);

// Pearson correlation of two equally long series; NaN if either is constant or n < 2.
double pearson(const std::vector<double>& a, const std::vector<double>& b);
// The statistics of estimated against true angles (degrees). NaN where undefined (corr of a
// constant, rel_rms of an all-zero truth, anything of an empty series).
AngleStats angle_stats(const std::vector<double>& est_deg, const std::vector<double>& true_deg);
// Angle between the estimated and true gravity direction in the body frame, degrees:
// ∠(R̂ᵀ e_z, Rᵀ e_z) = 2·acos(√(w_e² + z_e²)) of q_e = q_nb_est ⊗ q_nb_true⁻¹ (docs/metrics.md).
double inclination_error_deg(const Eigen::Quaterniond& q_est, const Eigen::Quaterniond& q_true);

// Scores `est` against `truth`; throws std::invalid_argument if no estimate overlaps the truth.
OrientationScore score_orientation(const std::vector<OrientationSample>& est, const TruthSeries& truth,
                                   double from_s = -1e300);

// score_orientation one estimate at a time (the estimates need not be held: the baselines of
// emu run are scored as they come out of the filter). score_orientation(est, truth, from_s) is
// this with every estimate added in order, then finish(). `expected` (if known) is how many
// estimates will come: room is made once. `truth` must outlive the scorer.
class OrientationScorer {
public:
    OrientationScorer(const TruthSeries& truth, double from_s = -1e300, std::size_t expected = 0);
    void add(const OrientationSample& e);
    // Throws std::invalid_argument if no estimate overlaps the truth.
    OrientationScore finish() const;

private:
    const TruthSeries& truth_;
    double from_s_;
    std::vector<double> er_, tr_, ep_, tp_;  // roll and pitch, estimated and true, of each scored one
    double si_ = 0, mi_ = 0;                 // inclination: sum of squares, largest
    std::size_t j_ = 0;                      // truth row at or before the last estimate's time
    std::size_t added_ = 0;
    double first_t_s_ = 0, last_t_s_ = 0;   // of the estimates added (for the message)
};

// {"samples": n, "orientation": {"roll": {corr, rel_rms_pct, rmse_deg, max_err_deg}, "pitch": {...},
//  "inclination_rmse_deg", "inclination_max_deg"}}; NaN is written as null.
nlohmann::ordered_json score_json(const OrientationScore& s);

}  // namespace emu::host
