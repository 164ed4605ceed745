// Units (tools/host/units.hpp): the datasheet sensitivities, and the round trip from a known
// acceleration or rate to the register words the sensors give and back. The seed's steps 10
// and 11 (2/2^14 g and 250/2^14 deg/s per count) are a factor of two off: pinned here.
#include <doctest/doctest.h>

#include "test_decode_builder.hpp"
#include "tools/host/log_decode.hpp"
#include "tools/host/timebase.hpp"
#include "tools/host/units.hpp"

using namespace emu::host;

TEST_CASE("units: 0.5 g is 2048 counts, left-justified 0x2000, and decodes to exactly 0.5 g") {
    CHECK(units::accel_word(0.5) == 0x2000);  // 2048 << 2
    const std::uint8_t be[2] = {0x20, 0x00};  // OUT_X_MSB, OUT_X_LSB
    CHECK(units::be16(be) == 0x2000);
    CHECK(units::accel_g(units::be16(be)) == 0.5);
    CHECK(units::accel_g(units::accel_word(1.0)) == 1.0);    // 4096 counts per g (+-2 g)
    CHECK(units::accel_g(units::accel_word(-1.0)) == -1.0);
    CHECK(units::accel_g(static_cast<std::int16_t>(0xFFFC)) == -1.0 / 4096);  // -1 count: the shift keeps the sign
    CHECK(units::accel_g(static_cast<std::int16_t>(0x8000)) == -2.0);          // full scale
    CHECK(units::accel_word(3.0) == 8191 * 4);                                 // saturates
    // The seed's step 10 (14-bit count x 2/2^14) would read 0.25 g here: half.
    CHECK(2048 * 2.0 / 16384 == 0.25);
}

TEST_CASE("units: 100 deg/s is 13100 counts and decodes back") {
    CHECK(units::gyro_word(100.0) == 13100);  // 131 LSB per deg/s (+-250 deg/s)
    const std::uint8_t be[2] = {0x33, 0x2C};  // 13100 = 0x332C
    CHECK(units::be16(be) == 13100);
    CHECK(units::gyro_dps(units::be16(be)) == doctest::Approx(100.0).epsilon(1e-12));
    CHECK(units::gyro_dps(units::gyro_word(-250.0)) == doctest::Approx(-250.0).epsilon(1e-12));
    // The seed's step 11 (16-bit word x 250/2^14) would read 199.9 deg/s here: twice.
    CHECK(13100 * 250.0 / 16384 == doctest::Approx(199.89).epsilon(1e-4));
}

TEST_CASE("units: through a flash image to imu.csv units, with and without calibration") {
    using namespace test_decode;
    std::vector<Tick> g(1), a(1);
    g[0].samples = {{units::gyro_word(100.0), units::gyro_word(-45.0), 0}};
    a[0].samples = {{units::accel_word(0.5), units::accel_word(-0.25), units::accel_word(1.0)}};
    const DecodedLog log = decode_flash(flash_image(region_bytes(g), region_bytes(a)));
    const Eigen::Vector3d ag = sample_units(log.accel.ticks[0].samples[0], SensorKind::accel, nullptr);
    const Eigen::Vector3d gd = sample_units(log.gyro.ticks[0].samples[0], SensorKind::gyro, nullptr);
    CHECK(ag == Eigen::Vector3d(0.5, -0.25, 1.0));
    CHECK(gd.x() == doctest::Approx(100.0).epsilon(1e-12));
    CHECK(gd.y() == doctest::Approx(-45.0).epsilon(1e-12));
    SensorCal c;
    c.offset = Eigen::Vector3d(0.5, 0, 0);
    c.scale = Eigen::Vector3d(2, 1, 1);
    CHECK(sample_units(log.accel.ticks[0].samples[0], SensorKind::accel, &c) == Eigen::Vector3d(0.0, -0.25, 1.0));
}

TEST_CASE("units: a word at the firmware's other ranges - IMU-3000 65.5/32.8/16.4 LSB per deg/s, MMA8451Q 2048/1024 counts per g") {
    CHECK(units::gyro_lsb_per_dps(250) == 131.0);
    CHECK(units::gyro_lsb_per_dps(500) == 65.5);
    CHECK(units::gyro_lsb_per_dps(1000) == 32.8);
    CHECK(units::gyro_lsb_per_dps(2000) == 16.4);
    CHECK(units::accel_counts_per_g(4) == 2048.0);
    CHECK(units::accel_counts_per_g(8) == 1024.0);
    // sample_units with a SensorLog's counts_per_unit; 0 is the default range.
    const std::array<std::int16_t, 3> g = {1640, -164, 0};
    CHECK(sample_units(g, SensorKind::gyro, nullptr, 16.4).x() == doctest::Approx(100.0).epsilon(1e-12));
    CHECK(sample_units(g, SensorKind::gyro, nullptr, 0).x() == doctest::Approx(1640 / 131.0).epsilon(1e-12));
    const std::array<std::int16_t, 3> a = {1024 * 4, 0, 0};  // 1024 counts, left-justified
    CHECK(sample_units(a, SensorKind::accel, nullptr, 1024).x() == 1.0);
    CHECK(sample_units(a, SensorKind::accel, nullptr, 0).x() == 0.25);
}
