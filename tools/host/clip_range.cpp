#include "tools/host/clip_range.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <fmt/format.h>

namespace emu::host {

double clip_threshold(double range) { return range * (1.0 - kClipRangeTolerance); }

namespace {

void check_range(const std::optional<double>& r, const char* what) {
    if (r && !(std::isfinite(*r) && *r > 0))
        throw std::invalid_argument(fmt::format("{} {}: expected a finite number > 0 (the sensor's full scale)", what, *r));
}

std::uint8_t bits_at(const Eigen::Vector3d& v, double threshold) {
    std::uint8_t b = 0;
    for (int i = 0; i < 3; ++i)
        if (std::abs(v(i)) >= threshold) b = static_cast<std::uint8_t>(b | (1u << i));  // NaN: false
    return b;
}

}  // namespace

void mark_clipped(ImuSeries& s, std::optional<double> accel_range_g, std::optional<double> gyro_range_dps) {
    check_range(accel_range_g, "accel range (g)");
    check_range(gyro_range_dps, "gyro range (deg/s)");
    const double ta = accel_range_g ? clip_threshold(*accel_range_g) : 0, tg = gyro_range_dps ? clip_threshold(*gyro_range_dps) : 0;
    for (auto& x : s.samples) {
        if (accel_range_g) x.accel_clipped = static_cast<std::uint8_t>(x.accel_clipped | bits_at(x.accel_g, ta));
        if (gyro_range_dps) x.gyro_clipped = static_cast<std::uint8_t>(x.gyro_clipped | bits_at(x.gyro_dps, tg));
    }
}

}  // namespace emu::host
