// robust's revisions (Filter::revised, issue #11): while its gyro is clipped the filter can only
// take full scale for the rate; when the spell has ended it bridges the rotation it missed and
// replays the spell. Offline (smooth = 1) the replayed attitudes replace what the spell's own
// samples were given, and fuse() puts them in place, in both passes. These tests drive the
// filter through one clipped turn and check each step of that.
#include <doctest/doctest.h>

#include <cmath>

#include "disturbance_synth.hpp"
#include "tools/host/filters/filter.hpp"
#include "tools/host/metrics.hpp"
#include "tools/host/quat.hpp"

using namespace emu::host;

namespace {

// A still body turned 120° about x in 0.4 s (raised-cosine rate, peak 600 °/s): the ±250 °/s
// gyro clips for about 0.2 s. The hand that turns it also shakes it (0.8 g at 2–5 Hz, as a
// lever arm would), so that the accelerometer cannot tell the tilt during the turn either. No
// noise, no bias: the error is the clipping's.
synth::Data clipped_turn() {
    disturb::Scenario sc;
    sc.duration_s = 8;
    sc.base = disturb::Base{{0, 0, 0.3, 0}, {0, 0, 0.2, 0}, 0, 0};
    sc.accel_noise_g = sc.gyro_noise_dps = 0;
    sc.gyro_bias_dps.setZero();
    sc.turns.push_back({Eigen::Vector3d::UnitX(), 3.0, 0.4, 120, 0});
    sc.bursts.push_back({2.8, 0.9, 0.8, 2, 5, 8});
    return disturb::make(sc);
}

double inclination_deg(const Eigen::Quaterniond& est, const Eigen::Quaterniond& truth) {
    return inclination_error_deg(est, truth);
}

struct Stepped {
    std::vector<Filter::Estimate> live;  // what q_nb()/p_trace() said at each step
    std::vector<Filter::Estimate> final_;  // with every revision applied
    std::size_t revisions = 0, revised_samples = 0;
    bool last_is_current = true;  // every revised() ended with the current step's estimate
};

Stepped step_through(const synth::Data& d, double smooth) {
    FilterParams p;
    p.values["smooth"] = smooth;
    p = without_gyro_delay("robust", p);
    const FilterInfo& info = find_filter("robust");
    auto f = info.make(resolve_params(info, p));
    const Mount mount{};
    const Eigen::Matrix3d b_from_s = mount.body_from_sensor();
    f->set_sensor_axes(b_from_s);
    Stepped out;
    const auto& s = d.imu.samples;
    for (std::size_t k = 0; k < s.size(); ++k) {
        const Eigen::Vector3d a = b_from_s * s[k].accel_g, w = b_from_s * (s[k].gyro_dps * quat::kRadPerDeg);
        if (k == 0)
            f->start(a, w);
        else
            f->step_flagged(a, w, s[k].t_s - s[k - 1].t_s, s[k].accel_clipped, s[k].gyro_clipped);
        out.live.push_back({f->q_nb(), f->p_trace()});
        out.final_.push_back(out.live.back());
        const auto& rev = f->revised();
        if (rev.empty()) continue;
        ++out.revisions;
        out.revised_samples += rev.size();
        out.last_is_current = out.last_is_current && rev.back().q_nb.coeffs() == f->q_nb().coeffs();
        REQUIRE(rev.size() <= k + 1);
        for (std::size_t j = 0; j < rev.size(); ++j) out.final_[k + 1 - rev.size() + j] = rev[j];
    }
    return out;
}

}  // namespace

TEST_CASE("robust revisions: a clipped turn's samples get the bridged attitude, offline only") {
    const synth::Data d = clipped_turn();
    std::size_t clipped = 0;
    for (const auto& s : d.imu.samples) clipped += s.gyro_clipped != 0;
    REQUIRE(clipped >= 15);  // the turn does clip (about 0.2 s at 100 Hz)

    const Stepped on = step_through(d, 1);
    CHECK(on.revisions >= 1);
    // The revision covers the spell: at least its clipped samples, ending with the current step.
    CHECK(on.revised_samples >= clipped);
    CHECK(on.last_is_current);

    // In the turn, the revised attitudes are better than the live ones, which took ±250 °/s
    // for a rate of up to 600 °/s (today 10.1° against 7.2° RMS; the rest is the bridge's
    // own error: its parabola is sharper than the raised cosine's top, so it misses ~10° of
    // the turn, and the live estimate ends the spell with the same).
    const auto rms_in_turn = [&](const std::vector<Filter::Estimate>& e) {
        double sum = 0;
        int n = 0;
        for (std::size_t k = 0; k < d.imu.samples.size(); ++k) {
            const double t = d.imu.samples[k].t_s;
            if (t < 3.0 || t > 3.4) continue;
            sum += std::pow(inclination_deg(e[k].q_nb, d.truth.q_nb[k]), 2);
            ++n;
        }
        return std::sqrt(sum / n);
    };
    const double live_rms = rms_in_turn(on.live), final_rms = rms_in_turn(on.final_);
    CAPTURE(live_rms);
    CAPTURE(final_rms);
    CHECK(live_rms > 8);                   // the clipped rate's error
    CHECK(final_rms < 0.8 * live_rms);  // the bridge's (without revisions: equal)

    // smooth = 0 is the causal filter (as on a device): it never revises the past.
    const Stepped off = step_through(d, 0);
    CHECK(off.revisions == 0);

    // fuse() applies the revisions (and combines with the backward pass, which meets the turn
    // from its other end): its output in the turn is no worse than the revised attitude.
    FilterParams p;
    p = without_gyro_delay("robust", p);
    const auto fused = fuse(d.imu, "robust", p, Mount{});
    std::vector<Filter::Estimate> fused_e;
    for (const auto& o : fused) fused_e.push_back({o.q_nb, o.p_trace});
    const double fused_rms = rms_in_turn(fused_e);
    CAPTURE(fused_rms);
    CHECK(fused_rms < 0.7 * live_rms);
}
