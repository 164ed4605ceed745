// replay: a CSV written from a profile replays to the same motion; gyro-only files integrate;
// truth.csv-style and BROAD-style files load.
#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>
#include <unistd.h>

#include <fmt/format.h>

#include "motion_helpers.hpp"
#include "tools/host/broad_columns.hpp"
#include "support/scratch.hpp"

using namespace emu::motion;
using namespace motion_test;

namespace {

std::string temp_dir() {
    // A fresh folder each call, as mkdtemp gave, inside the process's scratch folder.
    static int n = 0;
    const auto d = emu::test::scratch_folder("motion-replay") / std::to_string(n++);
    std::filesystem::create_directories(d);
    return d.string();
}

// Write t_s, qw..qz, ax_g.., gx_dps.. (sensor frame) at rate_hz from tr.
void write_csv(const std::string& path, const Trajectory& tr, const Mount& m, double rate_hz, bool quat, bool accel,
               bool gyro) {
    std::ofstream o(path);
    o << "# written by test_replay\nt_s";
    if (quat) o << ",qw,qx,qy,qz";
    if (accel) o << ",ax_g,ay_g,az_g";
    if (gyro) o << ",gx_dps,gy_dps,gz_dps";
    o << ",extra\n";
    o.precision(17);
    const Eigen::Matrix3d c = sensor_from_body(m);
    for (int i = 0; i <= static_cast<int>(tr.duration_s() * rate_hz + 1e-9); ++i) {
        const double t = i / rate_hz;
        const State s = tr.at(t);
        o << t;
        if (quat) o << "," << s.q_nb.w() << "," << s.q_nb.x() << "," << s.q_nb.y() << "," << s.q_nb.z();
        const Eigen::Vector3d f = c * s.f_b_g, w = c * s.omega_b_dps;
        if (accel) o << "," << f.x() << "," << f.y() << "," << f.z();
        if (gyro) o << "," << w.x() << "," << w.y() << "," << w.z();
        o << ",7\n";
    }
}

}  // namespace

TEST_CASE("motion: replay round trip reproduces orientation, rate and specific force") {
    Mount m;
    m.rotation = {0, 0, 30};  // a turned board: the file is in sensor axes
    const auto src = make_profile({seg("static", {{"duration_s", 1}}), seg("sit_to_stand"),
                                   seg("rotate", {{"duration_s", 6}, {"amplitude_deg", 25}, {"freq_hz", 0.5}}, {{"axis", "y"}}),
                                   seg("static", {{"duration_s", 1}})},
                                  m, 1);
    const std::string dir = temp_dir();
    write_csv(dir + "/rec.csv", *src, m, 200, true, true, true);
    SegmentSpec r = seg("replay", {}, {{"file", "rec.csv"}});
    const auto rep = make_profile({r}, m, 1, dir);  // relative path against base_dir
    CHECK(rep->duration_s() == doctest::Approx(src->duration_s()));
    const emu::ImuStimulus a = stimulus_of(*src, m), b = stimulus_of(*rep, m);
    double worst_f = 0, worst_w = 0, worst_q = 0, worst_p = 0;
    for (double t = 1.1; t < src->duration_s() - 1.1; t += 0.0123) {
        worst_f = std::max(worst_f, (a.specific_force_g(t) - b.specific_force_g(t)).norm());
        worst_w = std::max(worst_w, (a.angular_rate_dps(t) - b.angular_rate_dps(t)).norm());
        worst_q = std::max(worst_q, 1 - std::abs(src->at(t).q_nb.dot(rep->at(t).q_nb)));
        worst_p = std::max(worst_p, (src->at(t).p_n_m - rep->at(t).p_n_m).norm());
    }
    CHECK(worst_f < 5e-4);  // g: spline error of 200 Hz rows, about 2 LSB of the 14-bit +-2 g part
    CHECK(worst_w < 0.05);  // deg/s
    CHECK(worst_q < 1e-9);
    CHECK(worst_p < 1e-3);  // double integration of the replayed acceleration, from rest
    // The replay itself obeys the kinematic identities.
    for (double t = 0.3; t < rep->duration_s(); t += 0.77) {
        const Mismatch mm = consistency(*rep, t);
        CHECK(mm.omega < 1e-5);
        CHECK(mm.a < 1e-3);
        CHECK(mm.f < 1e-12);
    }
    // It ends at rest.
    CHECK(rep->at(rep->duration_s()).omega_b_dps.norm() < 1e-9);
}

TEST_CASE("motion: replay of gyro and accelerometer only integrates the rate from the first tilt") {
    const auto src = make_profile({seg("static", {{"duration_s", 2}, {"roll_deg", 20}}),
                                   seg("rotate", {{"duration_s", 4}, {"rate_dps", 45}}, {{"axis", "z"}, {"waveform", "constant"}}),
                                   seg("static", {{"duration_s", 2}})},
                                  Mount{}, 1);
    const std::string dir = temp_dir();
    write_csv(dir + "/imu.csv", *src, Mount{}, 100, false, true, true);
    const auto rep = make_profile({seg("replay", {}, {{"file", dir + "/imu.csv"}})}, Mount{}, 1);
    for (double t : {1.0, 3.0, 4.5, 6.5}) {
        CAPTURE(t);
        CHECK((src->at(t).omega_b_dps - rep->at(t).omega_b_dps).norm() < 0.05);
        CHECK(std::abs(src->at(t).q_nb.dot(rep->at(t).q_nb)) > 1 - 1e-8);
    }
    // rate_hz for a file without t_s.
    {
        std::ofstream o(dir + "/euler.csv");
        o << "roll_deg,pitch_deg,yaw_deg\n";
        for (int i = 0; i <= 100; ++i) o << 0 << "," << 10.0 * i / 100 << "," << 0 << "\n";
    }
    const auto eul = make_profile({seg("replay", {{"rate_hz", 50}}, {{"file", "euler.csv"}})}, Mount{}, 1, dir);
    CHECK(eul->duration_s() == doctest::Approx(2));
    CHECK(euler_of(eul->at(1).q_nb).pitch_deg == doctest::Approx(5).epsilon(1e-6));
    CHECK(eul->at(1).omega_b_dps.y() == doctest::Approx(5).epsilon(1e-3));  // 10 deg in 2 s
}

TEST_CASE("motion: replay loads a BROAD recording and reads about +1 g at rest") {
    // The repository's copy of trial 10 (data/broad, .cols.gz), unpacked into the CSV replay
    // reads - exactly the recording's digits (tools/host/broad_columns.hpp).
    const emu::host::CsvTable t = emu::host::read_broad_columns(std::string(EMU_SOURCE_DIR) +
                                                                "/data/broad/10_undisturbed_slow_translation_A.cols.gz");
    const std::string file = temp_dir() + "/10.csv";
    {
        std::ofstream o(file);
        for (std::size_t c = 0; c < t.columns.size(); ++c) o << (c ? "," : "") << t.columns[c];
        o << "\n";
        for (const auto& r : t.rows) {
            for (std::size_t c = 0; c < r.size(); ++c) o << (c ? "," : "") << fmt::format("{:.17g}", r[c]);
            o << "\n";
        }
    }
    const auto rep = make_profile({seg("replay", {{"duration_s", 30}}, {{"file", file}, {"orientation", "sensor_enu"}})},
                                  Mount{}, 1);
    const emu::ImuStimulus st = stimulus_of(*rep, Mount{});
    // The first rows: at rest, z up.
    const Eigen::Vector3d f = st.specific_force_g(0.5);
    CHECK(f.z() == doctest::Approx(1.0).epsilon(0.03));
    CHECK(std::abs(f.x()) < 0.05);
    CHECK(std::abs(f.y()) < 0.05);
    CHECK(rep->duration_s() == doctest::Approx(30));
    // The mocap orientation and the recorded accelerometer agree on the tilt at rest.
    const Eigen::Vector3d from_q = sensor_from_body(Mount{}) * rep->at(0.5).f_b_g;
    CHECK((from_q - f).norm() < 1e-9);
    const Eigen::Vector3d g_s = sensor_from_body(Mount{}) *
                                (rep->at(0.5).q_nb.toRotationMatrix().transpose() * Eigen::Vector3d(0, 0, -1));
    CHECK((g_s - f).norm() < 0.05);
}
