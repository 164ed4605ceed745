// Synthetic IMU data with known truth for the filter tests: Euler-angle motions written as
// sums of sines, their exact body rate and specific force (docs/conventions.md), mapped to
// sensor axes S with the mount, plus seeded noise from our own generator (no std::*_distribution,
// whose output differs between standard libraries).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "tools/host/filters/filter.hpp"
#include "tools/host/metrics.hpp"
#include "tools/host/quat.hpp"

namespace synth {

using emu::host::quat::kRadPerDeg;

// splitmix64 and Box–Muller: deterministic on every platform.
struct Rng {
    std::uint64_t s;
    explicit Rng(std::uint64_t seed) : s(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    double uniform() { return (next() >> 11) * (1.0 / 9007199254740992.0) + 1e-300; }
    double normal() { return std::sqrt(-2 * std::log(uniform())) * std::cos(2 * M_PI * uniform()); }
};

// One sine per Euler angle: angle(t) = offset + amp·sin(2π f t + phase), degrees.
struct Sine {
    double offset_deg = 0, amp_deg = 0, freq_hz = 0, phase_rad = 0;
    double value(double t) const { return (offset_deg + amp_deg * std::sin(2 * M_PI * freq_hz * t + phase_rad)) * kRadPerDeg; }
    double rate(double t) const { return amp_deg * 2 * M_PI * freq_hz * std::cos(2 * M_PI * freq_hz * t + phase_rad) * kRadPerDeg; }
};

struct Motion {
    Sine roll, pitch, yaw;
    // Horizontal translational acceleration along north, g: amp·sin(2π f t).
    double accel_n_amp_g = 0, accel_n_freq_hz = 0;
};

struct Noise {
    double accel_g = 0, gyro_dps = 0;
    Eigen::Vector3d gyro_bias_dps = Eigen::Vector3d::Zero();
    std::uint64_t seed = 1;
};

struct Data {
    emu::host::ImuSeries imu;      // sensor axes S
    emu::host::TruthSeries truth;  // q_nb
};

// Samples at rate_hz for duration_s. Body rate from the ZYX Euler rates (Titterton & Weston
// eq. 3.52 inverted): p = φ̇ − ψ̇ sθ, q = θ̇ cφ + ψ̇ sφ cθ, r = −θ̇ sφ + ψ̇ cφ cθ. Specific force
// f_B = R_nbᵀ (a_N − g_N)/g0 with g_N = (0, 0, g0). v_S = mount.sensor_from_body() · v_B.
inline Data make(const Motion& m, const Noise& n, double duration_s, double rate_hz = 100.0,
                 const emu::host::Mount& mount = {}) {
    Data d;
    Rng rng(n.seed);
    const Eigen::Matrix3d s_from_b = mount.sensor_from_body();
    const long count = static_cast<long>(std::llround(duration_s * rate_hz));
    for (long k = 0; k <= count; ++k) {
        const double t = k / rate_hz;
        const double ph = m.roll.value(t), th = m.pitch.value(t), ps = m.yaw.value(t);
        const double dph = m.roll.rate(t), dth = m.pitch.rate(t), dps = m.yaw.rate(t);
        const Eigen::Quaterniond q = emu::host::quat::from_euler(ph, th, ps);
        const Eigen::Vector3d w_b(dph - dps * std::sin(th), dth * std::cos(ph) + dps * std::sin(ph) * std::cos(th),
                                  -dth * std::sin(ph) + dps * std::cos(ph) * std::cos(th));
        const Eigen::Vector3d a_n(m.accel_n_amp_g * std::sin(2 * M_PI * m.accel_n_freq_hz * t), 0, 0);
        const Eigen::Vector3d f_b = q.toRotationMatrix().transpose() * (a_n - Eigen::Vector3d(0, 0, 1));
        emu::host::ImuSample s;
        s.t_s = t;
        s.accel_g = s_from_b * f_b;
        s.gyro_dps = s_from_b * (w_b / kRadPerDeg);
        for (int i = 0; i < 3; ++i) {
            s.accel_g(i) += n.accel_g * rng.normal();
            s.gyro_dps(i) += n.gyro_bias_dps(i) + n.gyro_dps * rng.normal();
        }
        d.imu.samples.push_back(s);
        d.truth.t_s.push_back(t);
        d.truth.q_nb.push_back(q);
        d.truth.valid.push_back(true);
    }
    return d;
}

inline emu::host::OrientationScore run(const Data& d, const std::string& filter, double from_s = 0,
                                       const emu::host::FilterParams& p = {}, const emu::host::Mount& mount = {}) {
    // The synthetic gyro is the exact rate at each sample's time: no filter delay to compensate
    // (robust's gyro_delay_s, docs/filters.md), unless the test sets one.
    const emu::host::FilterParams q = emu::host::without_gyro_delay(filter, p);
    return emu::host::score_orientation(emu::host::fuse(d.imu, filter, q, mount), d.truth, from_s);
}

}  // namespace synth
