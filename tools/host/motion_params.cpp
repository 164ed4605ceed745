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

// Velocity by trapezoidal integration of the acceleration over [i0, i1] from v(i0) = 0, in
// the samples themselves (t_s and accel_n_mps2 set).
void integrate_velocity(std::vector<MotionSample>& m, std::size_t i0, std::size_t i1) {
    m[i0].vel_n_mps.setZero();
    for (std::size_t i = i0 + 1; i <= i1; ++i)
        m[i].vel_n_mps = m[i - 1].vel_n_mps + trapezoid(m[i - 1].accel_n_mps2, m[i].accel_n_mps2, m[i].t_s - m[i - 1].t_s);
}

// Drift subtraction (seed 2.5; Sabatini et al., IEEE TBME 52(3) 2005, seed ref [13]): the
// velocity is zero at both ends of a cycle, so what the integration left at the end is drift,
// assumed to have grown linearly in time (a constant acceleration error) and removed as a ramp.
void remove_linear_drift(std::vector<MotionSample>& m, std::size_t i0, std::size_t i1) {
    const Vec3 drift = m[i1].vel_n_mps;
    const double span = m[i1].t_s - m[i0].t_s;
    if (span <= 0) return;
    for (std::size_t i = i0; i <= i1; ++i) m[i].vel_n_mps -= drift * ((m[i].t_s - m[i0].t_s) / span);
}

// Displacement by trapezoidal integration of the velocity from the first sample.
void positions(std::vector<MotionSample>& m) {
    if (m.empty()) return;
    m[0].pos_n_m.setZero();
    for (std::size_t i = 1; i < m.size(); ++i)
        m[i].pos_n_m = m[i - 1].pos_n_m + trapezoid(m[i - 1].vel_n_mps, m[i].vel_n_mps, m[i].t_s - m[i - 1].t_s);
}

// The rest detector of detect_rest on the samples' times, |ω| and a_N.
std::vector<std::pair<std::size_t, std::size_t>> rests_of(const std::vector<double>& t, const std::vector<double>& rate,
                                                          const std::vector<Vec3>& a_n, const MotionOptions& o) {
    const std::size_t n = t.size();
    std::vector<double> dev(n);
    for (std::size_t i = 0; i < n; ++i) dev[i] = a_n[i].norm();
    std::vector<bool> still(n, false);
    const double half = 0.5 * o.rest_window_s;
    std::size_t lo = 0, hi = 0;  // the centred window [lo, hi)
    for (std::size_t i = 0; i < n; ++i) {
        while (t[lo] < t[i] - half - kTimeTol_s) ++lo;
        if (hi < i + 1) hi = i + 1;
        while (hi < n && t[hi] <= t[i] + half + kTimeTol_s) ++hi;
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
        if (t[j] - t[i] >= o.rest_min_s - kTimeTol_s) rests.emplace_back(i, j);
        i = j + 1;
    }
    return rests;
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
    std::vector<double> t(n), rate(n);
    for (std::size_t i = 0; i < n; ++i) {
        t[i] = s[i].t_s;
        rate[i] = s[i].gyro_dps.norm();
    }
    return rests_of(t, rate, a_n, o);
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

MotionInput motion_input(const ImuSeries& imu, const std::vector<AttitudeSample>& att, const MotionOptions& o) {
    if (att.empty()) throw std::invalid_argument("motion: no orientation samples");
    // The IMU samples the attitude covers, counted first: one allocation of each column.
    const auto inside = [&](const ImuSample& s) {
        return s.t_s >= att.front().t_s - kTimeTol_s && s.t_s <= att.back().t_s + kTimeTol_s;
    };
    std::size_t n = 0;
    for (const auto& s : imu.samples) n += inside(s) ? 1 : 0;
    if (n < 2)
        throw std::invalid_argument(fmt::format(
            "motion: the IMU samples ({} of them, t_s {:.3f}..{:.3f}) and the orientation (t_s {:.3f}..{:.3f}) overlap "
            "in fewer than 2 samples",
            imu.samples.size(), imu.samples.empty() ? 0.0 : imu.samples.front().t_s,
            imu.samples.empty() ? 0.0 : imu.samples.back().t_s, att.front().t_s, att.back().t_s));
    MotionInput in;
    in.t_s.reserve(n);
    for (const auto& s : imu.samples)
        if (inside(s)) in.t_s.push_back(s.t_s);
    check_increasing(in.t_s, "motion: imu");

    // a_N = g0·R_nb·f_B + g_N (docs/conventions.md, "Specific force and gravity").
    in.rate_dps.reserve(n);
    in.accel_n_mps2.reserve(n);
    const Vec3 g_n(0, 0, o.g0_mps2);
    std::size_t j = 0, i = 0;
    for (const auto& s : imu.samples) {
        if (!inside(s)) continue;
        const Eigen::Quaterniond q = attitude_at(att, in.t_s[i++], j);
        in.accel_n_mps2.push_back(o.g0_mps2 * (q * (o.body_from_sensor * s.accel_g)) + g_n);
        in.rate_dps.push_back(s.gyro_dps.norm());
    }
    return in;
}

std::vector<MotionSample> motion_from_input(MotionInput&& in, const MotionOptions& o) {
    const std::size_t n = in.t_s.size();
    const auto rests = rests_of(in.t_s, in.rate_dps, in.accel_n_mps2, o);
    std::vector<double>().swap(in.rate_dps);  // `= {}` would keep the memory
    std::vector<MotionSample> out(n);
    for (std::size_t i = 0; i < n; ++i) {
        out[i].t_s = in.t_s[i];
        out[i].accel_n_mps2 = in.accel_n_mps2[i];
    }
    in = MotionInput{};  // all of it is in `out` now
    for (const auto& r : rests)
        for (std::size_t i = r.first; i <= r.second; ++i) out[i].rest = true;

    switch (o.method) {
        case MotionMethod::integrate: integrate_velocity(out, 0, n - 1); break;
        case MotionMethod::rest: {
            // Anchors where v = 0: the start (a recording starts at rest) and every rest
            // interval. Between two anchors the drift is removed; after the last one the
            // integration runs on uncorrected.
            std::size_t from = 0;  // last sample known to be at rest
            for (const auto& r : rests) {
                if (r.first > from) {
                    integrate_velocity(out, from, r.first);
                    remove_linear_drift(out, from, r.first);
                }
                for (std::size_t i = r.first; i <= r.second; ++i) out[i].vel_n_mps.setZero();
                from = r.second;
            }
            if (from + 1 < n) integrate_velocity(out, from, n - 1);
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
            const double t0 = out[0].t_s;
            std::size_t i0 = 0;  // first sample of the current window
            long current = -1;
            Vec3 vw = Vec3::Zero(), pw = Vec3::Zero();
            std::size_t at = 0;  // the sample vw, pw belong to
            for (std::size_t i = 0; i < n; ++i) {
                const long k = std::max(0L, static_cast<long>(std::floor((out[i].t_s - t0 - lead) / o.hop_s + 1e-9)));
                if (k != current) {
                    current = k;
                    const double start = t0 + static_cast<double>(k) * o.hop_s;
                    while (i0 < n && out[i0].t_s < start - kTimeTol_s) ++i0;
                    vw.setZero();
                    pw.setZero();
                    at = i0;
                }
                for (; at < i; ++at) {
                    const double dt = out[at + 1].t_s - out[at].t_s;
                    const Vec3 v1 = vw + trapezoid(out[at].accel_n_mps2, out[at + 1].accel_n_mps2, dt);
                    pw += trapezoid(vw, v1, dt);
                    vw = v1;
                }
                out[i].vel_n_mps = vw;
                out[i].pos_n_m = pw;
            }
            return out;
        }
    }
    positions(out);
    return out;
}

std::vector<MotionSample> motion_parameters(const ImuSeries& imu, const std::vector<AttitudeSample>& att,
                                            const MotionOptions& o) {
    return motion_from_input(motion_input(imu, att, o), o);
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
    nlohmann::json r;
    r["method"] = motion_method_name(o.method);
    r["samples"] = idx.size();

    // One pass over the scored samples with the truth interpolated at each (not held: 56 bytes
    // a sample): continuous velocity and displacement, |error| as a 3-D vector; and the cycles,
    // from the end of one rest to the start of the next (a stride, an arm swing).
    double sv = 0, sp = 0;
    std::size_t n_rest = 0;
    double sc = 0, len = 0, len_true = 0;
    std::size_t cycles = 0;
    std::size_t last_rest_end = idx.size();  // none yet
    TruthMotion tr_prev, tr_rest_end;       // the truth at sample k - 1 and at last_rest_end
    {
        std::size_t j = 0;
        for (std::size_t k = 0; k < idx.size(); ++k) {
            const TruthMotion tr = truth_at(truth, m[idx[k]].t_s, j);
            sv += (m[idx[k]].vel_n_mps - tr.vel_n_mps).squaredNorm();
            sp += (m[idx[k]].pos_n_m - tr.pos_n_m).squaredNorm();
            if (m[idx[k]].rest) ++n_rest;
            const bool rest = m[idx[k]].rest;
            const bool prev_rest = k > 0 && m[idx[k - 1]].rest;
            if (!rest && prev_rest) {
                last_rest_end = k - 1;
                tr_rest_end = tr_prev;
            }
            if (rest && !prev_rest && k > 0 && last_rest_end < idx.size()) {
                const std::size_t a0 = last_rest_end;
                const Vec3 de = m[idx[k]].pos_n_m - m[idx[a0]].pos_n_m;
                const Vec3 dt = tr.pos_n_m - tr_rest_end.pos_n_m;
                sc += (de - dt).squaredNorm();
                len += de.head<2>().norm();
                len_true += dt.head<2>().norm();
                ++cycles;
            }
            tr_prev = tr;
        }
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

    r["cycles"] = cycles;
    r["cycle_displacement_rmse_m"] = rmse_or_null(sc, cycles);
    r["cycle_length_mean_m"] = cycles ? nlohmann::json(len / double(cycles)) : nlohmann::json(nullptr);
    r["cycle_length_true_mean_m"] = cycles ? nlohmann::json(len_true / double(cycles)) : nlohmann::json(nullptr);
    return nlohmann::json{{"motion", r}};
}

}  // namespace emu::host
