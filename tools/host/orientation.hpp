// orientation.csv: what `emu fuse` writes and `emu score` reads.
//
//   t_s,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg[,p_trace]
//
// q is q_nb (body FRD → NED, Hamilton, scalar first; docs/conventions.md), the Euler angles are
// its ZYX angles, p_trace (optional last column) the trace of a Kalman filter's covariance.
// Fixed-point text (%.6f time and angles, %.9f quaternion and p_trace), so the same input
// gives a byte-identical file.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace emu::host {

struct OrientationSample {
    // q_nb first: it is 16-byte aligned, so that a sample is 48 bytes, not 64 (a run holds
    // hundreds of thousands of them).
    Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
    double t_s = 0;
    double p_trace = std::numeric_limits<double>::quiet_NaN();  // NaN: the filter has no covariance

    OrientationSample() = default;
    OrientationSample(double t, const Eigen::Quaterniond& q,
                      double p = std::numeric_limits<double>::quiet_NaN())
        : q_nb(q), t_s(t), p_trace(p) {}
};

// Writes the p_trace column when `with_p_trace`. Throws std::runtime_error if it cannot write.
void write_orientation_csv(const std::string& path, const std::vector<OrientationSample>& samples, bool with_p_trace);

// The same file one row at a time (emu run writes orientation_gyro.csv as the filter makes
// it): write_orientation_csv is this with every sample added, then close().
class CsvOut;
class OrientationCsvWriter {
public:
    OrientationCsvWriter(const std::string& path, bool with_p_trace);
    ~OrientationCsvWriter();
    void add(const OrientationSample& s);
    void close();  // throws std::runtime_error if it could not write

private:
    std::unique_ptr<CsvOut> f_;
    bool with_p_trace_;
};

// Reads qw,qx,qy,qz (and p_trace if present) by column name; the Euler columns are not needed.
// Throws CsvError naming the file (and row) on a missing column, a non-unit quaternion or a
// time that does not increase.
std::vector<OrientationSample> read_orientation_csv(const std::string& path);

}  // namespace emu::host
