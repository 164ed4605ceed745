// `emu fuse`: runs an orientation filter over imu.csv and writes orientation.csv (tools/host:
// filters/, orientation.hpp; docs/filters.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "host_commands.hpp"
#include "tools/host/output_file.hpp"
#include "tools/host/clip_range.hpp"
#include "tools/host/filters/filter.hpp"
#include "tools/host/imu_series.hpp"
#include "tools/host/orientation.hpp"

namespace emu::cli {
namespace {

constexpr const char* kHelp =
    "Fuse accelerometer and gyro into an orientation estimate (q_nb: body FRD -> NED) and its\n"
    "roll, pitch and yaw. Reads any CSV with the imu.csv columns t_s,ax_g,ay_g,az_g,gx_dps,gy_dps,gz_dps\n"
    "(sensor axes, +1 g on the axis pointing up at rest; other columns ignored) at any constant rate.\n"
    "Writes t_s,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg[,p_trace]. Without a magnetometer the yaw drifts.\n\n"
    "Clipping: imu.csv's accel_clipped,gyro_clipped columns (bit masks, bit 0 = x; emu decode writes them)\n"
    "tell the filter which axes read full scale. For a CSV without them, --accel-range-g G and\n"
    "--gyro-range-dps R mark an axis clipped where |value| >= range * (1 - 3/16384) (1.5 counts of a\n"
    "14-bit converter: the MMA8451Q's +8191 counts at +-2 g is 1.99976 g); with the columns, both count.\n\n"
    "Examples:\n"
    "  emu fuse out/walk/imu.csv --out out/walk/orientation.csv            (filter robust)\n"
    "  emu fuse imu.csv --filter seed_ekf --out o.csv      the seed's EKF, with p_trace (its Fig 6.3)\n"
    "  emu fuse imu.csv --filter madgwick --param beta=0.1 --out o.csv\n"
    "  emu fuse imu.csv --mount 0,90,0 --out o.csv         board mounted pitched 90 deg on the segment\n"
    "  emu fuse their.csv --gyro-range-dps 250 --accel-range-g 2 --out o.csv   a +-250 deg/s, +-2 g recording\n"
    "  emu fuse --list                                     filters and their parameters\n"
    "  emu score o.csv out/walk/truth.csv                  then compare with the truth\n";

struct Options {
    std::string imu, out, filter = host::kDefaultFilter, mount = "0,0,0";
    std::vector<std::string> params;
    std::string accel_range_g, gyro_range_dps;  // "" = not given; parsed in run() for a clear error
    double rate_hz = 0;
    bool list = false, timing = false;
};

int list_filters() {
    for (const auto& f : host::filter_registry()) {
        std::printf("%-14s %s\n", f.name.c_str(), f.description.c_str());
        for (const auto& p : f.params)
            std::printf("    %-16s %-10g %s [%s%g .. %g]\n", p.name.c_str(), p.default_value, p.meaning.c_str(),
                        p.whole ? "whole, " : "", p.min_value, p.max_value);
    }
    return 0;
}

// A sensor range option: a finite number > 0, or a message naming the option and what to give.
std::optional<double> parse_range(const std::string& text, const char* option, const char* example) {
    if (text.empty()) return std::nullopt;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size() || !std::isfinite(v) || !(v > 0))
        throw std::invalid_argument(
            fmt::format("{} '{}': expected a number > 0, the sensor's full scale (e.g. {} {})", option, text, option, example));
    return v;
}

int run(const Options& o) {
    if (o.list) return list_filters();
    try {
        if (o.imu.empty() || o.out.empty())
            throw std::invalid_argument("expected an input file and --out FILE (see emu fuse --help)");
        const host::FilterInfo& info = host::find_filter(o.filter);
        host::FilterParams params;
        for (const auto& p : o.params) params.set(p);
        host::resolve_params(info, params);  // unknown names fail before reading the file
        const host::Mount mount = host::parse_mount(o.mount);
        const auto accel_range = parse_range(o.accel_range_g, "--accel-range-g", "2");
        const auto gyro_range = parse_range(o.gyro_range_dps, "--gyro-range-dps", "250");
        host::ImuSeries imu = host::read_imu_csv(o.imu);
        host::mark_clipped(imu, accel_range, gyro_range);
        const auto t0 = std::chrono::steady_clock::now();
        const auto est = host::fuse(imu, o.filter, params, mount, o.rate_hz);
        const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        host::OutputSet outs;
        host::write_orientation_csv(outs.stage(o.out), est, info.has_p_trace);
        outs.commit();
        std::size_t clipped_a = 0, clipped_g = 0;  // samples with any axis flagged (columns or ranges)
        for (const auto& x : imu.samples) {
            clipped_a += x.accel_clipped ? 1 : 0;
            clipped_g += x.gyro_clipped ? 1 : 0;
        }
        std::printf("emu fuse: %zu samples (%.3f .. %.3f s), filter %s -> %s; clipped: accel %zu, gyro %zu samples\n",
                    est.size(), est.front().t_s, est.back().t_s, o.filter.c_str(), o.out.c_str(), clipped_a, clipped_g);
        if (o.timing)
            std::fprintf(stderr, "emu fuse: filter %s: %.3f s for %zu samples, %.0f samples/s\n", o.filter.c_str(),
                         wall_s, est.size(), est.size() / std::max(wall_s, 1e-9));
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "emu fuse: %s\n", e.what());
        return 2;
    }
}

}  // namespace

HostCommand add_fuse_command(CLI::App& app) {
    auto o = std::make_shared<Options>();
    HostCommand c;
    c.sub = app.add_subcommand("fuse", "fuse imu.csv into orientation.csv (EKF, Madgwick, Mahony, ...)");
    c.sub->footer(kHelp);
    // Required but for --list, so checked in run(): the usage line says so itself.
    c.sub->add_option("imu", o->imu, "input CSV with the imu.csv columns (sensor axes S); REQUIRED (but with --list)")
        ->type_name("IMU.CSV");
    c.sub->add_option("--out,-o", o->out, "output orientation.csv; REQUIRED (but with --list)")->type_name("FILE");
    c.sub->add_option("--filter,-f", o->filter, "filter name (emu fuse --list)")->capture_default_str();
    c.sub->add_option("--param,-p", o->params, "filter parameter name=value, repeatable (emu fuse --list)");
    c.sub->add_option("--mount", o->mount, "board mount on the segment: roll,pitch,yaw in degrees (ZYX)")
        ->capture_default_str();
    c.sub->add_option("--accel-range-g", o->accel_range_g,
                      "accelerometer full scale, g: mark |a| at it clipped (for CSVs without accel_clipped)")
        ->type_name("G");
    c.sub->add_option("--gyro-range-dps", o->gyro_range_dps,
                      "gyro full scale, deg/s: mark |w| at it clipped (for CSVs without gyro_clipped)")
        ->type_name("R");
    c.sub->add_option("--rate-hz", o->rate_hz, "sample rate, Hz (0.1 to 100000); default: the steps of t_s")
        ->check(CLI::Range(0.1, 100000.0));
    c.sub->add_flag("--list", o->list, "list the filters, their parameters and defaults");
    c.sub->add_flag("--timing", o->timing, "print the filter's throughput (samples/s) on stderr");
    c.run = [o] { return run(*o); };
    return c;
}

}  // namespace emu::cli
