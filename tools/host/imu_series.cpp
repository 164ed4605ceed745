#include "tools/host/imu_series.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "tools/host/csv.hpp"

namespace emu::host {

ImuSeries read_imu_csv(const std::string& path) {
    const CsvTable t = read_csv(path);
    const std::size_t it = t.column("t_s"), ax = t.column("ax_g"), ay = t.column("ay_g"), az = t.column("az_g"),
                      gx = t.column("gx_dps"), gy = t.column("gy_dps"), gz = t.column("gz_dps");
    // The clip columns are optional (files before them, truth.csv, other people's data): absent, 0.
    const bool has_ac = t.has("accel_clipped"), has_gc = t.has("gyro_clipped");
    const std::size_t ac = has_ac ? t.column("accel_clipped") : 0, gc = has_gc ? t.column("gyro_clipped") : 0;
    // A bit mask of the three axes: an integer 0..7, nothing else.
    const auto mask = [&](double v, const char* name, std::size_t row) -> std::uint8_t {
        if (!(v >= 0 && v <= 7 && v == std::floor(v)))
            throw CsvError(fmt::format("{}: data row {}: {} = {}: expected a bit mask 0..7 (bit 0 = x, 1 = y, 2 = z)",
                                       path, row + 1, name, v));
        return static_cast<std::uint8_t>(v);
    };
    ImuSeries s;
    s.samples.reserve(t.rows.size());
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const auto& r = t.rows[k];
        ImuSample x;
        x.t_s = r[it];
        x.accel_g = Eigen::Vector3d(r[ax], r[ay], r[az]);
        x.gyro_dps = Eigen::Vector3d(r[gx], r[gy], r[gz]);
        if (has_ac) x.accel_clipped = mask(r[ac], "accel_clipped", k);
        if (has_gc) x.gyro_clipped = mask(r[gc], "gyro_clipped", k);
        s.samples.push_back(x);
    }
    return s;
}

void write_imu_csv(const std::string& path, const ImuSeries& series) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
    if (!f) throw std::runtime_error(fmt::format("{}: cannot write", path));
    std::fputs("t_s,ax_g,ay_g,az_g,gx_dps,gy_dps,gz_dps,accel_clipped,gyro_clipped\n", f.get());
    // %.17g would round-trip every double; 9 significant digits is far below the sensors'
    // resolution (1/4096 g, 1/131 deg/s) and keeps the file small.
    for (const auto& x : series.samples)
        std::fprintf(f.get(), "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%u,%u\n", x.t_s, x.accel_g.x(), x.accel_g.y(),
                     x.accel_g.z(), x.gyro_dps.x(), x.gyro_dps.y(), x.gyro_dps.z(), unsigned{x.accel_clipped},
                     unsigned{x.gyro_clipped});
    if (std::ferror(f.get())) throw std::runtime_error(fmt::format("{}: write failed", path));
}

}  // namespace emu::host
