// Filter throughput (issue #11: "Throughput (bench, filter only, one core): >= 2 M samples/s for
// the default filter"). Every registered filter over BROAD trial 10 (data/broad), as recorded
// (285.7 Hz) and as the device records it (device_like, 100 Hz), on one thread. Only the filter
// is timed: the samples are mapped into the body frame beforehand (as fuse() maps them), then
// each pass does what fuse() does per sample — step_flagged with the clipping flags, q_nb and
// p_trace — without storing the output. Passes repeat until one second has gone by (and at
// least three); the best pass counts (a shared VM's speed varies between passes), and the mean
// is printed beside it. Exit 1 if host::kDefaultFilter is below 2 M samples/s in either
// condition, 2 on bad input.
//
// Usage: emu_bench_filters [TRIAL_FILE]   (default: the source tree's data/broad trial 10)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "tools/host/broad.hpp"
#include "tools/host/filters/filter.hpp"
#include "tools/host/quat.hpp"

namespace {

using namespace emu::host;
using Clock = std::chrono::steady_clock;

constexpr double kTargetSamplesPerS = 2e6;  // issue #11, for host::kDefaultFilter
constexpr double kMinTotal_s = 1.0;
constexpr int kMinPasses = 3;
volatile double sink;  // the filters' outputs go here, so that no pass is optimised away

struct BodySample {
    Eigen::Vector3d accel_b_g, gyro_b_rps;
    double dt_s;
    std::uint8_t accel_clipped, gyro_clipped;
};

std::vector<BodySample> to_body(const ImuSeries& imu) {
    const Eigen::Matrix3d b_from_s = Mount{}.body_from_sensor();
    std::vector<BodySample> out;
    for (std::size_t k = 0; k < imu.samples.size(); ++k) {
        const ImuSample& s = imu.samples[k];
        out.push_back({b_from_s * s.accel_g, b_from_s * (s.gyro_dps * quat::kRadPerDeg),
                       k ? s.t_s - imu.samples[k - 1].t_s : 0.0, s.accel_clipped, s.gyro_clipped});
    }
    return out;
}

struct Rate {
    double best = 0, mean = 0;
    double checksum = 0;  // keeps the outputs alive
};

Rate measure(const FilterInfo& info, const std::vector<BodySample>& samples) {
    const ParamValues pv = resolve_params(info, FilterParams{});
    const Eigen::Matrix3d b_from_s = Mount{}.body_from_sensor();
    Rate r;
    double total_s = 0;
    std::size_t total_n = 0;
    for (int pass = 0; pass < kMinPasses || total_s < kMinTotal_s; ++pass) {
        const auto t0 = Clock::now();
        std::unique_ptr<Filter> f = info.make(pv);
        f->set_sensor_axes(b_from_s);
        f->start(samples.front().accel_b_g, samples.front().gyro_b_rps);
        double sum = 0;
        for (std::size_t k = 1; k < samples.size(); ++k) {
            const BodySample& s = samples[k];
            f->step_flagged(s.accel_b_g, s.gyro_b_rps, s.dt_s, s.accel_clipped, s.gyro_clipped);
            sum += f->q_nb().w() + (info.has_p_trace ? f->p_trace() : 0.0);
        }
        const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
        r.checksum += sum;
        total_s += dt;
        total_n += samples.size();
        r.best = std::max(r.best, samples.size() / std::max(dt, 1e-9));
    }
    r.mean = total_n / std::max(total_s, 1e-9);
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const std::string trial_file =
            argc > 1 ? argv[1] : broad_trial_file(std::string(EMU_SOURCE_DIR) + "/data/broad", broad_trials()[3]);
        const BroadTrial trial = read_broad(trial_file);
        const std::vector<BodySample> recorded = to_body(trial.imu), device = to_body(device_like(trial.imu, 100.0));
        std::printf("filter throughput, one thread, filter only: %s\n", trial_file.c_str());
        std::printf("  %zu samples as recorded, %zu as the device records them (100 Hz); best pass (mean of passes)\n",
                    recorded.size(), device.size());
        std::printf("%-14s %22s %22s %10s  %s\n", "filter", "recorded samples/s", "device samples/s", "target", "result");
        int fail = 0;
        double checksum = 0;
        for (const auto& info : filter_registry()) {
            const Rate a = measure(info, recorded), b = measure(info, device);
            checksum += a.checksum + b.checksum;
            const bool is_default = info.name == kDefaultFilter;
            const bool ok = !is_default || (a.best >= kTargetSamplesPerS && b.best >= kTargetSamplesPerS);
            if (!ok) fail = 1;
            char ra[64], rb[64];
            std::snprintf(ra, sizeof ra, "%.2f M (%.2f M)", a.best / 1e6, a.mean / 1e6);
            std::snprintf(rb, sizeof rb, "%.2f M (%.2f M)", b.best / 1e6, b.mean / 1e6);
            std::printf("%-14s %22s %22s %10s  %s\n", info.name.c_str(), ra, rb, is_default ? ">=2 M" : "-",
                        is_default ? (ok ? "ok" : "BELOW") : "");
        }
        sink = checksum;
        return fail;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "emu_bench_filters: %s\n", e.what());
        return 2;
    }
}
