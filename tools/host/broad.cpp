#include "tools/host/broad.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "tools/host/broad_columns.hpp"
#include "tools/host/csv.hpp"
#include "tools/host/quat.hpp"
#include "tools/host/units.hpp"

namespace emu::host {

const std::vector<std::string>& broad_trials() {
    static const std::vector<std::string> names = {
        "03_undisturbed_slow_rotation_C",    "07_undisturbed_fast_rotation_B",
        "09_undisturbed_fast_rotation_with_breaks_B", "10_undisturbed_slow_translation_A",
        "12_undisturbed_slow_translation_C", "15_undisturbed_fast_translation_A",
        "25_disturbed_tapping_B",            "27_disturbed_phone_vibration_B"};
    return names;
}

std::string broad_trial_file(const std::string& dir, const std::string& name) { return dir + "/" + name + ".cols.gz"; }

BroadTrial read_broad(const std::string& path) {
    const CsvTable t = is_gzip_file(path) ? read_broad_columns(path) : read_csv(path);
    const std::size_t it = t.column("t_s"), ax = t.column("ax_g"), ay = t.column("ay_g"), az = t.column("az_g"),
                      gx = t.column("gx_dps"), gy = t.column("gy_dps"), gz = t.column("gz_dps"), iw = t.column("qw"),
                      ix = t.column("qx"), iy = t.column("qy"), iz = t.column("qz"), im = t.column("moving");
    BroadTrial b;
    b.path = path;
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const auto& r = t.rows[k];
        ImuSample s;
        s.t_s = r[it];
        s.accel_g = Eigen::Vector3d(r[ax], r[ay], r[az]);
        s.gyro_dps = Eigen::Vector3d(r[gx], r[gy], r[gz]);
        if (!std::isfinite(s.t_s) || !s.accel_g.allFinite() || !s.gyro_dps.allFinite())
            throw CsvError(fmt::format("{}: data row {}: expected finite t_s and IMU values", path, k + 1));
        if (!b.imu.samples.empty() && !(s.t_s > b.imu.samples.back().t_s))
            throw CsvError(fmt::format("{}: data row {}: t_s={} does not increase", path, k + 1, s.t_s));
        b.imu.samples.push_back(s);
        const Eigen::Quaterniond q(r[iw], r[ix], r[iy], r[iz]);
        const bool ok = q.coeffs().allFinite() && std::abs(q.norm() - 1.0) < 1e-2;
        b.q_enu_s.push_back(ok ? q.normalized() : Eigen::Quaterniond::Identity());
        b.truth_ok.push_back(ok);
        b.moving.push_back(r[im] == 1.0);
    }
    return b;
}

Eigen::Quaterniond q_nb_from_sensor_enu(const Eigen::Quaterniond& q_enu_s, const Mount& mount) {
    Eigen::Matrix3d m_ned_enu;  // (E, N, U) → (N, E, D)
    m_ned_enu << 0, 1, 0, 1, 0, 0, 0, 0, -1;
    const Eigen::Matrix3d r_nb = m_ned_enu * q_enu_s.toRotationMatrix() * mount.sensor_from_body();
    return Eigen::Quaterniond(r_nb).normalized();
}

TruthSeries broad_truth(const BroadTrial& trial, const Mount& mount) {
    TruthSeries t;
    const std::size_t n = trial.imu.samples.size();
    t.t_s.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
        t.t_s.push_back(trial.imu.samples[k].t_s);
        const bool ok = trial.truth_ok[k] && trial.moving[k];
        t.valid.push_back(ok);
        t.q_nb.push_back(ok ? q_nb_from_sensor_enu(trial.q_enu_s[k], mount) : Eigen::Quaterniond::Identity());
    }
    return t;
}

ImuSeries device_like(const ImuSeries& imu, double rate_hz) {
    ImuSeries out;
    if (imu.samples.empty()) return out;
    const double t0 = imu.samples.front().t_s, t1 = imu.samples.back().t_s;
    auto quantise = [](double v, double lsb_per_unit, double full_scale) {
        return std::round(std::clamp(v, -full_scale, full_scale) * lsb_per_unit) / lsb_per_unit;
    };
    std::size_t j = 0;
    for (long k = 0;; ++k) {
        const double t = t0 + static_cast<double>(k) / rate_hz;
        if (t > t1 + 1e-9) break;
        while (j + 2 < imu.samples.size() && imu.samples[j + 1].t_s <= t) ++j;
        const ImuSample& a = imu.samples[j];
        const ImuSample& b = imu.samples[std::min(j + 1, imu.samples.size() - 1)];
        const double s = b.t_s > a.t_s ? std::clamp((t - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0) : 0.0;
        ImuSample x;
        x.t_s = t;
        const Eigen::Vector3d acc = (1 - s) * a.accel_g + s * b.accel_g;
        const Eigen::Vector3d gyr = (1 - s) * a.gyro_dps + s * b.gyro_dps;
        for (int i = 0; i < 3; ++i) {
            x.accel_g(i) = quantise(acc(i), units::kAccelCountsPerG, 2.0);
            x.gyro_dps(i) = quantise(gyr(i), units::kGyroLsbPerDps, 250.0);
            // The device's reading at full scale says only "at least this much" (ImuSample).
            if (std::abs(acc(i)) >= 2.0) x.accel_clipped |= static_cast<std::uint8_t>(1u << i);
            if (std::abs(gyr(i)) >= 250.0) x.gyro_clipped |= static_cast<std::uint8_t>(1u << i);
        }
        out.samples.push_back(x);
    }
    return out;
}

BroadResult run_broad(const BroadTrial& trial, const std::string& filter, const FilterParams& params, bool device) {
    BroadResult r;
    r.filter = filter;
    r.device_like = device;
    const Mount mount{};
    const ImuSeries device_imu = device ? device_like(trial.imu, 100.0) : ImuSeries{};
    const ImuSeries& imu = device ? device_imu : trial.imu;
    const auto& s = trial.imu.samples;
    r.rate_hz = device ? 100.0 : s.size() > 1 ? (s.size() - 1) / (s.back().t_s - s.front().t_s) : 0.0;
    r.score = score_orientation(fuse(imu, filter, params, mount), broad_truth(trial, mount));
    return r;
}

}  // namespace emu::host
