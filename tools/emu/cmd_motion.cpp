// `emu motion DIR`: velocity and displacement from imu.csv and orientation.csv (motion.csv),
// scored against truth.csv when it is there (tools/host/motion_params.hpp, docs/motion.md).
#include <cstdio>
#include <exception>
#include <fstream>
#include <memory>
#include <string>
#include <sys/stat.h>

#include <optional>

#include <fmt/format.h>

#include "host_commands.hpp"
#include "tools/host/output_file.hpp"
#include "tools/host/imu_series.hpp"
#include "tools/host/motion_params.hpp"

namespace emu::cli {

HostCommand add_motion_command(CLI::App& app) {
    struct Args {
        std::string dir, imu, orientation, out, truth, score, method = "rest";
        double window_s = 1.0, hop_s = 0.5, rest_gyro_dps = 100, rest_accel_mps2 = 0.4, rest_min_s = 0.1;
    };
    auto a = std::make_shared<Args>();
    HostCommand c;
    c.sub = app.add_subcommand("motion", "linear acceleration, velocity, displacement (NED) with drift reduction: motion.csv");
    c.sub->add_option("dir", a->dir, "Run folder with imu.csv and orientation.csv (and truth.csv to score)")->required();
    c.sub->add_option("--imu", a->imu, "imu.csv (default DIR/imu.csv): t_s,ax_g..gz_dps in sensor axes");
    c.sub->add_option("--orientation", a->orientation, "orientation.csv (default DIR/orientation.csv): t_s,qw..qz");
    c.sub->add_option("--out,-o", a->out, "motion.csv to write (default DIR/motion.csv)");
    c.sub->add_option("--truth", a->truth, "truth.csv to score against (default DIR/truth.csv if it exists)");
    c.sub->add_option("--score", a->score, "also write the score JSON to this file");
    c.sub->add_option("--method,-m", a->method,
                      "rest: remove the linear velocity drift between rest points (default); window: 1 s windows "
                      "overlapping by 0.5 s, reset at each start; integrate: plain double integration")
        ->check(CLI::IsMember({"rest", "window", "integrate"}));
    // Bounded: a hop of 1e-9 s asked for 10^9 windows a second (issue #13); the data are 100 Hz.
    c.sub->add_option("--window-s", a->window_s, "integration window, s (default 1; 0.01 to 3600)")
        ->check(CLI::Range(0.01, 3600.0));
    c.sub->add_option("--hop-s", a->hop_s, "a window starts every hop, s (default 0.5: 0.5 s overlap; 0.01 to 3600)")
        ->check(CLI::Range(0.01, 3600.0));
    c.sub->add_option("--rest-gyro-dps", a->rest_gyro_dps, "rest: mean |rate| below this over 0.1 s (default 100)")
        ->check(CLI::NonNegativeNumber);
    c.sub->add_option("--rest-accel-mps2", a->rest_accel_mps2,
                      "rest: gravity-free |a_N| below this over 0.1 s (default 0.4)")
        ->check(CLI::NonNegativeNumber);
    c.sub->add_option("--rest-min-s", a->rest_min_s, "rest: shortest rest interval, s (default 0.1)")
        ->check(CLI::NonNegativeNumber);
    c.sub->footer(
        "The mount is taken as zero (v_B = diag(1,-1,-1) v_S), as emu fuse's default.\n"
        "Methods, rest detection and every score: docs/motion.md.\n"
        "Examples:\n"
        "  emu motion out/walk                         # out/walk/motion.csv, scores on stdout\n"
        "  emu motion out/walk --method window --score out/walk/motion_score.json\n"
        "  emu motion . --imu imu.csv --orientation orientation.csv --out motion.csv\n"
        "Exit 0 ok, 2 bad input.");
    c.run = [a]() -> int {
        try {
            auto exists = [](const std::string& p) {
                struct stat st {};
                return ::stat(p.c_str(), &st) == 0;
            };
            const std::string imu_p = a->imu.empty() ? a->dir + "/imu.csv" : a->imu;
            const std::string att_p = a->orientation.empty() ? a->dir + "/orientation.csv" : a->orientation;
            const std::string out_p = a->out.empty() ? a->dir + "/motion.csv" : a->out;
            std::string truth_p = a->truth;
            if (truth_p.empty() && exists(a->dir + "/truth.csv")) truth_p = a->dir + "/truth.csv";
            emu::host::MotionOptions o;
            o.method = emu::host::parse_motion_method(a->method);
            o.window_s = a->window_s;
            o.hop_s = a->hop_s;
            o.rest_gyro_dps = a->rest_gyro_dps;
            o.rest_accel_mps2 = a->rest_accel_mps2;
            o.rest_min_s = a->rest_min_s;
            const auto imu = emu::host::read_imu_csv(imu_p);
            const auto att = emu::host::read_attitude_csv(att_p);
            const auto m = emu::host::motion_parameters(imu, att, o);
            // The truth is read before anything is written: a bad truth file leaves no motion.csv.
            std::optional<nlohmann::json> score;
            if (!truth_p.empty()) score = emu::host::score_motion(m, emu::host::read_truth_motion_csv(truth_p), o);
            emu::host::OutputSet outs;
            emu::host::write_motion_csv(outs.stage(out_p), m);
            if (score && !a->score.empty()) emu::host::write_text_file(outs.stage(a->score), score->dump(2) + "\n");
            outs.commit();
            fmt::print(stderr, "emu motion: {} samples ({:.3f} .. {:.3f} s), method {} -> {}\n", m.size(),
                       m.front().t_s, m.back().t_s, a->method, out_p);
            if (score) fmt::print("{}\n", score->dump(2));
            return 0;
        } catch (const std::exception& e) {
            fmt::print(stderr, "emu motion: {}\n", e.what());
            return 2;
        }
    };
    return c;
}

}  // namespace emu::cli
