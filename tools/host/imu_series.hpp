// The in-memory imu.csv: decoded (and optionally calibrated) sensor samples on one time grid,
// accelerometer in g and gyro in deg/s, both in the sensor frame S (docs/conventions.md).
// `emu decode` writes it, `emu calibrate` and `emu fuse` read it.
//
// imu.csv: a header line `t_s,ax_g,ay_g,az_g,gx_dps,gy_dps,gz_dps,accel_clipped,gyro_clipped`,
// then one row per grid point; the last two are ImuSample's bit masks (integers 0..7, bit 0 = x).
// The reader finds columns by name (tools/host/csv.hpp), so extra columns are ignored, the two
// clip columns are optional (absent: 0), and truth.csv / truth_accel.csv-style files with these
// columns read as well.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace emu::host {

struct ImuSample {
    double t_s = 0;
    Eigen::Vector3d accel_g = Eigen::Vector3d::Zero();   // specific force, g, sensor axes
    Eigen::Vector3d gyro_dps = Eigen::Vector3d::Zero();  // angular rate, deg/s, sensor axes
    // Bit i set: sensor axis i (0 x, 1 y, 2 z) read its full scale in this sample (or in a raw
    // sample it was interpolated from), so the value is a lower bound on the magnitude, not the
    // value. Set by the decoder from the raw counts, by device_like() where it clips, and by
    // `emu fuse --accel-range-g/--gyro-range-dps`; imu.csv columns accel_clipped, gyro_clipped.
    std::uint8_t accel_clipped = 0;
    std::uint8_t gyro_clipped = 0;
};

struct ImuSeries {
    std::vector<ImuSample> samples;  // in time order
};

// Reads imu.csv (columns t_s, ax_g, ay_g, az_g, gx_dps, gy_dps, gz_dps, found by name; and
// accel_clipped, gyro_clipped when present). Throws CsvError naming the file and line on a
// missing file, column or bad number, or the row of a clip mask that is not an integer 0..7.
ImuSeries read_imu_csv(const std::string& path);

// Writes imu.csv with the header above; numbers with enough digits to read back exactly
// (%.9g for values, %.6f for t_s). Throws std::runtime_error if the file cannot be written.
void write_imu_csv(const std::string& path, const ImuSeries& series);

}  // namespace emu::host
