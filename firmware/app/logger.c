/*
 * logger: the seed's motion logger (chapter 4) on the IMU board (emu/board/imu_board.hpp).
 * Formats: docs/formats.md (the contract). Same source for XC16 and emu (mcu.h only).
 *
 * - Clock: FRC 8 MHz, Fcy 4 MHz (the reset configuration). All pins digital.
 * - PPS: SDI1 <- RP24, SDO1 -> RP22, SCK1 -> RP9, U1RX <- RP19, U1TX -> RP20 (seed 4.2).
 *   Flash CS# RC9, WP# RC7, HOLD# RB4: outputs, high.
 * - I2C2 400 kHz nominal (BRG 9: 385 kHz). UART1 9600 8N1 (BRG 25: 9615 baud).
 * - SPI1 mode 0 at 2 MHz: the seed's 4 MHz = Fcy / 1 needs 1:1 x 1:1, which the PIC24 does
 *   not allow (emu reports prescale-1-1); the fastest allowed is 1:1 x 2:1 = Fcy / 2.
 * - Parameters (logger_params.h; `emu fw info logger`): by default MMA8451Q 100 Hz, +-2 g,
 *   circular FIFO; IMU-3000 100 Hz, +-250 deg/s, 42 Hz DLPF, gyro X/Y/Z into the FIFO with
 *   FIFO_FOOTER (a read leaves the footer word); the accelerometer on I2C2 (accel_bus mcu);
 *   buffered flash writes; the log kept over a restart. Flash unprotected (WRSR 00).
 * - Timer1 on the 32.768 kHz SOSC (counts in Sleep), PR1 tick_pr1 (3276: a tick every 0.100006 s). Its
 *   ISR reads the accelerometer FIFO (F_STATUS, then all samples), then the gyro FIFO
 *   (FIFO_COUNT, then all but the footer word), builds one tick per region in RAM ([gap record]
 *   tick record + samples) and programs it, split at 256-byte page boundaries, then commits
 *   both tick records (flash_log.c): a power cut never leaves a tick that reads whole but is not.
 * - Time not recorded (stopped, an r's cut-off TMR1 phase, a reset) is a gap record before the
 *   next tick: tick numbers count recorded ticks, the gap records say when (docs/formats.md).
 * - UART1 RX ISR queues the commands r, e, s, t; main executes them and sleeps otherwise. A
 *   character with a framing or parity error (noise, a break) is dropped, never a command.
 * - t sends the LOG2 transfer (log_xfer.c): a CRC per block of at most one flash page, so a PC
 *   on a noisy line keeps every block that arrived intact (docs/formats.md, "Transfer").
 *   Before Sleep: TX drained (TRMT), U1MODE.WAKE set: the PC's first character (send "\0")
 *   wakes the part; main then Idles (UART running) for 2-3 ticks after any UART activity.
 *
 * Build options (-D); the seed's erase at start, page program per sample and the aux jumper
 * are parameters (erase_at_start, flash_write, accel_bus in logger_params.h):
 *   LOGGER_SEED_NO_RECOVERY      no fault recovery (the seed): polls without time-outs, no
 *                                retries, no re-initialisation, no watchdog (issue #13); UART
 *                                characters with FERR/PERR are taken as they come, and the
 *                                transfer is LOG1 (one CRC per section).
 *   LOGGER_GYRO_START/_END, LOGGER_ACCEL_START/_END   region bounds [start, end).
 *   LOGGER_TEST_RESET_AT_TICK=n  (tests) software reset once, at tick n of the first boot.
 *   LOGGER_TEST_EVENTS_AT_TICK=n (tests) six events queued at tick n (logger_event.h).
 *   LOGGER_TEST_SKIP_UNPROTECT   (tests) leave the flash as it powers up, write-protected: every
 *                                program is refused (emu's flash_hazards check must see it).
 *
 * Static RAM (host build, `nm -S --size-sort` of the logger's app + driver objects but
 * logger_params.o, whose globals and table are host-only: on XC16 the parameters are
 * constants; the XC16 build has the same buffers): raw 510 + gyro_tick 426 + accel_tick 264
 * (sized for accel_bus gyro_aux, whose ticks hold up to 37 samples; 234 would do for mcu) +
 * xfer_buf 64 + the rest = 1489 bytes (host pointers are 8 bytes, 2 on the PIC24), of the
 * part's 8192: more than 6.5 KB left for the stack.
 */
#include <stdint.h>

#include "flash_log.h"
#include "i2c2.h"
#include "logger_event.h"
#include "logger_params.h"
#include "logger_wdt.h"
#include "imu3000.h"
#include "log_xfer.h"
#include "board_pps.h"
#include "mcu.h"
#include "mma8451q.h"
#include "sensor_health.h"
#include "spi1.h"
#include "sst25vf.h"
#include "timer1.h"
#include "uart1.h"

#ifndef LOGGER_GYRO_START
#define LOGGER_GYRO_START 0x000000ul
#endif
#ifndef LOGGER_GYRO_END
#define LOGGER_GYRO_END 0x400000ul
#endif
#ifndef LOGGER_ACCEL_START
#define LOGGER_ACCEL_START 0x400001ul /* the seed's */
#endif
#ifndef LOGGER_ACCEL_END
#define LOGGER_ACCEL_END 0x800000ul
#endif

/* Gyro FIFO record: GX GY GZ [AX AY AZ] FOOTER, 2 bytes each (logger_params.h). */
#define AUX (FWP(accel_bus) == ACCEL_BUS_GYRO_AUX)
#define GYRO_REC LOGGER_GYRO_REC
#define ACCEL_MAX_AUX 37u /* 510 / 14 + 1 */
#define ACCEL_MAX (AUX ? ACCEL_MAX_AUX : MMA_FIFO_MAX)
#define GYRO_MAX 64u /* 510 / 8 + 1 */
#if defined(SENSOR_HEALTH)
#define HEALTH (!AUX) /* sensor_health.c does not handle the accelerometer behind the aux master */
#endif

enum { ST_STOPPED = 0, ST_RECORDING = 1, ST_FULL = 2 };

/* State, visible to tests by name. */
volatile uint8_t logger_state;
volatile uint32_t logger_tick;      /* number of the next tick record */
volatile uint32_t logger_ticks_written;
volatile uint8_t logger_transferring;
volatile uint32_t logger_transfers, logger_aborts;
volatile uint32_t logger_rx_errors; /* characters dropped: framing/parity error, overrun */
flog_region logger_gyro = {LOGGER_GYRO_START, LOGGER_GYRO_END, LOGGER_GYRO_START, 0u, 0u, 0u};
flog_region logger_accel = {LOGGER_ACCEL_START, LOGGER_ACCEL_END, LOGGER_ACCEL_START, 0u, 0u, 0u};

static uint8_t raw[IMU_FIFO_BYTES - 2u];
/* Per region: [gap record] [event records] tick record, samples. Room for the gap record and
 * the most events a tick carries (logger_event.h) is always there, before the tick record. */
#define PREFIX_RECS (1u + LOGGER_EVENTS_PER_TICK + 1u)
static uint8_t gyro_tick[FLOG_REC * (PREFIX_RECS + 1u + GYRO_MAX)];
static uint8_t accel_tick[FLOG_REC * (PREFIX_RECS + 1u + ACCEL_MAX_AUX)]; /* the larger of the two */
#define TICK_AT (FLOG_REC * PREFIX_RECS) /* the tick record's offset in gyro_tick/accel_tick */
#define SAMPLES_AT (TICK_AT + FLOG_REC)  /* the first sample's */
static uint8_t phase;       /* byte position within the gyro FIFO record stream */
static uint8_t full_said;   /* "FULL" still to be said */
static volatile uint8_t awake_ticks; /* Idle instead of Sleep while > 0 (UART activity) */
static volatile uint8_t abort_xfer;
static volatile uint8_t cmdq[8];
static volatile uint8_t cmd_head, cmd_tail;

/* Time not recorded since the last recorded tick, written as a gap record before the next one
 * (docs/formats.md, "Gap record"): whole Timer1 periods that recorded nothing, the TMR1 phase
 * an `r` cut off, and whether a reset lost the clock altogether. */
#define T1_PR ((uint16_t)FWP(tick_pr1))  /* PR1: 3276 = 10 Hz from the 32.768 kHz SOSC */
#define T1_PERIOD ((uint32_t)T1_PR + 1u) /* Timer1 counts per tick (TMR1 0..PR1) */
static volatile uint32_t unrecorded_periods;
static uint32_t gap_counts;
static uint8_t gap_unknown;

#define TICK_OPEN (FWP(flash_write) == FLASH_WRITE_BUFFERED) /* the seed's scheme has no commit */

/* ---- acquisition (Timer1 ISR) ---- */

typedef char i2c_events_match[(I2C2_EV_FAILED == EV_I2C_FAILED && I2C2_EV_RECOVERED == EV_I2C_RECOVERED) ? 1 : -1];

#ifdef SENSOR_HEALTH
/* The driver's events, but not a transfer that failed because the part NACKed its address or a
 * byte every time: sensor health says that once (sensor-lost), where the driver would say it at
 * every probe of a part that is off. A bus that failed (time-out, collision) is the driver's to say. */
static void i2c_event(uint8_t cause, uint32_t detail) {
    if (cause == EV_I2C_FAILED && ((detail >> 8) & 0xFFu) == I2C2_ERR_NACK) return;
    logger_event(cause, detail);
}
#endif

/* A sensor's data for this tick is lost when one of its I2C transfers failed every attempt
 * since `before` (i2c2.h: bounded waits, retries, bus clear); the driver's events say why.
 * Its FIFO is then restarted, so that no sample of a lost tick is taken into a later one (the
 * PC times a tick's samples by its interval); if the restart fails too (the bus still down),
 * the next tick does it instead of reading and is lost as well (i2c_resync). */
#define RESYNC_ACCEL 1u
#define RESYNC_GYRO 2u
static uint8_t i2c_resync;
#ifndef LOGGER_SEED_NO_RECOVERY
static int i2c_lost(uint16_t before) { return i2c2_failures() != before; }
#else
static int i2c_lost(uint16_t before) { (void)before; return 0; } /* the seed looks at nothing */
#endif

/* Restarts a sensor's FIFO; if the bus fails for that too, the next tick restarts it (`which`). */
static void fifo_restart(void (*reset)(void), uint8_t which) {
    uint16_t fails = i2c2_failures();
    reset();
    if (i2c_lost(fails)) i2c_resync |= which;
    else i2c_resync &= (uint8_t)~which;
}

static void acquire(void) {
    uint16_t na = 0, ng = 0, cnt, i;
    int lost_a = 0, lost_g = 0;
    uint32_t bytes_a, bytes_g, at_a, at_g;
    uint16_t first, events, fails;
    int gap;
#ifdef SENSOR_HEALTH
    int restart = 0;
#endif

#ifdef LOGGER_TEST_EVENTS_AT_TICK
    if (logger_tick == (uint32_t)LOGGER_TEST_EVENTS_AT_TICK)
        for (i = 0; i < 6u; ++i) logger_event(0x0Fu, 0x100000ul + i); /* 4 kept, 2 counted as dropped */
#endif
#ifdef SENSOR_HEALTH
    if (HEALTH) {
        na = sh_accel_read(&accel_tick[SAMPLES_AT], &lost_a); /* checked: sensor_health.h */
        cnt = sh_gyro_count(phase, (uint8_t)GYRO_REC, &lost_g, &restart);
        if (restart) phase = 0;
    } else
#endif
    {
        if (!AUX) {
            fails = i2c2_failures();
            if (i2c_resync & RESYNC_ACCEL) { /* its FIFO holds samples of a lost tick: restart it, lose this one */
                mma_fifo_reset();
                if (!i2c_lost(fails)) i2c_resync &= (uint8_t)~RESYNC_ACCEL;
                lost_a = 1;
            } else {
                na = mma_read_fifo(&accel_tick[SAMPLES_AT], &lost_a); /* accelerometer first, as the seed */
                if (i2c_lost(fails)) { /* what was read cannot be trusted: none of it, and a fresh FIFO */
                    na = 0;
                    lost_a = 1;
                    fifo_restart(mma_fifo_reset, RESYNC_ACCEL);
                }
            }
        }
        fails = i2c2_failures();
        if (i2c_resync & RESYNC_GYRO) cnt = IMU_FIFO_BYTES; /* as for the accelerometer */
        else cnt = imu_fifo_count();
        if (i2c_lost(fails)) cnt = IMU_FIFO_BYTES; /* count unknown: as an overflow (the FIFO starts over) */
    }
    if (cnt >= IMU_FIFO_BYTES) { /* overflowed: alignment lost, start over */
        fifo_restart(imu_fifo_reset, RESYNC_GYRO);
        phase = 0;
        lost_g = 1;
        if (AUX) lost_a = 1;
    } else if (cnt > 2u) {
        cnt = (uint16_t)(cnt - 2u); /* leave the footer word (PS 10.14) */
        fails = i2c2_failures();
        imu_fifo_read(raw, cnt);
        for (i = 0; i < cnt; ++i) {
            uint8_t p = phase;
            if (p < 6u) {
                gyro_tick[SAMPLES_AT + FLOG_REC * ng + p] = raw[i];
                if (p == 5u && ng < GYRO_MAX) ++ng;
            }
            else if (AUX && p < 12u) {
                accel_tick[SAMPLES_AT + FLOG_REC * na + (p - 6u)] = raw[i];
                if (p == 11u && na < ACCEL_MAX) ++na;
            }
            phase = (uint8_t)(p + 1u == GYRO_REC ? 0u : p + 1u);
        }
        CYCLES(8u * cnt); /* the de-interleave loop */
        if (i2c_lost(fails)) { /* a read cut short: alignment lost */
            fifo_restart(imu_fifo_reset, RESYNC_GYRO);
            phase = 0;
            ng = 0;
            lost_g = 1;
            if (AUX) {
                na = 0;
                lost_a = 1;
            }
        }
    }
#ifdef SENSOR_HEALTH
    if (HEALTH) {
        na = sh_accel_frozen(&accel_tick[SAMPLES_AT], na, &lost_a);
        ng = sh_gyro_frozen(&gyro_tick[SAMPLES_AT], ng, &lost_g, &restart);
        if (restart) phase = 0;
    }
#endif

    gap_counts += unrecorded_periods * T1_PERIOD;
    unrecorded_periods = 0;
    gap = logger_tick > 0u && (gap_unknown || gap_counts); /* a gap after an earlier tick */
    events = logger_events_pending();
    bytes_a = FLOG_REC * (1u + (uint32_t)na + (gap ? 1u : 0u) + events);
    bytes_g = FLOG_REC * (1u + (uint32_t)ng + (gap ? 1u : 0u) + events);
    if (!flog_fits(&logger_gyro, bytes_g) || !flog_fits(&logger_accel, bytes_a)) {
        logger_state = ST_FULL; /* a tick is written whole or not at all */
        full_said = 1;
        return;
    }
    /* [gap record] [events] tick record: the prefix ends just before the tick record. */
    (void)logger_events_write(&accel_tick[TICK_AT]);
    (void)logger_events_write(&gyro_tick[TICK_AT]);
    logger_events_clear();
    first = (uint16_t)(TICK_AT - FLOG_REC * (events + (gap ? 1u : 0u)));
    if (gap) {
        flog_gap_record(&accel_tick[first], gap_unknown ? FLOG_GAP_UNKNOWN : gap_counts);
        flog_gap_record(&gyro_tick[first], gap_unknown ? FLOG_GAP_UNKNOWN : gap_counts);
    }
    gap_counts = 0;
    gap_unknown = 0;
    flog_tick_record(&accel_tick[TICK_AT], logger_tick, na, lost_a, TICK_OPEN);
    flog_tick_record(&gyro_tick[TICK_AT], logger_tick, ng, lost_g, TICK_OPEN);
    /* Each is read back; a failed page is skipped and the tick written again (flash_log.c). */
    at_a = flog_write(&logger_accel, &accel_tick[first], (uint16_t)bytes_a);
    at_g = flog_write(&logger_gyro, &gyro_tick[first], (uint16_t)bytes_g);
    if (TICK_OPEN) {
        /* Only now, with every byte of both ticks programmed, do the records become valid. */
        (void)flog_commit(&logger_accel, at_a, (uint16_t)(TICK_AT - first), accel_tick[TICK_AT + 4u]);
        (void)flog_commit(&logger_gyro, at_g, (uint16_t)(TICK_AT - first), gyro_tick[TICK_AT + 4u]);
    }
    ++logger_tick;
    ++logger_ticks_written;
}

#ifndef LOGGER_SEED_NO_RECOVERY
static uint32_t rx_errors_said; /* logger_rx_errors already in an event */
#endif

ISR(_T1Interrupt) {
    SFR_CLR(IFS0, IFS0_T1IF);
#ifndef LOGGER_SEED_NO_RECOVERY
    if (logger_state == ST_RECORDING && logger_rx_errors != rx_errors_said) { /* noise on the command line */
        logger_event(EV_UART_RX_ERROR, logger_rx_errors - rx_errors_said);
        rx_errors_said = logger_rx_errors;
    }
#endif
    if (awake_ticks) --awake_ticks;
    if (logger_state == ST_RECORDING) acquire();
    else ++unrecorded_periods;
}

/* ---- commands (UART1 RX ISR queues, main executes) ---- */

/* Wakes the transfer's Idle when the UART has room again (uart1_put_idle). */
ISR(_U1TXInterrupt) { SFR_CLR(IFS0, IFS0_U1TXIF); }

ISR(_U1RXInterrupt) {
    SFR_CLR(IFS0, IFS0_U1RXIF);
#ifdef LOGGER_SEED_NO_RECOVERY
    if (SFR_RD(U1STA) & U1STA_OERR) SFR_CLR(U1STA, U1STA_OERR);
#endif
    while (SFR_RD(U1STA) & U1STA_URXDA) {
#ifndef LOGGER_SEED_NO_RECOVERY
        /* FERR/PERR belong to the character at the top of the buffer: read them before U1RXREG
         * (FRM DS39708 section 21, "Receive Error Handling"). A character with a framing error
         * (a bit error, a break: 0x00 with FERR) is read to take it out, and dropped: noise on
         * the cable must not be taken for a command. */
        const uint16_t st = SFR_RD(U1STA);
        uint8_t c = (uint8_t)SFR_RD(U1RXREG);
        if (st & (U1STA_FERR | U1STA_PERR)) {
            ++logger_rx_errors;
            continue;
        }
#else
        uint8_t c = (uint8_t)SFR_RD(U1RXREG);
#endif
        if (c == 'r' || c == 'e' || c == 's' || c == 't') {
            uint8_t next = (uint8_t)((cmd_head + 1u) & 7u);
            if (next != cmd_tail) {
                cmdq[cmd_head] = c;
                cmd_head = next;
            }
            if (logger_transferring) abort_xfer = 1;
        }
    }
#ifndef LOGGER_SEED_NO_RECOVERY
    /* An overrun: the characters before it were read above; clearing OERR resets the buffer and
     * lets reception go on (FRM section 21, "Receive Buffer Overrun Error"). */
    if (SFR_RD(U1STA) & U1STA_OERR) {
        SFR_CLR(U1STA, U1STA_OERR);
        ++logger_rx_errors;
    }
#endif
    awake_ticks = 3; /* the wake-up edge or a character: keep listening in Idle */
}

static void reset_sensors(void) {
    if (!AUX) mma_fifo_reset();
    imu_fifo_reset();
    phase = 0;
}

/* Not recording (s, t, FULL): both sensors to standby, so they neither draw their running
 * current nor overflow FIFOs nobody reads (MMA8451Q CTRL_REG1.ACTIVE = 0; IMU-3000
 * PWR_MGM.SLEEP = 1, which also stops its aux master). */
static int sensors_asleep;
static void sensors_standby(void) {
    if (sensors_asleep) return;
    (void)i2c2_write_reg(IMU_ADDR, 0x3D, 0x00); /* USER_CTRL: aux master and FIFO off */
    (void)i2c2_write_reg(IMU_ADDR, 0x3E, 0x41); /* PWR_MGM: SLEEP, PLL X */
    (void)mma_standby(); /* CTRL_REG1.ACTIVE = 0 (direct or pass-through) */
    sensors_asleep = 1;
}

/* Configure both sensors for recording (at start, and on r after a standby). */
static void sensors_start(void) {
    /* With accel_bus gyro_aux: the aux master off first, so that the pass-through reaches the
     * MMA8451Q (configured with its FIFO off) before the IMU-3000's aux master starts. */
    if (AUX) (void)i2c2_write_reg(IMU_ADDR, 0x3D, 0x00);
    (void)logger_accel_config();
    (void)logger_gyro_config();
    sensors_asleep = 0;
    phase = 0;
#ifdef SENSOR_HEALTH
    if (HEALTH) sh_started(); /* WHO_AM_I of both at the next tick */
#endif
}

static void transfer(void) {
    int ok;
    abort_xfer = 0;
    logger_transferring = 1;
    uart1_puts(XFER_MAGIC);
    ok = xfer_section('G', &logger_gyro, &abort_xfer);
    if (ok) uart1_puts("ACCEL\n"); /* the sensor identification marker (seed 4.6) */
    if (ok) ok = xfer_section('A', &logger_accel, &abort_xfer);
    logger_transferring = 0;
    if (ok) {
        uart1_puts("END\r\n");
        ++logger_transfers;
    } else {
        uart1_puts("\r\nABORT\r\n");
        ++logger_aborts;
    }
}

static void execute(uint8_t c) {
    uint16_t phase_counts;
    SFR_CLR(IEC0, IEC0_T1IE); /* no tick while main uses the buses; one due waits (T1IF) */
    switch (c) {
    case 'r': /* timer and sensor reset: restart acquisition */
        phase_counts = SFR_RD(TMR1);
        SFR_WR(TMR1, 0);
        if (SFR_RD(IFS0) & IFS0_T1IF) ++unrecorded_periods; /* one ended while masked */
        SFR_CLR(IFS0, IFS0_T1IF);
        /* The next tick comes a full period after now: what TMR1 had counted is not recorded. */
        gap_counts += unrecorded_periods * T1_PERIOD + phase_counts;
        unrecorded_periods = 0;
        if (sensors_asleep && logger_state != ST_FULL) sensors_start();
        reset_sensors();
        if (logger_state != ST_FULL) logger_state = ST_RECORDING;
        uart1_puts(logger_state == ST_FULL ? "FULL\r\n" : "OK r\r\n");
        break;
    case 'e': /* erase */
#ifndef LOGGER_SEED_NO_RECOVERY
        if (!sst25_chip_erase() || !sst25_wait_ready_for(SST25_POLLS_ERASE) || !flog_erased(&logger_gyro) ||
            !flog_erased(&logger_accel)) {
            /* Not erased (the part stayed BUSY, or bytes stayed programmed): the log is kept,
             * and recording goes on behind it (same write positions, same tick numbers, no gap);
             * say so instead of OK. */
            uart1_puts("ERASE FAILED\r\n");
            break;
        }
#else
        (void)sst25_chip_erase();
        (void)sst25_wait_ready_for(SST25_POLLS_ERASE);
#endif
        logger_gyro.pos = logger_gyro.start;
        logger_gyro.commit_at = logger_accel.commit_at = 0u; /* nothing to read back in an erased log */
        logger_accel.pos = logger_accel.start;
        logger_tick = 0;
        gap_counts = 0; /* a new log: no time before it to account for */
        gap_unknown = 0;
        unrecorded_periods = 0;
        if (logger_state == ST_FULL) logger_state = ST_STOPPED;
        reset_sensors();
        uart1_puts("OK e\r\n");
        break;
    case 's':
        if (logger_state == ST_RECORDING) logger_state = ST_STOPPED;
        sensors_standby();
        uart1_puts("OK s\r\n");
        break;
    default: /* 't': stop recording, then send the log */
        if (logger_state == ST_RECORDING) logger_state = ST_STOPPED;
        sensors_standby();
        SFR_SET(IEC0, IEC0_T1IE); /* not recording: the tick only counts periods, off the buses */
        transfer();
        break;
    }
    SFR_SET(IEC0, IEC0_T1IE); /* a tick that came meanwhile runs now, late but not lost */
}


int main(void) {
    uint32_t next = 0;
#ifdef LOGGER_TEST_RESET_AT_TICK
    const int first_boot = !(SFR_RD(RCON) & RCON_SWR);
#endif
#ifndef LOGGER_SEED_NO_RECOVERY
    const uint16_t reset_rcon = logger_reset_cause(); /* why this start (logger_wdt.h) */
#endif

    SFR_WR(AD1PCFG, 0xFFFF); /* all pins digital */
    sst25_pins_init();
    board_pps_map();
    uart1_init(25);
    i2c2_init(9);
#ifdef SENSOR_HEALTH
    i2c2_set_event_hook(HEALTH ? i2c_event : logger_event); /* the driver's failures and recoveries, into the log */
#elif !defined(LOGGER_SEED_NO_RECOVERY)
    i2c2_set_event_hook(logger_event);
#endif
    spi1_init(3, 6); /* 1:1 x 2:1: 2 MHz */

#ifndef LOGGER_TEST_SKIP_UNPROTECT
    sst25_unprotect();
#endif
    if (FWP(erase_at_start)) { /* the seed's */
        (void)sst25_chip_erase();
        (void)sst25_wait_ready_for(SST25_POLLS_ERASE);
    }
    /* Both scans run: each region's end is its own. A log that already holds records gets a
     * gap of unknown length before the first new tick: no clock survives a reset. */
    gap_unknown = (uint8_t)(flog_scan(&logger_gyro, &next) | flog_scan(&logger_accel, &next));
    logger_tick = next;
#ifndef LOGGER_SEED_NO_RECOVERY
    if (gap_unknown) logger_reset_event(reset_rcon); /* before the restart's first tick */
#endif

    sensors_start();
    logger_state = ST_RECORDING;
    uart1_puts("logger\r\n");

    SFR_CLR(IFS0, IFS0_U1RXIF);
    SFR_SET(IEC0, IEC0_U1RXIE);
    timer1_start_sosc(T1_PR); /* 10 Hz from the SOSC, counts in Sleep */
    logger_wdt_start(); /* after the start-up scan, which may read the whole log */

    for (;;) {
        logger_wdt_clear();
        while (cmd_tail != cmd_head) {
            uint8_t c = cmdq[cmd_tail];
            cmd_tail = (uint8_t)((cmd_tail + 1u) & 7u);
            execute(c);
        }
        if (full_said) {
            full_said = 0;
            SFR_CLR(IEC0, IEC0_T1IE); /* no tick while main uses the I2C bus */
            sensors_standby();
            SFR_SET(IEC0, IEC0_T1IE);
            uart1_puts("FULL\r\n");
        }
#ifdef LOGGER_TEST_RESET_AT_TICK
        if (first_boot && logger_tick >= next + (uint32_t)LOGGER_TEST_RESET_AT_TICK) RESET();
#endif
        uart1_flush(); /* Sleep stops the baud clock: let the last character out */
        if (awake_ticks) {
            SFR_CLR(U1MODE, U1MODE_WAKE);
            IDLE(); /* the UART receives in Idle */
        } else {
            SFR_SET(U1MODE, U1MODE_WAKE);
            SLEEP();
        }
    }
}
