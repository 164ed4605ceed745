#include "truth_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "tools/host/csv_out.hpp"

namespace emu::sim {

namespace {

const char* kHeader =
    "t_s,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,gx_dps,gy_dps,gz_dps,ax_g,ay_g,az_g,vn_mps,ve_mps,vd_mps,pn_m,pe_m,pd_m\n";

// What the previous row of a file printed: a still wearer (night_sleep) repeats most columns
// row after row, and the same double prints the same text (CsvOut::FixedMemo); the same
// attitude has the same Euler angles.
struct RowMemo {
    host::CsvOut::FixedMemo col[19];  // every column after t_s
    bool have_q = false;
    double q[4] = {0, 0, 0, 0};
    motion::Euler e{};
};

// One row; `kept` (if not null) gets the columns the PC side scores against, as the file reads back.
void row(host::CsvOut& f, double t, const motion::Trajectory& traj, const Eigen::Matrix3d& s_from_b,
         host::TruthRow* kept, RowMemo& memo) {
    const motion::State st = traj.at(t);
    const double q[4] = {st.q_nb.w(), st.q_nb.x(), st.q_nb.y(), st.q_nb.z()};
    if (!memo.have_q || std::memcmp(q, memo.q, sizeof q) != 0) {
        memo.e = motion::euler_of(st.q_nb);
        std::memcpy(memo.q, q, sizeof q);
        memo.have_q = true;
    }
    const auto& e = memo.e;
    const Eigen::Vector3d w = s_from_b * st.omega_b_dps, a = s_from_b * st.f_b_g;
    // Fixed decimals: the same doubles print the same bytes on every run and machine
    // ("%.6f,%.9f,%.9f,%.9f,%.9f,%.6f,...,%.7f,%.7f,%.7f,%.6f,...", as printf: host::CsvOut).
    host::TruthRow r;
    r.t_s = f.fixed(t, 6);
    f.put(',');
    host::CsvOut::FixedMemo* c = memo.col;
    for (int i = 0; i < 4; ++i) {
        r.q_wxyz[i] = f.fixed(q[i], 9, *c++);
        f.put(',');
    }
    for (double v : {e.roll_deg, e.pitch_deg, e.yaw_deg}) {
        f.fixed(v, 6, *c++);
        f.put(',');
    }
    for (int i = 0; i < 3; ++i) {
        r.gyro_dps[i] = f.fixed(w[i], 6, *c++);
        f.put(',');
    }
    for (int i = 0; i < 3; ++i) {
        f.fixed(a[i], 7, *c++);
        f.put(',');
    }
    for (int i = 0; i < 3; ++i) {
        r.vel_n_mps[i] = f.fixed(st.v_n_mps[i], 6, *c++);
        f.put(',');
    }
    for (int i = 0; i < 3; ++i) {
        r.pos_n_m[i] = f.fixed(st.p_n_m[i], 6, *c++);
        f.put(i < 2 ? ',' : '\n');
    }
    if (kept) *kept = r;
}

}  // namespace

void write_truth_csv(const std::string& path, const motion::Trajectory& traj, const motion::Mount& mount,
                     double rate_hz, double duration_s, host::TruthTable* kept, double keep_to_s) {
    host::CsvOut f(path);
    f.text(kHeader);
    const Eigen::Matrix3d s_from_b = motion::sensor_from_body(mount);
    const auto n = static_cast<long long>(std::floor(duration_s * rate_hz + 1e-9));
    if (kept) {
        *kept = host::TruthTable{};
        kept->path = path;
        kept->rows_in_file = static_cast<std::size_t>(n + 1);
        // The rows up to keep_to_s (the count the loop below keeps, give or take one).
        const double upto = std::min(static_cast<double>(n), std::floor(std::max(0.0, keep_to_s) * rate_hz)) + 2;
        kept->reserve(static_cast<std::size_t>(upto));
    }
    host::TruthRow r;
    RowMemo memo;
    for (long long k = 0; k <= n; ++k) {
        const double t = static_cast<double>(k) / rate_hz;
        const bool keep = kept && t <= keep_to_s;
        row(f, t, traj, s_from_b, keep ? &r : nullptr, memo);
        if (keep) kept->add(r);
    }
    f.close();
}

void write_truth_at(const std::string& path, const motion::Trajectory& traj, const motion::Mount& mount,
                    const std::vector<double>& times_s) {
    write_truth_at(path, traj, mount, times_s.size(), [&times_s](std::uint64_t k) { return times_s[k]; });
}

void write_truth_at(const std::string& path, const motion::Trajectory& traj, const motion::Mount& mount,
                    std::uint64_t n, const std::function<double(std::uint64_t)>& time_s) {
    host::CsvOut f(path);
    f.text(kHeader);
    const Eigen::Matrix3d s_from_b = motion::sensor_from_body(mount);
    RowMemo memo;
    for (std::uint64_t k = 0; k < n; ++k) row(f, time_s(k), traj, s_from_b, nullptr, memo);
    f.close();
}

}  // namespace emu::sim
