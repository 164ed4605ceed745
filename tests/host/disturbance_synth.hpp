// Synthetic IMU data with injected disturbances, for the filter recovery tests (issue #11: the
// default filter "returns to accelerometer-level accuracy within a bounded time after any
// disturbance"). A slow true motion (roll and pitch sines, a yaw drift) with, on top of it:
//   - turns about a body axis, q_nb = q_base ⊗ R(u₁, θ₁(t)) ⊗ R(u₂, θ₂(t)) ⊗ …, each θ with a
//     raised-cosine rate (fast turns, a flip; an offset gives a start upside down);
//   - linear acceleration: band-limited random bursts (navigation frame), taps (one-sample
//     impulses, body frame), vibration (a sine, body frame);
//   - gyro glitches: a sensor axis reads a given value while the body does not turn so.
// The exact body rate follows from the chain (for q ⊗ R(u, θ): ω ← Rᵀ ω + θ̇ u), the specific
// force is f_B = R_nbᵀ (a_N − g_N)/g0 + a_B, both mapped to sensor axes with Mount{}
// (v_S = diag(1, −1, −1) v_B: at rest S reads +1 g up). Then noise and a constant gyro bias,
// then the device's ranges (±2 g, ±250 °/s): a reading at full scale is clamped and its
// ImuSample clip bit set, as device_like (tools/host/broad.cpp) does. Every random draw comes
// from its own seeded stream (synth::Rng), so adding a consumer perturbs no other.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "test_filters_synth.hpp"

namespace disturb {

using emu::host::quat::kDegPerRad;
using emu::host::quat::kRadPerDeg;

// The quiet motion every case runs on (docs: slow rotations, as in daily life).
struct Base {
    synth::Sine roll{0, 20, 0.3, 0}, pitch{5, 15, 0.2, 1.0};
    double yaw0_deg = 0, yaw_rate_dps = 3.0;
};

// θ(t) about the unit body axis u: offset before t0, then a raised-cosine rate
// θ̇ = (angle/dur)(1 − cos 2π τ/dur) over τ = t − t0 ∈ [0, dur] (peak 2·angle/dur), then
// offset + angle.
struct Turn {
    Eigen::Vector3d axis_b = Eigen::Vector3d::UnitX();
    double t0_s = 0, dur_s = 1, angle_deg = 0, offset_deg = 0;
    double angle_rad(double t) const {
        const double tau = std::clamp(t - t0_s, 0.0, dur_s) / dur_s;
        return (offset_deg + angle_deg * (tau - std::sin(2 * M_PI * tau) / (2 * M_PI))) * kRadPerDeg;
    }
    double rate_rps(double t) const {
        if (t <= t0_s || t >= t0_s + dur_s) return 0;
        return angle_deg / dur_s * (1 - std::cos(2 * M_PI * (t - t0_s) / dur_s)) * kRadPerDeg;
    }
};

// Random linear acceleration of the device, navigation frame: per axis a sum of `components`
// sines with frequencies uniform in [f_lo, f_hi] and random phases, tapered (0.25 s cosine
// ends) and scaled so that the largest |a_i| on the sample grid is peak_g.
struct Burst {
    double t0_s = 0, dur_s = 3, peak_g = 0.5, f_lo_hz = 2, f_hi_hz = 5;
    int components = 8;
};

// count impulses of peak_g, each one sample long (10 ms at 100 Hz), spacing_s apart, each in
// a random body direction.
struct Taps {
    double t0_s = 0;
    int count = 10;
    double spacing_s = 0.5, peak_g = 8;
};

// a_B = amp·sin(2π f t)·dir over [t0, t0 + dur].
struct Vibration {
    double t0_s = 0, dur_s = 5, amp_g = 0.3, freq_hz = 40;
    Eigen::Vector3d dir_b = Eigen::Vector3d(0.6, 0.48, 0.64).normalized();
};

// Sensor axis `axis` reads value_dps (clip bit set if at full scale) over [t0, t0 + dur).
struct Glitch {
    double t0_s = 0, dur_s = 0.2, value_dps = 250;
    int axis = 0;
};

struct Scenario {
    double duration_s = 30, rate_hz = 100;
    Base base;
    std::vector<Turn> turns;
    std::vector<Burst> bursts;
    std::vector<Taps> taps;
    std::vector<Vibration> vibrations;
    std::vector<Glitch> glitches;
    double accel_noise_g = 0.003, gyro_noise_dps = 0.05;
    Eigen::Vector3d gyro_bias_dps = Eigen::Vector3d(0.3, -0.3, 0.3);
    double accel_range_g = 2, gyro_range_dps = 250;  // the device's (MMA8451Q ±2 g, IMU-3000 ±250 °/s)
    std::uint64_t seed = 1;

    // The same motion and noise without any disturbance (turns, accelerations, glitches).
    Scenario quiet() const {
        Scenario q = *this;
        q.turns.clear();
        q.bursts.clear();
        q.taps.clear();
        q.vibrations.clear();
        q.glitches.clear();
        return q;
    }
};

// One random stream per consumer: the scenario seed mixed with the consumer's number.
inline synth::Rng stream(std::uint64_t seed, std::uint64_t consumer) {
    return synth::Rng(seed * 0x9e3779b97f4a7c15ULL + consumer * 0xd1b54a32d192ed03ULL + 1);
}
enum Consumer : std::uint64_t { kAccelNoise = 1, kGyroNoise, kBurst, kTaps, kVibration };

inline synth::Data make(const Scenario& sc) {
    const long n = static_cast<long>(std::llround(sc.duration_s * sc.rate_hz)) + 1;
    std::vector<Eigen::Vector3d> a_n(n, Eigen::Vector3d::Zero()), a_b(n, Eigen::Vector3d::Zero());
    const auto index = [&](double t) { return static_cast<long>(std::llround(t * sc.rate_hz)); };
    const auto time = [&](long k) { return static_cast<double>(k) / sc.rate_hz; };

    synth::Rng burst_rng = stream(sc.seed, kBurst);
    for (const Burst& b : sc.bursts) {
        const long k0 = std::max(0L, index(b.t0_s)), k1 = std::min(n - 1, index(b.t0_s + b.dur_s));
        for (int axis = 0; axis < 3; ++axis) {
            std::vector<double> f(b.components), ph(b.components);
            for (int c = 0; c < b.components; ++c) {
                f[c] = b.f_lo_hz + (b.f_hi_hz - b.f_lo_hz) * burst_rng.uniform();
                ph[c] = 2 * M_PI * burst_rng.uniform();
            }
            std::vector<double> v(k1 - k0 + 1, 0.0);
            double peak = 0;
            for (long k = k0; k <= k1; ++k) {
                const double tau = time(k) - b.t0_s, taper = 0.25;
                const double w = tau < taper             ? 0.5 * (1 - std::cos(M_PI * tau / taper))
                                 : tau > b.dur_s - taper ? 0.5 * (1 - std::cos(M_PI * (b.dur_s - tau) / taper))
                                                         : 1.0;
                double s = 0;
                for (int c = 0; c < b.components; ++c) s += std::sin(2 * M_PI * f[c] * tau + ph[c]);
                v[k - k0] = w * s;
                peak = std::max(peak, std::abs(w * s));
            }
            for (long k = k0; k <= k1; ++k) a_n[k](axis) += b.peak_g * v[k - k0] / peak;
        }
    }
    synth::Rng tap_rng = stream(sc.seed, kTaps);
    for (const Taps& tp : sc.taps)
        for (int i = 0; i < tp.count; ++i) {
            const long k = index(tp.t0_s + i * tp.spacing_s);
            Eigen::Vector3d dir(tap_rng.normal(), tap_rng.normal(), tap_rng.normal());
            if (k >= 0 && k < n) a_b[k] += tp.peak_g * dir.normalized();
        }
    synth::Rng vib_rng = stream(sc.seed, kVibration);
    for (const Vibration& v : sc.vibrations) {
        const double ph = 2 * M_PI * vib_rng.uniform();
        for (long k = std::max(0L, index(v.t0_s)); k <= std::min(n - 1, index(v.t0_s + v.dur_s)); ++k)
            a_b[k] += v.amp_g * std::sin(2 * M_PI * v.freq_hz * (time(k) - v.t0_s) + ph) * v.dir_b;
    }

    synth::Rng accel_noise = stream(sc.seed, kAccelNoise), gyro_noise = stream(sc.seed, kGyroNoise);
    const Eigen::Matrix3d s_from_b = emu::host::Mount{}.sensor_from_body();
    synth::Data d;
    d.imu.samples.reserve(n);
    for (long k = 0; k < n; ++k) {
        const double t = time(k);
        const double ph = sc.base.roll.value(t), th = sc.base.pitch.value(t);
        const double ps = (sc.base.yaw0_deg + sc.base.yaw_rate_dps * t) * kRadPerDeg;
        const double dph = sc.base.roll.rate(t), dth = sc.base.pitch.rate(t), dps = sc.base.yaw_rate_dps * kRadPerDeg;
        Eigen::Quaterniond q = emu::host::quat::from_euler(ph, th, ps);
        // ZYX Euler rates → body rate (as synth::make).
        Eigen::Vector3d w_b(dph - dps * std::sin(th), dth * std::cos(ph) + dps * std::sin(ph) * std::cos(th),
                            -dth * std::sin(ph) + dps * std::cos(ph) * std::cos(th));
        for (const Turn& tr : sc.turns) {
            const double a = tr.angle_rad(t), da = tr.rate_rps(t);
            if (a == 0 && da == 0) continue;
            const Eigen::Matrix3d r = Eigen::AngleAxisd(a, tr.axis_b).toRotationMatrix();
            q = q * Eigen::Quaterniond(r);
            w_b = r.transpose() * w_b + da * tr.axis_b;
        }
        q.normalize();
        const Eigen::Vector3d f_b = q.toRotationMatrix().transpose() * (a_n[k] - Eigen::Vector3d::UnitZ()) + a_b[k];
        emu::host::ImuSample s;
        s.t_s = t;
        s.accel_g = s_from_b * f_b;
        s.gyro_dps = s_from_b * (w_b * kDegPerRad);
        for (int i = 0; i < 3; ++i) {
            s.accel_g(i) += sc.accel_noise_g * accel_noise.normal();
            s.gyro_dps(i) += sc.gyro_bias_dps(i) + sc.gyro_noise_dps * gyro_noise.normal();
        }
        for (const Glitch& g : sc.glitches)
            if (t >= g.t0_s - 1e-9 && t < g.t0_s + g.dur_s - 1e-9) s.gyro_dps(g.axis) = g.value_dps;
        for (int i = 0; i < 3; ++i) {
            if (std::abs(s.accel_g(i)) >= sc.accel_range_g) {
                s.accel_g(i) = std::clamp(s.accel_g(i), -sc.accel_range_g, sc.accel_range_g);
                s.accel_clipped |= static_cast<std::uint8_t>(1u << i);
            }
            if (std::abs(s.gyro_dps(i)) >= sc.gyro_range_dps) {
                s.gyro_dps(i) = std::clamp(s.gyro_dps(i), -sc.gyro_range_dps, sc.gyro_range_dps);
                s.gyro_clipped |= static_cast<std::uint8_t>(1u << i);
            }
        }
        d.imu.samples.push_back(s);
        d.truth.t_s.push_back(t);
        d.truth.q_nb.push_back(q);
        d.truth.valid.push_back(true);
    }
    return d;
}

}  // namespace disturb
