#include "tools/host/align.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tools/host/csv.hpp"

namespace emu::host {

RateTruth read_rate_truth(const std::string& truth_csv) { return rate_truth(read_csv(truth_csv)); }

RateTruth rate_truth(const CsvTable& t) {
    const std::size_t ct = t.column("t_s"), cx = t.column("gx_dps"), cy = t.column("gy_dps"), cz = t.column("gz_dps");
    RateTruth r;
    for (const auto& row : t.rows) {
        r.t_s.push_back(row[ct]);
        r.gyro_dps.emplace_back(row[cx], row[cy], row[cz]);
    }
    return r;
}

namespace {

// The first row later than t (upper_bound), from `hint`, the answer for an earlier t: a walk
// forward of a row or two when the times come in order, as they do below (the samples of a
// window at one lag), instead of a binary search over the whole truth per sample.
std::size_t later_row(const std::vector<double>& t_s, double t, std::size_t& hint) {
    std::size_t k = hint;
    if (k > t_s.size() || (k > 0 && t_s[k - 1] > t)) k = 0;  // earlier than the hint: search all
    // A few steps forward, then a binary search of the rest (a first call, a jump).
    for (int step = 0; step < 4 && k < t_s.size() && t_s[k] <= t; ++step) ++k;
    if (k < t_s.size() && t_s[k] <= t)
        k = static_cast<std::size_t>(std::upper_bound(t_s.begin() + static_cast<std::ptrdiff_t>(k), t_s.end(), t) -
                                     t_s.begin());
    hint = k;
    return k;
}

// The true rate at time t by linear interpolation (truth rows are uniform and increasing).
bool truth_at(const RateTruth& tr, double t, Eigen::Vector3d& out, std::size_t& hint) {
    if (tr.t_s.size() < 2 || t < tr.t_s.front() || t > tr.t_s.back()) return false;
    const std::size_t after = later_row(tr.t_s, t, hint);
    const std::size_t k = after == tr.t_s.size() ? tr.t_s.size() - 1 : after;
    const std::size_t j = k - 1;
    const double span = tr.t_s[k] - tr.t_s[j];
    const double w = span > 0 ? (t - tr.t_s[j]) / span : 0.0;
    out = (1 - w) * tr.gyro_dps[j] + w * tr.gyro_dps[k];
    return true;
}

// Normalised correlation of the decoded rate with the truth shifted by `offset`, over the
// window's samples that the truth covers: at least 90 % of them, so that a lag which pushes
// most of the window past the truth's end cannot win on the few samples left.
double correlation(const std::vector<const ImuSample*>& s, const RateTruth& tr, double offset) {
    double xy = 0, xx = 0, yy = 0;
    std::size_t n = 0, hint = 0;
    Eigen::Vector3d g;
    for (const ImuSample* p : s) {
        if (!truth_at(tr, p->t_s + offset, g, hint)) continue;
        xy += p->gyro_dps.dot(g);
        xx += p->gyro_dps.squaredNorm();
        yy += g.squaredNorm();
        ++n;
    }
    if (n < 10 || 10 * n < 9 * s.size() || xx <= 0 || yy <= 0) return -std::numeric_limits<double>::infinity();
    return xy / std::sqrt(xx * yy);
}

}  // namespace

TimeOffset estimate_time_offset(const ImuSeries& imu, const RateTruth& truth, double fallback_s, double max_lag_s,
                                double analysis_s, double min_rate_rms_dps) {
    TimeOffset r;
    r.offset_s = fallback_s;
    r.corr = std::numeric_limits<double>::quiet_NaN();
    if (imu.samples.empty() || truth.t_s.size() < 2) return r;
    // The analysis window: the first analysis_s seconds. Rates are compared as they are (the
    // offsets of an uncalibrated gyro are a few deg/s against tens of deg/s of motion).
    std::vector<const ImuSample*> window;
    const double t0 = imu.samples.front().t_s;
    double true_ss = 0;
    std::size_t true_n = 0, hint = 0;
    Eigen::Vector3d g;
    for (const auto& s : imu.samples) {
        if (s.t_s - t0 > analysis_s) break;
        window.push_back(&s);
        if (truth_at(truth, s.t_s + fallback_s, g, hint)) {
            true_ss += g.squaredNorm();
            ++true_n;
        }
    }
    if (true_n == 0 || std::sqrt(true_ss / static_cast<double>(true_n)) < min_rate_rms_dps) return r;
    double best = fallback_s, best_c = -std::numeric_limits<double>::infinity();
    for (double lag = -max_lag_s; lag <= max_lag_s + 1e-12; lag += 0.010) {
        const double c = correlation(window, truth, fallback_s + lag);
        if (c > best_c) best_c = c, best = fallback_s + lag;
    }
    const double coarse = best;
    for (int k = -10; k <= 10; ++k) {
        const double c = correlation(window, truth, coarse + 0.001 * k);
        if (c > best_c) best_c = c, best = coarse + 0.001 * k;
    }
    r.offset_s = best;
    r.corr = best_c;
    r.from_correlation = true;
    return r;
}

ImuSeries shift_time(const ImuSeries& imu, double offset_s) {
    ImuSeries out = imu;
    for (auto& s : out.samples) s.t_s += offset_s;
    return out;
}

}  // namespace emu::host
