// Kinematic identities: for every primitive and across every transition, omega is the
// derivative of q, alpha of omega, v of p, a of v, and f = R^T (a - g) / g0; the profile is
// continuous (C2) at segment boundaries; rotations integrate to their angles.
#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>

#include "motion_helpers.hpp"

using namespace emu::motion;
using namespace motion_test;

namespace {

void check_profile(const std::vector<SegmentSpec>& segs, const char* what) {
    Mount m;
    m.lever_arm_b_m = {0.08, -0.05, 0.03};  // off the segment's origin: lever-arm terms on
    const auto tr = make_profile(segs, m, 7);
    const double T = tr->duration_s();
    std::vector<double> times;
    for (int i = 0; i <= 3000; ++i) times.push_back(T * i / 3000.0 + 1e-4);
    Mismatch worst;
    // The single fields the chips ask for (Trajectory::omega_b_dps, temperature_c) are at()'s
    // to the bit, in blends and before the start too: the gyro's samples use them
    // (docs/performance.md, issue #12 third pass).
    int field_mismatches = 0;
    for (double t : {-1.0, 0.0, 0.25, 0.5, 0.999}) times.push_back(t);
    for (double t : times) {
        const State s = tr->at(t);
        const Eigen::Vector3d w = tr->omega_b_dps(t);
        if (!(w.x() == s.omega_b_dps.x() && w.y() == s.omega_b_dps.y() && w.z() == s.omega_b_dps.z()) ||
            tr->temperature_c(t) != s.temperature_c)
            ++field_mismatches;
    }
    CAPTURE(what);
    CHECK(field_mismatches == 0);
    for (double t : times) {
        if (t < 1e-4) continue;
        const Mismatch mm = consistency(*tr, t);
        worst.omega = std::max(worst.omega, mm.omega);
        worst.alpha = std::max(worst.alpha, mm.alpha);
        worst.v = std::max(worst.v, mm.v);
        worst.a = std::max(worst.a, mm.a);
        worst.f = std::max(worst.f, mm.f);
    }
    CHECK(worst.omega < 1e-5);
    CHECK(worst.alpha < 1e-3);
    CHECK(worst.v < 1e-5);
    CHECK(worst.a < 1e-3);
    CHECK(worst.f < 1e-12);
}

// Largest jump of omega and f across the boundaries of a profile, over a 2 us gap.
double worst_jump(const Trajectory& tr, const std::vector<double>& boundaries) {
    double worst = 0;
    for (double b : boundaries) {
        const State l = tr.at(b - 1e-6), r = tr.at(b + 1e-6);
        worst = std::max(worst, (l.omega_b_dps - r.omega_b_dps).norm());
        worst = std::max(worst, 100 * (l.f_b_g - r.f_b_g).norm());
        worst = std::max(worst, 100 * (l.v_n_mps - r.v_n_mps).norm());
    }
    return worst;
}

}  // namespace

TEST_CASE("motion: kinematic identities hold for every primitive with a lever arm") {
    const auto tilt = seg("static", {{"duration_s", 2}, {"roll_deg", 10}, {"pitch_deg", -5}, {"yaw_deg", 30}});
    check_profile({tilt, seg("static", {{"duration_s", 3}, {"roll_deg", -40}, {"pitch_deg", 60}})}, "static");
    for (const char* wf : {"sine", "step", "ramp", "constant"})
        for (const char* ax : {"x", "y", "z"}) {
            auto r = seg("rotate", {{"duration_s", 6}}, {{"axis", ax}, {"waveform", wf}});
            check_profile({tilt, r}, wf);
        }
    for (const char* pl : {"waist", "wrist", "ankle"})
        for (const char* side : {"left", "right"}) {
            // side applies to the wrist and ankle only (refused at the waist).
            if (std::string(pl) == "waist" && std::string(side) == "right") continue;
            auto w = seg("walk", {{"duration_s", 12}, {"cadence_spm", 112}}, {{"placement", pl}});
            if (std::string(pl) != "waist") w.words["side"] = side;
            check_profile({seg("static", {{"duration_s", 2}}), w, seg("static", {{"duration_s", 2}})}, pl);
        }
    check_profile({seg("static", {{"duration_s", 1}}), seg("sit_to_stand"), seg("static", {{"duration_s", 1}}),
                   seg("stand_to_sit"), seg("lie_down", {}, {{"posture", "left"}}), seg("get_up")},
                  "postures");
    for (const char* dir : {"forward", "backward", "lateral"})
        check_profile({seg("static", {{"duration_s", 1}}), seg("fall", {{"lie_s", 3}}, {{"direction", dir}})}, dir);
    check_profile({seg("lie_down"), seg("sleep", {{"duration_s", 1800}, {"turns_per_hour", 20}, {"plm_per_hour", 100}},
                                        {{"placement", "ankle"}}),
                   seg("get_up")},
                  "sleep");
    check_profile({tilt, seg("tremor", {{"duration_s", 8}}, {{"axis", "y"}})}, "tremor");
}

TEST_CASE("motion: transitions between segments are continuous in rate, specific force and velocity") {
    // Jumps in attitude between segments are blended, not stepped.
    const std::vector<SegmentSpec> segs{
        seg("static", {{"duration_s", 3}}),
        seg("static", {{"duration_s", 3}, {"roll_deg", 45}}),
        seg("rotate", {{"duration_s", 4}, {"amplitude_deg", 40}, {"freq_hz", 1}}, {{"axis", "y"}}),
        seg("walk", {{"duration_s", 10}}, {{"placement", "wrist"}}),
        seg("tremor", {{"duration_s", 4}}),
        seg("sleep", {{"duration_s", 30}}),
        seg("static", {{"duration_s", 3}, {"roll_deg", 0}, {"pitch_deg", 0}}),
    };
    const auto tr = make_profile(segs, Mount{}, 3);
    std::vector<double> b;
    double t = 0;
    for (double d : {3.0, 3.0, 4.0, 10.0, 4.0, 30.0}) b.push_back(t += d);
    CHECK(worst_jump(*tr, b) < 1e-3);
    CHECK(tr->duration_s() == doctest::Approx(57));
    // The profile starts at rest at the origin and ends at rest.
    const State s0 = tr->at(0);
    CHECK(s0.p_n_m.norm() < 1e-12);
    CHECK(s0.v_n_mps.norm() < 1e-12);
    CHECK(s0.omega_b_dps.norm() < 1e-12);
    const State se = tr->at(60);
    CHECK(se.omega_b_dps.norm() < 1e-9);
    CHECK(se.v_n_mps.norm() < 1e-9);
    CHECK(se.f_b_g.z() == doctest::Approx(-1).epsilon(1e-9));
}

TEST_CASE("motion: constant rate rotation integrates to the angle") {
    const double rate = 90, T = 4, rise = 0.25;
    const auto tr = make_profile({seg("rotate", {{"duration_s", T}, {"rate_dps", rate}, {"rise_s", rise}},
                                      {{"axis", "x"}, {"waveform", "constant"}})},
                                 Mount{}, 1);
    // Trapezoid integration of the body rate at 1 kHz.
    double angle = 0;
    const double dt = 1e-3;
    Eigen::Vector3d prev = tr->at(0).omega_b_dps;
    for (int i = 1; i <= 5000; ++i) {
        const Eigen::Vector3d w = tr->at(i * dt).omega_b_dps;
        angle += 0.5 * (prev.x() + w.x()) * dt;
        prev = w;
    }
    CHECK(angle == doctest::Approx(rate * (T - rise)).epsilon(1e-6));
    CHECK(tr->at(2).omega_b_dps.x() == doctest::Approx(rate).epsilon(1e-12));
    // And q agrees: the final attitude is a roll by the same angle.
    const Eigen::Quaterniond want(Eigen::AngleAxisd(angle * kDeg, Eigen::Vector3d::UnitX()));
    CHECK(std::abs(std::abs(tr->at(T).q_nb.dot(want)) - 1) < 1e-9);
    // Ramp: the total angle is amplitude_deg; step: reached within rise_s.
    const auto ramp = make_profile({seg("rotate", {{"duration_s", 5}, {"amplitude_deg", 70}}, {{"waveform", "ramp"}, {"axis", "y"}})},
                                   Mount{}, 1);
    CHECK(euler_of(ramp->at(5).q_nb).pitch_deg == doctest::Approx(70).epsilon(1e-9));
    const auto step = make_profile(
        {seg("rotate", {{"duration_s", 3}, {"amplitude_deg", -45}, {"rise_s", 0.2}}, {{"waveform", "step"}, {"axis", "z"}})},
        Mount{}, 1);
    CHECK(euler_of(step->at(0.2).q_nb).yaw_deg == doctest::Approx(-45).epsilon(1e-9));
    CHECK(step->at(1).omega_b_dps.norm() < 1e-12);
}

TEST_CASE("motion: sine rotate has the set amplitude and frequency, like the seed's CMG tests") {
    const double A = 30, f = 0.5;
    const auto tr = make_profile({seg("rotate", {{"duration_s", 20}, {"amplitude_deg", A}, {"freq_hz", f}}, {{"axis", "x"}})},
                                 Mount{}, 1);
    double max_roll = 0, max_rate = 0;
    std::vector<double> rate;
    for (double t = 2; t < 18; t += 0.01) {
        const State s = tr->at(t);
        max_roll = std::max(max_roll, std::abs(euler_of(s.q_nb).roll_deg));
        max_rate = std::max(max_rate, std::abs(s.omega_b_dps.x()));
        rate.push_back(s.omega_b_dps.x());
        CHECK(std::abs(s.omega_b_dps.y()) + std::abs(s.omega_b_dps.z()) < 1e-9);
    }
    CHECK(max_roll == doctest::Approx(A).epsilon(1e-4));
    CHECK(max_rate == doctest::Approx(2 * M_PI * f * A).epsilon(1e-4));
    CHECK(peak_frequency(rate, 100, 0.1, 2, 0.002) == doctest::Approx(f).epsilon(0.01));
    // It starts and ends at rest at the starting attitude.
    CHECK(tr->at(0).omega_b_dps.norm() < 1e-12);
    CHECK(std::abs(euler_of(tr->at(20).q_nb).roll_deg) < 1e-9);
    // Integrating the gyro over one 2 s period in the steady part returns to the start (seed 5.3).
    double ang = 0;
    for (double t = 4; t < 6 - 1e-9; t += 1e-3) ang += tr->at(t + 5e-4).omega_b_dps.x() * 1e-3;
    CHECK(std::abs(ang) < 1e-3);
}
