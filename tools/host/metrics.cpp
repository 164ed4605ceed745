#include "tools/host/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "tools/host/csv.hpp"
#include "tools/host/json_number.hpp"
#include "tools/host/quat.hpp"

namespace emu::host {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

TruthSeries read_truth_csv(const std::string& path) { return truth_series(read_csv(path)); }

void append_truth_row(TruthSeries& s, const std::string& path, std::size_t k, double t_s, const double q_wxyz[4]) {
    if (!std::isfinite(t_s)) throw CsvError(fmt::format("{}: data row {}: t_s is not a number", path, k + 1));
    if (!s.t_s.empty() && !(t_s > s.t_s.back()))
        throw CsvError(fmt::format("{}: data row {}: t_s={} does not increase (previous {})", path, k + 1, t_s,
                                   s.t_s.back()));
    const Eigen::Quaterniond q(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]);
    const bool ok = q.coeffs().allFinite() && std::abs(q.norm() - 1.0) < 1e-2;
    if (q.coeffs().allFinite() && !ok)
        throw CsvError(fmt::format("{}: data row {}: |q| = {}, expected a unit quaternion", path, k + 1, q.norm()));
    s.t_s.push_back(t_s);
    s.q_nb.push_back(ok ? q.normalized() : Eigen::Quaterniond::Identity());
    s.valid.push_back(ok);
}

TruthSeries truth_series(const CsvTable& t) {
    const std::size_t it = t.column("t_s"), iw = t.column("qw"), ix = t.column("qx"), iy = t.column("qy"),
                      iz = t.column("qz");
    TruthSeries s;
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const auto& r = t.rows[k];
        const double q[4] = {r[iw], r[ix], r[iy], r[iz]};
        append_truth_row(s, t.path, k, r[it], q);
    }
    return s;
}

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
    const std::size_t n = std::min(a.size(), b.size());
    if (n < 2) return kNaN;
    double ma = 0, mb = 0;
    for (std::size_t i = 0; i < n; ++i) ma += a[i], mb += b[i];
    ma /= n;
    mb /= n;
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < n; ++i) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
    }
    // A constant series (to rounding) has no correlation.
    if (saa <= 1e-24 * n || sbb <= 1e-24 * n) return kNaN;
    return sab / std::sqrt(saa * sbb);
}

AngleStats angle_stats(const std::vector<double>& est_deg, const std::vector<double>& true_deg) {
    AngleStats s;
    const std::size_t n = std::min(est_deg.size(), true_deg.size());
    if (n == 0) return AngleStats{kNaN, kNaN, kNaN, kNaN};
    double se = 0, st = 0, mx = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double e = quat::wrap_deg(est_deg[i] - true_deg[i]);
        se += e * e;
        st += true_deg[i] * true_deg[i];
        mx = std::max(mx, std::abs(e));
    }
    s.corr = pearson(est_deg, true_deg);
    s.rmse_deg = std::sqrt(se / n);
    s.rel_rms_pct = st > 0 ? 100.0 * std::sqrt(se / st) : kNaN;
    s.max_err_deg = mx;
    return s;
}

double inclination_error_deg(const Eigen::Quaterniond& q_est, const Eigen::Quaterniond& q_true) {
    return quat::angle_between(quat::down_in_body(q_est), quat::down_in_body(q_true)) * quat::kDegPerRad;
}

OrientationScorer::OrientationScorer(const TruthSeries& truth, double from_s, std::size_t expected)
    : truth_(truth), from_s_(from_s) {
    // At most one of each per estimate: one allocation each, not a doubling's two at once.
    for (auto* v : {&er_, &tr_, &ep_, &tp_}) v->reserve(expected);
}

void OrientationScorer::add(const OrientationSample& e) {
    if (added_++ == 0) first_t_s_ = e.t_s;
    last_t_s_ = e.t_s;
    const TruthSeries& truth = truth_;
    if (e.t_s < from_s_ || truth.t_s.empty()) return;
    if (e.t_s < truth.t_s.front() || e.t_s > truth.t_s.back()) return;
    std::size_t& j = j_;
    while (j + 1 < truth.t_s.size() && truth.t_s[j + 1] <= e.t_s) ++j;
    Eigen::Quaterniond qt;
    if (truth.t_s[j] == e.t_s) {
        if (!truth.valid[j]) return;
        qt = truth.q_nb[j];
    } else {
        if (j + 1 >= truth.t_s.size() || !truth.valid[j] || !truth.valid[j + 1]) return;
        const double s = (e.t_s - truth.t_s[j]) / (truth.t_s[j + 1] - truth.t_s[j]);
        qt = quat::nlerp(truth.q_nb[j], truth.q_nb[j + 1], s);
    }
    const Eigen::Vector3d ee = quat::to_euler(e.q_nb) * quat::kDegPerRad;
    const Eigen::Vector3d et = quat::to_euler(qt) * quat::kDegPerRad;
    er_.push_back(ee.x());
    tr_.push_back(et.x());
    ep_.push_back(ee.y());
    tp_.push_back(et.y());
    const double inc = inclination_error_deg(e.q_nb, qt);
    si_ += inc * inc;
    mi_ = std::max(mi_, inc);
}

OrientationScore OrientationScorer::finish() const {
    const TruthSeries& truth = truth_;
    if (er_.empty())
        throw std::invalid_argument(fmt::format(
            "score: no estimate overlaps the truth (estimates {:.3f}..{:.3f} s, truth {:.3f}..{:.3f} s, from {:.3f} s)",
            added_ == 0 ? kNaN : first_t_s_, added_ == 0 ? kNaN : last_t_s_,
            truth.t_s.empty() ? kNaN : truth.t_s.front(), truth.t_s.empty() ? kNaN : truth.t_s.back(),
            from_s_ < -1e299 ? 0.0 : from_s_));
    OrientationScore s;
    s.samples = er_.size();
    s.roll = angle_stats(er_, tr_);
    s.pitch = angle_stats(ep_, tp_);
    s.inclination_rmse_deg = std::sqrt(si_ / er_.size());
    s.inclination_max_deg = mi_;
    return s;
}

OrientationScore score_orientation(const std::vector<OrientationSample>& est, const TruthSeries& truth, double from_s) {
    OrientationScorer scorer(truth, from_s, est.size());
    for (const auto& e : est) scorer.add(e);
    return scorer.finish();
}

nlohmann::ordered_json score_json(const OrientationScore& s) {
    auto angle = [](const AngleStats& a) {
        nlohmann::ordered_json j;
        j["corr"] = number_or_null(a.corr);
        j["rel_rms_pct"] = number_or_null(a.rel_rms_pct);
        j["rmse_deg"] = number_or_null(a.rmse_deg);
        j["max_err_deg"] = number_or_null(a.max_err_deg);
        return j;
    };
    nlohmann::ordered_json j;
    j["samples"] = s.samples;
    j["orientation"]["roll"] = angle(s.roll);
    j["orientation"]["pitch"] = angle(s.pitch);
    j["orientation"]["inclination_rmse_deg"] = number_or_null(s.inclination_rmse_deg);
    j["orientation"]["inclination_max_deg"] = number_or_null(s.inclination_max_deg);
    return j;
}

}  // namespace emu::host
