#include "mma8451q.h"

#include "i2c2.h"

/* CTRL_REG1.ACTIVE = 0, every other bit as it is. A write that clears ACTIVE is taken whole
 * (datasheet register-map note: "Except for STANDBY mode selection", the other CTRL_REG1 bits
 * are writable in STANDBY only; Linux mma8452_standby() and Adafruit write 0x00), so a plain
 * 0x00 would do too; keeping the other bits changes the data rate only when mma_config asks. */
int mma_standby(void) {
    uint8_t c1 = 0;
    int ok = i2c2_read_regs(MMA_ADDR, 0x2A, &c1, 1) == 1;
    ok &= i2c2_write_reg(MMA_ADDR, 0x2A, (uint8_t)(c1 & ~0x01u)) == 1;
    return ok;
}

static uint8_t f_setup_on; /* F_SETUP as mma_config left it (the FIFO mode to restart in) */

int mma_config(uint8_t ctrl_reg1, uint8_t fs, uint8_t f_setup) {
    int ok = mma_standby();
    f_setup_on = f_setup;
    ok &= i2c2_write_reg(MMA_ADDR, 0x0E, fs) == 1;        /* XYZ_DATA_CFG.FS */
    ok &= i2c2_write_reg(MMA_ADDR, 0x09, f_setup) == 1;   /* F_SETUP: F_MODE, F_WMRK */
    ok &= i2c2_write_reg(MMA_ADDR, 0x2A, ctrl_reg1) == 1; /* DR, ACTIVE last */
    return ok;
}

void mma_fifo_reset(void) {
    /* F_MODE 00 flushes; a change between two non-zero modes must pass through 00 (F_SETUP). */
    (void)i2c2_write_reg(MMA_ADDR, 0x09, 0x00);
    (void)i2c2_write_reg(MMA_ADDR, 0x09, f_setup_on);
}

int mma_who_am_i(uint8_t *id) { return i2c2_read_regs(MMA_ADDR, 0x0D, id, 1) == 1; }

int mma_fifo_status(uint8_t *st) { return i2c2_read_regs(MMA_ADDR, 0x00, st, 1) == 1; }

int mma_fifo_data(uint8_t *out, uint16_t n) {
    return n ? i2c2_read_regs(MMA_ADDR, 0x01, out, (uint16_t)(6u * n)) == 1 : 1; /* wraps at OUT_Z_LSB */
}

uint16_t mma_read_fifo(uint8_t *out, int *overflow) {
    uint8_t st = 0;
    uint16_t n;
    (void)mma_fifo_status(&st); /* F_STATUS: F_OVF b7, F_CNT b5..0 */
    n = (uint16_t)(st & 0x3Fu);
    if (n > MMA_FIFO_MAX) n = MMA_FIFO_MAX;
    *overflow = (st & 0x80u) != 0;
    (void)mma_fifo_data(out, n);
    return n;
}
