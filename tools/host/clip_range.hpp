// Clipping flags from a stated sensor range, for data that do not carry them (a CSV without
// imu.csv's accel_clipped / gyro_clipped columns, e.g. a third party's recording): a sample
// whose |value| on an axis reaches the range, within a tolerance, is marked clipped on that axis
// (ImuSample). `emu fuse --accel-range-g / --gyro-range-dps` (docs/filters.md, "Clipping").
#pragma once

#include <optional>

#include "tools/host/imu_series.hpp"

namespace emu::host {

// The tolerance, as a fraction of the range: 3/16384, i.e. 1.5 counts of a 14-bit converter
// spanning ±range (6 of a 16-bit one). A two's-complement converter's positive end is one count
// short of the range (the MMA8451Q at ±2 g tops out at +8191 counts = 1.99976 g, datasheet §6,
// units.hpp), so the tolerance must exceed one count of the coarsest converter expected, and it
// stays below two, so that a value two counts inside (1.99951 g) is not flagged.
constexpr double kClipRangeTolerance = 3.0 / 16384.0;

// The threshold |v| ≥ range · (1 − kClipRangeTolerance) at which an axis counts as clipped.
double clip_threshold(double range);

// ORs into each sample's accel_clipped (gyro_clipped) the axes with |accel_g| (|gyro_dps|) at or
// above clip_threshold(range); an absent range leaves those bits as they are. A NaN value is not
// clipped. Throws std::invalid_argument when a range is not a finite number > 0.
void mark_clipped(ImuSeries& series, std::optional<double> accel_range_g, std::optional<double> gyro_range_dps);

}  // namespace emu::host
