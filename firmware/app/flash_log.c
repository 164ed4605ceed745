#include "flash_log.h"

#include "logger_event.h"
#include "logger_params.h"

#include "mcu.h"
#include "sst25vf.h"

static uint8_t sum5(const uint8_t *rec) { return (uint8_t)(rec[0] + rec[1] + rec[2] + rec[3] + rec[4]); }

void flog_tick_record(uint8_t *rec, uint32_t tick, uint16_t count, int lost, int open) {
    rec[0] = FLOG_MAGIC;
    rec[1] = (uint8_t)(tick >> 16);
    rec[2] = (uint8_t)(tick >> 8);
    rec[3] = (uint8_t)tick;
    rec[4] = (uint8_t)((count & FLOG_COUNT_MASK) | (lost ? FLOG_LOST : 0u));
    rec[5] = (uint8_t)(0u - sum5(rec)); /* the committed record's checksum */
    if (open) rec[4] = (uint8_t)(rec[4] | FLOG_OPEN);
}

void flog_gap_record(uint8_t *rec, uint32_t counts) {
    rec[0] = FLOG_GAP_MAGIC;
    rec[1] = (uint8_t)(counts >> 24);
    rec[2] = (uint8_t)(counts >> 16);
    rec[3] = (uint8_t)(counts >> 8);
    rec[4] = (uint8_t)counts;
    rec[5] = (uint8_t)(0u - sum5(rec));
}

void flog_event_record(uint8_t *rec, uint8_t cause, uint32_t detail) {
    rec[0] = FLOG_EVENT_MAGIC;
    rec[1] = cause;
    rec[2] = (uint8_t)(detail >> 16);
    rec[3] = (uint8_t)(detail >> 8);
    rec[4] = (uint8_t)detail;
    rec[5] = (uint8_t)(0u - sum5(rec));
}

int flog_event_valid(const uint8_t *rec) {
    return rec[0] == FLOG_EVENT_MAGIC && (uint8_t)(sum5(rec) + rec[5]) == 0u;
}

int flog_tick_valid(const uint8_t *rec) {
    return rec[0] == FLOG_MAGIC && !(rec[4] & FLOG_OPEN) && (uint8_t)(sum5(rec) + rec[5]) == 0u;
}

int flog_gap_valid(const uint8_t *rec) {
    return rec[0] == FLOG_GAP_MAGIC && (uint8_t)(sum5(rec) + rec[5]) == 0u;
}

static int erased(const uint8_t *rec) {
    uint16_t i;
    for (i = 0; i < FLOG_REC; ++i)
        if (rec[i] != 0xFFu) return 0;
    return 1;
}

/* The bytes of the whole record (and its samples) starting at p: 0 if rec is neither a
 * committed tick record whose samples fit in the region nor a gap record. */
static uint32_t step_size(const flog_region *r, uint32_t p, const uint8_t *rec) {
    uint32_t n;
    if (flog_gap_valid(rec) || flog_event_valid(rec)) return FLOG_REC;
    if (!flog_tick_valid(rec)) return 0;
    n = FLOG_REC * (1u + (uint32_t)(rec[4] & FLOG_COUNT_MASK));
    return p + n <= r->end ? n : 0;
}

/* After damage at p - 1: the next position to go on from. A record found byte by byte counts
 * only when the record after it confirms the step (a whole record, an erased record, or the
 * region's end), so sample bytes that happen to look like a record are passed over. The first
 * page boundary that reads erased ends the search: the firmware resumes writing there after
 * damage, so nothing whole lies between the damage and it. */
static uint32_t resync(const flog_region *r, uint32_t p) {
    uint8_t rec[FLOG_REC], next[FLOG_REC];
    uint32_t n;
    for (; p + FLOG_REC <= r->end; ++p) {
        sst25_read(p, rec, FLOG_REC);
        CYCLES(20); /* the comparisons */
        if ((p & (SST25_PAGE - 1u)) == 0u && erased(rec)) return p;
        if (rec[0] != FLOG_MAGIC && rec[0] != FLOG_GAP_MAGIC && rec[0] != FLOG_EVENT_MAGIC) continue;
        n = step_size(r, p, rec);
        if (!n) continue;
        if (p + n + FLOG_REC > r->end) return p;
        sst25_read(p + n, next, FLOG_REC);
        if (erased(next) || step_size(r, p + n, next)) return p;
    }
    return r->end;
}

int flog_scan(flog_region *r, uint32_t *next_tick) {
    uint8_t rec[FLOG_REC];
    uint32_t p = r->start, n, t;
    int any = 0;
    while (p + FLOG_REC <= r->end) {
        sst25_read(p, rec, FLOG_REC);
        if (erased(rec)) {
#ifndef LOGGER_SEED_NO_RECOVERY
            /* A failed program leaves erased pages behind an open tick; the firmware wrote the
             * tick again past them (flog_write): the log goes on at a later page boundary. */
            uint32_t q = (p | (SST25_PAGE - 1u)) + 1u;
            uint16_t k;
            for (k = 0; k < FLOG_SKIP_PAGES_MAX && q + FLOG_REC <= r->end; ++k, q += SST25_PAGE) {
                /* The first byte first: at the end of a log it reads erased (a short look). */
                if (!sst25_read(q, rec, 1u) || rec[0] == 0xFFu) continue;
                sst25_read(q, rec, FLOG_REC);
                CYCLES(20);
                if (step_size(r, q, rec)) break;
            }
            if (k < FLOG_SKIP_PAGES_MAX && q + FLOG_REC <= r->end) {
                p = q;
                continue;
            }
#endif
            break;
        }
        any = 1;
        n = step_size(r, p, rec);
        if (!n) { /* a tick cut short by a power loss, or bits that changed: skip it */
            p = resync(r, p + 1u);
            continue;
        }
        if (rec[0] == FLOG_MAGIC) {
            t = ((uint32_t)rec[1] << 16) | ((uint32_t)rec[2] << 8) | rec[3];
            if (t + 1u > *next_tick) *next_tick = t + 1u;
        }
        p += n;
        CYCLES(20); /* the loop's arithmetic */
    }
    r->pos = p > r->end ? r->end : p;
    return any;
}

int flog_fits(const flog_region *r, uint32_t n) { return r->pos + n <= r->end; }

volatile uint32_t flog_failures, flog_retries;

/* The cause goes in an event record before the next tick (docs/formats.md "Event record"). */
static void flog_event(uint8_t cause, uint32_t page) {
    ++flog_failures;
    logger_event(cause, page);
}

#ifndef LOGGER_SEED_NO_RECOVERY
static uint8_t stuck; /* a BUSY wait timed out: the part may still be in that operation */

/* Reads back n bytes at a: 1 if they are data. 0 also if the part stayed BUSY (*timed_out). */
static int verify(uint32_t a, const uint8_t *data, uint16_t n, int *timed_out) {
    static uint8_t back[32];
    uint16_t i, k;
    while (n) {
        k = n < sizeof back ? n : (uint16_t)sizeof back;
        if (!sst25_read(a, back, k)) {
            *timed_out = 1;
            return 0;
        }
        for (i = 0; i < k; ++i)
            if (back[i] != data[i]) return 0;
        CYCLES(6u * k); /* the comparison */
        a += k;
        data += k;
        n = (uint16_t)(n - k);
    }
    return 1;
}

/* Programs n bytes at a, split at page boundaries, each piece read back: FLOG_FAILED if all
 * of it is in the flash, else the address of the piece that failed. */
static uint32_t program_checked(uint32_t a, const uint8_t *data, uint16_t n, int *timed_out) {
    while (n) {
        uint16_t room = (uint16_t)(SST25_PAGE - (a & (SST25_PAGE - 1u)));
        uint16_t k = n < room ? n : room;
        if (!sst25_program(a, data, k)) {
            *timed_out = 1;
            return a;
        }
        if (!verify(a, data, k, timed_out)) return a;
        a += k;
        data += k;
        n = (uint16_t)(n - k);
    }
    return FLOG_FAILED;
}

/* The bytes from `from` on were written with a failure at `bad`: report it once, and move
 * r->pos to the page boundary after bad (unless FLOG_SKIP_PAGES_MAX pages were skipped in a
 * row already: then the retry rewrites the same bytes in place, so a reset's scan still finds
 * the end). 0 if the part is still BUSY: nothing more can be tried now. */
static int skip_failed(flog_region *r, uint32_t from, uint32_t bad, int timed_out) {
    uint32_t next = (bad | (SST25_PAGE - 1u)) + 1u;
    uint32_t pages = (next - (from & ~(uint32_t)(SST25_PAGE - 1u))) / SST25_PAGE;
    if (!stuck) flog_event(timed_out ? EV_FLASH_BUSY_TIMEOUT : EV_FLASH_PROGRAM_FAILED, bad >> 8);
    if (r->skipped + pages <= FLOG_SKIP_PAGES_MAX) {
        r->skipped += pages;
        r->pos = next;
    }
    if (timed_out) {
        /* Give the part the longest time any operation may take before trying again. */
        stuck = (uint8_t)!sst25_wait_ready_for(SST25_POLLS_ERASE);
        if (stuck) return 0;
    }
    return 1;
}

/* The last commit of this region, read back (it has long finished): one that did not take is
 * programmed again in place (the same 1 -> 0 change), once. */
static void check_commit(flog_region *r) {
    int timed_out = 0;
    uint32_t a = r->commit_at;
    if (!a) return;
    r->commit_at = 0;
    if (verify(a, &r->commit_byte, 1u, &timed_out)) return;
    flog_event(timed_out ? EV_FLASH_BUSY_TIMEOUT : EV_FLASH_PROGRAM_FAILED, a >> 8);
    ++flog_retries;
    if (sst25_program(a, &r->commit_byte, 1u)) (void)verify(a, &r->commit_byte, 1u, &timed_out);
}
#endif

uint32_t flog_write(flog_region *r, const uint8_t *data, uint16_t n) {
    uint32_t at = r->pos;
    if (FWP(flash_write) == FLASH_WRITE_PAGE_PER_SAMPLE) {
        /* The seed: one page program per 6-byte record, wherever it falls. A record that starts
         * within 6 bytes of a page end wraps to that page's start (a page-wrap hazard). */
        while (n >= FLOG_REC) {
            (void)sst25_program(r->pos, data, FLOG_REC);
            r->pos += FLOG_REC;
            data += FLOG_REC;
            n = (uint16_t)(n - FLOG_REC);
        }
        return at;
    }
#if defined(LOGGER_SEED_NO_RECOVERY)
    while (n) {
        uint16_t room = (uint16_t)(SST25_PAGE - (r->pos & (SST25_PAGE - 1u)));
        uint16_t k = n < room ? n : room;
        (void)sst25_program(r->pos, data, k);
        r->pos += k;
        data += k;
        n = (uint16_t)(n - k);
    }
#else
    int attempt, timed_out;
    uint32_t bad;
    /* The part was stuck BUSY at the last try: one status read, no waiting in every tick. */
    if (stuck) {
        stuck = (uint8_t)!sst25_wait_ready_for(1u);
        if (stuck) return FLOG_FAILED;
    }
    check_commit(r);
    for (attempt = 0; attempt < 2; ++attempt) {
        if (attempt) ++flog_retries;
        if (!flog_fits(r, n)) return FLOG_FAILED;
        at = r->pos;
        timed_out = 0;
        bad = program_checked(at, data, n, &timed_out);
        if (bad == FLOG_FAILED) {
            r->pos = at + n;
            r->skipped = 0;
            return at;
        }
        if (!skip_failed(r, at, bad, timed_out)) return FLOG_FAILED;
    }
    return FLOG_FAILED;
#endif
    return at;
}

int flog_commit(flog_region *r, uint32_t at, uint16_t rec_off, uint8_t count_byte) {
    uint8_t b = (uint8_t)(count_byte & (uint8_t)~FLOG_OPEN);
    if (at == FLOG_FAILED) return 0;
    /* 1 -> 0 only: the rest of the record is unchanged. Not waited for: the next write to the
     * region reads it back (check_commit), when the part has long finished. */
    if (!sst25_program(at + rec_off + 4u, &b, 1u)) return 0;
#ifndef LOGGER_SEED_NO_RECOVERY
    r->commit_at = at + rec_off + 4u;
    r->commit_byte = b;
#else
    (void)r;
#endif
    return 1;
}

int flog_erased(const flog_region *r) {
    uint8_t rec[FLOG_REC];
    uint32_t a = r->start;
    /* Every sector start the log used, and the region's first record: a failed erase leaves
     * all of them programmed, a worn sector its own. */
    while (a < r->pos) {
        if (!sst25_read(a, rec, FLOG_REC) || !erased(rec)) {
            flog_event(EV_FLASH_ERASE_FAILED, a >> 8);
            return 0;
        }
        a = (a | 4095u) + 1u;
        CYCLES(20);
    }
    return 1;
}
