// Time bases (tools/host/timebase): the resampled one recovers each sensor's true rate and
// sample times from the counts per tick and a known signal on the 100 Hz grid; the seed's pads
// and drops to 10 per tick at k·T + i·T/10; lost ticks and FIFO overflows break the sample chain.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>

#include "test_decode_builder.hpp"
#include "tools/host/log_decode.hpp"
#include "tools/host/timebase.hpp"
#include "tools/host/units.hpp"

using namespace emu::host;

namespace {

using test_decode::Words;
constexpr double kPi = 3.14159265358979323846;

// A sensor producing samples at t0 + j / rate_hz, read at each tick's ISR, (k + 1)·T: tick k gets
// the samples produced in ((k)·T, (k+1)·T] (after t0). Values from f(t), in register words.
SensorLog simulate(double rate_hz, double t0, std::uint32_t ticks, const std::function<Words(double)>& f,
                   std::vector<double>* times = nullptr) {
    SensorLog s;
    s.present = true;
    std::size_t j = 0;
    for (std::uint32_t k = 0; k < ticks; ++k) {
        TickData t;
        t.tick = k;
        const double read = (k + 1) * kTickPeriod_s;
        for (;; ++j) {
            const double tj = t0 + static_cast<double>(j) / rate_hz;
            if (tj > read) break;
            t.samples.push_back(f(tj));
            if (times) times->push_back(tj);
        }
        s.ticks.push_back(t);
    }
    return s;
}

Words accel_sine(double t) {
    return {units::accel_word(0.5 * std::sin(2 * kPi * 2.0 * t)), 0, units::accel_word(1.0)};
}
Words gyro_sine(double t) { return {0, units::gyro_word(100 * std::sin(2 * kPi * 1.5 * t + 0.3)), 0}; }

}  // namespace

TEST_CASE("timebase: tick k's ISR is at (k + 1) T_tick, T_tick = 3277/32768 s") {
    CHECK(kTickPeriod_s == 3277.0 / 32768.0);
    CHECK(tick_time_s(0) == kTickPeriod_s);
    CHECK(tick_time_s(9) == doctest::Approx(1.00006103515625));
}

TEST_CASE("timebase: the true rate and sample times from the counts per tick") {
    // 108.7 Hz and 91.3 Hz: the counts per tick vary (10 or 11, 9 or 10) in a pattern that pins
    // the phase down.
    std::vector<double> ta, tg;
    DecodedLog log;
    log.accel = simulate(108.7, 0.0031, 300, accel_sine, &ta);
    log.gyro = simulate(91.3, 0.0072, 300, gyro_sine, &tg);
    const SensorTimeline a = estimate_timeline(log.accel, SensorKind::accel, nullptr);
    const SensorTimeline g = estimate_timeline(log.gyro, SensorKind::gyro, nullptr);
    CHECK(a.rate_hz == doctest::Approx(108.7).epsilon(1e-5));
    CHECK(g.rate_hz == doctest::Approx(91.3).epsilon(1e-5));
    REQUIRE(a.t_s.size() == ta.size());
    REQUIRE(g.t_s.size() == tg.size());
    double worst = 0;
    for (std::size_t i = 0; i < ta.size(); ++i) worst = std::max(worst, std::abs(a.t_s[i] - ta[i]));
    for (std::size_t i = 0; i < tg.size(); ++i) worst = std::max(worst, std::abs(g.t_s[i] - tg[i]));
    // The pattern of 300 counts pins each sample down to about 1 % of a sample period (and the
    // period to 1e-5): 0.2 ms.
    CHECK(worst < 0.2e-3);
    CHECK(a.segment_start == std::vector<std::size_t>{0});
}

TEST_CASE("timebase: at exactly 110 Hz and 90 Hz (11 and 9 per tick) the phase is known to half a sample") {
    std::vector<double> ta, tg;
    DecodedLog log;
    log.accel = simulate(110.0, 0.0031, 300, accel_sine, &ta);
    log.gyro = simulate(90.0, 0.0072, 300, gyro_sine, &tg);
    const SensorTimeline a = estimate_timeline(log.accel, SensorKind::accel, nullptr);
    const SensorTimeline g = estimate_timeline(log.gyro, SensorKind::gyro, nullptr);
    // The rate: one sample over the 30 s record at most, i.e. 1/30 Hz.
    CHECK(std::abs(a.rate_hz - 110.0) < 1.0 / 30);
    CHECK(std::abs(g.rate_hz - 90.0) < 1.0 / 30);
    double wa = 0, wg = 0;
    for (std::size_t i = 0; i < ta.size(); ++i) wa = std::max(wa, std::abs(a.t_s[i] - ta[i]));
    for (std::size_t i = 0; i < tg.size(); ++i) wg = std::max(wg, std::abs(g.t_s[i] - tg[i]));
    CHECK(wa <= 0.5 / 110 + 1e-6);
    CHECK(wg <= 0.5 / 90 + 1e-6);
}

TEST_CASE("timebase: a sine sampled at about 110 Hz in 0.1 s ticks comes out on the 100 Hz grid") {
    for (const double fa : {108.7, 110.0}) {
        CAPTURE(fa);
        const double fg = fa == 110.0 ? 90.0 : 91.3;
        DecodedLog log;
        log.accel = simulate(fa, 0.0031, 300, accel_sine);
        log.gyro = simulate(fg, 0.0072, 300, gyro_sine);
        TimebaseReport rep;
        const ImuSeries s = to_imu(log, Timebase::resample, nullptr, &rep);
        CHECK(rep.accel_rate_hz == doctest::Approx(fa).epsilon(3e-4));
        REQUIRE(s.samples.size() > 2900);
        double worst_a = 0, worst_g = 0, prev = -1;
        for (const auto& x : s.samples) {
            // On the grid: t = n / 100 exactly.
            CHECK(std::abs(x.t_s * 100 - std::round(x.t_s * 100)) < 1e-9);
            if (prev >= 0) CHECK(x.t_s - prev == doctest::Approx(0.01));
            prev = x.t_s;
            worst_a = std::max(worst_a, std::abs(x.accel_g.x() - 0.5 * std::sin(2 * kPi * 2.0 * x.t_s)));
            worst_g = std::max(worst_g, std::abs(x.gyro_dps.y() - 100 * std::sin(2 * kPi * 1.5 * x.t_s + 0.3)));
            CHECK(x.accel_g.z() == 1.0);
        }
        // Bound: linear interpolation misses at most h^2/8 |f''| = (1/fa)^2 / 8 * 0.5 (4 pi)^2
        // <= 8.4e-4 g (gyro: (1/fg)^2 / 8 * 100 (3 pi)^2 <= 0.14 deg/s), plus half a count
        // (1.2e-4 g, 0.004 deg/s), plus the time error times the steepest slope (6.3 g/s,
        // 942 deg/s/s): 0.2 ms where the counts pin the phase, half a sample period where not.
        const double dta = fa == 110.0 ? 0.5 / fa : 0.2e-3, dtg = fa == 110.0 ? 0.5 / fg : 0.2e-3;
        CHECK(worst_a < 8.4e-4 + 1.3e-4 + 6.3 * dta);
        CHECK(worst_g < 0.14 + 0.004 + 942 * dtg);
    }
}

TEST_CASE("timebase: the seed's - 10 samples per tick, padded with the last or cut, at k T + i T / 10") {
    DecodedLog log;
    log.gyro.present = log.accel.present = true;
    const std::vector<int> na = {11, 9, 10}, ng = {9, 10, 12};
    for (std::uint32_t k = 0; k < 3; ++k) {
        TickData a, g;
        a.tick = g.tick = k;
        for (int i = 0; i < na[k]; ++i) a.samples.push_back({units::accel_word(0.01 * (10 * k + i)), 0, 0});
        for (int i = 0; i < ng[k]; ++i) g.samples.push_back({units::gyro_word(10 * k + i), 0, 0});
        log.accel.ticks.push_back(a);
        log.gyro.ticks.push_back(g);
    }
    TimebaseReport rep;
    const ImuSeries s = to_imu(log, Timebase::seed, nullptr, &rep);
    REQUIRE(s.samples.size() == 30);
    CHECK(rep.padded == 2);   // accel tick 1 (9), gyro tick 0 (9)
    CHECK(rep.dropped == 3);  // accel tick 0 (11), gyro tick 2 (12)
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 10; ++i) {
            const ImuSample& x = s.samples[static_cast<std::size_t>(10 * k + i)];
            CHECK(x.t_s == doctest::Approx(k * kTickPeriod_s + i * kTickPeriod_s / 10).epsilon(1e-12));
            const int ia = std::min(i, na[static_cast<std::size_t>(k)] - 1);
            const int ig = std::min(i, ng[static_cast<std::size_t>(k)] - 1);
            CHECK(x.accel_g.x() == units::accel_g(units::accel_word(0.01 * (10 * k + ia))));
            CHECK(x.gyro_dps.x() == doctest::Approx(10 * k + ig));
        }
}

TEST_CASE("timebase: a lost tick and a FIFO overflow break the sample chain, no rows in the gap") {
    DecodedLog log;
    log.accel = simulate(110.0, 0.0031, 60, accel_sine);
    log.gyro = simulate(90.0, 0.0072, 60, gyro_sine);
    log.gyro.ticks.erase(log.gyro.ticks.begin() + 20);  // tick 20 lost in the gyro region
    log.accel.ticks[40].overflow = true;                 // samples lost before accelerometer tick 40
    const SensorTimeline g = estimate_timeline(log.gyro, SensorKind::gyro, nullptr);
    const SensorTimeline a = estimate_timeline(log.accel, SensorKind::accel, nullptr);
    CHECK(g.segment_start.size() == 2);
    CHECK(a.segment_start.size() == 2);
    CHECK(g.rate_hz == doctest::Approx(90.0).epsilon(1e-3));
    REQUIRE(g.segment_start.size() == 2);
    const ImuSeries s = resample_linear(a, g);
    // The gyro gap: samples of tick 20 were produced in (20 T, 21 T]: no grid point strictly
    // inside the gap between the last sample before it and the first after.
    const double gap0 = g.t_s[g.segment_start[1] - 1], gap1 = g.t_s[g.segment_start[1]];
    CHECK(gap1 - gap0 > 0.1);
    bool jump = false;
    for (std::size_t i = 0; i < s.samples.size(); ++i) {
        CHECK(!(s.samples[i].t_s > gap0 + 1e-9 && s.samples[i].t_s < gap1 - 1e-9));
        if (i && s.samples[i].t_s - s.samples[i - 1].t_s > 0.015) jump = true;
    }
    CHECK(jump);
}

TEST_CASE("timebase: the accelerometer through the gyro's aux master - the zero record left out, one sample earlier") {
    // accel_bus gyro_aux (the logger's parameter): both regions hold the same count every tick; record n of the
    // accelerometer holds the burst read with gyro sample n - 1, so the first is all zeros.
    std::vector<double> tg;
    DecodedLog log;
    log.gyro = simulate(90.0, 0.0072, 50, gyro_sine, &tg);
    log.accel = log.gyro;
    std::size_t j = 0;
    for (auto& t : log.accel.ticks)
        for (auto& w : t.samples) {
            w = j < 2 ? Words{0, 0, 0} : accel_sine(tg[j - 1]);  // the second: before the first conversion
            ++j;
        }
    CHECK(accel_via_aux(log));
    TimebaseReport rep;
    const ImuSeries s = to_imu(log, Timebase::resample, nullptr, &rep);
    CHECK(rep.accel_aux);
    REQUIRE(!s.samples.empty());
    for (const auto& x : s.samples) {
        CHECK(x.accel_g.z() == 1.0);  // never the zero record
        CHECK(std::abs(x.accel_g.x() - 0.5 * std::sin(2 * kPi * 2.0 * x.t_s)) < 0.03);
    }
    // Independent clocks (the default jumpers) never look like this.
    DecodedLog direct;
    direct.gyro = log.gyro;
    direct.accel = simulate(110.0, 0.0031, 50, accel_sine);
    CHECK(!accel_via_aux(direct));
}
