/*
 * The logger's build-time choices (fw_param.h): constants in the XC16 build, values the
 * emulator sets from the scenario (`firmware: {name: logger, params: {...}}`, the device.*
 * keys, --set firmware.params.NAME=V) in the host build. `emu fw info logger` lists them.
 *
 * Register values (logger_params.c): MMA8451Q CTRL_REG1.DR for accel_odr_hz (800 / 2^DR Hz,
 * DR 0..4; 12.5, 6.25, 1.56 Hz at DR 5..7), XYZ_DATA_CFG.FS for accel_range_g (2/4/8 g: 0/1/2),
 * F_SETUP F_MODE (01 circular, 10 fill) and F_WMRK; IMU-3000 SMPLRT_DIV = Finternal /
 * gyro_rate_hz - 1 (Finternal 8 kHz with DLPF_CFG 0, else 1 kHz), DLPF_FS FS_SEL for
 * gyro_range_dps (250/500/1000/2000: 0..3), DLPF_CFG for gyro_dlpf_hz (256/188/98/42/20/10/5:
 * 0..6) (docs/research/mma8451q-facts.md, imu3000-facts.md; chips.md 1.5, 2.3).
 */
#ifndef FIRMWARE_APP_LOGGER_PARAMS_H
#define FIRMWARE_APP_LOGGER_PARAMS_H

#include "fw_param.h"

/* accel_bus */
#define ACCEL_BUS_MCU 0
#define ACCEL_BUS_GYRO_AUX 1
/* accel_fifo_mode */
#define ACCEL_FIFO_CIRCULAR 0
#define ACCEL_FIFO_FILL 1
/* flash_write */
#define FLASH_WRITE_BUFFERED 0
#define FLASH_WRITE_PAGE_PER_SAMPLE 1

#define LOGGER_PARAMS(P)                                                                                     \
    P(accel_bus, WORD, ACCEL_BUS_MCU, FW_WORDS("mcu", "gyro_aux"), "",                                       \
      "where the MMA8451Q is read: mcu = I2C2 directly (jumpers J2/J3 1-2), gyro_aux = by the IMU-3000's "   \
      "aux master into the gyro FIFO (J2/J3 2-3); set with the board's device.accel_bus")                    \
    P(accel_odr_hz, REAL, 100, FW_CHOICES(800, 400, 200, 100, 50, 12.5, 6.25, 1.56), "Hz",                   \
      "MMA8451Q output data rate (CTRL_REG1.DR)")                                                            \
    P(accel_range_g, INT, 2, FW_CHOICES(2, 4, 8), "g", "MMA8451Q full scale, +-range (XYZ_DATA_CFG.FS)")     \
    P(accel_fifo_mode, WORD, ACCEL_FIFO_CIRCULAR, FW_WORDS("circular", "fill"), "",                          \
      "MMA8451Q FIFO mode (F_SETUP.F_MODE): circular keeps the newest 32 samples, fill stops when full; "    \
      "accel_bus mcu only")                                                                                  \
    P(accel_fifo_watermark, INT, 0, FW_RANGE(0, 32), "samples",                                             \
      "MMA8451Q FIFO watermark (F_SETUP.F_WMRK; 0 = none; F_STATUS.F_WMRK_FLAG); accel_bus mcu only")       \
    P(gyro_rate_hz, REAL, 100, FW_RANGE(3.90625, 8000), "Hz",                                               \
      "IMU-3000 sample rate: 1 kHz / (SMPLRT_DIV + 1), 8 kHz / (SMPLRT_DIV + 1) with gyro_dlpf_hz 256")      \
    P(gyro_range_dps, INT, 250, FW_CHOICES(250, 500, 1000, 2000), "deg/s",                                  \
      "IMU-3000 full scale, +-range (DLPF_FS.FS_SEL)")                                                      \
    P(gyro_dlpf_hz, INT, 42, FW_CHOICES(256, 188, 98, 42, 20, 10, 5), "Hz",                                 \
      "IMU-3000 low-pass bandwidth (DLPF_FS.DLPF_CFG); 256 runs the sampling at 8 kHz")                     \
    P(tick_pr1, INT, 3276, FW_RANGE(327, 65535), "SOSC counts - 1",                                          \
      "Timer1 period register PR1: a tick (one FIFO read, one tick record) every (PR1 + 1) / 32768 s")      \
    P(flash_write, WORD, FLASH_WRITE_BUFFERED, FW_WORDS("buffered", "page_per_sample"), "",                  \
      "buffered = a tick's records in page-sized programs, then a commit; page_per_sample = the seed's one " \
      "page program per 6-byte record (records wrap inside pages)")                                         \
    P(erase_at_start, BOOL, 0, FW_BOOL_LIMITS, "",                                                          \
      "chip erase at every start (the seed); else keep the log and scan for its end")

FW_PARAMS_DECLARE(LOGGER_PARAMS)

/* Gyro FIFO record bytes: GX GY GZ [AX AY AZ] FOOTER, 2 bytes each. */
#define LOGGER_GYRO_REC (FWP(accel_bus) == ACCEL_BUS_GYRO_AUX ? 14u : 8u)

/* The sensors as the parameters say (logger_params.c). Return 1 if all ACKed. */
int logger_accel_config(void); /* direct (FIFO on) or through the IMU-3000's pass-through (FIFO off) */
int logger_gyro_config(void);  /* with the aux master reading the accelerometer when accel_bus gyro_aux */
/* 0, or "name: why" for a combination of values the logger refuses (the emulator calls it
 * before main(); the XC16 build has the defaults, which pass). */
const char *logger_params_check(void);

#endif
