#include "tools/host/imu_series.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "tools/host/csv.hpp"
#include "tools/host/csv_out.hpp"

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
    CsvOut f(path);
    f.text("t_s,ax_g,ay_g,az_g,gx_dps,gy_dps,gz_dps,accel_clipped,gyro_clipped\n");
    // "%.6f,%.9g,...,%u,%u" (CsvOut writes what printf does). %.17g would round-trip every
    // double; 9 significant digits is far below the sensors' resolution (1/4096 g, 1/131 deg/s)
    // and keeps the file small.
    for (const auto& x : series.samples) {
        f.fixed(x.t_s, 6);
        for (int i = 0; i < 3; ++i) {
            f.put(',');
            f.g9(x.accel_g[i]);
        }
        for (int i = 0; i < 3; ++i) {
            f.put(',');
            f.g9(x.gyro_dps[i]);
        }
        f.put(',');
        f.uint(x.accel_clipped);
        f.put(',');
        f.uint(x.gyro_clipped);
        f.put('\n');
    }
    f.close();
}

}  // namespace emu::host
