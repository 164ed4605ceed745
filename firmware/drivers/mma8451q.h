/*
 * MMA8451Q accelerometer on I2C2 (i2c2.h), address 0x1D (SA0 high): data rate, range and FIFO
 * mode as mma_config is told (the logger: logger_params.h), 14-bit. Registers: docs/research/mma8451q-facts.md.
 */
#ifndef FIRMWARE_DRIVERS_MMA8451Q_H
#define FIRMWARE_DRIVERS_MMA8451Q_H

#include <stdint.h>

/* 7-bit address 0x1D with SA0 high, 0x1C with SA0 low (MMA8451Q datasheet, I2C address
 * table); the board ties SA0 high (emu/board/imu_board.hpp). A test build overrides it. */
#ifndef MMA_ADDR
#define MMA_ADDR 0x1Du
#endif
#define MMA_FIFO_MAX 32u

/* CTRL_REG1.ACTIVE = 0 only (read-modify-write). Returns 1 if all ACKed. */
int mma_standby(void);
/* Standby, then XYZ_DATA_CFG = fs (FS 0/1/2: +-2/4/8 g), F_SETUP = f_setup (F_MODE b7..6:
 * 00 FIFO off, 01 circular, 10 fill; F_WMRK b5..0), CTRL_REG1 = ctrl_reg1 (DR b5..3, ACTIVE
 * b0; 0x19 = 100 Hz, active). Returns 1 if all ACKed. */
#define MMA_CTRL_REG1_100HZ_ACTIVE 0x19u
#define MMA_F_SETUP_CIRCULAR 0x40u
int mma_config(uint8_t ctrl_reg1, uint8_t fs, uint8_t f_setup);
/* Flushes the FIFO (F_MODE 00, then the mode mma_config set again). */
void mma_fifo_reset(void);
/* Reads F_STATUS, then every sample in the FIFO in one burst from OUT_X_MSB (6 bytes each:
 * X, Y, Z MSB/LSB as read) into out (room for MMA_FIFO_MAX samples). Returns the count;
 * *overflow is set when F_OVF was set. */
uint16_t mma_read_fifo(uint8_t *out, int *overflow);
/* WHO_AM_I (0x0D; 0x1A for this part, MMA_WHO_AM_I). Returns 1 if all ACKed. */
#define MMA_WHO_AM_I 0x1Au
int mma_who_am_i(uint8_t *id);
/* F_STATUS (F_OVF b7, F_WMRK_FLAG b6, F_CNT b5..0) alone. Returns 1 if all ACKed. */
int mma_fifo_status(uint8_t *st);
/* n samples in one burst from OUT_X_MSB (6 bytes each). Returns 1 if all ACKed. */
int mma_fifo_data(uint8_t *out, uint16_t n);

#endif
