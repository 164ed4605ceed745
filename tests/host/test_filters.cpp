// The filters (tools/host/filters) on synthetic motion with known truth: signs of static tilt,
// a 0.5 Hz roll sine (the seed's test motion, §5 and §6.5), combined motion with translational
// acceleration, the mount, and the registry. Bounds are the measured values with margin
// (docs/filters.md lists the measurements).
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include <doctest/doctest.h>

#include "test_filters_synth.hpp"
#include "tools/host/csv.hpp"
#include "tools/host/filters/filter.hpp"
#include "tools/host/quat.hpp"

using namespace emu::host;

namespace {

const std::string kAll[] = {"seed_ekf", "gekf", "robust", "gyro", "accel", "complementary", "madgwick", "mahony"};

ImuSeries constant(const Eigen::Vector3d& accel_s_g, double duration_s) {
    ImuSeries s;
    for (int k = 0; k <= duration_s * 100; ++k) s.samples.push_back(ImuSample{k * 0.01, accel_s_g, Eigen::Vector3d::Zero()});
    return s;
}

Eigen::Vector3d last_euler_deg(const std::vector<OrientationSample>& o) {
    return quat::to_euler(o.back().q_nb) * quat::kDegPerRad;
}

}  // namespace

TEST_CASE("filters: static tilt converges to the right roll and pitch, with the right signs") {
    // docs/conventions.md worked example: pitch +30° nose up → accel S = (+0.5, 0, +0.866) g;
    // roll +30° right side down → (0, +0.5, +0.866) g; level → (0, 0, +1) g.
    const double c = std::cos(30 * quat::kRadPerDeg);
    struct Case {
        Eigen::Vector3d accel_s;
        double roll_deg, pitch_deg;
    } cases[] = {{{0.5, 0, c}, 0, 30}, {{0, 0.5, c}, 30, 0}, {{0, 0, 1}, 0, 0}, {{-0.5, 0, c}, 0, -30},
                 {{0, -1, 0}, -90, 0}};
    for (const auto& cs : cases)
        for (const std::string& f : kAll) {
            CAPTURE(f);
            CAPTURE(cs.accel_s.transpose());
            const auto o = fuse(constant(cs.accel_s, 5.0), f, {}, Mount{});
            const Eigen::Vector3d e = last_euler_deg(o);
            CHECK(std::abs(e.x() - cs.roll_deg) < 0.01);
            CHECK(std::abs(e.y() - cs.pitch_deg) < 0.01);
        }
}

TEST_CASE("filters: a static tilt far from the start is reached (a fused filter corrects, gyro does not)") {
    // Start level, then the accelerometer jumps to pitch +30° with no rate: only the filters that
    // use the accelerometer move; the time they take shows their crossover.
    const double c = std::cos(30 * quat::kRadPerDeg);
    ImuSeries s = constant({0, 0, 1}, 60.0);
    for (auto& x : s.samples)
        if (x.t_s > 0.005) x.accel_g = {0.5, 0, c};
    std::map<std::string, double> pitch;
    for (const std::string& f : kAll) pitch[f] = last_euler_deg(fuse(s, f, {}, Mount{})).y();
    CHECK(std::abs(pitch["gyro"]) < 1e-9);
    for (const char* f : {"seed_ekf", "accel", "complementary", "madgwick", "mahony", "gekf"}) {
        CAPTURE(f);
        CHECK(std::abs(pitch[f] - 30) < 0.5);
    }
}

TEST_CASE("filters: 0.5 Hz 30° roll sine with noise — every filter within its bound, seed_ekf as Table 6.1") {
    synth::Motion m;
    m.roll = {0, 30, 0.5, 0};
    synth::Noise n;
    n.accel_g = 0.003;          // MMA8451Q ±2 g: 99 µg/√Hz → ~3 mg rms at 100 Hz bandwidth
    n.gyro_dps = 0.1;           // IMU-3000: 0.01 °/s/√Hz → 0.1 °/s rms at 100 Hz
    n.gyro_bias_dps = {0.2, -0.1, 0.1};
    n.seed = 6;
    const auto d = synth::make(m, n, 60.0);
    // Measured (docs/filters.md) inclination RMSE, deg; bounds ~1.5× plus a floor.
    const std::map<std::string, double> bound = {{"seed_ekf", 0.2}, {"gekf", 0.15}, {"robust", 0.45}, {"gyro", 12.0},
                                                 {"accel", 0.4},    {"complementary", 0.35}, {"madgwick", 1.0},
                                                 {"mahony", 0.35}};
    std::map<std::string, double> rmse;
    for (const std::string& f : kAll) {
        const auto s = synth::run(d, f, 2.0);
        rmse[f] = s.inclination_rmse_deg;
        MESSAGE(f, ": inclination rmse ", s.inclination_rmse_deg, " deg, roll corr ", s.roll.corr, " rel ",
                s.roll.rel_rms_pct, " %");
        CAPTURE(f);
        CHECK(s.inclination_rmse_deg < bound.at(f));
        CHECK(s.roll.corr > 0.98);
    }
    // The seed's Table 6.1: roll corr 0.998, rel. RMS 5.5 %; our seed_ekf does at least as well.
    const auto se = synth::run(d, "seed_ekf", 2.0);
    CHECK(se.roll.corr > 0.998);
    CHECK(se.roll.rel_rms_pct < 5.5);
    for (const std::string& f : kAll)
        if (f != "gekf") CHECK(rmse["gekf"] < rmse[f]);
}

TEST_CASE("filters: roll, pitch and yaw with translational acceleration — the default rejects it best") {
    synth::Motion m;
    m.roll = {10, 25, 0.5, 0};
    m.pitch = {-5, 20, 0.3, 1.0};
    m.yaw = {0, 90, 0.1, 0};
    m.accel_n_amp_g = 0.3;  // a 1 Hz ±0.3 g sway: the accelerometer alone tilts by up to ~17°
    m.accel_n_freq_hz = 1.0;
    synth::Noise n;
    n.accel_g = 0.003;
    n.gyro_dps = 0.1;
    n.gyro_bias_dps = {0.3, 0.2, -0.2};
    n.seed = 7;
    const auto d = synth::make(m, n, 60.0);
    std::map<std::string, double> rmse;
    for (const std::string& f : kAll) {
        rmse[f] = synth::run(d, f, 2.0).inclination_rmse_deg;
        MESSAGE(f, ": inclination rmse ", rmse[f], " deg");
    }
    CHECK(rmse["accel"] > 5.0);
    CHECK(rmse["gekf"] < 1.0);
    // The default (robust, averaging the accelerometer in the gyro's frame) rejects the sway best;
    // gekf beats every other.
    for (const std::string& f : kAll) {
        if (f != kDefaultFilter) CHECK(rmse[kDefaultFilter] < rmse[f]);
        if (f != "gekf" && f != kDefaultFilter) CHECK(rmse["gekf"] < rmse[f]);
    }
}

TEST_CASE("filters: the mount maps sensor axes to body (conventions.md examples)") {
    // Mount yaw 90° with the segment pitched up 30° → accel S = (0, −0.5, +0.866) g; fused with
    // that mount the body reads pitch +30°, roll 0.
    const double c = std::cos(30 * quat::kRadPerDeg);
    for (const std::string& f : kAll) {
        CAPTURE(f);
        const Eigen::Vector3d e = last_euler_deg(fuse(constant({0, -0.5, c}, 2.0), f, {}, Mount{0, 0, 90}));
        CHECK(std::abs(e.x()) < 0.01);
        CHECK(std::abs(e.y() - 30) < 0.01);
        // Board face down (mount roll 180°) at rest reads (0, 0, −1) g: the body is level.
        const Eigen::Vector3d l = last_euler_deg(fuse(constant({0, 0, -1}, 2.0), f, {}, Mount{180, 0, 0}));
        CHECK(std::abs(quat::wrap_deg(l.x())) < 0.01);
        CHECK(std::abs(l.y()) < 0.01);
    }
    // A moving case: data generated with a mount and fused with it gives the body attitude that
    // the same motion gives with mount zero (these three filters treat all body axes alike).
    synth::Motion m;
    m.roll = {0, 30, 0.5, 0};
    m.pitch = {10, 15, 0.25, 0};
    synth::Noise n;
    n.seed = 3;
    n.accel_g = 0.003;
    n.gyro_dps = 0.1;
    const Mount mount{20, -60, 45};
    const auto d0 = synth::make(m, n, 20.0);
    auto dm = d0;
    for (auto& x : dm.imu.samples) {  // the same body signals, seen by the mounted board
        x.accel_g = mount.sensor_from_body() * (Mount{}.body_from_sensor() * x.accel_g);
        x.gyro_dps = mount.sensor_from_body() * (Mount{}.body_from_sensor() * x.gyro_dps);
    }
    for (const char* f : {"gyro", "gekf", "mahony"}) {
        CAPTURE(f);
        const auto a = fuse(d0.imu, f, {}, Mount{});
        const auto b = fuse(dm.imu, f, {}, mount);
        double worst = 0;
        for (std::size_t k = 0; k < a.size(); ++k)
            worst = std::max(worst, inclination_error_deg(a[k].q_nb, b[k].q_nb));
        CHECK(worst < 1e-6);
        CHECK(synth::run(dm, f, 0, {}, mount).inclination_rmse_deg ==
              doctest::Approx(synth::run(d0, f, 0, {}, Mount{}).inclination_rmse_deg).epsilon(1e-6));
    }
}

TEST_CASE("filters: the same input gives the same output, rate from t_s or --rate-hz") {
    synth::Motion m;
    m.roll = {0, 30, 0.5, 0};
    synth::Noise n;
    n.accel_g = 0.003;
    n.gyro_dps = 0.1;
    const auto d = synth::make(m, n, 5.0);
    for (const std::string& f : kAll) {
        const auto a = fuse(d.imu, f, {}, Mount{});
        const auto b = fuse(d.imu, f, {}, Mount{}, 100.0);
        REQUIRE(a.size() == d.imu.samples.size());
        bool same = true;
        for (std::size_t k = 0; k < a.size(); ++k)
            same = same && (a[k].q_nb.coeffs() - b[k].q_nb.coeffs()).norm() < 1e-9 && a[k].t_s == d.imu.samples[k].t_s;
        CAPTURE(f);
        CHECK(same);
    }
}

TEST_CASE("filters: registry, parameters and errors") {
    const auto& r = filter_registry();
    REQUIRE(r.size() == 8);
    for (const std::string& f : kAll) CHECK(find_filter(f).description.size() > 10);
    CHECK_THROWS_WITH_AS(find_filter("kalman"), doctest::Contains("seed_ekf, gekf"), std::invalid_argument);
    FilterParams p;
    p.set("beta=0.1");
    CHECK(resolve_params(find_filter("madgwick"), p)("beta") == 0.1);
    CHECK_THROWS_WITH_AS(resolve_params(find_filter("mahony"), p), doctest::Contains("no parameter 'beta'"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(p.set("beta"), doctest::Contains("name=value"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(p.set("beta=x"), doctest::Contains("not a finite number"), std::invalid_argument);
    // A larger Madgwick β follows the accelerometer faster.
    const double c = std::cos(30 * quat::kRadPerDeg);
    ImuSeries s = constant({0, 0, 1}, 1.0);
    for (auto& x : s.samples)
        if (x.t_s > 0.005) x.accel_g = {0.5, 0, c};
    FilterParams slow, fast;
    slow.set("beta=0.01");
    fast.set("beta=0.5");
    CHECK(last_euler_deg(fuse(s, "madgwick", fast, Mount{})).y() > last_euler_deg(fuse(s, "madgwick", slow, Mount{})).y() + 5);
    ImuSeries bad = constant({0, 0, 1}, 0.05);
    bad.samples[3].t_s = bad.samples[2].t_s;
    CHECK_THROWS_WITH_AS(fuse(bad, "gekf", {}, Mount{}), doctest::Contains("sample 4"), std::invalid_argument);
    bad.samples[3].t_s = 0.03;
    bad.samples[2].accel_g.x() = std::nan("");
    CHECK_THROWS_WITH_AS(fuse(bad, "gekf", {}, Mount{}), doctest::Contains("sample 3"), std::invalid_argument);
    CHECK_THROWS_AS(fuse(ImuSeries{}, "gekf", {}, Mount{}), std::invalid_argument);
    CHECK_THROWS_WITH_AS(parse_mount("0,90"), doctest::Contains("expected 3"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(parse_mount("0,x,0"), doctest::Contains("'x' is not a number"), std::invalid_argument);
    CHECK(parse_mount("1.5,-2,3").pitch_deg == -2);
}

TEST_CASE("emu fuse / emu score: the command line end to end (skipped if the emu binary is not built)") {
    std::FILE* probe = std::fopen(EMU_BINARY, "rb");
    if (!probe) {
        MESSAGE("skipped: " EMU_BINARY " not built");
        return;
    }
    std::fclose(probe);
    synth::Motion m;
    m.roll = {0, 30, 0.5, 0};
    synth::Noise n;
    n.accel_g = 0.003;
    n.gyro_dps = 0.1;
    const auto d = synth::make(m, n, 10.0);
    const std::string dir = "/tmp/emu_host_test_fuse_cli";
    std::system(("mkdir -p " + dir).c_str());
    write_imu_csv(dir + "/imu.csv", d.imu);
    write_orientation_csv(dir + "/truth.csv", [&] {
        std::vector<OrientationSample> t;
        for (std::size_t k = 0; k < d.truth.t_s.size(); ++k) t.push_back({d.truth.t_s[k], d.truth.q_nb[k]});
        return t;
    }(), false);
    const std::string emu = EMU_BINARY;
    auto rc = [](const std::string& cmd) { return WEXITSTATUS(std::system((cmd + " > /dev/null 2>&1").c_str())); };
    REQUIRE(rc(emu + " fuse " + dir + "/imu.csv --filter seed_ekf --out " + dir + "/a.csv") == 0);
    REQUIRE(rc(emu + " fuse " + dir + "/imu.csv --filter seed_ekf --out " + dir + "/b.csv") == 0);
    CHECK(rc("cmp -s " + dir + "/a.csv " + dir + "/b.csv") == 0);  // byte-identical
    const CsvTable a = read_csv(dir + "/a.csv");
    CHECK(a.has("p_trace"));
    CHECK(a.rows.size() == d.imu.samples.size());
    REQUIRE(rc(emu + " score " + dir + "/a.csv " + dir + "/truth.csv --from-s 1 --json " + dir + "/s.json") == 0);
    std::ifstream js(dir + "/s.json");
    const auto j = nlohmann::json::parse(js);
    CHECK(j["orientation"]["roll"]["corr"].get<double>() > 0.998);
    CHECK(j["orientation"]["inclination_rmse_deg"].get<double>() < 0.3);
    CHECK(rc(emu + " fuse " + dir + "/missing.csv --out " + dir + "/x.csv") == 2);
    CHECK(rc(emu + " fuse " + dir + "/imu.csv --filter nope --out " + dir + "/x.csv") == 2);
    CHECK(rc(emu + " fuse " + dir + "/imu.csv --param beta=1 --out " + dir + "/x.csv") == 2);  // gekf has no beta
    CHECK(rc(emu + " score " + dir + "/a.csv " + dir + "/imu.csv") == 2);                      // no quaternion
    CHECK(rc(emu + " fuse --list") == 0);
    std::system(("rm -rf " + dir).c_str());
}
