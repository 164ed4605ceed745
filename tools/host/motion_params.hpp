// Motion parameters (the seed's section 1.2: linear acceleration, linear velocity and
// displacement) from the fused orientation and the accelerometer, with the seed's drift
// reduction (section 2.5): integration over short overlapping windows with periodic reset, and
// drift subtraction between rest points for cyclic movement. docs/motion.md defines the
// methods and the scores.
//
// Frames (docs/conventions.md): imu.csv is in sensor axes S; the body is v_B = D·R_m·v_S with
// D = diag(1, -1, -1) and R_m the mount (identity for mount zero); q_nb takes B to NED. The
// accelerometer reads specific force f_B = R_nbᵀ(a_N − g_N)/g0, so the acceleration is
// a_N = g0·R_nb·f_B + g_N with g_N = (0, 0, +g0).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "tools/host/csv.hpp"
#include "tools/host/imu_series.hpp"
#include "tools/host/orientation.hpp"

namespace emu::host {

// An orientation.csv row (t_s, q_nb body FRD -> NED; p_trace unused here): the fused
// estimate goes in as it is.
using AttitudeSample = OrientationSample;

// Reads t_s,qw,qx,qy,qz from orientation.csv or truth.csv (columns by name, extra columns
// ignored). Throws CsvError naming the file and data row on a non-unit quaternion or a time
// that does not increase, or when there is no data row.
std::vector<AttitudeSample> read_attitude_csv(const std::string& path);

enum class MotionMethod {
    rest,       // drift subtraction between rest points (default; seed 2.5, Sabatini et al. 2005)
    window,     // 1 s windows overlapping by 0.5 s, reset at each window start (seed 2.5)
    integrate,  // plain double integration from rest at the first sample (the baseline)
};
MotionMethod parse_motion_method(const std::string& name);  // "rest", "window", "integrate"
const char* motion_method_name(MotionMethod m);

struct MotionOptions {
    MotionMethod method = MotionMethod::rest;
    // Body from sensor: v_B = body_from_sensor·v_S. Mount zero: diag(1, -1, -1).
    Eigen::Matrix3d body_from_sensor = Eigen::Vector3d(1, -1, -1).asDiagonal();
    double g0_mps2 = 9.80665;  // standard gravity, as docs/conventions.md
    // Windowed integration (seed 2.5: "1 s with 0.5 s overlap"): a window starts every hop_s.
    double window_s = 1.0;
    double hop_s = 0.5;
    // Rest (zero-velocity) detector: a sample is still when, over the centred rest_window_s,
    // the mean |ω| stays below rest_gyro_dps and every |a_N| (gravity-free acceleration) below
    // rest_accel_mps2; a rest is a run of still samples lasting at least rest_min_s. Threshold
    // detectors on the rate and the acceleration, as the simple detectors compared by Skog et
    // al., "Zero-velocity detection — an algorithm evaluation", IEEE TBME 57(11) 2010; |a_N|
    // rather than | |f| − 1 g |, because the magnitude hides a horizontal acceleration (0.25 g
    // moves |f| by only 0.03 g: measured at the start of walk.yaml, where the waist reaches
    // 0.3 m/s with | |f| − 1 g | < 0.035 g).
    double rest_window_s = 0.1;
    // Loose: the sensor point is what must be still. A shank-mounted sensor at the ankle turns
    // at 45-80 deg/s about the planted foot in stance (walk.yaml with placement: ankle, truth.csv).
    double rest_gyro_dps = 100.0;
    double rest_accel_mps2 = 0.4;  // ~0.04 g: tilt errors of ~1 deg (0.17 m/s²) stay below it
    double rest_min_s = 0.1;
};

struct MotionSample {
    double t_s = 0;
    Eigen::Vector3d accel_n_mps2 = Eigen::Vector3d::Zero();  // gravity-free acceleration, NED
    Eigen::Vector3d vel_n_mps = Eigen::Vector3d::Zero();     // velocity, NED
    Eigen::Vector3d pos_n_m = Eigen::Vector3d::Zero();       // displacement from the start, NED
    bool rest = false;                                        // the detector's verdict
};

// One sample per IMU sample inside the attitude's time span (the attitude is slerped to the IMU
// times). Throws std::invalid_argument if the two do not overlap or fewer than 2 samples remain,
// or if the IMU times do not increase.
std::vector<MotionSample> motion_parameters(const ImuSeries& imu, const std::vector<AttitudeSample>& attitude,
                                            const MotionOptions& options);

// motion_parameters in two steps, so that a caller (the pipeline) can free the attitude between
// them: motion_input takes what the rest needs of the IMU rows and the attitude (the rows inside
// the attitude's span: their times, rates and gravity-free accelerations; it throws what
// motion_parameters throws), motion_from_input the rest (it frees the input as it goes).
// motion_parameters(imu, att, o) == motion_from_input(motion_input(imu, att, o), o).
struct MotionInput {
    std::vector<double> t_s;
    std::vector<double> rate_dps;              // |ω| of each row (the rest detector's)
    std::vector<Eigen::Vector3d> accel_n_mps2;  // a_N
};
MotionInput motion_input(const ImuSeries& imu, const std::vector<AttitudeSample>& attitude,
                         const MotionOptions& options);
std::vector<MotionSample> motion_from_input(MotionInput&& input, const MotionOptions& options);

// The windowed integration on its own (what MotionMethod::window outputs): for every window
// start, the velocity change and displacement since that start with v = 0 at the start.
struct WindowMotion {
    double t0_s = 0, t1_s = 0;
    Eigen::Vector3d dv_n_mps = Eigen::Vector3d::Zero();  // v(t1) − v(t0)
    Eigen::Vector3d dp_n_m = Eigen::Vector3d::Zero();    // p(t1) − p(t0) − v(t0)·(t1 − t0)
};
std::vector<WindowMotion> window_motion(const std::vector<double>& t_s, const std::vector<Eigen::Vector3d>& a_n_mps2,
                                        double window_s, double hop_s);

// Rest intervals [first, last] (sample indices) found by the detector above, from the IMU
// samples and the gravity-free acceleration at the same samples.
std::vector<std::pair<std::size_t, std::size_t>> detect_rest(const ImuSeries& imu,
                                                             const std::vector<Eigen::Vector3d>& accel_n_mps2,
                                                             const MotionOptions& options);

// motion.csv: t_s,an_mps2,ae_mps2,ad_mps2,vn_mps,ve_mps,vd_mps,pn_m,pe_m,pd_m ("%.6f").
void write_motion_csv(const std::string& path, const std::vector<MotionSample>& motion);
std::vector<MotionSample> read_motion_csv(const std::string& path);

// truth.csv's t_s, vn_mps..pd_m.
struct TruthMotion {
    double t_s = 0;
    Eigen::Vector3d vel_n_mps = Eigen::Vector3d::Zero();
    Eigen::Vector3d pos_n_m = Eigen::Vector3d::Zero();
};
std::vector<TruthMotion> read_truth_motion_csv(const std::string& path);
std::vector<TruthMotion> truth_motion(const CsvTable& table);  // from a table already read

// Scores against the truth (docs/motion.md, "Scores"): {"motion": {"method", "samples",
// "velocity_rmse_mps", "displacement_rmse_m", "window_velocity_rmse_mps",
// "window_displacement_rmse_m", "windows", "cycles", "cycle_displacement_rmse_m",
// "cycle_length_mean_m", "cycle_length_true_mean_m", "rest_fraction"}}. Figures that have
// nothing to measure (no cycle) are null. Truth is interpolated linearly to the estimate's times.
nlohmann::json score_motion(const std::vector<MotionSample>& motion, const std::vector<TruthMotion>& truth,
                            const MotionOptions& options);

}  // namespace emu::host
