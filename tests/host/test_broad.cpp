// The BROAD trials (data/broad, tools/host/broad.hpp): the repository's .cols.gz reads back the
// CSV's doubles and fails loudly when damaged, all eight trials parse, the inclination metric
// equals the README's formula on the ENU quaternions and does not depend on the mount, and gekf
// beats every other filter on trials 10 and 12 at both rates. The full table is
// `emu score --broad` (docs/filters.md).
#include <zlib.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <string>

#include <doctest/doctest.h>
#include <unistd.h>

#include "tools/host/broad.hpp"
#include "tools/host/broad_columns.hpp"
#include "tools/host/quat.hpp"

using namespace emu::host;

namespace {

// In the repository (data/broad/README.md): a fresh clone has them.
const std::string kDir = std::string(EMU_SOURCE_DIR) + "/data/broad";
const std::string kTrial10 = broad_trial_file(kDir, "10_undisturbed_slow_translation_A");
const std::string kTrial12 = broad_trial_file(kDir, "12_undisturbed_slow_translation_C");

std::string tmp_path(const std::string& name) { return "/tmp/emu_host_broad_" + std::to_string(::getpid()) + "_" + name; }

void write_gz(const std::string& path, const std::string& text) {
    gzFile f = gzopen(path.c_str(), "wb");
    REQUIRE(f != nullptr);
    REQUIRE(gzwrite(f, text.data(), static_cast<unsigned>(text.size())) == static_cast<int>(text.size()));
    REQUIRE(gzclose(f) == Z_OK);
}

std::uint64_t bits(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

const BroadTrial& trial(const std::string& path) {
    static std::map<std::string, BroadTrial> cache;
    auto it = cache.find(path);
    if (it == cache.end()) it = cache.emplace(path, read_broad(path)).first;
    return it->second;
}

}  // namespace

TEST_CASE("broad: a .cols.gz reads as the same doubles as its CSV, nan and -0 included") {
    // The CSV as the dataset's conversion writes it, and the same digits packed as
    // scripts/broad_pack.py does (deltas in units of the last decimal).
    const std::string csv = tmp_path("t.csv"), gz = tmp_path("t.cols.gz");
    {
        std::ofstream o(csv);
        o << "t_s,gx_dps,qw\n0.000000,0.42730,nan\n0.003500,-0.00000,0.9997349\n0.007000,-0.06100,-0.0000000\n"
             "0.010500,1446.12345,-1.0000000\n";
    }
    write_gz(gz, "emu-broad-columns 1\n# a comment\nrows 4\ncolumn t_s 6\n0\n3500\n3500\n3500\n"
                 "column gx_dps 5\n42730\n-0\n-6100\n144618445\ncolumn qw 7\nnan\n9997349\n-0\n-10000000\nend\n");
    CHECK(is_gzip_file(gz));
    CHECK_FALSE(is_gzip_file(csv));
    const CsvTable a = read_csv(csv), b = read_broad_columns(gz);
    REQUIRE(a.columns == b.columns);
    REQUIRE(a.rows.size() == b.rows.size());
    for (std::size_t k = 0; k < a.rows.size(); ++k)
        for (std::size_t i = 0; i < a.columns.size(); ++i) {
            CAPTURE(k);
            CAPTURE(i);
            if (std::isnan(a.rows[k][i]))
                CHECK(std::isnan(b.rows[k][i]));
            else
                CHECK(bits(a.rows[k][i]) == bits(b.rows[k][i]));  // -0.0 keeps its sign
        }
    CHECK(std::signbit(b.rows[1][1]));
    std::remove(csv.c_str());
    std::remove(gz.c_str());
}

TEST_CASE("broad: a damaged .cols.gz is refused with its file and line") {
    const std::string gz = tmp_path("bad.cols.gz");
    auto error_of = [&](const std::string& text) {
        write_gz(gz, text);
        try {
            read_broad_columns(gz);
        } catch (const CsvError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string head = "emu-broad-columns 1\nrows 2\ncolumn t_s 6\n0\n";
    CHECK(error_of("emu-broad-columns 2\n").find(":1: expected 'emu-broad-columns 1'") != std::string::npos);
    CHECK(error_of(head + "3500\n").find("without 'end' (it is cut)") != std::string::npos);
    CHECK(error_of(head).find(":4: column 't_s' ends after 1 of 2 values") != std::string::npos);
    CHECK(error_of(head + "3.5\nend\n").find(":5: column 't_s': '3.5' is not an integer") != std::string::npos);
    CHECK(error_of("emu-broad-columns 1\nrows 1\ncolumn t_s 99\n0\nend\n").find("DECIMALS") != std::string::npos);
    CHECK(error_of("emu-broad-columns 1\nrows 0\nend\n").find("no columns") != std::string::npos);
    // A gzip stream cut short (the last bytes gone) is a decompression error, not a short file.
    write_gz(gz, head + "3500\nend\n");
    {
        std::ifstream i(gz, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(i)), std::istreambuf_iterator<char>());
        std::ofstream o(gz, std::ios::binary | std::ios::trunc);
        o << bytes.substr(0, bytes.size() - 12);
    }
    bool threw = false;
    try {
        read_broad(gz);
    } catch (const CsvError& e) {
        threw = std::string(e.what()).find(gz) != std::string::npos;
    }
    CHECK(threw);
    CHECK_THROWS_AS(read_broad_columns(tmp_path("absent.cols.gz")), CsvError);
    std::remove(gz.c_str());
}

TEST_CASE("broad: all eight shipped trials parse (rows, moving rows with truth, first row exact)") {
    // Counted on the dataset's CSVs (awk): rows, moving = 1, moving = 1 with a quaternion.
    const std::map<std::string, std::array<std::size_t, 3>> expected = {
        {"03_undisturbed_slow_rotation_C", {58412, 34385, 34385}},
        {"07_undisturbed_fast_rotation_B", {52518, 33617, 33617}},
        {"09_undisturbed_fast_rotation_with_breaks_B", {53711, 30097, 30097}},
        {"10_undisturbed_slow_translation_A", {55409, 34861, 34819}},
        {"12_undisturbed_slow_translation_C", {56121, 36809, 36809}},
        {"15_undisturbed_fast_translation_A", {52556, 30226, 30140}},
        {"25_disturbed_tapping_B", {56494, 33898, 33898}},
        {"27_disturbed_phone_vibration_B", {54952, 33531, 33531}}};
    REQUIRE(broad_trials().size() == 8);
    for (const auto& name : broad_trials()) {
        CAPTURE(name);
        REQUIRE(expected.count(name) == 1);
        const BroadTrial& t = trial(broad_trial_file(kDir, name));
        const auto& s = t.imu.samples;
        std::size_t moving = 0, scored = 0;
        for (std::size_t k = 0; k < s.size(); ++k) {
            moving += t.moving[k];
            scored += t.moving[k] && t.truth_ok[k];
        }
        CHECK(s.size() == expected.at(name)[0]);
        CHECK(moving == expected.at(name)[1]);
        CHECK(scored == expected.at(name)[2]);
        CHECK((s.size() - 1) / (s.back().t_s - s.front().t_s) == doctest::Approx(285.714).epsilon(1e-4));
    }
    // Trial 10's first CSV rows: 0.000000,-0.018182,-0.042434,1.011989,0.00000,0.06100,-0.06100,...
    // and 0.003500,...: the same doubles as strtod of those digits.
    const BroadTrial& t = trial(kTrial10);
    CHECK(bits(t.imu.samples[0].accel_g.x()) == bits(std::strtod("-0.018182", nullptr)));
    CHECK(bits(t.imu.samples[0].accel_g.z()) == bits(std::strtod("1.011989", nullptr)));
    CHECK(bits(t.imu.samples[0].gyro_dps.z()) == bits(std::strtod("-0.06100", nullptr)));
    CHECK(bits(t.imu.samples[0].gyro_dps.y()) == bits(std::strtod("0.06100", nullptr)));
    CHECK(bits(t.imu.samples[1].t_s) == bits(std::strtod("0.003500", nullptr)));
}

TEST_CASE("broad: the trials parse (rate, rows, moving rows with truth)") {
    const BroadTrial& t = trial(kTrial10);
    REQUIRE(t.imu.samples.size() == 55409);
    const auto& s = t.imu.samples;
    CHECK((s.size() - 1) / (s.back().t_s - s.front().t_s) == doctest::Approx(285.714).epsilon(1e-4));
    std::size_t moving = 0, scored = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
        moving += t.moving[k];
        scored += t.moving[k] && t.truth_ok[k];
    }
    CHECK(moving == 34861);
    CHECK(scored == 34819);
    // At rest the sensor reads about +1 g (README; conventions.md).
    CHECK(s[0].accel_g.norm() == doctest::Approx(1.0).epsilon(0.03));
    CHECK(trial(kTrial12).imu.samples.size() == 56121);
}

TEST_CASE("broad: the inclination metric equals the README's formula and is mount-independent") {
    const BroadTrial& t = trial(kTrial10);
    const Mount zero{};
    const auto est = fuse(t.imu, "mahony", {}, zero);
    // README: q_e = q_est ⊗ q_true⁻¹ of the sensor → ENU quaternions, 2·acos(√(w_e² + z_e²)).
    // The estimate in the README's frames: R_enu←s = Mᵀ · R_nb · A⁻¹.
    Eigen::Matrix3d m;
    m << 0, 1, 0, 1, 0, 0, 0, 0, -1;
    const Eigen::Matrix3d a_inv = zero.sensor_from_body().transpose();
    double sum_readme = 0, sum_ours = 0, worst = 0;
    std::size_t n = 0;
    const TruthSeries truth = broad_truth(t, zero);
    for (std::size_t k = 0; k < est.size(); ++k) {
        if (!truth.valid[k]) continue;
        const Eigen::Quaterniond q_est_enu(Eigen::Matrix3d(m.transpose() * est[k].q_nb.toRotationMatrix() * a_inv));
        const Eigen::Quaterniond e = q_est_enu * t.q_enu_s[k].inverse();
        const double readme =
            2 * std::acos(std::min(1.0, std::sqrt(e.w() * e.w() + e.z() * e.z()))) * quat::kDegPerRad;
        const double ours = inclination_error_deg(est[k].q_nb, truth.q_nb[k]);
        worst = std::max(worst, std::abs(readme - ours));
        sum_readme += readme * readme;
        sum_ours += ours * ours;
        ++n;
    }
    CHECK(n == 34819);
    CHECK(worst < 1e-5);
    const double rmse = std::sqrt(sum_ours / n);
    CHECK(rmse == doctest::Approx(std::sqrt(sum_readme / n)).epsilon(1e-9));
    CHECK(score_orientation(est, truth).inclination_rmse_deg == doctest::Approx(rmse).epsilon(1e-12));
    // The body/sensor flip cancels: the same filter run with a very different mount (its body
    // frame is another one) scores the same inclination, to rounding.
    const Mount odd{30, 60, -45};
    const double odd_rmse = score_orientation(fuse(t.imu, "mahony", {}, odd), broad_truth(t, odd)).inclination_rmse_deg;
    CHECK(odd_rmse == doctest::Approx(rmse).epsilon(1e-6));
}

TEST_CASE("broad: device_like resamples to 100 Hz and quantises like the MMA8451Q and IMU-3000") {
    ImuSeries s;
    for (int k = 0; k < 30; ++k)
        s.samples.push_back(ImuSample{k * 0.0035, Eigen::Vector3d(0.1 + k * 0.001, 3.0, -2.5),
                                      Eigen::Vector3d(k * 1.0, 300.0, -0.0123)});
    const ImuSeries d = device_like(s, 100.0);
    REQUIRE(d.samples.size() == 11);  // 0 .. 0.1015 s at 10 ms
    CHECK(d.samples[3].t_s == doctest::Approx(0.03));
    for (const auto& x : d.samples) {
        for (int i = 0; i < 3; ++i) {
            CHECK(x.accel_g(i) * 4096 == doctest::Approx(std::round(x.accel_g(i) * 4096)));
            CHECK(x.gyro_dps(i) * 131 == doctest::Approx(std::round(x.gyro_dps(i) * 131)));
        }
        CHECK(x.accel_g.y() == 2.0);    // clipped at +2 g
        CHECK(x.accel_g.z() == -2.0);   // and −2 g
        CHECK(x.gyro_dps.y() == 250.0); // at +250 °/s
    }
    // Linear interpolation: at 0.03 s, gyro x = 0.03/0.0035 deg/s, then quantised.
    CHECK(d.samples[3].gyro_dps.x() == doctest::Approx(std::round(0.03 / 0.0035 * 131) / 131));
}

TEST_CASE("broad: gekf beats seed_ekf and every baseline on both trials, at 285.7 Hz and at 100 Hz") {
    const char* others[] = {"seed_ekf", "gyro", "accel", "complementary", "madgwick", "mahony"};
    for (const std::string& path : {kTrial10, kTrial12})
        for (const bool device : {false, true}) {
            CAPTURE(path);
            CAPTURE(device);
            const double g = run_broad(trial(path), "gekf", {}, device).score.inclination_rmse_deg;
            MESSAGE(path.substr(kDir.size() + 1), device ? " 100 Hz: " : " native: ", "gekf ", g, " deg");
            CHECK(g < 0.5);  // measured 0.27–0.33° (docs/filters.md)
            for (const char* f : others) {
                const double o = run_broad(trial(path), f, {}, device).score.inclination_rmse_deg;
                CAPTURE(f);
                CHECK(g < o);
                CHECK(o < 60);  // sanity: the scoring runs and is bounded
            }
        }
}
