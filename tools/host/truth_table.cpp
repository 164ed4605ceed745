#include "tools/host/truth_table.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "tools/host/csv.hpp"

namespace emu::host {

double TruthTable::kept_to_s() const {
    return rate.t_s.empty() ? -std::numeric_limits<double>::infinity() : rate.t_s.back();
}

void TruthTable::reserve(std::size_t n) {
    rate.t_s.reserve(n);
    rate.gyro_dps.reserve(n);
    attitude.t_s.reserve(n);
    attitude.q_nb.reserve(n);
    attitude.valid.reserve(n);
    motion.reserve(n);
}

void TruthTable::add(const TruthRow& r) {
    // The checks and conversions of truth_series (metrics.cpp) and truth_motion
    // (motion_params.cpp), row by row, in the same order.
    const std::size_t k = rows_kept;
    if (!std::isfinite(r.t_s)) throw CsvError(fmt::format("{}: data row {}: t_s is not a number", path, k + 1));
    if (!attitude.t_s.empty() && !(r.t_s > attitude.t_s.back()))
        throw CsvError(fmt::format("{}: data row {}: t_s={} does not increase (previous {})", path, k + 1, r.t_s,
                                   attitude.t_s.back()));
    const Eigen::Quaterniond q(r.q_wxyz[0], r.q_wxyz[1], r.q_wxyz[2], r.q_wxyz[3]);
    const bool ok = q.coeffs().allFinite() && std::abs(q.norm() - 1.0) < 1e-2;
    if (q.coeffs().allFinite() && !ok)
        throw CsvError(fmt::format("{}: data row {}: |q| = {}, expected a unit quaternion", path, k + 1, q.norm()));
    attitude.t_s.push_back(r.t_s);
    attitude.q_nb.push_back(ok ? q.normalized() : Eigen::Quaterniond::Identity());
    attitude.valid.push_back(ok);
    rate.t_s.push_back(r.t_s);
    rate.gyro_dps.push_back(r.gyro_dps);
    TruthMotion m;
    m.t_s = r.t_s;
    m.vel_n_mps = r.vel_n_mps;
    m.pos_n_m = r.pos_n_m;
    motion.push_back(m);
    ++rows_kept;
}

}  // namespace emu::host
