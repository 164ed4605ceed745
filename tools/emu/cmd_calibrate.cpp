// `emu calibrate accel|gyro`: the seed's offset and scale calibration (sections 5.2, 5.3) from a
// decoded imu.csv, into cal.json (tools/host/calibration; docs/decode.md).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "host_commands.hpp"
#include "tools/host/output_file.hpp"
#include "tools/host/calibration.hpp"
#include "tools/host/imu_series.hpp"

namespace emu::cli {
namespace {

constexpr const char* kHelp =
    "Calibrates offset and scale per axis, output = scale * (reading - offset) (seed eq. 5.1), from an\n"
    "uncalibrated imu.csv (emu decode without --calibration).\n\n"
    "accel: the six static orientations of the seed's section 5.2 (each axis along +g and -g, held still a\n"
    "few seconds each, in any order): offset = (up + down) / 2, scale = 2 / (up - down).\n"
    "gyro: the offset is the mean over the static stretches (section 5.3: 20 s); the scale compares the\n"
    "integrated, offset-free rate with a known rotation about each axis:\n"
    "  --known-amplitude-deg A   the peak angle of a sinusoidal rotation (the seed's CMG; calib_gyro.yaml: 45)\n"
    "  --known-angle-deg X       the total angle of each rest-to-rest rotation (a turntable: e.g. 90)\n"
    "  --offset-only             no rotation: scale 1\n"
    "Static stretches are found automatically: over a --window-s window every axis varies less than\n"
    "--accel-std-g and --gyro-std-dps, --trim-s is cut from each end, at least --min-static-s remain.\n\n"
    "Examples:\n"
    "  emu run scenarios/calib_accel_six.yaml --out out/ca -q && emu decode out/ca/flash.bin --out out/ca/imu.csv\n"
    "  emu calibrate accel out/ca/imu.csv --out cal.json\n"
    "  emu calibrate gyro out/cg/imu.csv --known-amplitude-deg 45 --out cal.json --merge\n"
    "  emu decode flash.bin --out imu.csv --calibration cal.json\n\n"
    "Exit codes: 0 calibrated, 2 bad arguments or data that cannot calibrate (a missing orientation,\n"
    "no static stretch, no rotation).";

struct Options {
    std::string sensor, imu, out, json, axes = "xyz";
    bool merge = false, offset_only = false, quiet = false;
    std::optional<double> amplitude, angle;
    host::StaticOptions statics;
};

nlohmann::ordered_json vec(const Eigen::Vector3d& v) { return nlohmann::ordered_json::array({v.x(), v.y(), v.z()}); }

nlohmann::ordered_json stretch_json(const host::Stretch& s) {
    return {{"t0_s", s.t0_s}, {"t1_s", s.t1_s}, {"samples", s.samples()}, {"accel_mean_g", vec(s.accel_mean)},
            {"accel_std_g", vec(s.accel_std)}, {"gyro_mean_dps", vec(s.gyro_mean)}, {"gyro_std_dps", vec(s.gyro_std)}};
}

int run(const Options& o) {
    using namespace emu::host;
    try {
        const ImuSeries imu = read_imu_csv(o.imu);
        Calibration cal;
        if (o.merge && std::filesystem::exists(o.out)) cal = read_calibration(o.out);
        nlohmann::ordered_json rep;
        rep["sensor"] = o.sensor;
        rep["input"] = o.imu;
        if (o.sensor == "accel") {
            AccelCalOptions ao;
            ao.statics = o.statics;
            const AccelCalResult r = calibrate_accel(imu, ao);
            cal.accel = r.cal;
            static const char* names[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
            if (!o.quiet) {
                std::printf("emu calibrate accel: %s: %zu static stretches\n", o.imu.c_str(), r.statics.size());
                for (int k = 0; k < 6; ++k) {
                    const Stretch& s = r.used[static_cast<std::size_t>(k)];
                    std::printf("  %s  t %8.2f .. %8.2f s  %6zu samples  mean %+.5f %+.5f %+.5f g  sd %.5f g\n", names[k],
                                s.t0_s, s.t1_s, s.samples(), s.accel_mean.x(), s.accel_mean.y(), s.accel_mean.z(),
                                s.accel_std[k / 2]);
                }
                std::printf("  offset_g  %+.5f %+.5f %+.5f\n  scale     %.5f %.5f %.5f\n", r.cal.offset.x(),
                            r.cal.offset.y(), r.cal.offset.z(), r.cal.scale.x(), r.cal.scale.y(), r.cal.scale.z());
            }
            rep["offset_g"] = vec(r.cal.offset);
            rep["scale"] = vec(r.cal.scale);
            nlohmann::ordered_json used;
            for (int k = 0; k < 6; ++k) used[names[k]] = stretch_json(r.used[static_cast<std::size_t>(k)]);
            rep["orientations"] = used;
            rep["static_stretches"] = r.statics.size();
        } else {
            GyroCalOptions go;
            go.statics = o.statics;
            go.known_amplitude_deg = o.amplitude;
            go.known_angle_deg = o.angle;
            go.offset_only = o.offset_only;
            go.axes = o.axes;
            const GyroCalResult r = calibrate_gyro(imu, go);
            cal.gyro = r.cal;
            if (!o.quiet) {
                double n = 0;
                for (const auto& s : r.statics) n += static_cast<double>(s.samples());
                std::printf("emu calibrate gyro: %s: offset from %zu static stretches (%.0f samples)\n", o.imu.c_str(),
                            r.statics.size(), n);
                for (int a = 0; a < 3; ++a) {
                    const GyroAxisResult& x = r.axes[static_cast<std::size_t>(a)];
                    if (!x.calibrated) continue;
                    std::printf("  %c  %s %.4f deg (%zu %s, t %.2f .. %.2f s)\n", "xyz"[a],
                                o.amplitude ? "amplitude" : "angle", x.measured_deg, x.cycles,
                                o.amplitude ? "half-swings" : "rotations", x.t0_s, x.t1_s);
                }
                std::printf("  offset_dps  %+.5f %+.5f %+.5f\n  scale       %.5f %.5f %.5f\n", r.cal.offset.x(),
                            r.cal.offset.y(), r.cal.offset.z(), r.cal.scale.x(), r.cal.scale.y(), r.cal.scale.z());
            }
            rep["offset_dps"] = vec(r.cal.offset);
            rep["scale"] = vec(r.cal.scale);
            nlohmann::ordered_json ax = nlohmann::ordered_json::object();
            for (int a = 0; a < 3; ++a) {
                const GyroAxisResult& x = r.axes[static_cast<std::size_t>(a)];
                if (x.calibrated)
                    ax[std::string(1, "xyz"[a])] = {{"measured_deg", x.measured_deg}, {"used", x.cycles},
                                                    {"t0_s", x.t0_s}, {"t1_s", x.t1_s}};
            }
            rep["axes"] = ax;
            nlohmann::ordered_json st = nlohmann::ordered_json::array();
            for (const auto& s : r.statics) st.push_back(stretch_json(s));
            rep["static_stretches"] = st;
        }
        OutputSet outs;  // cal.json and the report together or not at all
        write_calibration(outs.stage(o.out), cal);
        if (!o.json.empty()) write_text_file(outs.stage(o.json), rep.dump(2) + "\n");
        outs.commit();
        if (!o.quiet) std::printf("  -> %s%s\n", o.out.c_str(), o.merge ? " (merged)" : "");
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "emu calibrate %s: %s\n", o.sensor.c_str(), e.what());
        return 2;
    }
}

}  // namespace

HostCommand add_calibrate_command(CLI::App& app) {
    auto o = std::make_shared<Options>();
    HostCommand c;
    c.sub = app.add_subcommand("calibrate", "offset and scale per axis from imu.csv (seed 5.2, 5.3) into cal.json");
    c.sub->footer(kHelp);
    c.sub->add_option("sensor", o->sensor, "accel (six static orientations) or gyro (static + known rotation)")
        ->required()
        ->check(CLI::IsMember({"accel", "gyro"}));
    c.sub->add_option("imu", o->imu, "uncalibrated imu.csv (emu decode)")->required();
    c.sub->add_option("--out,-o", o->out, "cal.json to write")->required();
    c.sub->add_flag("--merge", o->merge, "keep the other sensor's part of an existing --out file");
    auto* amp = c.sub->add_option("--known-amplitude-deg", o->amplitude,
                                  "gyro: peak angle of the sinusoidal rotation about each axis, deg")
                     ->check(CLI::Range(0.1, 36000.0));
    auto* ang = c.sub->add_option("--known-angle-deg", o->angle, "gyro: total angle of each rest-to-rest rotation, deg")
                    ->check(CLI::Range(0.1, 36000.0));
    auto* off = c.sub->add_flag("--offset-only", o->offset_only, "gyro: offset only, scale 1");
    amp->excludes(ang)->excludes(off);
    ang->excludes(off);
    c.sub->add_option("--axes", o->axes, "gyro: axes whose scale to calibrate (others keep 1)")->capture_default_str();
    c.sub->add_option("--window-s", o->statics.window_s, "static test window, s")->capture_default_str()->check(CLI::PositiveNumber);
    c.sub->add_option("--accel-std-g", o->statics.accel_std_g, "static: accelerometer SD per axis below, g")
        ->capture_default_str()->check(CLI::PositiveNumber);
    c.sub->add_option("--gyro-std-dps", o->statics.gyro_std_dps, "static: gyro SD per axis below, deg/s")
        ->capture_default_str()->check(CLI::PositiveNumber);
    c.sub->add_option("--trim-s", o->statics.trim_s, "cut from each end of a static stretch, s")
        ->capture_default_str()->check(CLI::NonNegativeNumber);
    c.sub->add_option("--min-static-s", o->statics.min_duration_s, "shortest static stretch used (after trimming), s")
        ->capture_default_str()->check(CLI::PositiveNumber);
    c.sub->add_option("--json", o->json, "write a report: the stretches and rotations used");
    c.sub->add_flag("--quiet,-q", o->quiet, "no summary on stdout");
    c.run = [o] {
        if (o->sensor == "accel" && (o->amplitude || o->angle || o->offset_only)) {
            std::fprintf(stderr, "emu calibrate accel: --known-amplitude-deg, --known-angle-deg and --offset-only are for gyro\n");
            return 2;
        }
        return run(*o);
    };
    return c;
}

}  // namespace emu::cli
