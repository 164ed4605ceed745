# Firmware modules built for the host. Each is a .so in <build>/bin/firmware/ that `emu run`
# loads by name (scenario key `firmware:`) or by path (--firmware). emu_firmware: what the
# shipped scenarios, the benchmarks and `emu results` run (built with emu, README line 1);
# emu_firmware_tests: the tests' own firmware (tests/firmware, logger_test_*), built with the
# tests; emu_firmware_all: both.
add_custom_target(emu_firmware)
add_custom_target(emu_firmware_tests)
add_custom_target(emu_firmware_all)
add_dependencies(emu_firmware_all emu_firmware emu_firmware_tests)

set(EMU_SELFTEST_SOURCES selftest/selftest.c drivers/i2c2.c drivers/timer1.c drivers/board_pps.c drivers/uart1.c drivers/spi1.c)
emu_add_firmware(selftest SOURCES ${EMU_SELFTEST_SOURCES} INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/drivers)
add_dependencies(emu_firmware selftest)

# Firmware used only by tests lives beside its test (tests/firmware/).
file(GLOB EMU_TEST_FIRMWARE CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/firmware/*.c)
# Test firmware may use the shared drivers (firmware/drivers).
file(GLOB EMU_FIRMWARE_DRIVERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/firmware/drivers/*.c)
foreach(src ${EMU_TEST_FIRMWARE})
  get_filename_component(fw ${src} NAME_WE)
  emu_add_firmware(${fw} SOURCES ${src} ${EMU_FIRMWARE_DRIVERS} INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/firmware/drivers)
  add_dependencies(emu_firmware_tests ${fw})
endforeach()
# The same poll loop, read from two call sites: no loop the CPU fast-forwards (test_cpu.cpp).
emu_add_firmware(fw_poll_exit_plain SOURCES ${PROJECT_SOURCE_DIR}/tests/firmware/fw_poll_exit.c
                 DEFINITIONS POLL_TWO_SITES=1)
add_dependencies(emu_firmware_tests fw_poll_exit_plain)

# The polling benchmark (bench/): the self-test busy-polling a 100 kB UART transmit.
emu_add_firmware(selftest_busy_uart SOURCES ${EMU_SELFTEST_SOURCES} INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/drivers
                 DEFINITIONS SELFTEST_BUSY_UART_BYTES=100000)
add_dependencies(emu_firmware selftest_busy_uart)

# sampler: the logger's acquisition half (both FIFOs every 0.1 s), for scenarios until issue #5.
emu_add_firmware(sampler SOURCES sampler/sampler.c drivers/i2c2.c drivers/timer1.c INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/drivers)
emu_add_firmware(sampler_aux SOURCES sampler/sampler.c drivers/i2c2.c drivers/timer1.c INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/drivers
                 DEFINITIONS SAMPLER_ACCEL_ON_AUX=1)
emu_add_firmware(sampler_slow SOURCES sampler/sampler.c drivers/i2c2.c drivers/timer1.c
                 INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/drivers DEFINITIONS SAMPLER_TICK_PR1=16383)
add_dependencies(emu_firmware sampler sampler_aux sampler_slow)

# logger: the seed's logger (chapter 4, issue #5); formats in docs/formats.md. Its build-time
# choices (data rates, ranges, the aux jumper, the seed's erase at start and page program per
# sample, ...) are parameters (app/logger_params.h, `emu fw info logger`) that a scenario sets
# (firmware: {name: logger, params: {...}}), not modules of their own. Variants below: the
# seed's driver without fault recovery, and test builds.
set(EMU_LOGGER_SOURCES app/logger.c app/logger_params.c app/flash_log.c app/log_xfer.c app/logger_event.c app/logger_wdt.c
    app/sensor_health.c drivers/board_pps.c drivers/i2c2.c drivers/timer1.c drivers/spi1.c drivers/uart1.c
    drivers/sst25vf.c drivers/mma8451q.c drivers/imu3000.c)
set(EMU_LOGGER_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/drivers ${CMAKE_CURRENT_SOURCE_DIR}/app)
emu_add_firmware(logger SOURCES ${EMU_LOGGER_SOURCES} INCLUDE_DIRS ${EMU_LOGGER_INCLUDES})
# The logger without its fault recovery (issue #13): what the seed's firmware does when a bus
# locks up, a sensor drops out or a page fails, to compare with the default logger's recovery.
# The seed's firmware whole: this with params {erase_at_start: true, flash_write: page_per_sample}.
emu_add_firmware(logger_norecovery SOURCES ${EMU_LOGGER_SOURCES} INCLUDE_DIRS ${EMU_LOGGER_INCLUDES}
                 DEFINITIONS LOGGER_SEED_NO_RECOVERY=1)
emu_add_firmware(logger_test_reset SOURCES ${EMU_LOGGER_SOURCES} INCLUDE_DIRS ${EMU_LOGGER_INCLUDES} DEFINITIONS LOGGER_TEST_RESET_AT_TICK=20)
emu_add_firmware(logger_test_events SOURCES ${EMU_LOGGER_SOURCES} INCLUDE_DIRS ${EMU_LOGGER_INCLUDES}
                 DEFINITIONS LOGGER_TEST_EVENTS_AT_TICK=5 LOGGER_TEST_RESET_AT_TICK=8)
emu_add_firmware(logger_test_small SOURCES ${EMU_LOGGER_SOURCES} INCLUDE_DIRS ${EMU_LOGGER_INCLUDES}
                 DEFINITIONS LOGGER_GYRO_END=0x800 LOGGER_ACCEL_START=0x1001 LOGGER_ACCEL_END=0x1801)
# Layout and protection mistakes, for the checks that must catch them (tests/cli/test_checks.cpp).
emu_add_firmware(logger_test_overlap SOURCES ${EMU_LOGGER_SOURCES} INCLUDE_DIRS ${EMU_LOGGER_INCLUDES}
                 DEFINITIONS LOGGER_GYRO_END=0x400100)
emu_add_firmware(logger_test_protected SOURCES ${EMU_LOGGER_SOURCES} INCLUDE_DIRS ${EMU_LOGGER_INCLUDES}
                 DEFINITIONS LOGGER_TEST_SKIP_UNPROTECT=1)
emu_add_firmware(logger_test_spi_mode1 SOURCES ${EMU_LOGGER_SOURCES} INCLUDE_DIRS ${EMU_LOGGER_INCLUDES}
                 DEFINITIONS SPI1_CON1_MODE=0)
emu_add_firmware(logger_test_sa0_low SOURCES ${EMU_LOGGER_SOURCES} INCLUDE_DIRS ${EMU_LOGGER_INCLUDES}
                 DEFINITIONS MMA_ADDR=0x1Cu)
add_dependencies(emu_firmware logger logger_norecovery)
add_dependencies(emu_firmware_tests logger_test_reset logger_test_events logger_test_small logger_test_overlap
                 logger_test_protected logger_test_spi_mode1 logger_test_sa0_low)
