#include "tools/host/output_file.hpp"
#include "tools/host/input_file.hpp"
#include "tools/host/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace emu::host {

// ---- cal.json ------------------------------------------------------------------------------

namespace {

Eigen::Vector3d read_vec(const nlohmann::json& j, const std::string& path, const std::string& key) {
    if (!j.is_array() || j.size() != 3)
        throw CalibrationError(fmt::format("{}: key '{}': expected three numbers [x, y, z]", path, key));
    Eigen::Vector3d v;
    for (int a = 0; a < 3; ++a) {
        if (!j[static_cast<std::size_t>(a)].is_number())
            throw CalibrationError(fmt::format("{}: key '{}': element {} is not a number", path, key, a));
        v[a] = j[static_cast<std::size_t>(a)].get<double>();
    }
    return v;
}

SensorCal read_part(const nlohmann::json& j, const std::string& path, const std::string& part, const char* offset_key) {
    if (!j.is_object()) throw CalibrationError(fmt::format("{}: key '{}': expected an object", path, part));
    SensorCal c;
    for (const auto& [k, v] : j.items()) {
        if (k == offset_key)
            c.offset = read_vec(v, path, part + "." + k);
        else if (k == "scale")
            c.scale = read_vec(v, path, part + "." + k);
        else
            throw CalibrationError(
                fmt::format("{}: unknown key '{}.{}': expected {} and scale (docs/decode.md)", path, part, k, offset_key));
    }
    for (int a = 0; a < 3; ++a)
        if (!(c.scale[a] > 0))
            throw CalibrationError(fmt::format("{}: key '{}.scale': {} is not a positive factor", path, part, c.scale[a]));
    return c;
}

nlohmann::ordered_json vec_json(const Eigen::Vector3d& v) { return nlohmann::ordered_json::array({v.x(), v.y(), v.z()}); }

}  // namespace

Calibration read_calibration(const std::string& path) {
    try {
        check_input_file(path, 64 * 1024, "a calibration file (JSON, written by emu calibrate)");
    } catch (const InputFileError& e) {
        throw CalibrationError(e.what());
    }
    std::ifstream f(path);
    if (!f) throw CalibrationError(fmt::format("{}: cannot open", path));
    nlohmann::json j;
    try {
        f >> j;
    } catch (const std::exception& e) {
        throw CalibrationError(fmt::format("{}: not valid JSON: {}", path, e.what()));
    }
    return calibration_from_json(j, path);
}

Calibration calibration_from_json(const nlohmann::json& j, const std::string& path) {
    if (!j.is_object()) throw CalibrationError(fmt::format("{}: expected a JSON object", path));
    Calibration c;
    for (const auto& [k, v] : j.items()) {
        if (k == "accel")
            c.accel = read_part(v, path, k, "offset_g");
        else if (k == "gyro")
            c.gyro = read_part(v, path, k, "offset_dps");
        else
            throw CalibrationError(fmt::format("{}: unknown key '{}': expected accel and/or gyro (docs/decode.md)", path, k));
    }
    return c;
}

nlohmann::ordered_json calibration_json(const Calibration& c) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    if (c.accel) j["accel"] = {{"offset_g", vec_json(c.accel->offset)}, {"scale", vec_json(c.accel->scale)}};
    if (c.gyro) j["gyro"] = {{"offset_dps", vec_json(c.gyro->offset)}, {"scale", vec_json(c.gyro->scale)}};
    return j;
}

void write_calibration(const std::string& path, const Calibration& c) {
    const nlohmann::ordered_json j = calibration_json(c);
    try {
        write_text_file(path, j.dump(2) + "\n");
    } catch (const std::runtime_error& e) {
        throw CalibrationError(e.what());
    }
}

ImuSeries apply_calibration(const ImuSeries& s, const Calibration& c) {
    ImuSeries out = s;  // t_s and the clipped bits as they were
    for (auto& x : out.samples) {
        if (c.accel) x.accel_g = c.accel->apply(x.accel_g);
        if (c.gyro) x.gyro_dps = c.gyro->apply(x.gyro_dps);
    }
    return out;
}

// ---- static stretches ----------------------------------------------------------------------

namespace {

// Contiguous blocks of rows: a time step over 1.5 typical steps is a gap.
struct Blocks {
    double dt = 0.01;
    std::vector<std::pair<std::size_t, std::size_t>> runs;
};

Blocks blocks(const ImuSeries& s) {
    Blocks b;
    const auto& x = s.samples;
    if (x.size() < 2) {
        if (!x.empty()) b.runs.emplace_back(0, x.size());
        return b;
    }
    std::vector<double> d;
    d.reserve(x.size() - 1);
    for (std::size_t i = 1; i < x.size(); ++i) d.push_back(x[i].t_s - x[i - 1].t_s);
    std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
    b.dt = d[d.size() / 2] > 0 ? d[d.size() / 2] : 0.01;
    std::size_t start = 0;
    for (std::size_t i = 1; i <= x.size(); ++i)
        if (i == x.size() || x[i].t_s - x[i - 1].t_s > 1.5 * b.dt) {
            b.runs.emplace_back(start, i);
            start = i;
        }
    return b;
}

// Prefix sums of the six channels and their squares, for window means and deviations.
struct Prefix {
    std::vector<std::array<double, 12>> p;
    explicit Prefix(const ImuSeries& s) : p(s.samples.size() + 1) {
        p[0].fill(0);
        for (std::size_t i = 0; i < s.samples.size(); ++i) {
            const auto& x = s.samples[i];
            p[i + 1] = p[i];
            for (int a = 0; a < 3; ++a) {
                p[i + 1][a] += x.accel_g[a];
                p[i + 1][3 + a] += x.gyro_dps[a];
                p[i + 1][6 + a] += x.accel_g[a] * x.accel_g[a];
                p[i + 1][9 + a] += x.gyro_dps[a] * x.gyro_dps[a];
            }
        }
    }
    double mean(std::size_t b, std::size_t e, int ch) const { return (p[e][ch] - p[b][ch]) / static_cast<double>(e - b); }
    double sd(std::size_t b, std::size_t e, int ch) const {
        const double m = mean(b, e, ch);
        const double v = (p[e][6 + ch] - p[b][6 + ch]) / static_cast<double>(e - b) - m * m;
        return v > 0 ? std::sqrt(v) : 0.0;
    }
};

Stretch make_stretch(const ImuSeries& s, const Prefix& px, std::size_t b, std::size_t e) {
    Stretch st;
    st.begin = b;
    st.end = e;
    st.t0_s = s.samples[b].t_s;
    st.t1_s = s.samples[e - 1].t_s;
    for (int a = 0; a < 3; ++a) {
        st.accel_mean[a] = px.mean(b, e, a);
        st.gyro_mean[a] = px.mean(b, e, 3 + a);
        st.accel_std[a] = px.sd(b, e, a);
        st.gyro_std[a] = px.sd(b, e, 3 + a);
    }
    return st;
}

// The mask from the blocks and prefix sums a caller already has.
std::vector<bool> static_mask(const ImuSeries& s, const StaticOptions& o, const Blocks& bl, const Prefix& px) {
    std::vector<bool> m(s.samples.size(), false);
    const std::size_t w = std::max<std::size_t>(3, static_cast<std::size_t>(std::lround(o.window_s / bl.dt)));
    for (const auto& [b, e] : bl.runs) {
        if (e - b < w) continue;
        for (std::size_t j = b + w / 2; j + (w - w / 2) <= e; ++j) {
            const std::size_t wb = j - w / 2, we = wb + w;
            bool ok = true;
            for (int a = 0; a < 3 && ok; ++a)
                ok = px.sd(wb, we, a) < o.accel_std_g && px.sd(wb, we, 3 + a) < o.gyro_std_dps &&
                     std::abs(px.mean(wb, we, 3 + a)) < o.gyro_max_dps;
            m[j] = ok;
        }
    }
    return m;
}

}  // namespace

std::vector<bool> static_mask(const ImuSeries& s, const StaticOptions& o) {
    return static_mask(s, o, blocks(s), Prefix(s));
}

std::vector<Stretch> find_static(const ImuSeries& s, const StaticOptions& o) {
    std::vector<Stretch> out;
    const Blocks bl = blocks(s);
    const Prefix px(s);
    const std::vector<bool> m = static_mask(s, o, bl, px);
    const auto& x = s.samples;
    for (const auto& [bb, be] : bl.runs) {
        for (std::size_t i = bb; i < be;) {
            if (!m[i]) {
                ++i;
                continue;
            }
            std::size_t j = i;
            while (j < be && m[j]) ++j;
            // Trim the ends by time (transitions, and the half window the test reaches into them).
            const double t0 = x[i].t_s + o.trim_s, t1 = x[j - 1].t_s - o.trim_s;
            std::size_t b = i, e = j;
            while (b < e && x[b].t_s < t0 - 1e-9) ++b;
            while (e > b && x[e - 1].t_s > t1 + 1e-9) --e;
            if (e > b + 1 && x[e - 1].t_s - x[b].t_s >= o.min_duration_s - 1e-9) out.push_back(make_stretch(s, px, b, e));
            i = j;
        }
    }
    return out;
}

// ---- accelerometer -------------------------------------------------------------------------

namespace {
const char* const kOrientation[6] = {"+x (x up)", "-x (x down)", "+y (y up)", "-y (y down)", "+z (z up)", "-z (z down)"};
}

AccelCalResult calibrate_accel(const ImuSeries& s, const AccelCalOptions& o) {
    AccelCalResult r;
    if (s.samples.size() < 2) throw CalibrationError("accelerometer calibration: the series has no samples");
    r.statics = find_static(s, o.statics);
    if (r.statics.empty())
        throw CalibrationError(fmt::format(
            "accelerometer calibration: no static stretch found (needs {} s or more with accelerometer SD < {} g and "
            "gyro SD < {} deg/s); the six orientations of the seed's section 5.2 must each be held still",
            o.statics.min_duration_s + 2 * o.statics.trim_s, o.statics.accel_std_g, o.statics.gyro_std_dps));
    std::array<int, 6> pick;
    pick.fill(-1);
    for (std::size_t i = 0; i < r.statics.size(); ++i) {
        const Eigen::Vector3d& m = r.statics[i].accel_mean;
        int a = 0;
        m.cwiseAbs().maxCoeff(&a);
        if (std::abs(m[a]) < o.min_main_g) continue;
        bool aligned = true;
        for (int b = 0; b < 3; ++b)
            if (b != a && std::abs(m[b]) > o.max_cross_g) aligned = false;
        if (!aligned) continue;
        const int k = 2 * a + (m[a] > 0 ? 0 : 1);
        if (pick[k] < 0 || r.statics[i].samples() > r.statics[static_cast<std::size_t>(pick[k])].samples())
            pick[k] = static_cast<int>(i);
    }
    std::string missing, found;
    for (int k = 0; k < 6; ++k) {
        if (pick[k] < 0)
            missing += (missing.empty() ? "" : ", ") + std::string(kOrientation[k]);
        else
            found += (found.empty() ? "" : ", ") + std::string(kOrientation[k]);
    }
    if (!missing.empty())
        throw CalibrationError(fmt::format(
            "accelerometer calibration: no static stretch with {} (found: {}; {} static stretches in all). The seed's "
            "section 5.2 needs all six: each axis along +g and along -g, held still for a few seconds",
            missing, found.empty() ? "none aligned with an axis" : found, r.statics.size()));
    for (int a = 0; a < 3; ++a) {
        r.used[static_cast<std::size_t>(2 * a)] = r.statics[static_cast<std::size_t>(pick[2 * a])];
        r.used[static_cast<std::size_t>(2 * a + 1)] = r.statics[static_cast<std::size_t>(pick[2 * a + 1])];
        const double up = r.used[static_cast<std::size_t>(2 * a)].accel_mean[a];
        const double down = r.used[static_cast<std::size_t>(2 * a + 1)].accel_mean[a];
        r.cal.offset[a] = (up + down) / 2;
        r.cal.scale[a] = 2 / (up - down);
    }
    return r;
}

// ---- gyro ----------------------------------------------------------------------------------

namespace {

// Turning points of x with hysteresis h: a maximum is confirmed once x falls h below it,
// a minimum once it rises h above it. The start is not a turning point.
std::vector<std::size_t> turning_points(const std::vector<double>& x, double h) {
    std::vector<std::size_t> tp;
    if (x.empty()) return tp;
    int state = 0;  // 0 unknown, +1 rising (tracking a maximum), -1 falling
    std::size_t hi = 0, lo = 0, cand = 0;
    for (std::size_t i = 1; i < x.size(); ++i) {
        if (state == 0) {
            if (x[i] > x[hi]) hi = i;
            if (x[i] < x[lo]) lo = i;
            if (x[i] - x[lo] > h) {
                state = 1;
                cand = i;
            } else if (x[hi] - x[i] > h) {
                state = -1;
                cand = i;
            }
        } else if (state == 1) {
            if (x[i] > x[cand]) cand = i;
            else if (x[cand] - x[i] > h) {
                tp.push_back(cand);
                state = -1;
                cand = i;
            }
        } else {
            if (x[i] < x[cand]) cand = i;
            else if (x[i] - x[cand] > h) {
                tp.push_back(cand);
                state = 1;
                cand = i;
            }
        }
    }
    return tp;
}

// The extreme value near turning point i, from the parabola through i-1, i, i+1 (equal steps):
// the samples miss a 0.5 Hz peak by up to A (1 - cos(pi f / fs)) = 1.2e-4 A at 100 Hz.
double peak(const std::vector<double>& x, std::size_t i) {
    if (i == 0 || i + 1 >= x.size()) return x[i];
    const double a = x[i - 1], b = x[i], c = x[i + 1], den = a - 2 * b + c;
    if (den == 0) return b;
    const double d = 0.5 * (a - c) / den;
    return std::abs(d) <= 1 ? b - 0.25 * (a - c) * d : b;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int axis_index(char c) { return c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1; }

}  // namespace

GyroCalResult calibrate_gyro(const ImuSeries& s, const GyroCalOptions& o) {
    GyroCalResult r;
    if (s.samples.size() < 2) throw CalibrationError("gyro calibration: the series has no samples");
    for (char c : o.axes)
        if (axis_index(c) < 0) throw CalibrationError(fmt::format("gyro calibration: axes '{}': use x, y and z", o.axes));
    const int modes = (o.known_amplitude_deg ? 1 : 0) + (o.known_angle_deg ? 1 : 0);
    if (!o.offset_only && modes != 1)
        throw CalibrationError(
            "gyro calibration: give the known rotation, either --known-amplitude-deg A (the peak angle of a sinusoidal "
            "rotation about each axis, e.g. 45 for scenarios/calib_gyro.yaml or the seed's CMG) or --known-angle-deg X "
            "(the total angle of each rest-to-rest rotation, e.g. 90 on a turntable), or --offset-only");
    r.statics = find_static(s, o.statics);
    if (r.statics.empty())
        throw CalibrationError(fmt::format("gyro calibration: no static stretch found for the offset (needs {} s or more "
                                           "held still: accelerometer SD < {} g, gyro SD < {} deg/s); the seed averaged 20 s",
                                           o.statics.min_duration_s + 2 * o.statics.trim_s, o.statics.accel_std_g,
                                           o.statics.gyro_std_dps));
    double n = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& st : r.statics) {
        sum += st.gyro_mean * static_cast<double>(st.samples());
        n += static_cast<double>(st.samples());
    }
    r.cal.offset = sum / n;
    if (o.offset_only) return r;

    // Offset-free rate, and its angle integrated (trapezoid) within each contiguous block.
    const auto& x = s.samples;
    const Blocks bl = blocks(s);
    std::vector<Eigen::Vector3d> w(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) w[i] = x[i].gyro_dps - r.cal.offset;
    // The trapezoid rule's error is -h^2/12 of the rate's derivative (Euler-Maclaurin): removed
    // here, else a 0.5 Hz swing would read (pi/100)^2/12 = 8e-5 short at 100 Hz.
    std::vector<Eigen::Vector3d> theta(x.size(), Eigen::Vector3d::Zero());
    std::vector<std::size_t> block_of(x.size(), 0);
    for (std::size_t bi = 0; bi < bl.runs.size(); ++bi) {
        const auto [b, e] = bl.runs[bi];
        for (std::size_t i = b; i < e; ++i) {
            block_of[i] = bi;
            if (i > b) theta[i] = theta[i - 1] + 0.5 * (w[i] + w[i - 1]) * (x[i].t_s - x[i - 1].t_s);
        }
        if (e - b < 3) continue;
        std::vector<Eigen::Vector3d> corr(e - b);
        for (std::size_t i = b; i < e; ++i) {
            const std::size_t i0 = i > b ? i - 1 : i, i1 = i + 1 < e ? i + 1 : i;
            const Eigen::Vector3d wdot = (w[i1] - w[i0]) / (x[i1].t_s - x[i0].t_s);
            corr[i - b] = bl.dt * bl.dt / 12.0 * wdot;
        }
        for (std::size_t i = b; i < e; ++i) theta[i] -= corr[i - b];
    }

    std::vector<bool> rest_mask;  // the rest-to-rest branch's static windows, found once
    for (char c : o.axes) {
        const int a = axis_index(c);
        GyroAxisResult& ar = r.axes[static_cast<std::size_t>(a)];
        std::vector<double> measures;
        if (o.known_amplitude_deg) {
            // Where this axis rotates: its 1 s RMS rate over the threshold and dominant.
            const std::size_t win = std::max<std::size_t>(3, static_cast<std::size_t>(std::lround(1.0 / bl.dt)));
            std::vector<bool> active(x.size(), false);
            for (const auto& [b, e] : bl.runs) {
                if (e - b < win) continue;
                std::array<double, 3> ss{0, 0, 0};
                for (std::size_t i = b; i < b + win; ++i)
                    for (int k = 0; k < 3; ++k) ss[static_cast<std::size_t>(k)] += w[i][k] * w[i][k];
                for (std::size_t wb = b;; ++wb) {
                    std::array<double, 3> rms;
                    for (int k = 0; k < 3; ++k) rms[static_cast<std::size_t>(k)] = std::sqrt(std::max(0.0, ss[static_cast<std::size_t>(k)]) / static_cast<double>(win));
                    bool on = rms[static_cast<std::size_t>(a)] > o.active_rms_dps;
                    for (int k = 0; k < 3; ++k)
                        if (k != a && rms[static_cast<std::size_t>(a)] < o.dominance * rms[static_cast<std::size_t>(k)]) on = false;
                    active[wb + win / 2] = on;
                    if (wb + win >= e) break;
                    for (int k = 0; k < 3; ++k)
                        ss[static_cast<std::size_t>(k)] += w[wb + win][k] * w[wb + win][k] - w[wb][k] * w[wb][k];
                }
            }
            std::vector<double> amps;
            double t_first = -1, t_last = -1;
            for (std::size_t i = 0; i < x.size();) {
                if (!active[i]) {
                    ++i;
                    continue;
                }
                std::size_t j = i;
                while (j < x.size() && active[j] && block_of[j] == block_of[i]) ++j;
                if (x[j - 1].t_s - x[i].t_s >= 1.0) {
                    std::vector<double> th;
                    for (std::size_t k = i; k < j; ++k) th.push_back(theta[k][a]);
                    const double span = *std::max_element(th.begin(), th.end()) - *std::min_element(th.begin(), th.end());
                    const auto tp = turning_points(th, std::max(0.5, 0.25 * span));
                    for (std::size_t k = 1; k < tp.size(); ++k)
                        amps.push_back(std::abs(peak(th, tp[k]) - peak(th, tp[k - 1])) / 2);
                    if (tp.size() >= 2) {
                        if (t_first < 0) t_first = x[i + tp.front()].t_s;
                        t_last = x[i + tp.back()].t_s;
                    }
                }
                i = j;
            }
            if (!amps.empty()) {
                const double mx = *std::max_element(amps.begin(), amps.end());
                for (double v : amps)
                    if (v >= 0.95 * mx) measures.push_back(v);
            }
            ar.t0_s = t_first;
            ar.t1_s = t_last;
            if (measures.empty())
                throw CalibrationError(fmt::format(
                    "gyro calibration: no sinusoidal rotation about {} found (needs at least one full swing, its 1 s RMS "
                    "rate over {} deg/s and {} times that of the other axes); give --axes without {} to keep its scale 1",
                    c, o.active_rms_dps, o.dominance, c));
            ar.measured_deg = median(measures);
            ar.cycles = measures.size();
            r.cal.scale[a] = *o.known_amplitude_deg / ar.measured_deg;
        } else {
            // Rest-to-rest rotations: the angle turned over each stretch between static windows.
            if (rest_mask.empty()) rest_mask = static_mask(s, o.statics, bl, Prefix(s));
            const std::vector<bool>& m = rest_mask;
            double t_first = -1, t_last = -1;
            for (std::size_t i = 0; i < x.size();) {
                if (m[i]) {
                    ++i;
                    continue;
                }
                std::size_t j = i;
                while (j < x.size() && !m[j] && block_of[j] == block_of[i]) ++j;
                // Only motion with rest on both sides in the same block.
                const bool rest_before = i > 0 && m[i - 1] && block_of[i - 1] == block_of[i];
                const bool rest_after = j < x.size() && m[j] && block_of[j] == block_of[i];
                if (rest_before && rest_after) {
                    const Eigen::Vector3d d = theta[j] - theta[i - 1];
                    int dom = 0;
                    d.cwiseAbs().maxCoeff(&dom);
                    bool pure = true;
                    for (int k = 0; k < 3; ++k)
                        if (k != dom && std::abs(d[k]) > 0.25 * std::abs(d[dom])) pure = false;
                    if (dom == a && pure && std::abs(d[a]) > 0.5 * std::abs(*o.known_angle_deg)) {
                        measures.push_back(std::abs(d[a]));
                        if (t_first < 0) t_first = x[i].t_s;
                        t_last = x[j - 1].t_s;
                    }
                }
                i = j;
            }
            ar.t0_s = t_first;
            ar.t1_s = t_last;
            if (measures.empty())
                throw CalibrationError(fmt::format(
                    "gyro calibration: no rest-to-rest rotation about {} of about {} deg found (a stretch of motion "
                    "between two static stretches, turning mostly about {}); give --axes without {} to keep its scale 1",
                    c, std::abs(*o.known_angle_deg), c, c));
            ar.measured_deg = median(measures);
            ar.cycles = measures.size();
            r.cal.scale[a] = std::abs(*o.known_angle_deg) / ar.measured_deg;
        }
        ar.calibrated = true;
    }
    return r;
}

}  // namespace emu::host
