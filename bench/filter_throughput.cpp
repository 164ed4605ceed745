// Filter throughput (issue #11: "Throughput (bench, filter only, one core): >= 2 M samples/s for
// the default filter"). Every registered filter over BROAD trial 10 (data/broad), as recorded
// (285.7 Hz) and as the device records it (device_like, 100 Hz), on one thread. Each pass is one
// call of fuse(), what `emu fuse` and `emu run` do with the samples short of the CSV text: the
// mapping into the body frame, every step with its clipping flags, the stored q_nb and p_trace,
// and for a smoother (robust, the default) the backward pass and the combination. Passes repeat
// until one second has gone by (and at least three); the best pass counts (a shared VM's speed
// varies between passes), and the mean is printed beside it. Exit 1 if host::kDefaultFilter is
// below 2 M samples/s in either condition, 2 on bad input.
//
// Usage: emu_bench_filters [TRIAL_FILE]   (default: the source tree's data/broad trial 10)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "tools/host/broad.hpp"
#include "tools/host/filters/filter.hpp"

namespace {

using namespace emu::host;
using Clock = std::chrono::steady_clock;

constexpr double kTargetSamplesPerS = 2e6;  // issue #11, for host::kDefaultFilter
constexpr double kMinTotal_s = 1.0;
constexpr int kMinPasses = 3;
volatile double sink;  // the filters' outputs go here, so that no pass is optimised away

struct Rate {
    double best = 0, mean = 0;
    double checksum = 0;  // keeps the outputs alive
};

// fuse() itself, as `emu fuse` and `emu run` call it: the samples mapped into the body frame,
// every step with its clipping flags, q_nb and p_trace stored, and for a smoother (robust, the
// default) the backward pass and the combination too. Only the CSV text is left out.
Rate measure(const FilterInfo& info, const ImuSeries& imu) {
    Rate r;
    double total_s = 0;
    std::size_t total_n = 0;
    for (int pass = 0; pass < kMinPasses || total_s < kMinTotal_s; ++pass) {
        const auto t0 = Clock::now();
        const std::vector<OrientationSample> out = fuse(imu, info.name, FilterParams{}, Mount{});
        const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
        r.checksum += out.back().q_nb.w() + out[out.size() / 2].q_nb.x();
        total_s += dt;
        total_n += imu.samples.size();
        r.best = std::max(r.best, imu.samples.size() / std::max(dt, 1e-9));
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
        const ImuSeries& recorded = trial.imu;
        const ImuSeries device = device_like(trial.imu, 100.0);
        std::printf("filter throughput, one thread, fuse() without CSV text (smoothers: both passes): %s\n", trial_file.c_str());
        std::printf("  %zu samples as recorded, %zu as the device records them (100 Hz); best pass (mean of passes)\n",
                    recorded.samples.size(), device.samples.size());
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
