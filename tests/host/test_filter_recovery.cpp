// Injected disturbances (issue #11): after any disturbance the default filter returns to
// accelerometer-level accuracy within a bounded time and stays there. Each case is slow true motion
// (disturbance_synth.hpp) with one disturbance and a quiet recovery period; the inclination error
// (metrics.hpp) must be ≤ the accelerometer level — max(1°, 2 × the RMSE of the accel-only baseline
// `accel` on the same motion without the disturbance) — from at most kRecoveryBoundS after the
// disturbance ends to the end of the run. The default filter is held to it; gekf, madgwick and
// mahony and complementary are reported (MESSAGE) for comparison. docs/filters.md ("Recovery from disturbances")
// lists the figures measured.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "disturbance_synth.hpp"
#include "tools/host/filters/filter.hpp"
#include "tools/host/metrics.hpp"

using namespace emu::host;

namespace {

// The recovery bound: time from the end of a disturbance until the inclination error is back at the
// accelerometer level for good. The accelerometer alone is there at once; a fused filter needs a
// few time constants of its accelerometer correction.
constexpr double kRecoveryBoundS = 5.0;
constexpr double kAccelLevelFloorDeg = 1.0;
// Quiet time after each disturbance: the bound plus 10 s of "stays there".
constexpr double kQuietAfterS = kRecoveryBoundS + 10.0;

// A covariance trace beyond an attitude variance of π² per axis (plus bias states) means nothing:
// p_trace must stay below this.
constexpr double kPTraceCeiling = 40.0;

const char* const kCompared[] = {"gekf", "madgwick", "mahony", "complementary"};

std::vector<std::string> filters_to_run() {
    std::vector<std::string> f{kDefaultFilter};
    for (const char* c : kCompared)
        if (std::find(f.begin(), f.end(), c) == f.end()) f.emplace_back(c);
    return f;
}

struct Case {
    const char* key;  // the TEST_CASE's handle
    std::string name;
    disturb::Scenario scenario;
    double begin_s, end_s;  // the disturbance
};

// The quiet motion, long enough for kQuietAfterS after a disturbance that ends at end_s.
disturb::Scenario quiet(double end_s, std::uint64_t seed) {
    disturb::Scenario s;
    s.duration_s = end_s + kQuietAfterS;
    s.seed = seed;
    return s;
}

// The table: each disturbance alone, from t = 10 s (the filters have converged by then), with its
// own noise seed.
std::vector<Case> make_cases() {
    std::vector<Case> cases;
    {
        Case c{"burst", "linear-acceleration burst (3 s, ±0.5 g, 2–5 Hz)", quiet(13, 11), 10, 13};
        c.scenario.bursts.push_back({10, 3, 0.5, 2, 5, 8});
        cases.push_back(c);
    }
    {
        Case c{"taps", "taps (10 × 8 g for 10 ms, 0.5 s apart, clipped at ±2 g)", quiet(14.5, 12), 10, 14.5};
        c.scenario.taps.push_back({10, 10, 0.5, 8});
        cases.push_back(c);
    }
    {
        Case c{"vibration", "vibration (5 s, 0.3 g at 40 Hz)", quiet(15, 13), 10, 15};
        c.scenario.vibrations.push_back({10, 5, 0.3, 40});
        cases.push_back(c);
    }
    {
        // Two full turns about a horizontal body axis at 800 °/s peak (both sensor axes it projects
        // on clip at ±250 °/s), then back at 240 °/s peak (not clipped): what the gyro lost stays
        // lost.
        const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 0).normalized();
        const double fwd_s = 2 * 720.0 / 800.0, back_s = 2 * 720.0 / 240.0, end_s = 10 + fwd_s + back_s;
        Case c{"saturation", "gyro saturation (2 turns at 800 °/s peak, clipped at ±250 °/s, then back)",
               quiet(end_s, 14), 10, end_s};
        c.scenario.turns.push_back({axis, 10, fwd_s, 720, 0});
        c.scenario.turns.push_back({axis, 10 + fwd_s, back_s, -720, 0});
        cases.push_back(c);
    }
    {
        // The gyro's x axis reads +250 °/s (full scale, flagged) for 0.2 s while the body does not
        // turn so: a wrong "lower bound on the rate".
        Case c{"glitch", "gyro glitch (x reads +250 °/s, flagged, for 0.2 s)", quiet(10.2, 15), 10, 10.2};
        c.scenario.glitches.push_back({10, 0.2, 250, 0});
        cases.push_back(c);
    }
    {
        // Upside down for 2 s, then turned upright in 0.5 s (720 °/s peak, clipped): the filter
        // starts right, and the clipped turn leaves it far off.
        Case c{"upside_down", "start upside down, turned upright in 0.5 s (clipped)", quiet(2.5, 16), 0, 2.5};
        c.scenario.turns.push_back({Eigen::Vector3d::UnitX(), 2.0, 0.5, -180, 180});
        cases.push_back(c);
    }
    return cases;
}

const std::vector<Case>& cases() {
    static const std::vector<Case> table = make_cases();
    return table;
}

const Case& case_named(const std::string& key) {
    for (const Case& c : cases())
        if (key == c.key) return c;
    throw std::logic_error("test_filter_recovery: no case '" + key + "'");
}

struct Recovery {
    double peak_deg = 0;    // largest inclination error from the start of the disturbance on
    double recovery_s = 0;  // from the end of the disturbance until it stays ≤ the level; inf: never
    double final_deg = 0;   // the error at the last sample looked at
};

// Over samples [k0, k1): k0 the start of the disturbance, k1 the end of the quiet time after it.
Recovery measure(const std::vector<OrientationSample>& est, const std::vector<Eigen::Quaterniond>& truth,
                 std::size_t k0, std::size_t k1, double end_s, double level_deg) {
    Recovery r;
    std::size_t first_good = k0;  // the first sample of the final run at or below the level
    for (std::size_t k = k0; k < k1; ++k) {
        const double e = inclination_error_deg(est[k].q_nb, truth[k]);
        r.peak_deg = std::max(r.peak_deg, std::isfinite(e) ? e : 180.0);
        if (!(e <= level_deg)) first_good = k + 1;
        r.final_deg = e;
    }
    r.recovery_s =
        first_good >= k1 ? std::numeric_limits<double>::infinity() : std::max(0.0, est[first_good].t_s - end_s);
    return r;
}

bool finite_unit(const std::vector<OrientationSample>& est) {
    for (const auto& o : est)
        if (!o.q_nb.coeffs().allFinite() || std::abs(o.q_nb.norm() - 1) > 1e-6) return false;
    return true;
}

std::size_t sample_at(double t_s, const disturb::Scenario& sc) {
    return static_cast<std::size_t>(std::llround(std::max(0.0, t_s) * sc.rate_hz));
}

// max(1°, 2 × the accel-only RMSE on the same motion without the disturbance).
double accel_level_deg(const disturb::Scenario& sc) {
    const synth::Data q = disturb::make(sc.quiet());
    return std::max(kAccelLevelFloorDeg, 2 * synth::run(q, "accel").inclination_rmse_deg);
}

std::string label(const std::string& f) { return f + (f == kDefaultFilter ? " (default)" : ""); }

void check_recovers(const Case& c) {
    const synth::Data d = disturb::make(c.scenario);
    const double level = accel_level_deg(c.scenario);
    MESSAGE(c.name, ": accelerometer level ", level, " deg, recovery bound ", kRecoveryBoundS, " s");
    for (const std::string& f : filters_to_run()) {
        const auto est = fuse(d.imu, f, {}, Mount{});
        const Recovery r = measure(est, d.truth.q_nb, sample_at(c.begin_s, c.scenario), est.size(), c.end_s, level);
        MESSAGE("  ", label(f), ": recovery ", r.recovery_s, " s, peak ", r.peak_deg, " deg, at the end ", r.final_deg,
                " deg");
        if (f != kDefaultFilter) continue;
        CAPTURE(f);
        CHECK(finite_unit(est));
        CHECK(r.recovery_s <= kRecoveryBoundS);
    }
}

// 10 min of all of the above in random order, parameters and axes, each followed by
// (kQuietAfterS − 7 s) … kQuietAfterS of quiet (the sequence's own stream of the seed).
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
                sc.vibrations.push_back({t, 5, uniform(0.1, 0.3), uniform(20, 45),
                                         Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized()});
                end = t + 5;
                break;
            case 3: {  // 1 or 2 turns at 500–1000 °/s peak, back at 240 °/s peak
                const Eigen::Vector3d u = horizontal_axis();
                const double angle = 360.0 * (1 + rng.next() % 2), fwd = 2 * angle / uniform(500, 1000),
                             back = 2 * angle / 240;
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
    CHECK((pitched.imu.samples.back().accel_g - Eigen::Vector3d(0.5, 0, std::cos(30 * disturb::kRadPerDeg))).norm() <
          1e-12);
    for (const std::string& f : filters_to_run()) CHECK(synth::run(pitched, f).inclination_max_deg < 0.01);
    // Upside down (a 180° offset about x): +1 g along −z_S.
    st.base.pitch = {};
    st.turns.push_back({Eigen::Vector3d::UnitX(), 100, 1, 0, 180});
    CHECK((disturb::make(st).imu.samples.back().accel_g - Eigen::Vector3d(0, 0, -1)).norm() < 1e-12);
    // The body rate is the trajectory's: integrating the noise-free, unclipped gyro (filter `gyro`)
    // through the base motion and a 2-turn 800 °/s turn follows the truth.
    disturb::Scenario turn = case_named("saturation").scenario;
    turn.accel_noise_g = turn.gyro_noise_dps = 0;
    turn.gyro_bias_dps.setZero();
    turn.gyro_range_dps = 1e6;
    const auto d = disturb::make(turn);
    CHECK(synth::run(d, "gyro").inclination_max_deg < 0.5);
    bool any_clipped = false;
    for (const auto& s : disturb::make(case_named("saturation").scenario).imu.samples)
        any_clipped = any_clipped || s.gyro_clipped == 0b011;
    CHECK(any_clipped);  // the device's ±250 °/s clips sensor x and y in the fast turn
    // Every case of the table ends with kQuietAfterS of quiet motion.
    for (const Case& c : cases()) CHECK(c.scenario.duration_s - c.end_s >= kQuietAfterS - 1e-9);
}

TEST_SUITE("recovery") {
    TEST_CASE("filter recovery: linear-acceleration burst") { check_recovers(case_named("burst")); }
    TEST_CASE("filter recovery: taps clipped at ±2 g") {
        const Case& c = case_named("taps");
        int clipped = 0;
        for (const auto& s : disturb::make(c.scenario).imu.samples) clipped += s.accel_clipped != 0;
        CHECK(clipped == 10);  // every tap reads full scale on some axis, nothing else does
        check_recovers(c);
    }
    TEST_CASE("filter recovery: vibration") { check_recovers(case_named("vibration")); }
    TEST_CASE("filter recovery: gyro saturation in a fast turn") { check_recovers(case_named("saturation")); }
    TEST_CASE("filter recovery: gyro glitch at full scale") { check_recovers(case_named("glitch")); }
    TEST_CASE("filter recovery: start upside down") { check_recovers(case_named("upside_down")); }

    TEST_CASE("filter recovery: 10 min of random disturbances stay finite and bounded and recover after each") {
        const Sequence q = random_sequence(21, 600);
        const synth::Data d = disturb::make(q.scenario);
        const double level = accel_level_deg(q.scenario);
        MESSAGE(q.windows.size(), " disturbances, accelerometer level ", level, " deg");
        for (const std::string& f : filters_to_run()) {
            const auto est = fuse(d.imu, f, {}, Mount{});
            // Each disturbance's recovery, measured up to the start of the next one.
            double worst_s = 0, worst_peak = 0;
            int failed = 0;
            for (std::size_t i = 0; i < q.windows.size(); ++i) {
                const std::size_t k1 =
                    i + 1 < q.windows.size() ? sample_at(q.windows[i + 1].first, q.scenario) : est.size();
                const Recovery r = measure(est, d.truth.q_nb, sample_at(q.windows[i].first, q.scenario), k1,
                                           q.windows[i].second, level);
                worst_s = std::max(worst_s, r.recovery_s);
                worst_peak = std::max(worst_peak, r.peak_deg);
                failed += !(r.recovery_s <= kRecoveryBoundS);
            }
            const bool has_p = find_filter(f).has_p_trace;
            bool p_finite = true;
            double p_max = 0;
            for (const auto& o : est)
                if (has_p) {
                    p_finite = p_finite && std::isfinite(o.p_trace);
                    p_max = std::max(p_max, o.p_trace);
                }
            MESSAGE(
                "  ", label(f), ": ", failed, " not recovered within ", kRecoveryBoundS, " s, worst recovery ", worst_s,
                " s, worst peak ", worst_peak, " deg",
                has_p ? ", p_trace max " + std::to_string(p_max) + ", at the end " + std::to_string(est.back().p_trace)
                      : std::string(", no p_trace"));
            if (f != kDefaultFilter) continue;
            CAPTURE(f);
            CHECK(finite_unit(est));
            CHECK(p_finite);
            CHECK(p_max <= kPTraceCeiling);
            CHECK(failed == 0);
        }
    }
}
