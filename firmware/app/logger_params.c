/*
 * The logger's parameters (logger_params.h): their definition, the combinations the logger
 * refuses, and the sensor configuration they make.
 */
#include "logger_params.h"

#include "imu3000.h"
#include "mma8451q.h"

FW_PARAMS_DEFINE(LOGGER_PARAMS)

/* MMA8451Q CTRL_REG1.DR (bits 5:3) for accel_odr_hz (datasheet CTRL_REG1 table: 800, 400, 200,
 * 100, 50, 12.5, 6.25, 1.56 Hz at DR 0..7). */
static uint8_t accel_dr(void) {
    const double f = FWP(accel_odr_hz);
    return (uint8_t)(f >= 800 ? 0u : f >= 400 ? 1u : f >= 200 ? 2u : f >= 100 ? 3u : f >= 50 ? 4u : f >= 12.5 ? 5u
                                                                                   : f >= 6.25 ? 6u : 7u);
}

/* IMU-3000 DLPF_CFG (bits 2:0) for gyro_dlpf_hz (256, 188, 98, 42, 20, 10, 5 Hz at 0..6). */
static uint8_t gyro_dlpf_cfg(void) {
    const int32_t b = FWP(gyro_dlpf_hz);
    return (uint8_t)(b >= 256 ? 0u : b >= 188 ? 1u : b >= 98 ? 2u : b >= 42 ? 3u : b >= 20 ? 4u : b >= 10 ? 5u : 6u);
}

/* Fsample = Finternal / (SMPLRT_DIV + 1), Finternal 8 kHz with DLPF_CFG 0, else 1 kHz (RM
 * registers 21, 22). The quotient's distance from a whole number says whether the rate is one
 * the part makes (logger_params_check). */
static double gyro_div_plus_1(void) { return (gyro_dlpf_cfg() == 0u ? 8000.0 : 1000.0) / FWP(gyro_rate_hz); }

static uint8_t gyro_smplrt_div(void) { return (uint8_t)((uint16_t)(gyro_div_plus_1() + 0.5) - 1u); }

int logger_accel_config(void) {
    const uint8_t fs = (uint8_t)(FWP(accel_range_g) == 8 ? 2u : FWP(accel_range_g) == 4 ? 1u : 0u);
    uint8_t f_setup = 0u; /* FIFO off: read through the IMU-3000's aux master */
    if (FWP(accel_bus) == ACCEL_BUS_MCU)
        f_setup = (uint8_t)((FWP(accel_fifo_mode) == ACCEL_FIFO_FILL ? 0x80u : 0x40u) | (uint8_t)FWP(accel_fifo_watermark));
    return mma_config((uint8_t)((accel_dr() << 3) | 0x01u), fs, f_setup);
}

int logger_gyro_config(void) {
    const uint8_t fs_sel = (uint8_t)(FWP(gyro_range_dps) == 2000 ? 3u : FWP(gyro_range_dps) == 1000 ? 2u
                                     : FWP(gyro_range_dps) == 500  ? 1u : 0u);
    const uint8_t dlpf_fs = (uint8_t)((fs_sel << 3) | gyro_dlpf_cfg());
    if (FWP(accel_bus) == ACCEL_BUS_GYRO_AUX) return imu_config(1, MMA_ADDR, gyro_smplrt_div(), dlpf_fs);
    return imu_config(0, 0, gyro_smplrt_div(), dlpf_fs);
}

/* What one tick must hold: a period's samples at a clock 15 % fast (the seed board's run 10 %
 * off nominal, seed 5.4), or the FIFO overflows at every tick and each tick is marked lost. */
#define TICK_MARGIN 1.15

const char *logger_params_check(void) {
    const double tick_s = ((double)FWP(tick_pr1) + 1.0) / 32768.0;
    const double q = gyro_div_plus_1();
    const uint16_t rec = LOGGER_GYRO_REC;
    if (q < 0.9999 || q > 256.0001 || q - (double)(uint16_t)(q + 0.5) > 1e-6 || (double)(uint16_t)(q + 0.5) - q > 1e-6)
        return gyro_dlpf_cfg() == 0u
                   ? "gyro_rate_hz: with gyro_dlpf_hz 256 the IMU-3000 samples at 8 kHz / (SMPLRT_DIV + 1), "
                     "SMPLRT_DIV 0..255 (8000, 4000, 2000, 1000, 500, 250, ... Hz)"
                   : "gyro_rate_hz: the IMU-3000 samples at 1 kHz / (SMPLRT_DIV + 1), SMPLRT_DIV 0..255 (1000, 500, "
                     "333.33, 250, 200, 125, 100, ... Hz; 8 kHz / (n + 1) needs gyro_dlpf_hz 256)";
    if (FWP(gyro_rate_hz) * tick_s * TICK_MARGIN * rec > 510.0)
        return "gyro_rate_hz: a tick's gyro samples (at 15 % over the rate, for the clock's tolerance) do not fit "
               "the IMU-3000's 512-byte FIFO (8 bytes a sample, 14 with accel_bus gyro_aux): lower the rate or "
               "tick_pr1";
    if (FWP(accel_bus) == ACCEL_BUS_MCU && FWP(accel_odr_hz) * tick_s * TICK_MARGIN > (double)MMA_FIFO_MAX)
        return "accel_odr_hz: a tick's accelerometer samples (at 15 % over the rate, for the clock's tolerance) do "
               "not fit the MMA8451Q's 32-sample FIFO: lower the rate or tick_pr1";
    if (FWP(accel_bus) == ACCEL_BUS_GYRO_AUX && FWP(accel_fifo_mode) != ACCEL_FIFO_CIRCULAR)
        return "accel_fifo_mode: has no effect with accel_bus gyro_aux (the IMU-3000 reads the data registers, "
               "the MMA8451Q's FIFO is off): leave it at circular";
    if (FWP(accel_bus) == ACCEL_BUS_GYRO_AUX && FWP(accel_fifo_watermark) != 0)
        return "accel_fifo_watermark: has no effect with accel_bus gyro_aux (the MMA8451Q's FIFO is off): leave "
               "it at 0";
    return 0;
}

FW_PARAMS_CHECK(logger_params_check)
