/*
 * Sensor health (issue #13): the logger's acquisition asks here, once per tick, whether each
 * sensor answered, is the part it should be, and gave believable data, and re-initialises a
 * sensor that comes back. What it marks: the tick's lost flag (FLOG_LOST, count 0 when it has
 * no samples; tick numbers stay continuous) and an event record with the cause (EV_SENSOR_*,
 * flash_log.h; docs/formats.md "Event record"). Built unless LOGGER_SEED_NO_RECOVERY (the
 * seed's behaviour: no check, no recovery); not used with the parameter accel_bus gyro_aux (the
 * accelerometer behind the IMU-3000's aux master: not handled here).
 *
 * - At start (sh_started) and after any failed read: WHO_AM_I must read the part's ID.
 * - No answer: the tick is lost for that sensor (EV_SENSOR_LOST once per spell). When it
 *   answers with the right ID: mma_config / imu_config again (EV_SENSOR_REINIT, detail: the
 *   ticks it was lost). A wrong ID: EV_SENSOR_BAD_ID (detail: the ID read), checked every tick.
 * - Frozen: SH_FROZEN_RUN identical samples in a row across ticks (all 6 bytes): EV_SENSOR_FROZEN,
 *   re-initialised once; while every sample of a tick repeats the one before, the tick keeps
 *   none of them (lost); the first tick whose samples move again is kept whole.
 * - FIFO count: more than the part holds (MMA8451Q F_CNT > 32; IMU-3000 FIFO_COUNT > 512) or,
 *   for the gyro, a count that would not leave the read on a record's footer word: the count
 *   is wrong, the FIFO is restarted and the tick is lost (EV_SENSOR_FIFO_COUNT, detail: the
 *   count read). MMA8451Q samples past its content read 0x00 on all six bytes: trailing
 *   all-zero samples are dropped and the tick marked.
 * Event detail: sensor (SH_ACCEL / SH_GYRO) in bits 23..16, the value in bits 15..0.
 */
#ifndef FIRMWARE_APP_SENSOR_HEALTH_H
#define FIRMWARE_APP_SENSOR_HEALTH_H

#include <stdint.h>

#if !defined(LOGGER_SEED_NO_RECOVERY)
#define SENSOR_HEALTH 1
#endif

#define SH_ACCEL 1u
#define SH_GYRO 2u
/* Identical samples in a row (all six bytes) that mean "frozen". Measured at the seed board's
 * noise, 1 h at rest (emu run scenarios/night_sleep.yaml --set duration_s=3600, the longest
 * run of identical consecutive samples in flash.bin): gyro 0 repeats in 323993 samples;
 * accelerometer 21 repeated pairs in 395990 samples (its 14-bit noise is about 7 counts), the
 * longest run 2. 20 (two ticks of data) is far beyond any real run. */
#define SH_FROZEN_RUN 20u

/* The logger (re)configured both sensors: check their IDs at the next tick. */
void sh_started(void);
/* Accelerometer: F_STATUS, then its samples into out (6 bytes each). Returns the count to keep;
 * *lost = 1 when the tick lost samples. */
uint16_t sh_accel_read(uint8_t *out, int *lost);
/* Gyro: FIFO_COUNT, checked. Returns the count to go on with (as imu_fifo_count(); 0: nothing
 * to read). phase: the byte position in the record stream, rec its record size. *restart = 1:
 * the FIFO was restarted (the record phase is 0 again). */
uint16_t sh_gyro_count(uint8_t phase, uint8_t rec, int *lost, int *restart);
/* Freeze check of a tick's n samples (6 bytes each); returns the count to keep. */
uint16_t sh_accel_frozen(const uint8_t *samples, uint16_t n, int *lost);
uint16_t sh_gyro_frozen(const uint8_t *samples, uint16_t n, int *lost, int *restart);

#endif
