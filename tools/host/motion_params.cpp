#include "tools/host/motion_params.hpp"

#include "tools/host/orientation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "tools/host/csv.hpp"
#include "tools/host/csv_out.hpp"

namespace emu::host {

namespace {

constexpr double kTimeTol_s = 1e-6;  // slack when matching times of different files

using Vec3 = Eigen::Vector3d;

// Trapezoidal rule: the integral of a piecewise-linear signal through the samples.
Vec3 trapezoid(const Vec3& y0, const Vec3& y1, double dt) { return 0.5 * (y0 + y1) * dt; }

void check_increasing(const std::vector<double>& t, const std::string& what) {
    for (std::size_t i = 1; i < t.size(); ++i)
        if (!(t[i] > t[i - 1]))
            throw std::invalid_argument(fmt::format("{}: sample {}: t_s {:.6f} does not increase (previous {:.6f})",
                                                    what, i, t[i], t[i - 1]));
}

// Attitude at time t by slerp between the bracketing samples; `j` is a cursor that only moves
// forward (the IMU times increase).
Eigen::Quaterniond attitude_at(const std::vector<AttitudeSample>& att, double t, std::size_t& j) {
    while (j + 1 < att.size() && att[j + 1].t_s <= t) ++j;
    if (j + 1 >= att.size() || t <= att[j].t_s) return att[j].q_nb;
    const double u = (t - att[j].t_s) / (att[j + 1].t_s - att[j].t_s);
    return att[j].q_nb.slerp(u, att[j + 1].q_nb);
}

// Velocity by trapezoidal integration of a over [i0, i1] from v(i0) = 0.
void integrate_velocity(const std::vector<double>& t, const std::vector<Vec3>& a, std::size_t i0, std::size_t i1,
                        std::vector<Vec3>& v) {
    v[i0].setZero();
    for (std::size_t i = i0 + 1; i <= i1; ++i) v[i] = v[i - 1] + trapezoid(a[i - 1], a[i], t[i] - t[i - 1]);
}

// Drift subtraction (seed 2.5; Sabatini et al., IEEE TBME 52(3) 2005, seed ref [13]): the
// velocity is zero at both ends of a cycle, so what the integration left at the end is drift,
// assumed to have grown linearly in time (a constant acceleration error) and removed as a ramp.
void remove_linear_drift(const std::vector<double>& t, std::size_t i0, std::size_t i1, std::vector<Vec3>& v) {
    const Vec3 drift = v[i1];
    const double span = t[i1] - t[i0];
    if (span <= 0) return;
    for (std::size_t i = i0; i <= i1; ++i) v[i] -= drift * ((t[i] - t[i0]) / span);
}

std::vector<Vec3> positions(const std::vector<double>& t, const std::vector<Vec3>& v) {
    std::vector<Vec3> p(v.size(), Vec3::Zero());
    for (std::size_t i = 1; i < v.size(); ++i) p[i] = p[i - 1] + trapezoid(v[i - 1], v[i], t[i] - t[i - 1]);
    return p;
}

// Linear interpolation of the truth at time t (cursor j moves forward only).
TruthMotion truth_at(const std::vector<TruthMotion>& tr, double t, std::size_t& j) {
    while (j + 1 < tr.size() && tr[j + 1].t_s <= t) ++j;
    if (j + 1 >= tr.size() || t <= tr[j].t_s) return tr[j];
    const double u = (t - tr[j].t_s) / (tr[j + 1].t_s - tr[j].t_s);
    TruthMotion m;
    m.t_s = t;
    m.vel_n_mps = (1 - u) * tr[j].vel_n_mps + u * tr[j + 1].vel_n_mps;
    m.pos_n_m = (1 - u) * tr[j].pos_n_m + u * tr[j + 1].pos_n_m;
    return m;
}

nlohmann::json rmse_or_null(double sum_sq, std::size_t n) {
    if (n == 0) return nullptr;
    return std::sqrt(sum_sq / static_cast<double>(n));
}

}  // namespace

MotionMethod parse_motion_method(const std::string& name) {
    if (name == "rest") return MotionMethod::rest;
    if (name == "window") return MotionMethod::window;
    if (name == "integrate") return MotionMethod::integrate;
    throw std::invalid_argument(fmt::format("motion method '{}': expected rest, window or integrate", name));
}

const char* motion_method_name(MotionMethod m) {
    switch (m) {
        case MotionMethod::rest: return "rest";
        case MotionMethod::window: return "window";
        case MotionMethod::integrate: return "integrate";
    }
    return "?";
}

std::vector<AttitudeSample> read_attitude_csv(const std::string& path) {
    // orientation.csv's reader (columns by name, unit quaternions, increasing time) serves
    // truth.csv as well: the same t_s, qw, qx, qy, qz.
    std::vector<AttitudeSample> out = read_orientation_csv(path);
    if (out.empty()) throw CsvError(fmt::format("{}: no data rows (expected t_s,qw,qx,qy,qz)", path));
    return out;
}

std::vector<std::pair<std::size_t, std::size_t>> detect_rest(const ImuSeries& imu, const std::vector<Vec3>& a_n,
                                                             const MotionOptions& o) {
    const auto& s = imu.samples;
    const std::size_t n = s.size();
    if (a_n.size() != n) throw std::invalid_argument("detect_rest: one acceleration per IMU sample expected");
    std::vector<double> rate(n), dev(n);
    for (std::size_t i = 0; i < n; ++i) {
        rate[i] = s[i].gyro_dps.norm();
        dev[i] = a_n[i].norm();
    }
    std::vector<bool> still(n, false);
    const double half = 0.5 * o.rest_window_s;
    std::size_t lo = 0, hi = 0;  // the centred window [lo, hi)
    for (std::size_t i = 0; i < n; ++i) {
        while (s[lo].t_s < s[i].t_s - half - kTimeTol_s) ++lo;
        if (hi < i + 1) hi = i + 1;
        while (hi < n && s[hi].t_s <= s[i].t_s + half + kTimeTol_s) ++hi;
        double sum = 0, worst = 0;
        for (std::size_t j = lo; j < hi; ++j) {
            sum += rate[j];
            worst = std::max(worst, dev[j]);
        }
        still[i] = sum / static_cast<double>(hi - lo) < o.rest_gyro_dps && worst < o.rest_accel_mps2;
    }
    std::vector<std::pair<std::size_t, std::size_t>> rests;
    for (std::size_t i = 0; i < n;) {
        if (!still[i]) {
            ++i;
            continue;
        }
        std::size_t j = i;
        while (j + 1 < n && still[j + 1]) ++j;
        if (s[j].t_s - s[i].t_s >= o.rest_min_s - kTimeTol_s) rests.emplace_back(i, j);
        i = j + 1;
    }
    return rests;
}

std::vector<WindowMotion> window_motion(const std::vector<double>& t, const std::vector<Vec3>& a, double window_s,
                                        double hop_s) {
    if (!(window_s > 0) || !(hop_s > 0)) throw std::invalid_argument("window_s and hop_s must be positive");
    std::vector<WindowMotion> out;
    if (t.size() < 2) return out;
    std::size_t i0 = 0;
    for (long k = 0;; ++k) {
        const double start = t.front() + static_cast<double>(k) * hop_s;
        if (start + window_s > t.back() + kTimeTol_s) break;
        while (i0 < t.size() && t[i0] < start - kTimeTol_s) ++i0;
        Vec3 v = Vec3::Zero(), p = Vec3::Zero();
        std::size_t i = i0;
        while (i + 1 < t.size() && t[i + 1] <= start + window_s + kTimeTol_s) {
            const double dt = t[i + 1] - t[i];
            const Vec3 v1 = v + trapezoid(a[i], a[i + 1], dt);
            p += trapezoid(v, v1, dt);
            v = v1;
            ++i;
        }
        out.push_back({t[i0], t[i], v, p});
    }
    return out;
}

std::vector<MotionSample> motion_parameters(const ImuSeries& imu, const std::vector<AttitudeSample>& att,
                                            const MotionOptions& o) {
    if (att.empty()) throw std::invalid_argument("motion: no orientation samples");
    ImuSeries inside;  // the IMU samples the attitude covers
    inside.samples.reserve(imu.samples.size());  // one allocation, not a doubling's two at once
    for (const auto& s : imu.samples)
        if (s.t_s >= att.front().t_s - kTimeTol_s && s.t_s <= att.back().t_s + kTimeTol_s) inside.samples.push_back(s);
    if (inside.samples.size() < 2)
        throw std::invalid_argument(fmt::format(
            "motion: the IMU samples ({} of them, t_s {:.3f}..{:.3f}) and the orientation (t_s {:.3f}..{:.3f}) overlap "
            "in fewer than 2 samples",
            imu.samples.size(), imu.samples.empty() ? 0.0 : imu.samples.front().t_s,
            imu.samples.empty() ? 0.0 : imu.samples.back().t_s, att.front().t_s, att.back().t_s));
    const auto& s = inside.samples;
    const std::size_t n = s.size();
    std::vector<double> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i] = s[i].t_s;
    check_increasing(t, "motion: imu");

    // a_N = g0·R_nb·f_B + g_N (docs/conventions.md, "Specific force and gravity").
    std::vector<Vec3> a(n);
    const Vec3 g_n(0, 0, o.g0_mps2);
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Quaterniond q = attitude_at(att, t[i], j);
        a[i] = o.g0_mps2 * (q * (o.body_from_sensor * s[i].accel_g)) + g_n;
    }

    const auto rests = detect_rest(inside, a, o);
    std::vector<MotionSample> out(n);
    for (std::size_t i = 0; i < n; ++i) {
        out[i].t_s = t[i];
        out[i].accel_n_mps2 = a[i];
    }
    for (const auto& r : rests)
        for (std::size_t i = r.first; i <= r.second; ++i) out[i].rest = true;

    std::vector<Vec3> v(n, Vec3::Zero());
    switch (o.method) {
        case MotionMethod::integrate: integrate_velocity(t, a, 0, n - 1, v); break;
        case MotionMethod::rest: {
            // Anchors where v = 0: the start (a recording starts at rest) and every rest
            // interval. Between two anchors the drift is removed; after the last one the
            // integration runs on uncorrected.
            std::size_t from = 0;  // last sample known to be at rest
            for (const auto& r : rests) {
                if (r.first > from) {
                    integrate_velocity(t, a, from, r.first, v);
                    remove_linear_drift(t, from, r.first, v);
                }
                for (std::size_t i = r.first; i <= r.second; ++i) v[i].setZero();
                from = r.second;
            }
            if (from + 1 < n) integrate_velocity(t, a, from, n - 1, v);
            break;
        }
        case MotionMethod::window: {
            // Each sample takes the window it is most central in: window k starts at
            // t0 + k·hop and serves [start + (W − hop)/2, start + (W + hop)/2) (the first
            // window also serves its first quarter). v and p are the motion since that
            // window's start, where they are reset to zero (seed 2.5).
            if (!(o.window_s > 0) || !(o.hop_s > 0) || o.hop_s > o.window_s)
                throw std::invalid_argument("motion: expected 0 < hop_s <= window_s");
            const double lead = 0.5 * (o.window_s - o.hop_s);
            std::size_t i0 = 0;  // first sample of the current window
            long current = -1;
            Vec3 vw = Vec3::Zero(), pw = Vec3::Zero();
            std::size_t at = 0;  // the sample vw, pw belong to
            for (std::size_t i = 0; i < n; ++i) {
                const long k = std::max(0L, static_cast<long>(std::floor((t[i] - t[0] - lead) / o.hop_s + 1e-9)));
                if (k != current) {
                    current = k;
                    const double start = t[0] + static_cast<double>(k) * o.hop_s;
                    while (i0 < n && t[i0] < start - kTimeTol_s) ++i0;
                    vw.setZero();
                    pw.setZero();
                    at = i0;
                }
                for (; at < i; ++at) {
                    const double dt = t[at + 1] - t[at];
                    const Vec3 v1 = vw + trapezoid(a[at], a[at + 1], dt);
                    pw += trapezoid(vw, v1, dt);
                    vw = v1;
                }
                out[i].vel_n_mps = vw;
                out[i].pos_n_m = pw;
            }
            return out;
        }
    }
    const std::vector<Vec3> p = positions(t, v);
    for (std::size_t i = 0; i < n; ++i) {
        out[i].vel_n_mps = v[i];
        out[i].pos_n_m = p[i];
    }
    return out;
}

void write_motion_csv(const std::string& path, const std::vector<MotionSample>& m) {
    CsvOut f(path);
    f.text("t_s,an_mps2,ae_mps2,ad_mps2,vn_mps,ve_mps,vd_mps,pn_m,pe_m,pd_m\n");
    for (const auto& x : m) {  // "%.6f" each
        f.fixed(x.t_s, 6);
        for (const Vec3* v : {&x.accel_n_mps2, &x.vel_n_mps, &x.pos_n_m})
            for (int i = 0; i < 3; ++i) {
                f.put(',');
                f.fixed((*v)[i], 6);
            }
        f.put('\n');
    }
    f.close();
}

std::vector<MotionSample> read_motion_csv(const std::string& path) {
    const CsvTable t = read_csv(path);
    const std::size_t c[10] = {t.column("t_s"),    t.column("an_mps2"), t.column("ae_mps2"), t.column("ad_mps2"),
                               t.column("vn_mps"), t.column("ve_mps"),  t.column("vd_mps"),  t.column("pn_m"),
                               t.column("pe_m"),   t.column("pd_m")};
    std::vector<MotionSample> out;
    out.reserve(t.rows.size());
    for (const auto& r : t.rows) {
        MotionSample m;
        m.t_s = r[c[0]];
        m.accel_n_mps2 = Vec3(r[c[1]], r[c[2]], r[c[3]]);
        m.vel_n_mps = Vec3(r[c[4]], r[c[5]], r[c[6]]);
        m.pos_n_m = Vec3(r[c[7]], r[c[8]], r[c[9]]);
        out.push_back(m);
    }
    return out;
}

std::vector<TruthMotion> read_truth_motion_csv(const std::string& path) { return truth_motion(read_csv(path)); }

std::vector<TruthMotion> truth_motion(const CsvTable& t) {
    const std::string& path = t.path;
    const std::size_t c[7] = {t.column("t_s"),  t.column("vn_mps"), t.column("ve_mps"), t.column("vd_mps"),
                              t.column("pn_m"), t.column("pe_m"),   t.column("pd_m")};
    std::vector<TruthMotion> out;
    out.reserve(t.rows.size());
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
        const auto& r = t.rows[i];
        TruthMotion m;
        m.t_s = r[c[0]];
        m.vel_n_mps = Vec3(r[c[1]], r[c[2]], r[c[3]]);
        m.pos_n_m = Vec3(r[c[4]], r[c[5]], r[c[6]]);
        if (!out.empty() && !(m.t_s > out.back().t_s))
            throw CsvError(fmt::format("{}: data row {}: t_s {:.6f} does not increase", path, i + 1, m.t_s));
        out.push_back(m);
    }
    if (out.empty()) throw CsvError(fmt::format("{}: no data rows", path));
    return out;
}

nlohmann::json score_motion(const std::vector<MotionSample>& m, const std::vector<TruthMotion>& truth,
                            const MotionOptions& o) {
    if (truth.empty()) throw std::invalid_argument("score_motion: empty truth");
    // Only the estimate's samples the truth covers take part.
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < m.size(); ++i)
        if (m[i].t_s >= truth.front().t_s - kTimeTol_s && m[i].t_s <= truth.back().t_s + kTimeTol_s) idx.push_back(i);
    std::vector<TruthMotion> tr(idx.size());
    {
        std::size_t j = 0;
        for (std::size_t k = 0; k < idx.size(); ++k) tr[k] = truth_at(truth, m[idx[k]].t_s, j);
    }
    nlohmann::json r;
    r["method"] = motion_method_name(o.method);
    r["samples"] = idx.size();

    // Continuous velocity and displacement, |error| as a 3-D vector.
    double sv = 0, sp = 0;
    std::size_t n_rest = 0;
    for (std::size_t k = 0; k < idx.size(); ++k) {
        sv += (m[idx[k]].vel_n_mps - tr[k].vel_n_mps).squaredNorm();
        sp += (m[idx[k]].pos_n_m - tr[k].pos_n_m).squaredNorm();
        if (m[idx[k]].rest) ++n_rest;
    }
    r["velocity_rmse_mps"] = rmse_or_null(sv, idx.size());
    r["displacement_rmse_m"] = rmse_or_null(sp, idx.size());
    r["rest_fraction"] = idx.empty() ? nlohmann::json(nullptr) : nlohmann::json(double(n_rest) / double(idx.size()));

    // Windowed integration against the truth's motion within the same window.
    std::vector<double> t(idx.size());
    std::vector<Vec3> a(idx.size());
    for (std::size_t k = 0; k < idx.size(); ++k) {
        t[k] = m[idx[k]].t_s;
        a[k] = m[idx[k]].accel_n_mps2;
    }
    const auto windows = window_motion(t, a, o.window_s, o.hop_s);
    double swv = 0, swp = 0;
    {
        std::size_t j0 = 0, j1 = 0;
        for (const auto& w : windows) {
            const TruthMotion a0 = truth_at(truth, w.t0_s, j0), a1 = truth_at(truth, w.t1_s, j1);
            const Vec3 dv = a1.vel_n_mps - a0.vel_n_mps;
            const Vec3 dp = a1.pos_n_m - a0.pos_n_m - a0.vel_n_mps * (w.t1_s - w.t0_s);
            swv += (w.dv_n_mps - dv).squaredNorm();
            swp += (w.dp_n_m - dp).squaredNorm();
        }
    }
    r["windows"] = windows.size();
    r["window_velocity_rmse_mps"] = rmse_or_null(swv, windows.size());
    r["window_displacement_rmse_m"] = rmse_or_null(swp, windows.size());

    // Cycles: from the end of one rest to the start of the next (a stride, an arm swing).
    double sc = 0, len = 0, len_true = 0;
    std::size_t cycles = 0;
    std::size_t last_rest_end = idx.size();  // none yet
    for (std::size_t k = 0; k < idx.size(); ++k) {
        const bool rest = m[idx[k]].rest;
        const bool prev_rest = k > 0 && m[idx[k - 1]].rest;
        if (!rest && prev_rest) last_rest_end = k - 1;
        if (rest && !prev_rest && k > 0 && last_rest_end < idx.size()) {
            const std::size_t a0 = last_rest_end;
            const Vec3 de = m[idx[k]].pos_n_m - m[idx[a0]].pos_n_m;
            const Vec3 dt = tr[k].pos_n_m - tr[a0].pos_n_m;
            sc += (de - dt).squaredNorm();
            len += de.head<2>().norm();
            len_true += dt.head<2>().norm();
            ++cycles;
        }
    }
    r["cycles"] = cycles;
    r["cycle_displacement_rmse_m"] = rmse_or_null(sc, cycles);
    r["cycle_length_mean_m"] = cycles ? nlohmann::json(len / double(cycles)) : nlohmann::json(nullptr);
    r["cycle_length_true_mean_m"] = cycles ? nlohmann::json(len_true / double(cycles)) : nlohmann::json(nullptr);
    return nlohmann::json{{"motion", r}};
}

}  // namespace emu::host
