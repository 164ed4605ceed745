// Raw sensor words to physical units, with the datasheet sensitivities of the logger's
// configuration (firmware/drivers/mma8451q.c, imu3000.c; docs/formats.md "Sample record").
//
// MMA8451Q at ±2 g: the sample is 14 bits, left-justified in the 16-bit OUT_x_MSB:LSB word
// (bits 1..0 of the LSB are 0), 4096 counts per g (datasheet Table 3, "Sensitivity", and
// §6 "FS = 00: 4096 counts/g"). So g = (word >> 2) / 4096.
// IMU-3000 at ±250 °/s: signed 16 bits, 131 LSB per °/s (IMU-3000 datasheet, gyro
// sensitivity table, FS_SEL = 0). So °/s = word / 131.
//
// The seed's conversion (section 4.6, steps 10 and 11) is a factor of two off on both: step 10
// multiplies the 14-bit accelerometer count by 2/2^14 = 1/8192 g, half the true 1/4096 g
// (±2 g spans 4 g over 2^14 counts), and step 11 multiplies the 16-bit gyro word by
// 250/2^14 = 1/65.5 °/s, twice the true 1/131 (±250 °/s spans 500 °/s over 2^16 counts).
// This file uses the datasheet values; tests/host/test_decode_units.cpp pins the round trip.
#pragma once

#include <cmath>
#include <cstdint>

namespace emu::host::units {

constexpr double kAccelCountsPerG = 4096.0;  // MMA8451Q, ±2 g, 14-bit
constexpr double kGyroLsbPerDps = 131.0;     // IMU-3000, ±250 °/s, 16-bit

// The sensitivity at another full scale, as the firmware's accel_range_g / gyro_range_dps set it:
// MMA8451Q 4096/2048/1024 counts/g at ±2/4/8 g (datasheet Table 2, "Sensitivity"); IMU-3000
// 131/65.5/32.8/16.4 LSB/(°/s) at ±250/500/1000/2000 °/s (datasheet, gyro sensitivity table,
// FS_SEL 0..3: the printed values, which the chip model uses too, not 131/2^FS_SEL).
inline double accel_counts_per_g(double range_g) { return kAccelCountsPerG * 2.0 / range_g; }
inline double gyro_lsb_per_dps(double range_dps) {
    return range_dps == 500 ? 65.5 : range_dps == 1000 ? 32.8 : range_dps == 2000 ? 16.4 : kGyroLsbPerDps;
}

// A big-endian signed 16-bit word (MSB first, as the sensors' registers read).
inline std::int16_t be16(const std::uint8_t* p) {
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] << 8 | p[1]));
}

// The accelerometer's 16-bit register word (left-justified 14-bit sample) in g. The shift
// is arithmetic (the sign is kept): -4 >> 2 = -1 count.
inline double accel_g(std::int16_t word, double counts_per_g = kAccelCountsPerG) {
    return static_cast<double>(word >> 2) / counts_per_g;
}

// The gyro's 16-bit register word in °/s.
inline double gyro_dps(std::int16_t word, double lsb_per_dps = kGyroLsbPerDps) {
    return static_cast<double>(word) / lsb_per_dps;
}

// Full scale: the converter's end counts. A sample there says only "at least this much" (the
// true value may lie beyond), whatever range the firmware chose: the ends are counts, not g.
// MMA8451Q: 14-bit two's complement, left-justified in OUT_x_MSB:LSB (datasheet §6, register
// descriptions of OUT_X_MSB/LSB 0x01-0x06; Table 2, mechanical characteristics: ±2/±4/±8 g at
// 4096/2048/1024 counts/g), so a sample runs from -8192 to +8191 counts at every FS (-2 g to
// +1.99976 g at FS = 00).
// IMU-3000: 16-bit two's complement GYRO_XOUT_H:L (register map, GYRO_XOUT_H/L ... GYRO_ZOUT_H/L,
// 0x1D-0x22), -32768 to +32767 (±250.1 °/s at 131 LSB/(°/s), FS_SEL = 0).
constexpr int kAccelCountMin = -8192, kAccelCountMax = 8191;
constexpr int kGyroCountMin = -32768, kGyroCountMax = 32767;
inline bool accel_at_full_scale(std::int16_t word) {
    const int c = word >> 2;
    return c <= kAccelCountMin || c >= kAccelCountMax;
}
inline bool gyro_at_full_scale(std::int16_t word) { return word <= kGyroCountMin || word >= kGyroCountMax; }

// The other way, for tests and hand-made logs: the register word a sensor would give for a
// value (rounded to the nearest count, saturated at the word's range).
inline std::int16_t accel_word(double g) {
    const double c = std::nearbyint(g * kAccelCountsPerG);
    const double cc = c < -8192 ? -8192 : c > 8191 ? 8191 : c;
    return static_cast<std::int16_t>(static_cast<int>(cc) * 4);
}
inline std::int16_t gyro_word(double dps) {
    const double c = std::nearbyint(dps * kGyroLsbPerDps);
    return static_cast<std::int16_t>(c < -32768 ? -32768 : c > 32767 ? 32767 : c);
}

}  // namespace emu::host::units
