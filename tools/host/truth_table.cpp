#include "tools/host/truth_table.hpp"

namespace emu::host {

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
    append_truth_row(attitude, path, rows_kept, r.t_s, r.q_wxyz);
    rate.t_s.push_back(r.t_s);
    rate.gyro_dps.push_back(r.gyro_dps);
    TruthMotion m;
    m.t_s = r.t_s;
    m.vel_n_mps = r.vel_n_mps;
    m.pos_n_m = r.pos_n_m;
    motion.push_back(m);
    ++rows_kept;
    last_t_s_ = r.t_s;
}

}  // namespace emu::host
