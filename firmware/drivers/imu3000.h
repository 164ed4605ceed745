/*
 * IMU-3000 gyroscope on I2C2 (i2c2.h), address 0x68 (AD0 low): sample rate, range and DLPF as
 * imu_config is told (the logger: logger_params.h; 100 Hz, +-250 deg/s, 42 Hz by default), gyro X/Y/Z (and with aux = 1 the accelerometer on its aux bus)
 * into the FIFO with FIFO_FOOTER. Registers: docs/research/imu3000-facts.md.
 */
#ifndef FIRMWARE_DRIVERS_IMU3000_H
#define FIRMWARE_DRIVERS_IMU3000_H

#include <stdint.h>

#define IMU_ADDR 0x68u
#define IMU_FIFO_BYTES 512u

/* aux = 1: the MMA8451Q (aux_addr) sits on the aux bus; the IMU-3000 reads 6 bytes from its
 * OUT_X_MSB each sample into the FIFO (configure the MMA8451Q before, via the pass-through).
 * smplrt_div: SMPLRT_DIV (Fsample = Finternal / (div + 1); Finternal 8 kHz with DLPF_CFG 0,
 * else 1 kHz); dlpf_fs: DLPF_FS (FS_SEL b4..3: +-250/500/1000/2000 deg/s; DLPF_CFG b2..0:
 * 256/188/98/42/20/10/5 Hz). IMU_SMPLRT_DIV_100HZ, IMU_DLPF_FS_250DPS_42HZ: the seed's.
 * Returns 1 if all ACKed. */
#define IMU_SMPLRT_DIV_100HZ 9u
#define IMU_DLPF_FS_250DPS_42HZ 0x03u
int imu_config(int aux, uint8_t aux_addr, uint8_t smplrt_div, uint8_t dlpf_fs);
/* USER_CTRL.FIFO_RST, keeping the FIFO (and aux interface) enabled. */
void imu_fifo_reset(void);
/* FIFO_COUNT in bytes (0..512). */
uint16_t imu_fifo_count(void);
/* FIFO_COUNT in bytes (what the 10-bit register says: 0..1023). Returns 1 if all ACKed. */
int imu_read_count(uint16_t *n);
/* WHO_AM_I (0x00): the ID in bits 6:1 (IMU_WHO_AM_I under IMU_WHO_AM_I_MASK). Returns 1 if all ACKed. */
#define IMU_WHO_AM_I 0x68u
#define IMU_WHO_AM_I_MASK 0x7Eu
int imu_who_am_i(uint8_t *id);
/* Reads n bytes from FIFO_R in one burst. */
void imu_fifo_read(uint8_t *out, uint16_t n);

#endif
