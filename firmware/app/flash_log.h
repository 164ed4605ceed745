/*
 * The flash log (docs/formats.md): two regions of 6-byte records. At each tick position a
 * region holds a tick record followed by the sample records it counts, or a gap record; the
 * first erased (0xFF) tick position ends a region. One job: lay records into the SST25VF064C
 * without ever crossing a 256-byte page (or, with the parameter flash_write page_per_sample, one page
 * program per 6-byte record as the seed), commit each tick once all of it is programmed, and find where
 * the log ends after any reset, past damage a power loss left.
 */
#ifndef FIRMWARE_APP_FLASH_LOG_H
#define FIRMWARE_APP_FLASH_LOG_H

#include <stdint.h>

#define FLOG_REC 6u          /* bytes per record */
#define FLOG_MAGIC 0xA5u     /* tick record byte 0 */
#define FLOG_GAP_MAGIC 0xA6u /* gap record byte 0 */
#define FLOG_COUNT_MASK 0x3Fu /* tick record byte 4 b5..0: sample records that follow (<= 63) */
#define FLOG_OPEN 0x40u      /* tick record byte 4 b6: set while the tick is being programmed,
                              * cleared (1 -> 0, a 1-byte program) once all of it is in the
                              * flash. The checksum is that of the committed byte, so an open
                              * record never reads valid: a tick cut by a power loss is damage,
                              * never a tick whose missing samples read as 0xFF data. */
#define FLOG_LOST 0x80u      /* tick record byte 4 b7: samples were lost before this tick */
#define FLOG_GAP_UNKNOWN 0xFFFFFFFFul /* gap record: length unknown (reset, power loss) */
#define FLOG_EVENT_MAGIC 0xA7u /* event record byte 0: what the firmware saw go wrong (cause, detail) */

/* Event causes (event record byte 1; docs/formats.md, "Event record", has the same table).
 * Each part of the firmware owns a range: 0x01-0x0F the log itself, 0x10-0x1F the I2C bus,
 * 0x20-0x2F the sensors, 0x30-0x3F the flash, 0x40-0x4F the UART, 0x50-0x5F supply and resets. */
#define EV_DROPPED 0x01u /* more events than a tick holds: detail = how many were dropped */
/* I2C bus (firmware/drivers/i2c2.c reports them: I2C2_EV_*, the same numbers). detail =
 * addr7 << 16 | error << 8 | attempts, error 1 NACK, 2 timeout, 3 bus collision. */
#define EV_I2C_FAILED 0x10u    /* a transfer failed every attempt (the last attempt's error) */
#define EV_I2C_RECOVERED 0x11u /* a transfer succeeded after a failure (the first attempt's error) */
/* Sensors (firmware/app/sensor_health.c): detail = sensor (1 MMA8451Q, 2 IMU-3000) << 16 | value. */
#define EV_SENSOR_LOST 0x20u       /* it stopped answering (NACK): value 0 */
#define EV_SENSOR_REINIT 0x21u     /* configured again after it came back: value = ticks lost (0: after a freeze) */
#define EV_SENSOR_BAD_ID 0x22u     /* WHO_AM_I read wrong: value = the ID read */
#define EV_SENSOR_FROZEN 0x23u     /* SH_FROZEN_RUN identical samples in a row: value = the run */
#define EV_SENSOR_FIFO_COUNT 0x24u /* a FIFO count it cannot hold: value = the count read */
#define EV_UART_RX_ERROR 0x40u /* UART characters dropped (FERR/PERR, a break, an overrun): detail = how many since the last */
/* Supply and resets (logger_wdt.c): the restart of a log that already held records came from a
 * watchdog time-out, a brown-out or a power-on reset; detail = RCON as the reset left it. */
#define EV_RESET_WDT 0x50u /* RCON.WDTO */
#define EV_RESET_BOR 0x51u /* RCON.BOR without POR */
#define EV_RESET_POR 0x52u /* RCON.POR */

/* Flash failures (issue #13): event causes 0x30-0x3F (docs/formats.md "Event record"); the
 * detail is the page number (address >> 8) of the page that failed. */
#define EV_FLASH_PROGRAM_FAILED 0x30u /* a page program's read-back differs (bits unchanged) */
#define EV_FLASH_BUSY_TIMEOUT 0x31u   /* BUSY still 1 past twice the datasheet maximum */
#define EV_FLASH_ERASE_FAILED 0x32u   /* a chip erase that left programmed bytes (detail: page) */

/* After a failed program the firmware skips at most this many pages in a row (the failed one
 * and the rest of it): flog_scan looks this far past an erased tick position for the log's
 * continuation, so a reset finds the end the firmware left. */
#define FLOG_SKIP_PAGES_MAX 2u

#define FLOG_FAILED 0xFFFFFFFFul /* flog_write: the bytes are not in the flash */

typedef struct {
    uint32_t start; /* first byte */
    uint32_t end;   /* one past the last byte */
    uint32_t pos;   /* next write address */
    uint32_t skipped; /* pages skipped since the last good write (recovery) */
    uint32_t commit_at; /* the last commit's byte, to read back at the next write (0: none) */
    uint8_t commit_byte; /* the value it must hold */
} flog_region;

/* Flash faults the log met (for tests and the event records). */
extern volatile uint32_t flog_failures, flog_retries;

/* Fills rec[0..5]: A5, tick (24 bits, big-endian), count | lost | open, checksum of the
 * committed record (all six bytes with b6 = 0 sum to 0). */
void flog_tick_record(uint8_t *rec, uint32_t tick, uint16_t count, int lost, int open);
/* Fills rec[0..5]: A7, cause, detail (24 bits, big-endian), checksum. */
void flog_event_record(uint8_t *rec, uint8_t cause, uint32_t detail);
/* 1 if rec is an event record (magic and checksum). */
int flog_event_valid(const uint8_t *rec);
/* Fills rec[0..5]: A6, gap length in Timer1 counts (32 bits, big-endian), checksum. */
void flog_gap_record(uint8_t *rec, uint32_t counts);
/* 1 if rec is a committed tick record (magic, checksum, b6 clear). */
int flog_tick_valid(const uint8_t *rec);
/* 1 if rec is a gap record (magic and checksum). */
int flog_gap_valid(const uint8_t *rec);
/* Walks the region from its start record to record to the end of the log: sets r->pos to the
 * first erased tick position after the last whole record (after damage: to the first page
 * boundary past the damage that reads erased, when no whole record follows it).
 * *next_tick becomes at least last tick + 1. Returns 1 if the region holds any record. */
int flog_scan(flog_region *r, uint32_t *next_tick);
/* 1 if n more bytes fit into the region. */
int flog_fits(const flog_region *r, uint32_t n);
/* Appends n bytes (whole records) at r->pos, split at page boundaries, each piece read back.
 * A piece that fails (its read-back differs, or BUSY timed out) leaves the bytes written so far
 * as damage (their tick record open) and the whole n bytes are written again once, at the page
 * boundary after the failed page. Returns the address of data[0], or FLOG_FAILED (both tries
 * failed, or the retry does not fit: the tick is lost in this region). */
uint32_t flog_write(flog_region *r, const uint8_t *data, uint16_t n);
/* Commits the open tick record at at + rec_off (programs its byte 4 with b6 cleared), without
 * waiting; the next flog_write to the region reads it back and programs it again if it did not
 * take. Nothing if at is FLOG_FAILED. Returns 1 if the commit was sent. */
int flog_commit(flog_region *r, uint32_t at, uint16_t rec_off, uint8_t count_byte);
/* 1 if every sector start the region used, [start, pos), reads erased (after a chip erase);
 * else 0, with an EV_FLASH_ERASE_FAILED event naming the first page that did not. */
int flog_erased(const flog_region *r);

#endif
