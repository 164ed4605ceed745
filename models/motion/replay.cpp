// replay: drive the sensors from a recording (CSV; format in docs/conventions.md, "Replay
// CSV"). truth.csv of an earlier run replays as it is.
//
// Notes
// - Orientation, first found of: qw,qx,qy,qz (q_nb); roll_deg,pitch_deg,yaw_deg (ZYX);
//   (orientation: sensor_enu reads both as the sensor's attitude in an ENU world instead);
//   gx_dps,gy_dps,gz_dps integrated (RK4 on the spline of the rates) from the attitude the
//   previous segment ended in, or, with accelerometer columns, from the tilt of the first
//   accelerometer row and the current heading. None: the current attitude is held. When an
//   orientation is given, gyro columns are not used (the rate is the derivative of q).
// - Translation: with ax_g,ay_g,az_g, the acceleration a = g0 R f + g at each row is
//   interpolated by a cubic spline and integrated twice from rest; the specific force the
//   sensor then feels equals the recorded one at the rows. For real recordings position
//   and velocity drift (sensor bias, tilt error): they are what the record implies, no more.
//   Without accelerometer columns the segment origin stays where it was.
// - Resampling: natural cubic splines through the rows (any t, non-uniform rows allowed).
//   Rows with nan or an empty cell are dropped from that column group only.
// - The recording rarely ends at rest: over the last min(1 s, a quarter) of the segment the
//   pose is blended to the final one held still. The start is blended by the profile.
// - Recorded specific force is taken at the segment origin: a lever arm in the mount adds to it.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "models/motion/segment.hpp"

namespace emu::motion {

namespace {

constexpr double g0 = kStandardGravity;

std::string trim(const std::string& s) {
    std::size_t a = 0, b = s.size();
    while (a < b && (std::isspace(static_cast<unsigned char>(s[a])) || s[a] == '"')) ++a;
    while (b > a && (std::isspace(static_cast<unsigned char>(s[b - 1])) || s[b - 1] == '"')) --b;
    return s.substr(a, b - a);
}

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream in(line);
    while (std::getline(in, cell, ',')) out.push_back(trim(cell));
    if (!line.empty() && line.back() == ',') out.push_back("");
    return out;
}

struct Table {
    std::vector<std::string> names;
    std::vector<std::vector<double>> rows;
    std::vector<int> lines;
    int col(const std::string& n) const {
        auto it = std::find(names.begin(), names.end(), n);
        return it == names.end() ? -1 : static_cast<int>(it - names.begin());
    }
};

// Bounds on a replay file (as tools/host/csv.hpp's on the PC side's CSVs, issue #13): a regular
// file (/dev/zero read until memory ran out, found by tests/fuzz's scenario target), at most
// 4 GiB, lines of at most 64 KiB.
constexpr std::uintmax_t kMaxReplayBytes = std::uintmax_t{4} << 30;
constexpr std::size_t kMaxReplayLine = 64 * 1024;

void check_replay_file(const std::string& path) {
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(st)) throw MotionError("file", "cannot open replay file '" + path + "': no such file");
    if (!std::filesystem::is_regular_file(st))
        throw MotionError("file", "replay file '" + path + "' is not a regular file (a folder, a device?); expected a CSV");
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) throw MotionError("file", "replay file '" + path + "': " + ec.message());
    if (size > kMaxReplayBytes)
        throw MotionError("file", "replay file '" + path + "': " + std::to_string(size) +
                                      " bytes, more than the 4 GiB a recording can be");
}

Table read_csv(const std::string& path) {
    check_replay_file(path);
    std::ifstream in(path);
    if (!in) throw MotionError("file", "cannot open replay file '" + path + "'");
    Table t;
    std::string line;
    int n = 0;
    // Lines are read into a bounded buffer: one 1 GB "line" must not take gigabytes.
    std::vector<char> buf(kMaxReplayLine + 2);
    for (;;) {
        in.getline(buf.data(), static_cast<std::streamsize>(buf.size()));
        if (in.bad()) throw MotionError("file", path + ":" + std::to_string(n + 1) + ": read error");
        if (in.fail() && in.gcount() == static_cast<std::streamsize>(buf.size()) - 1)
            throw MotionError("file", path + ":" + std::to_string(n + 1) + ": a line longer than " +
                                          std::to_string(kMaxReplayLine) + " characters");
        if (in.fail() && in.gcount() == 0) break;  // end of file
        const bool last = in.eof();
        // gcount counts the newline taken; a NUL in the line is kept (then not a number).
        line.assign(buf.data(), static_cast<std::size_t>(in.gcount()) - (last ? 0 : 1));
        in.clear();
        ++n;
        if (last && line.empty()) break;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const std::string s = trim(line);
        if (s.empty() || s[0] == '#') continue;
        std::vector<std::string> cells = split(line);
        if (t.names.empty()) {
            t.names = cells;
            continue;
        }
        if (cells.size() != t.names.size())
            throw MotionError("file", path + ":" + std::to_string(n) + ": " + std::to_string(cells.size()) +
                                          " cells, the header has " + std::to_string(t.names.size()));
        std::vector<double> row;
        for (const auto& c : cells) {
            if (c.empty() || c == "nan" || c == "NaN" || c == "NAN") {
                row.push_back(std::numeric_limits<double>::quiet_NaN());
                continue;
            }
            char* end = nullptr;
            const double v = std::strtod(c.c_str(), &end);
            if (!end || *end != '\0')
                throw MotionError("file", path + ":" + std::to_string(n) + ": '" + c + "' is not a number");
            row.push_back(v);
        }
        t.rows.push_back(std::move(row));
        t.lines.push_back(n);
    }
    if (t.names.empty()) throw MotionError("file", path + ": empty file, expected a header line");
    return t;
}

// A vector quantity as three splines over the rows where all three are finite.
struct Series {
    std::vector<double> t;
    std::vector<Eigen::Vector3d> v;
};

class Replay : public Segment {
public:
    Replay(const Params& p, const Context& c) : p0_(c.p0) {
        std::string path = p.word("file");
        if (!path.empty() && path[0] != '/' && !c.base_dir.empty()) path = c.base_dir + "/" + path;
        const Table tab = read_csv(path);
        auto group = [&](std::initializer_list<const char*> names) -> std::vector<int> {
            std::vector<int> idx;
            std::string missing;
            for (const char* n : names) {
                const int i = tab.col(n);
                idx.push_back(i);
                if (i < 0) missing += (missing.empty() ? "" : ", ") + std::string(n);
            }
            const bool any = std::any_of(idx.begin(), idx.end(), [](int i) { return i >= 0; });
            const bool all = std::all_of(idx.begin(), idx.end(), [](int i) { return i >= 0; });
            if (any && !all) throw MotionError("file", path + ": incomplete column group, missing " + missing);
            return all ? idx : std::vector<int>{};
        };
        const auto gq = group({"qw", "qx", "qy", "qz"}), ge = group({"roll_deg", "pitch_deg", "yaw_deg"});
        const auto ga = group({"ax_g", "ay_g", "az_g"}), gg = group({"gx_dps", "gy_dps", "gz_dps"});
        if (tab.rows.size() < 2) throw MotionError("file", path + ": needs at least 2 data rows");
        // Time.
        std::vector<double> t(tab.rows.size());
        const int it = tab.col("t_s");
        if (it >= 0 && p.has("rate_hz"))
            p.fail("rate_hz", "rate_hz is for files without a t_s column; " + path + " has one");
        if (it < 0 && !p.has("rate_hz")) p.fail("rate_hz", path + " has no t_s column: give rate_hz (rows per second)");
        for (std::size_t i = 0; i < t.size(); ++i) {
            t[i] = it >= 0 ? tab.rows[i][it] : static_cast<double>(i) / p.num("rate_hz");
            if (!std::isfinite(t[i]) || (i && t[i] <= t[i - 1]))
                throw MotionError("file", path + ":" + std::to_string(tab.lines[i]) + ": t_s must increase from row to row");
        }
        const double t0 = t.front();
        for (double& x : t) x -= t0;
        const double span = t.back();
        duration_s = span;
        if (auto d = p.opt("duration_s")) {
            if (*d > span)
                p.fail("duration_s", "duration_s = " + num_text(*d) + " s is longer than the recording (" +
                                         num_text(span) + " s)");
            duration_s = *d;
        }
        const Eigen::Matrix3d c_sb = p.word("frame") == "sensor" ? sensor_from_body(c.mount) : Eigen::Matrix3d::Identity();
        auto series = [&](const std::vector<int>& g, double scale, bool to_body) {
            Series s;
            for (std::size_t i = 0; i < tab.rows.size(); ++i) {
                Eigen::Vector3d v(tab.rows[i][g[0]], tab.rows[i][g[1]], tab.rows[i][g[2]]);
                if (!v.allFinite()) continue;
                s.t.push_back(t[i]);
                s.v.push_back(scale * (to_body ? Eigen::Vector3d(c_sb.transpose() * v) : v));
            }
            if (s.t.size() < 2) throw MotionError("file", path + ": fewer than 2 usable rows in a column group");
            return s;
        };
        // Orientation knots.
        std::vector<double> qt;
        std::vector<Eigen::Quaterniond> qs;
        // orientation: sensor_enu: the rows are q_ws of the sensor in an east-north-up world (as
        // BROAD): q_nb = q_ne q_ws q_sb, q_ne taking ENU to NED (x_N = y_E, y_N = x_E, z_N = -z_E).
        const bool enu = p.word("orientation") == "sensor_enu";
        Eigen::Matrix3d r_ne;
        r_ne << 0, 1, 0, 1, 0, 0, 0, 0, -1;
        const Eigen::Quaterniond q_ne(r_ne), q_sb(Eigen::Matrix3d(sensor_from_body(c.mount)));
        if (!gq.empty() || !ge.empty()) {
            for (std::size_t i = 0; i < tab.rows.size(); ++i) {
                const auto& r = tab.rows[i];
                Eigen::Quaterniond q;
                if (!gq.empty()) {
                    q = Eigen::Quaterniond(r[gq[0]], r[gq[1]], r[gq[2]], r[gq[3]]);
                    if (!q.coeffs().allFinite() || q.norm() < 1e-6) continue;
                } else {
                    if (!std::isfinite(r[ge[0]] + r[ge[1]] + r[ge[2]])) continue;
                    q = quat_of({r[ge[0]], r[ge[1]], r[ge[2]]});
                }
                if (enu) q = q_ne * q.normalized() * q_sb;
                qt.push_back(t[i]);
                qs.push_back(q.normalized());
            }
            if (qt.size() < 2) throw MotionError("file", path + ": fewer than 2 usable orientation rows");
        } else if (!gg.empty()) {
            const Series w = series(gg, kDeg, true);
            Eigen::Quaterniond q = c.q0;
            if (!ga.empty()) {
                const Series f = series(ga, 1.0, true);
                const Eigen::Vector3d f0 = f.v.front();
                Euler e;
                e.roll_deg = std::atan2(-f0.y(), -f0.z()) / kDeg;
                e.pitch_deg = std::atan2(f0.x(), std::hypot(f0.y(), f0.z())) / kDeg;
                e.yaw_deg = euler_of(c.q0).yaw_deg;
                q = quat_of(e);
            }
            CubicSpline wx(w.t, comp(w.v, 0)), wy(w.t, comp(w.v, 1)), wz(w.t, comp(w.v, 2));
            auto rate = [&](double tt) { return Eigen::Vector3d(wx(tt).v, wy(tt).v, wz(tt).v); };
            auto deriv = [&](const Eigen::Quaterniond& qq, double tt) {
                const Eigen::Vector3d om = rate(tt);
                Eigen::Quaterniond d = qq * Eigen::Quaterniond(0, om.x(), om.y(), om.z());
                d.coeffs() *= 0.5;
                return d;
            };
            auto add = [](const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double k) {
                Eigen::Quaterniond r;
                r.coeffs() = a.coeffs() + k * b.coeffs();
                return r;
            };
            qt.push_back(w.t.front());
            qs.push_back(q);
            for (std::size_t i = 0; i + 1 < w.t.size(); ++i) {
                const int sub = 4;
                const double h = (w.t[i + 1] - w.t[i]) / sub;
                for (int k = 0; k < sub; ++k) {
                    const double ta = w.t[i] + k * h;
                    const auto k1 = deriv(q, ta), k2 = deriv(add(q, k1, h / 2), ta + h / 2);
                    const auto k3 = deriv(add(q, k2, h / 2), ta + h / 2), k4 = deriv(add(q, k3, h), ta + h);
                    q.coeffs() += h / 6 * (k1.coeffs() + 2 * k2.coeffs() + 2 * k3.coeffs() + k4.coeffs());
                    q.normalize();
                }
                qt.push_back(w.t[i + 1]);
                qs.push_back(q);
            }
        } else {
            qt = {0.0, span};
            qs = {c.q0, c.q0};
        }
        for (std::size_t i = 1; i < qs.size(); ++i)
            if (qs[i].dot(qs[i - 1]) < 0) qs[i].coeffs() *= -1;  // one hemisphere: q and -q are the same
        for (int k = 0; k < 4; ++k) {
            std::vector<double> y;
            for (const auto& q : qs) y.push_back(q.coeffs()[(k + 3) % 4]);  // w, x, y, z
            qspl_[k] = CubicSpline(qt, y);
        }
        // Translation.
        if (!ga.empty()) {
            const Series f = series(ga, 1.0, true);
            std::vector<Eigen::Vector3d> a;
            for (std::size_t i = 0; i < f.t.size(); ++i) {
                const Eigen::Quaterniond q = orientation(J(f.t[i])).val().normalized();
                a.push_back(g0 * (q * f.v[i]) + Eigen::Vector3d(0, 0, g0));
            }
            at_ = f.t;
            for (int k = 0; k < 3; ++k) {
                aspl_[k] = CubicSpline(f.t, comp(a, k));
                integrate(k);
            }
        }
        fade_ = std::min(1.0, duration_s / 4);
        end_ = raw(J(duration_s, 0.0, 0.0));
    }

    PoseJ at(J t) const override {
        if (t.v >= duration_s) return end_;
        const PoseJ r = raw(t);
        if (t.v <= duration_s - fade_) return r;
        const J s = smoothstep((t - (duration_s - fade_)) / fade_);
        return {nlerp(r.q, end_.q, s), r.p + s * (end_.p - r.p)};
    }

private:
    static std::vector<double> comp(const std::vector<Eigen::Vector3d>& v, int k) {
        std::vector<double> y;
        for (const auto& x : v) y.push_back(x[k]);
        return y;
    }

    JQ orientation(J t) const { return normalized({qspl_[0](t), qspl_[1](t), qspl_[2](t), qspl_[3](t)}); }

    // Velocity and position at the knots of the acceleration spline (from rest), axis k.
    void integrate(int k) {
        vk_[k].assign(at_.size(), 0.0);
        pk_[k].assign(at_.size(), 0.0);
        for (std::size_t i = 0; i + 1 < at_.size(); ++i) {
            double c[4];
            aspl_[k].coeffs(i, c);
            const double h = at_[i + 1] - at_[i];
            vk_[k][i + 1] = vk_[k][i] + h * (c[0] + h * (c[1] / 2 + h * (c[2] / 3 + h * c[3] / 4)));
            pk_[k][i + 1] = pk_[k][i] + h * (vk_[k][i] + h * (c[0] / 2 + h * (c[1] / 6 + h * (c[2] / 12 + h * c[3] / 20))));
        }
    }

    J position(J t, int k) const {
        if (at_.empty()) return 0.0;
        if (t.v <= at_.front()) return 0.0;
        const std::size_t n = at_.size() - 1;
        if (t.v >= at_.back()) return pk_[k][n] + vk_[k][n] * (t - at_.back());
        const std::size_t i = std::min<std::size_t>(
            static_cast<std::size_t>(std::upper_bound(at_.begin(), at_.end(), t.v) - at_.begin()) - 1, n - 1);
        double c[4];
        aspl_[k].coeffs(i, c);
        return polyval(t - at_[i], {c[3] / 20, c[2] / 12, c[1] / 6, c[0] / 2, vk_[k][i], pk_[k][i]});
    }

    PoseJ raw(J t) const {
        return {orientation(t), JV::constant(p0_) + JV{position(t, 0), position(t, 1), position(t, 2)}};
    }

    Eigen::Vector3d p0_;
    CubicSpline qspl_[4], aspl_[3];
    std::vector<double> at_, vk_[3], pk_[3];
    double fade_ = 0;
    PoseJ end_;
};

}  // namespace

std::vector<PrimitiveDef> replay_primitives() {
    return {{"replay",
             "drive the sensors from a CSV recording (docs/conventions.md, Replay CSV), resampled by cubic splines",
             {{"file", "word", "", 0, 0, false, "CSV path; relative paths are relative to the scenario file", {}},
              {"rate_hz", "number", "none", 0, 100000, true, "row rate for files without a t_s column, Hz", {}},
              {"duration_s", "number", "file", 0, 30 * 24 * 3600.0, true,
               "play only the first duration_s seconds (default: the whole file)", {}},
              {"orientation", "word", "body_ned", 0, 0, false,
               "what qw,qx,qy,qz and roll/pitch/yaw mean: body_ned (q_nb, as truth.csv) or sensor_enu (the sensor "
               "in an east-north-up world, as BROAD)",
               {"body_ned", "sensor_enu"}},
              {"frame", "word", "sensor", 0, 0, false,
               "axes of ax_g.. and gx_dps..: sensor (as a logger records, S with this mount) or body (B)",
               {"sensor", "body"}}},
             [](const Params& p, const Context& c) -> std::unique_ptr<Segment> { return std::make_unique<Replay>(p, c); }}};
}

}  // namespace emu::motion
