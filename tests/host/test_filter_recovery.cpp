// Injected disturbances (issue #11): after any disturbance the default filter returns to
// accelerometer-level accuracy within a bounded time and stays there. Each case is slow true
// motion (disturbance_synth.hpp) with one disturbance and a quiet recovery period; the
// inclination error (metrics.hpp) must be ≤ the accelerometer level — max(1°, 2 × the RMSE of
// the accel-only baseline `accel` on the same motion without the disturbance) — from at most
// kRecoveryBoundS after the disturbance ends to the end of the run. The default filter is held to
// it; gekf, madgwick and mahony are reported (MESSAGE) for comparison. docs/filters.md
// ("Recovery from disturbances") lists the figures measured.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "disturbance_synth.hpp"
#include "tools/host/filters/filter.hpp"
#include "tools/host/metrics.hpp"

using namespace emu::host;

namespace {

// The recovery bound: time from the end of a disturbance until the inclination error is back at
// the accelerometer level for good. The accelerometer alone is there at once; a fused filter
// needs a few time constants of its accelerometer correction.
constexpr double kRecoveryBoundS = 5.0;
constexpr double kAccelLevelFloorDeg = 1.0;
// Quiet time after each disturbance: the bound plus 10 s of "stays there".
constexpr double kQuietAfterS = kRecoveryBoundS + 10.0;

// A covariance trace beyond an attitude variance of π² per axis (plus bias states) means
// nothing: p_trace must stay below this.
constexpr double kPTraceCeiling = 40.0;

const char* const kCompared[] = {"gekf", "madgwick", "mahony"};

std::vector<std::string> filters_to_run() {
    std::vector<std::string> f{kDefaultFilter};
    for (const char* c : kCompared)
        if (std::find(f.begin(), f.end(), c) == f.end()) f.emplace_back(c);
    return f;
}

struct Case {
    std::string name;
    disturb::Scenario scenario;
    double begin_s, end_s;  // the disturbance
};

// The quiet motion with the first disturbance at t = 10 s (the filters have converged by then).
disturb::Scenario quiet(double disturbance_end_s, std::uint64_t seed) {
    disturb::Scenario s;
    s.duration_s = disturbance_end_s + kQuietAfterS;
    s.seed = seed;
    return s;
}

Case burst_case() {
    Case c{"linear-acceleration burst (3 s, ±0.5 g, 2–5 Hz)", quiet(13, 11), 10, 13};
    c.scenario.bursts.push_back({10, 3, 0.5, 2, 5, 8});
    return c;
}
Case taps_case() {
    Case c{"taps (10 × 8 g for 10 ms, 0.5 s apart, clipped at ±2 g)", quiet(14.5, 12), 10, 14.5};
    c.scenario.taps.push_back({10, 10, 0.5, 8});
    return c;
}
Case vibration_case() {
    Case c{"vibration (5 s, 0.3 g at 40 Hz)", quiet(15, 13), 10, 15};
    c.scenario.vibrations.push_back({10, 5, 0.3, 40});
    return c;
}
// Two full turns about a horizontal body axis at 800 °/s peak (both sensor axes it projects
// on clip at ±250 °/s), then back at 240 °/s peak (not clipped): what the gyro lost stays lost.
Case saturation_case() {
    const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 0).normalized();
    const double fwd_s = 2 * 720.0 / 800.0, back_s = 2 * 720.0 / 240.0;
    Case c{"gyro saturation (2 turns at 800 °/s peak, clipped at ±250 °/s, then back)", quiet(10 + fwd_s + back_s, 14),
           10, 10 + fwd_s + back_s};
    c.scenario.turns.push_back({axis, 10, fwd_s, 720, 0});
    c.scenario.turns.push_back({axis, 10 + fwd_s, back_s, -720, 0});
    return c;
}
// The gyro's x axis reads +250 °/s (full scale, flagged) for 0.2 s while the body does not
// turn so: a wrong "lower bound on the rate".
Case glitch_case() {
    Case c{"gyro glitch (x reads +250 °/s, flagged, for 0.2 s)", quiet(10.2, 15), 10, 10.2};
    c.scenario.glitches.push_back({10, 0.2, 250, 0});
    return c;
}
// Upside down for 2 s, then turned upright in 0.5 s (720 °/s peak, clipped): the filter
// starts right, and the clipped turn leaves it far off.
Case start_far_off_case() {
    Case c{"start upside down, turned upright in 0.5 s (clipped)", quiet(2.5, 16), 0, 2.5};
    c.scenario.turns.push_back({Eigen::Vector3d::UnitX(), 2.0, 0.5, -180, 180});
    return c;
}

struct Recovery {
    double peak_deg = 0;     // largest inclination error from the start of the disturbance on
    double recovery_s = 0;   // from the end of the disturbance until the error stays ≤ the level; inf: never
    double final_deg = 0;    // the error at the last sample
    bool finite_unit = true;  // every quaternion finite and of unit norm
};

Recovery measure(const synth::Data& d, const std::vector<OrientationSample>& est, double begin_s, double end_s,
                 double level_deg) {
    Recovery r;
    double last_above_s = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < est.size(); ++k) {
        const auto& q = est[k].q_nb;
        if (!q.coeffs().allFinite() || std::abs(q.norm() - 1) > 1e-6) r.finite_unit = false;
        if (est[k].t_s < begin_s - 1e-9) continue;
        const double e = inclination_error_deg(q, d.truth.q_nb[k]);
        r.peak_deg = std::max(r.peak_deg, std::isfinite(e) ? e : 180.0);
        if (!(e <= level_deg)) last_above_s = est[k].t_s;
        r.final_deg = e;
    }
    const double dt = 1.0 / 100;
    if (last_above_s >= est.back().t_s - 1e-9)
        r.recovery_s = std::numeric_limits<double>::infinity();
    else
        r.recovery_s = std::max(0.0, last_above_s + dt - end_s);
    return r;
}

// max(1°, 2 × the accel-only RMSE on the same motion without the disturbance).
double accel_level_deg(const disturb::Scenario& sc) {
    const synth::Data q = disturb::make(sc.quiet());
    return std::max(kAccelLevelFloorDeg, 2 * synth::run(q, "accel").inclination_rmse_deg);
}

void check_recovers(const Case& c) {
    const synth::Data d = disturb::make(c.scenario);
    const double level = accel_level_deg(c.scenario);
    MESSAGE(c.name, ": accelerometer level ", level, " deg, recovery bound ", kRecoveryBoundS, " s");
    for (const std::string& f : filters_to_run()) {
        const Recovery r = measure(d, fuse(d.imu, f, {}, Mount{}), c.begin_s, c.end_s, level);
        MESSAGE("  ", f + (f == kDefaultFilter ? " (default)" : ""), ": recovery ", r.recovery_s, " s, peak ",
                r.peak_deg, " deg, at the end ", r.final_deg, " deg");
        if (f != kDefaultFilter) continue;
        CAPTURE(f);
        CHECK(r.finite_unit);
        CHECK(r.recovery_s <= kRecoveryBoundS);
    }
}

// 10 min of all of the above in random order, parameters and axes, each followed by
// kQuietAfterS − 7 … kQuietAfterS quiet seconds (sequence stream of the seed).
struct Sequence {
    disturb::Scenario scenario;
    std::vector<std::pair<double, double>> windows;  // each disturbance's begin and end, s
};

Sequence random_sequence(std::uint64_t seed, double duration_s) {
    Sequence q;
    q.scenario.duration_s = duration_s;
    q.scenario.seed = seed;
    synth::Rng rng = disturb::stream(seed, 100);
    const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
    const auto horizontal_axis = [&] {
        const double a = uniform(0, 2 * M_PI);
        return Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    };
    double t = 10;
    for (;;) {
        const int kind = static_cast<int>(rng.next() % 6);
        double end = t;
        auto& sc = q.scenario;
        switch (kind) {
            case 0:
                sc.bursts.push_back({t, 3, uniform(0.2, 0.5), 2, 5, 8});
                end = t + 3;
                break;
            case 1:
                sc.taps.push_back({t, 10, 0.5, uniform(4, 8)});
                end = t + 4.5;
                break;
            case 2:
                sc.vibrations.push_back({t, 5, uniform(0.1, 0.3), uniform(20, 45), Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized()});
                end = t + 5;
                break;
            case 3: {  // 1 or 2 turns at 500–1000 °/s peak, back at 240 °/s peak
                const Eigen::Vector3d u = horizontal_axis();
                const double angle = 360.0 * (1 + rng.next() % 2), fwd = 2 * angle / uniform(500, 1000), back = 2 * angle / 240;
                sc.turns.push_back({u, t, fwd, angle, 0});
                sc.turns.push_back({u, t + fwd, back, -angle, 0});
                end = t + fwd + back;
                break;
            }
            case 4:
                sc.glitches.push_back({t, 0.2, rng.next() % 2 ? 250.0 : -250.0, static_cast<int>(rng.next() % 3)});
                end = t + 0.2;
                break;
            default: {  // flip over in 0.5 s (clipped), 3 s upside down, flip back
                const Eigen::Vector3d u = horizontal_axis();
                sc.turns.push_back({u, t, 0.5, 180, 0});
                sc.turns.push_back({u, t + 3.5, 0.5, -180, 0});
                end = t + 4;
                break;
            }
        }
        q.windows.emplace_back(t, end);
        t = end + uniform(kQuietAfterS - 7, kQuietAfterS);
        if (t + 10 + kQuietAfterS > duration_s) break;
    }
    return q;
}

}  // namespace

TEST_CASE("filter recovery: the generator's frames, signs and rates (static, tilted, gyro-integrated turn)") {
    // At rest, level: the sensor reads +1 g up and no rate (docs/filters.md "Frames").
    disturb::Scenario st;
    st.duration_s = 2;
    st.base = {};
    st.base.roll = {};
    st.base.pitch = {};
    st.base.yaw_rate_dps = 0;
    st.accel_noise_g = st.gyro_noise_dps = 0;
    st.gyro_bias_dps.setZero();
    const auto level = disturb::make(st);
    CHECK((level.imu.samples.back().accel_g - Eigen::Vector3d(0, 0, 1)).norm() < 1e-12);
    CHECK(level.imu.samples.back().gyro_dps.norm() < 1e-12);
    // Pitch +30° nose up reads (+0.5, 0, +0.866) g (conventions.md), and every filter says so.
    st.base.pitch = {30, 0, 0, 0};
    const auto pitched = disturb::make(st);
    CHECK((pitched.imu.samples.back().accel_g - Eigen::Vector3d(0.5, 0, std::cos(30 * disturb::kRadPerDeg))).norm() < 1e-12);
    for (const std::string& f : filters_to_run())
        CHECK(synth::run(pitched, f).inclination_max_deg < 0.01);
    // Upside down (a 180° offset about x): +1 g along −z_S.
    st.base.pitch = {};
    st.turns.push_back({Eigen::Vector3d::UnitX(), 100, 1, 0, 180});
    CHECK((disturb::make(st).imu.samples.back().accel_g - Eigen::Vector3d(0, 0, -1)).norm() < 1e-12);
    // The body rate is the trajectory's: integrating the noise-free, unclipped gyro (filter
    // `gyro`) through the base motion and a 2-turn 800 °/s turn follows the truth.
    disturb::Scenario turn = saturation_case().scenario;
    turn.accel_noise_g = turn.gyro_noise_dps = 0;
    turn.gyro_bias_dps.setZero();
    turn.gyro_range_dps = 1e6;
    const auto d = disturb::make(turn);
    CHECK(synth::run(d, "gyro").inclination_max_deg < 0.5);
    bool any_clipped = false;
    for (const auto& s : disturb::make(saturation_case().scenario).imu.samples)
        any_clipped = any_clipped || s.gyro_clipped == 0b011;
    CHECK(any_clipped);  // the device's ±250 °/s clips sensor x and y in the fast turn
}

TEST_SUITE("recovery") {
    TEST_CASE("filter recovery: linear-acceleration burst") { check_recovers(burst_case()); }
    TEST_CASE("filter recovery: taps clipped at ±2 g") {
        const Case c = taps_case();
        int clipped = 0;
        for (const auto& s : disturb::make(c.scenario).imu.samples) clipped += s.accel_clipped != 0;
        CHECK(clipped == 10);  // every tap reads full scale on some axis, nothing else does
        check_recovers(c);
    }
    TEST_CASE("filter recovery: vibration") { check_recovers(vibration_case()); }
    TEST_CASE("filter recovery: gyro saturation in a fast turn") { check_recovers(saturation_case()); }
    TEST_CASE("filter recovery: gyro glitch at full scale") { check_recovers(glitch_case()); }
    TEST_CASE("filter recovery: start upside down") { check_recovers(start_far_off_case()); }
}

TEST_SUITE("recovery") {
    TEST_CASE("filter recovery: 10 min of random disturbances — finite, unit, bounded, recovers after each") {
        const Sequence q = random_sequence(21, 600);
        const synth::Data d = disturb::make(q.scenario);
        const double level = accel_level_deg(q.scenario);
        MESSAGE(q.windows.size(), " disturbances, accelerometer level ", level, " deg");
        for (const std::string& f : filters_to_run()) {
            const auto est = fuse(d.imu, f, {}, Mount{});
            // Per disturbance: recovery measured up to the start of the next one.
            double worst_s = 0, worst_peak = 0;
            int failed = 0;
            for (std::size_t i = 0; i < q.windows.size(); ++i) {
                const double next = i + 1 < q.windows.size() ? q.windows[i + 1].first : d.imu.samples.back().t_s + 1;
                std::size_t k0 = static_cast<std::size_t>(std::llround(q.windows[i].first * 100));
                std::size_t k1 = std::min(est.size(), static_cast<std::size_t>(std::llround(next * 100)));
                const std::vector<OrientationSample> part(est.begin() + k0, est.begin() + k1);
                synth::Data dp;
                dp.truth.q_nb.assign(d.truth.q_nb.begin() + k0, d.truth.q_nb.begin() + k1);
                const Recovery r = measure(dp, part, q.windows[i].first, q.windows[i].second, level);
                worst_s = std::max(worst_s, r.recovery_s);
                worst_peak = std::max(worst_peak, r.peak_deg);
                failed += !(r.recovery_s <= kRecoveryBoundS);
            }
            bool finite_unit = true, p_finite = true;
            double p_max = 0;
            for (const auto& o : est) {
                finite_unit = finite_unit && o.q_nb.coeffs().allFinite() && std::abs(o.q_nb.norm() - 1) < 1e-6;
                if (find_filter(f).has_p_trace) {
                    p_finite = p_finite && std::isfinite(o.p_trace);
                    p_max = std::max(p_max, o.p_trace);
                }
            }
            MESSAGE("  ", f + (f == kDefaultFilter ? " (default)" : ""), ": ", failed, " not recovered within ",
                    kRecoveryBoundS, " s, worst recovery ", worst_s, " s, worst peak ", worst_peak, " deg, p_trace max ",
                    p_max, ", p_trace at the end ", est.back().p_trace);
            if (f != kDefaultFilter) continue;
            CAPTURE(f);
            CHECK(finite_unit);
            CHECK(p_finite);
            CHECK(p_max <= kPTraceCeiling);
            CHECK(failed == 0);
        }
    }
}
