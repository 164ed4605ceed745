// Time for decoded samples (docs/decode.md, "Time bases"). The log has no timestamps: only
// tick records every kTickPeriod_s and the samples each tick read from a sensor's FIFO. Two
// ways to put the samples on one 100 Hz grid:
//
// - seed (the seed's section 4.6 steps 13-15): per tick, exactly 10 samples per sensor (pad
//   with the last sample, and its clipped bits, when fewer; drop the extras when more), tick k's samples at
//   t = k·T_tick + i·T_tick/10. With the seed_board clocks (≈11 accelerometer and ≈9 gyro
//   samples per tick) this squeezes and stretches time by ±10 %.
// - resample (default): each sensor's true rate is estimated from the tick counts, every
//   sample gets its own time, and both are interpolated linearly onto t = n/100 s.
//
// Latency convention: tick k's ISR runs at t = (k+1)·T_tick after Timer1 started (the first
// ISR comes one period after the start), and the samples it reads were produced during the
// interval before it: the last one at or before the read. Time 0 is the Timer1 start. The
// seed's formula puts tick k's samples in [k·T_tick, (k+1)·T_tick): the same interval.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tools/host/calibration.hpp"
#include "tools/host/imu_series.hpp"
#include "tools/host/log_decode.hpp"

namespace emu::host {

enum class Timebase { seed, resample };
const char* timebase_name(Timebase t);

// tick_time_s(k): the ISR time of tick number k, (k + 1) · kTickPeriod_s (log_decode.hpp), plus
// the known gaps before it (DecodedLog::tick_time_s, docs/formats.md's gap record).

enum class SensorKind { accel, gyro };

// One sensor's samples in units (g or °/s, calibrated if asked), each with its time.
struct SensorTimeline {
    std::vector<double> t_s;
    std::vector<Eigen::Vector3d> value;
    std::vector<std::uint8_t> clipped;       // per sample, as ImuSample's: bit i = axis i at full scale
    std::vector<std::size_t> segment_start;  // first sample index of each run without a gap
    double rate_hz = 0;                      // estimated sample rate; NaN when the sensor gave no sample
};

// Samples of a sensor in units: accel_g / gyro_dps of each register word, then the
// calibration when given (output = scale · (reading - offset)).
// counts_per_unit: SensorLog::counts_per_unit (0: the default range's sensitivity).
Eigen::Vector3d sample_units(const std::array<std::int16_t, 3>& words, SensorKind kind, const SensorCal* cal,
                             double counts_per_unit = 0);
// Bit i set when register word i is at the converter's end (units::accel_at_full_scale,
// gyro_at_full_scale): ImuSample's accel_clipped / gyro_clipped of that sample. Taken from the
// raw word, so a calibration does not change it (a calibrated full-scale value is still a bound).
std::uint8_t sample_clipped(const std::array<std::int16_t, 3>& words, SensorKind kind);

// Estimates the sample rate and each sample's time (resample time base). Ticks are split into
// segments at lost ticks, at FIFO overflows and at gap records (all break the sample chain);
// tick k's time is (k + 1)·T plus the known `gaps` before it. Within a
// segment, sample j is at t0 + j·p. Every tick k bounds p and t0: the read at T_k came after
// sample N_k - 1 and before sample N_k (N_k: samples so far in the segment), i.e.
// T_k - N_k·p < t0 <= T_k - (N_k - 1)·p. p is the period that leaves the widest t0 interval
// (searched around the least-squares slope of N_k against T_k, pooled over segments), t0 the
// middle of each segment's interval. The phase is as good as the count pattern: when a sensor
// gives the same count every tick (f·T_tick close to a whole number, as 110 Hz and 90 Hz are),
// it is known only to within half a sample period.
SensorTimeline estimate_timeline(const SensorLog& log, SensorKind kind, const SensorCal* cal,
                                 double tick_period_s = kTickPeriod_s, const std::vector<GapData>& gaps = {});

// Interpolates two timelines linearly onto t = n / rate_hz where both have samples on both
// sides within one segment; grid points in a gap are left out (no row), so t_s jumps there.
// A grid sample's clipped bits are the OR of those of the samples it is made from (the one or
// two with a non-zero weight): a value interpolated towards a clipped sample is a bound too.
// A sensor without a single sample (a sensor that never answered) does not hold the other
// back: the rows follow the other sensor, with nan in the silent one's columns.
ImuSeries resample_linear(const SensorTimeline& accel, const SensorTimeline& gyro, double rate_hz = 100.0);

// The accelerometer was read through the IMU-3000's aux master (jumpers J2/J3 2-3,
// the logger's parameter accel_bus gyro_aux; docs/formats.md): both regions hold the same count in every tick and the
// very first accelerometer record is all zeros (record n holds the burst of gyro sample n - 1).
// The log says so nowhere else; a real sample of exactly 0, 0, 0 (free fall, to the count) is
// not expected as the first one.
bool accel_via_aux(const DecodedLog& log);

// What to_imu did, for the report.
struct TimebaseReport {
    Timebase timebase = Timebase::resample;
    double accel_rate_hz = 0, gyro_rate_hz = 0;  // estimated (resample) or 10 / T_tick (seed); NaN: no sample
    std::size_t accel_segments = 0, gyro_segments = 0;
    std::size_t rows = 0;
    std::size_t padded = 0, dropped = 0;  // seed: samples added by padding, extras dropped
    bool accel_aux = false;  // accel_via_aux: the zero record dropped, accelerometer times one gyro sample earlier
};

// The decoded log as imu.csv rows, in the chosen time base, calibrated if `cal` is given.
// With accel_via_aux (resample time base) the accelerometer's zero first record is left out and
// its samples are timed one gyro sample earlier (the burst they hold was read then).
ImuSeries to_imu(const DecodedLog& log, Timebase tb, const Calibration* cal, TimebaseReport* report = nullptr);

}  // namespace emu::host
