// Offset and scale calibration of the two sensors (the seed's sections 5.1-5.3), automated:
// output = scale · (reading - offset) per axis (seed eq. 5.1).
//
// - Accelerometer: six static orientations, each axis along +g and -g. Static stretches are
//   found automatically (low accelerometer and gyro variation over a window, transitions
//   trimmed); per axis the +1 g and -1 g stretches give offset = (up + down) / 2 and
//   scale = 2 / (up - down).
// - Gyro: offset = the mean over the static stretches; scale per axis from a known rotation:
//   the amplitude of a sinusoidal rotation (the seed's CMG, scenarios/calib_gyro.yaml) or the
//   total angle of a rest-to-rest rotation (a turntable), compared with the integrated,
//   offset-free rate. Scale is a magnitude: the sign with which a body rotation reads on a
//   sensor axis (docs/conventions.md: S y = -y_B, S z = -z_B) does not matter.
//
// cal.json: {"accel": {"offset_g": [x, y, z], "scale": [x, y, z]},
//            "gyro": {"offset_dps": [x, y, z], "scale": [x, y, z]}}, either part optional.
// docs/decode.md has the procedure, the thresholds and the tolerances.
#pragma once

#include <array>
#include <optional>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tools/host/imu_series.hpp"

namespace emu::host {

struct CalibrationError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// One sensor's calibration: output = scale ⊙ (reading - offset).
struct SensorCal {
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // g or °/s
    Eigen::Vector3d scale = Eigen::Vector3d::Ones();
    Eigen::Vector3d apply(const Eigen::Vector3d& reading) const { return scale.cwiseProduct(reading - offset); }
};

struct Calibration {
    std::optional<SensorCal> accel, gyro;
};

// Reads cal.json; throws CalibrationError naming the file and the key on any problem.
Calibration read_calibration(const std::string& path);
// The same from JSON already read (summary.json's pc.calibration_values); `path` names it in errors.
Calibration calibration_from_json(const nlohmann::json& j, const std::string& path);
// cal.json's content: the parts present.
nlohmann::ordered_json calibration_json(const Calibration& cal);
// Writes cal.json with the parts present. Throws CalibrationError if it cannot.
void write_calibration(const std::string& path, const Calibration& cal);
// The series with the calibration applied to each sample (parts absent: unchanged). The clipped
// bits are kept: a calibrated full-scale value is still only a bound (so are the decoder's,
// tools/host/timebase.hpp's sample_clipped, which reads them from the raw word).
ImuSeries apply_calibration(const ImuSeries& series, const Calibration& cal);

// ---- static stretches ----------------------------------------------------------------------

struct StaticOptions {
    double window_s = 1.0;         // centred window for the variation test
    double accel_std_g = 0.01;     // per-axis standard deviation within the window, below this
    double gyro_std_dps = 1.0;     // likewise for the gyro (the offset itself may be several °/s)
    double gyro_max_dps = 10.0;    // and the window's mean rate, per axis, below this
    double trim_s = 1.0;           // cut from each end of a stretch, beyond the half window the
                                   // centred test already keeps from motion (slow starts of moves)
    double min_duration_s = 2.0;   // after trimming
};

struct Stretch {
    std::size_t begin = 0, end = 0;  // samples [begin, end) of the series
    double t0_s = 0, t1_s = 0;       // first and last sample times
    Eigen::Vector3d accel_mean = Eigen::Vector3d::Zero(), accel_std = Eigen::Vector3d::Zero();
    Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero(), gyro_std = Eigen::Vector3d::Zero();
    std::size_t samples() const { return end - begin; }
};

// The static stretches of a series, in time order, already trimmed.
std::vector<Stretch> find_static(const ImuSeries& series, const StaticOptions& options = {});
// Per sample: inside a static window (before trimming). Used for the rest-to-rest rotations.
std::vector<bool> static_mask(const ImuSeries& series, const StaticOptions& options = {});

// ---- accelerometer -------------------------------------------------------------------------

struct AccelCalResult {
    SensorCal cal;  // offset in g
    // The stretch used for each orientation: +x, -x, +y, -y, +z, -z (the axis that reads +1 g
    // or -1 g), and all static stretches found.
    std::array<Stretch, 6> used;
    std::vector<Stretch> statics;
};

// Orientation test: a stretch is "axis a at ±1 g" when |mean_a| ≥ min_main_g and the other two
// axes each read at most max_cross_g. With several stretches per orientation the longest is used.
struct AccelCalOptions {
    StaticOptions statics;
    double min_main_g = 0.8, max_cross_g = 0.25;
};

// Throws CalibrationError naming the orientations missing.
AccelCalResult calibrate_accel(const ImuSeries& series, const AccelCalOptions& options = {});

// ---- gyro ----------------------------------------------------------------------------------

struct GyroCalOptions {
    StaticOptions statics;
    // Exactly one of these, unless offset_only: the peak angle of a sinusoidal rotation about
    // each axis (deg, e.g. 45 in calib_gyro.yaml), or the total angle of each rest-to-rest
    // rotation (deg, e.g. 90 on a turntable).
    std::optional<double> known_amplitude_deg, known_angle_deg;
    bool offset_only = false;       // scale 1 on every axis
    std::string axes = "xyz";       // the axes whose scale is calibrated (others keep 1)
    double active_rms_dps = 5.0;    // an axis is rotating where its 1 s RMS rate exceeds this
    double dominance = 3.0;         // ... and that of each other axis this many times
};

struct GyroAxisResult {
    bool calibrated = false;
    double measured_deg = 0;        // amplitude or |angle| from the integrated rate
    std::size_t cycles = 0;         // half-swings (amplitude) or rotations (angle) used
    double t0_s = 0, t1_s = 0;      // where
};

struct GyroCalResult {
    SensorCal cal;  // offset in °/s
    std::array<GyroAxisResult, 3> axes;
    std::vector<Stretch> statics;   // used for the offset
};

// Throws CalibrationError when there is no static stretch, or no rotation about an axis asked for.
GyroCalResult calibrate_gyro(const ImuSeries& series, const GyroCalOptions& options);

}  // namespace emu::host
