// truth.csv: the true motion, for scoring what the PC side makes of the sensors (docs/formats.md
// and docs/conventions.md): at a uniform rate, and at given instants (a sensor's own samples).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "models/motion/trajectory.hpp"
#include "tools/host/truth_table.hpp"

namespace emu::sim {

// Columns: t_s, qw, qx, qy, qz (q_nb: body to NED), roll_deg, pitch_deg, yaw_deg (ZYX of q_nb),
// gx_dps, gy_dps, gz_dps (true rate, sensor axes), ax_g, ay_g, az_g (specific force, sensor
// axes: what an ideal accelerometer reads), vn_mps, ve_mps, vd_mps, pn_m, pe_m, pd_m (sensor
// velocity and position in NED). Fixed-point text, so files are byte-identical across runs.
// `kept` (if not null) gets the rows up to keep_to_s as the PC side reads them (host::TruthTable).
void write_truth_csv(const std::string& path, const motion::Trajectory& traj, const motion::Mount& mount,
                     double rate_hz, double duration_s, host::TruthTable* kept = nullptr, double keep_to_s = 0);
void write_truth_at(const std::string& path, const motion::Trajectory& traj, const motion::Mount& mount,
                    const std::vector<double>& times_s);
// The same at the instants time_s(0), ..., time_s(n - 1), made one at a time (a sensor's samples
// of a long run are millions: not held).
void write_truth_at(const std::string& path, const motion::Trajectory& traj, const motion::Mount& mount,
                    std::uint64_t n, const std::function<double(std::uint64_t)>& time_s);

}  // namespace emu::sim
