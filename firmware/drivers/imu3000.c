#include "imu3000.h"

#include "i2c2.h"

static uint8_t user_ctrl; /* USER_CTRL without the reset strobes */

int imu_config(int aux, uint8_t aux_addr, uint8_t smplrt_div, uint8_t dlpf_fs) {
    int ok = 1;
    ok &= i2c2_write_reg(IMU_ADDR, 0x3E, 0x01) == 1;       /* PWR_MGM: PLL with X gyro */
    ok &= i2c2_write_reg(IMU_ADDR, 0x15, smplrt_div) == 1; /* SMPLRT_DIV: Finternal / (div + 1) */
    ok &= i2c2_write_reg(IMU_ADDR, 0x16, dlpf_fs) == 1;    /* DLPF_FS: FS_SEL b4..3, DLPF_CFG b2..0 */
    if (aux) {
        ok &= i2c2_write_reg(IMU_ADDR, 0x14, aux_addr) == 1; /* AUX_SLV_ADDR */
        ok &= i2c2_write_reg(IMU_ADDR, 0x18, 0x01) == 1;     /* AUX_BURST_ADDR: OUT_X_MSB */
        ok &= i2c2_write_reg(IMU_ADDR, 0x12, 0x7F) == 1;     /* FIFO_EN: gyro X/Y/Z, aux X/Y/Z, footer */
        user_ctrl = 0x60;                               /* FIFO_EN, AUX_IF_EN */
    } else {
        ok &= i2c2_write_reg(IMU_ADDR, 0x12, 0x71) == 1; /* FIFO_EN: gyro X/Y/Z, footer */
        user_ctrl = 0x40;                           /* FIFO_EN */
    }
    ok &= i2c2_write_reg(IMU_ADDR, 0x3D, (uint8_t)(user_ctrl | 0x02u)) == 1; /* + FIFO_RST */
    return ok;
}

void imu_fifo_reset(void) { (void)i2c2_write_reg(IMU_ADDR, 0x3D, (uint8_t)(user_ctrl | 0x02u)); }

int imu_read_count(uint16_t *n) {
    uint8_t c[2] = {0, 0};
    int ok = i2c2_read_regs(IMU_ADDR, 0x3A, c, 2) == 1; /* FIFO_COUNTH (b1..0), FIFO_COUNTL */
    *n = (uint16_t)(((uint16_t)(c[0] & 3u) << 8) | c[1]);
    return ok;
}

uint16_t imu_fifo_count(void) {
    uint16_t n = 0;
    (void)imu_read_count(&n);
    return n;
}

int imu_who_am_i(uint8_t *id) { return i2c2_read_regs(IMU_ADDR, 0x00, id, 1) == 1; }

void imu_fifo_read(uint8_t *out, uint16_t n) { (void)i2c2_read_regs(IMU_ADDR, 0x3C, out, n); }
