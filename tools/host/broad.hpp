// The BROAD benchmark trials (data/broad/README.md; Laidig, Caruso, Cereatti & Seel, "BROAD — A
// Benchmark for Robust Inertial Orientation Estimation", Data 6(7), 2021, CC BY 4.0): real IMU
// data with optical ground truth, used to score the filters on motion we did not generate. The
// eight development trials ship in the repository as data/broad/*.cols.gz.
//
// The file's IMU columns are in the sensor's own frame and read +1 g on the up axis at rest, the
// same convention as imu.csv (sensor axes S). Its truth quaternion maps the sensor frame to an
// ENU-like world. To score with the same code as `emu run`'s truth.csv we express the truth as
// q_nb of the body frame the filter estimates: with the mount (v_S = A·v_B, A =
// Mount::sensor_from_body()) and NED = M·ENU (x↔y, z → −z),
//
//   R_nb = M · R_enu←s · A
//
// The inclination error (angle between the gravity directions in the body frame) does not
// depend on the mount or on M: both rotate the true and the estimated direction alike
// (tests/host/test_broad.cpp checks it against the README's formula on the ENU quaternions).
#pragma once

#include <string>
#include <vector>

#include "tools/host/filters/filter.hpp"
#include "tools/host/imu_series.hpp"
#include "tools/host/metrics.hpp"

namespace emu::host {

struct BroadTrial {
    std::string path;
    ImuSeries imu;            // sensor axes, g and deg/s, at the file's rate (285.714 Hz)
    std::vector<Eigen::Quaterniond> q_enu_s;  // truth as in the file: sensor → ENU-like world
    std::vector<bool> truth_ok;  // no nan in the quaternion
    std::vector<bool> moving;    // the README's moving flag
};

// The eight trials in data/broad (their names without .cols.gz), in the README's order.
const std::vector<std::string>& broad_trials();

// DIR/NAME.cols.gz: a shipped trial's file.
std::string broad_trial_file(const std::string& dir, const std::string& name);

// Reads a BROAD trial: a data/broad .cols.gz (tools/host/broad_columns.hpp; told by its gzip
// bytes) or a CSV with the same columns (t_s, ax_g..gz_dps, qw..qz, moving by name), which give
// the same doubles. Throws CsvError naming the file and row on a bad file, a non-finite IMU
// value or a time that does not increase.
BroadTrial read_broad(const std::string& path);

// The rows the README scores (moving = 1 and no nan), as q_nb of the body frame under `mount`.
TruthSeries broad_truth(const BroadTrial& trial, const Mount& mount);

// q_nb of the body frame from a sensor → ENU quaternion (R_nb = M · R_enu←s · A, see above).
Eigen::Quaterniond q_nb_from_sensor_enu(const Eigen::Quaterniond& q_enu_s, const Mount& mount);

// As the emulated device would record it: resampled to rate_hz by linear interpolation at
// t0 + k/rate_hz, clipped to ±2 g and ±250 deg/s, and quantised to 1/4096 g (MMA8451Q ±2 g,
// 14 bit, 4096 counts/g, datasheet table 2) and 1/131 deg/s (IMU-3000 ±250 °/s, 131 LSB/(°/s)).
// A sample whose interpolated value reached full scale has its clipped bit set (ImuSample).
ImuSeries device_like(const ImuSeries& imu, double rate_hz = 100.0);

struct BroadResult {
    std::string filter;
    double rate_hz = 0;
    bool device_like = false;
    OrientationScore score;  // inclination is the README's metric
};

// Runs `filter` on the trial (at its own rate, or device_like at 100 Hz) with mount zero and
// scores it against the trial's truth.
BroadResult run_broad(const BroadTrial& trial, const std::string& filter, const FilterParams& params, bool device);

}  // namespace emu::host
