/* Sensor health: see sensor_health.h. */
#include "sensor_health.h"

#include "flash_log.h"
#include "imu3000.h"
#include "logger_event.h"
#include "logger_params.h"
#include "mma8451q.h"

typedef struct {
    uint8_t verify;   /* check WHO_AM_I before the next read */
    uint8_t down;     /* not answering (or the wrong ID): re-initialise when it is back */
    uint8_t said;     /* this spell's cause was reported: 1 lost, 2 a wrong ID */
    uint8_t frozen;
    uint16_t down_ticks;
    uint16_t run;     /* identical samples in a row */
    uint8_t have_last;
    uint8_t last[6];
} sh_sensor;

static sh_sensor accel, gyro;

static void event(uint8_t cause, uint8_t sensor, uint16_t value) {
    logger_event(cause, ((uint32_t)sensor << 16) | value);
}

static void reset_state(sh_sensor *s) {
    s->down = 0;
    s->said = 0;
    s->frozen = 0;
    s->down_ticks = 0;
    s->run = 0;
    s->have_last = 0;
    s->verify = 1;
}

void sh_started(void) {
    reset_state(&accel);
    reset_state(&gyro);
}

/* A read failed: lost for this tick, WHO_AM_I again at the next. */
static void lost_spell(sh_sensor *s, uint8_t sensor) {
    if (!s->down && !s->said) event(EV_SENSOR_LOST, sensor, 0);
    if (!s->said) s->said = 1; /* 2 (a wrong ID said) stays */
    s->down = 1;
    if (s->down_ticks < 0xFFFFu) ++s->down_ticks;
}

/* WHO_AM_I; 1 if it answered with the part's ID. */
static int id_ok(sh_sensor *s, uint8_t sensor) {
    uint8_t id = 0;
    int ok = sensor == SH_ACCEL ? mma_who_am_i(&id) : imu_who_am_i(&id);
    if (!ok) return 0;
    if (sensor == SH_ACCEL ? id == MMA_WHO_AM_I : (id & IMU_WHO_AM_I_MASK) == IMU_WHO_AM_I) return 1;
    if (!(s->down && s->said == 2)) event(EV_SENSOR_BAD_ID, sensor, id);
    s->said = 2;
    return 0;
}

static int configure(uint8_t sensor) { return sensor == SH_ACCEL ? logger_accel_config() : logger_gyro_config(); }

/* Before a read: 1 if the sensor may be read this tick. A sensor that is down or unverified
 * must answer with its ID; one that was down is configured again (its FIFO restarts: nothing
 * to read this tick, so 0). */
static int ready(sh_sensor *s, uint8_t sensor, int *restarted) {
    if (!s->down && !s->verify) return 1;
    if (!id_ok(s, sensor)) {
        lost_spell(s, sensor);
        return 0;
    }
    s->verify = 0;
    if (!s->down) return 1;
    if (!configure(sensor)) {
        lost_spell(s, sensor);
        return 0;
    }
    event(EV_SENSOR_REINIT, sensor, s->down_ticks);
    s->down = 0;
    s->said = 0;
    s->down_ticks = 0;
    s->run = 0;
    s->have_last = 0;
    s->frozen = 0;
    *restarted = 1;
    return 0;
}

uint16_t sh_accel_read(uint8_t *out, int *lost) {
    uint8_t st = 0;
    uint16_t n;
    int restarted = 0;
    *lost = 0;
    (void)restarted;
    if (!ready(&accel, SH_ACCEL, &restarted)) {
        *lost = 1;
        return 0;
    }
    if (!mma_fifo_status(&st)) {
        lost_spell(&accel, SH_ACCEL);
        *lost = 1;
        return 0;
    }
    n = (uint16_t)(st & 0x3Fu);
    *lost = (st & 0x80u) != 0;
    if (n > MMA_FIFO_MAX) { /* more than the part holds (F_CNT 0..32): the count is wrong */
        event(EV_SENSOR_FIFO_COUNT, SH_ACCEL, n);
        mma_fifo_reset();
        *lost = 1;
        return 0;
    }
    if (!mma_fifo_data(out, n)) {
        lost_spell(&accel, SH_ACCEL);
        *lost = 1;
        return 0;
    }
    if (n) { /* samples past the FIFO's content read 0x00 x 6: a count higher than it held */
        uint16_t keep = n;
        while (keep) {
            const uint8_t *r = out + 6u * (keep - 1u);
            if (r[0] | r[1] | r[2] | r[3] | r[4] | r[5]) break;
            --keep;
        }
        if (keep != n) {
            event(EV_SENSOR_FIFO_COUNT, SH_ACCEL, n);
            *lost = 1;
            n = keep;
        }
    }
    return n;
}

uint16_t sh_gyro_count(uint8_t phase, uint8_t rec, int *lost, int *restart) {
    uint16_t cnt = 0;
    *restart = 0;
    if (!ready(&gyro, SH_GYRO, restart)) {
        *lost = 1;
        return 0;
    }
    if (!imu_read_count(&cnt)) {
        lost_spell(&gyro, SH_GYRO);
        *lost = 1;
        return 0;
    }
    /* A true count ends the read on the footer word the read leaves (PS 10.14): after cnt - 2
     * bytes the record phase is rec - 2. A count above 512 or off that grid is wrong. */
    if (cnt > IMU_FIFO_BYTES ||
        (cnt > 2u && cnt < IMU_FIFO_BYTES && (uint16_t)((phase + cnt - 2u) % rec) != (uint16_t)(rec - 2u))) {
        event(EV_SENSOR_FIFO_COUNT, SH_GYRO, cnt);
        imu_fifo_reset();
        *restart = 1;
        *lost = 1;
        return 0;
    }
    return cnt;
}

static int same6(const uint8_t *a, const uint8_t *b) {
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2] && a[3] == b[3] && a[4] == b[4] && a[5] == b[5];
}

static uint16_t frozen(sh_sensor *s, uint8_t sensor, const uint8_t *rec, uint16_t n, int *lost, int *restart) {
    uint16_t i;
    uint8_t moved = 0; /* a sample in this tick differs from the one before it in this tick */
    for (i = 0; i < n; ++i) {
        const uint8_t *r = rec + 6u * i;
        uint8_t k;
        if (s->have_last && same6(r, s->last)) {
            if (s->run < 0xFFFFu) ++s->run;
        } else {
            s->run = 1;
            if (i) moved = 1;
        }
        for (k = 0; k < 6u; ++k) s->last[k] = r[k];
        s->have_last = 1;
    }
    if (!n) return 0;
    if (s->frozen) {
        if (moved) {
            s->frozen = 0;
            return n;
        }
        *lost = 1;
        return 0;
    }
    if (s->run < SH_FROZEN_RUN) return n;
    event(EV_SENSOR_FROZEN, sensor, s->run);
    s->frozen = 1;
    if (configure(sensor)) event(EV_SENSOR_REINIT, sensor, 0);
    *restart = 1;
    *lost = 1;
    return 0;
}

uint16_t sh_accel_frozen(const uint8_t *samples, uint16_t n, int *lost) {
    int restart = 0;
    return frozen(&accel, SH_ACCEL, samples, n, lost, &restart);
}

uint16_t sh_gyro_frozen(const uint8_t *samples, uint16_t n, int *lost, int *restart) {
    return frozen(&gyro, SH_GYRO, samples, n, lost, restart);
}
