// The PC side's one-at-a-time forms (docs/performance.md, "Issue #12: the PC side, streamed"):
// each must give exactly what the whole-series function gives, bit for bit, since emu run uses
// the one and `emu fuse`, `emu score`, `emu motion` the other.
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <doctest/doctest.h>

#include "test_filters_synth.hpp"
#include "tools/host/filters/filter.hpp"
#include "tools/host/metrics.hpp"
#include "tools/host/motion_params.hpp"
#include "tools/host/orientation.hpp"

using namespace emu::host;

namespace {

// 30 s of rolling, pitching and swaying at 100 Hz, with noise: every filter has work to do.
synth::Data moving() {
    synth::Motion m;
    m.roll = {5, 20, 0.5, 0};
    m.pitch = {-3, 10, 0.3, 1};
    m.yaw = {0, 30, 0.1, 0};
    m.accel_n_amp_g = 0.2;
    m.accel_n_freq_hz = 1.0;
    synth::Noise n;
    n.accel_g = 0.01;
    n.gyro_dps = 0.2;
    return synth::make(m, n, 30.0);
}

bool same_bits(const OrientationSample& a, const OrientationSample& b) {
    return std::memcmp(&a.t_s, &b.t_s, sizeof(double)) == 0 && std::memcmp(&a.p_trace, &b.p_trace, sizeof(double)) == 0 &&
           std::memcmp(a.q_nb.coeffs().data(), b.q_nb.coeffs().data(), 4 * sizeof(double)) == 0;
}

std::string slurp(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("streamed: fuse_each hands out fuse's estimates, bit for bit, for every filter (smoothers too)") {
    const synth::Data d = moving();
    for (const auto& info : filter_registry()) {
        CAPTURE(info.name);
        const auto whole = fuse(d.imu, info.name, FilterParams{}, Mount{});
        std::vector<OrientationSample> each;
        fuse_each(d.imu, info.name, FilterParams{}, Mount{}, [&each](const OrientationSample& e) { each.push_back(e); });
        REQUIRE(each.size() == whole.size());
        std::size_t differ = 0;
        for (std::size_t i = 0; i < whole.size(); ++i) differ += same_bits(each[i], whole[i]) ? 0 : 1;
        CHECK(differ == 0);
    }
    // The same checks, the same messages.
    ImuSeries bad = d.imu;
    bad.samples[7].t_s = bad.samples[6].t_s;
    const auto nothing = [](const OrientationSample&) {};
    CHECK_THROWS_WITH_AS(fuse_each(bad, "gyro", FilterParams{}, Mount{}, nothing), doctest::Contains("does not increase"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(fuse_each(d.imu, "nope", FilterParams{}, Mount{}, nothing), doctest::Contains("unknown filter"),
                         std::invalid_argument);
}

TEST_CASE("streamed: OrientationScorer one estimate at a time equals score_orientation") {
    const synth::Data d = moving();
    const auto est = fuse(d.imu, "madgwick", FilterParams{}, Mount{});
    for (const double from_s : {-1e300, 0.0, 12.5}) {
        CAPTURE(from_s);
        const OrientationScore whole = score_orientation(est, d.truth, from_s);
        OrientationScorer scorer(d.truth, from_s);  // no size hint: it grows as it must
        for (const auto& e : est) scorer.add(e);
        CHECK(score_json(scorer.finish()).dump() == score_json(whole).dump());
        CHECK(scorer.finish().samples == whole.samples);
    }
    OrientationScorer late(d.truth, 1e9, est.size());
    for (const auto& e : est) late.add(e);
    CHECK_THROWS_WITH_AS(late.finish(), doctest::Contains("no estimate overlaps the truth (estimates 0.000..30.000 s"),
                         std::invalid_argument);
}

TEST_CASE("streamed: OrientationCsvWriter row by row writes write_orientation_csv's bytes") {
    const synth::Data d = moving();
    const auto est = fuse(d.imu, "robust", FilterParams{}, Mount{});
    const std::string a = "/tmp/emu_host_test_streamed_a.csv", b = "/tmp/emu_host_test_streamed_b.csv";
    for (const bool p_trace : {false, true}) {
        write_orientation_csv(a, est, p_trace);
        OrientationCsvWriter w(b, p_trace);
        for (const auto& e : est) w.add(e);
        w.close();
        CHECK(slurp(a) == slurp(b));
    }
    std::remove(a.c_str());
    std::remove(b.c_str());
    CHECK(sizeof(OrientationSample) == 48);  // q first: no padding (a run holds 600 000 of them)
}

TEST_CASE("streamed: motion_input then motion_from_input equals motion_parameters, every method") {
    const synth::Data d = moving();
    const auto att = fuse(d.imu, "robust", FilterParams{}, Mount{});
    for (const MotionMethod method : {MotionMethod::rest, MotionMethod::window, MotionMethod::integrate}) {
        CAPTURE(motion_method_name(method));
        MotionOptions o;
        o.method = method;
        o.rest_gyro_dps = 30;  // some rests in this motion, so that the drift removal runs
        o.rest_accel_mps2 = 3;
        const auto whole = motion_parameters(d.imu, att, o);
        const auto two = motion_from_input(motion_input(d.imu, att, o), o);
        REQUIRE(two.size() == whole.size());
        std::size_t differ = 0, rests = 0;
        for (std::size_t i = 0; i < whole.size(); ++i) {
            const auto& x = whole[i];
            const auto& y = two[i];
            differ += (x.t_s == y.t_s && x.accel_n_mps2 == y.accel_n_mps2 && x.vel_n_mps == y.vel_n_mps &&
                       x.pos_n_m == y.pos_n_m && x.rest == y.rest)
                          ? 0
                          : 1;
            rests += x.rest ? 1 : 0;
        }
        CHECK(differ == 0);
        if (method == MotionMethod::rest) CHECK(rests > 0);
    }
    // The attitude's span and fewer than two rows: the same error from the first step.
    const std::vector<AttitudeSample> none;
    CHECK_THROWS_WITH_AS(motion_input(d.imu, none, MotionOptions{}), doctest::Contains("no orientation samples"),
                         std::invalid_argument);
}
