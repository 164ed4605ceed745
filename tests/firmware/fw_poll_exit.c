/*
 * When a poll loop ends: main starts Timer1 (PR1 = 999, 1000 Tcy) and polls T1IF until the
 * match, then reads TMR1 (which restarted from 0 at the match). Built twice:
 * - fw_poll_exit: one read per iteration from one call site, a loop the emulator fast-forwards;
 * - with POLL_TWO_SITES (fw_poll_exit_plain, firmware/CMakeLists.txt): two reads per iteration
 *   from two call sites, which it cannot take for a loop, so every read is made.
 * Every read costs the same cycle, so both loops read IFS0 at the same instants and must end at
 * the same one: the first read at or after T1IF was set (tests/mcu/test_cpu.cpp).
 */
#include <stdint.h>

#include "mcu.h"

volatile uint16_t tmr_after;
volatile uint32_t done;

int main(void) {
    SFR_WR(PR1, 999);
    SFR_WR(T1CON, T1CON_TON);
#ifdef POLL_TWO_SITES
    for (;;) {
        if (SFR_RD(IFS0) & IFS0_T1IF) break;
        if (SFR_RD(IFS0) & IFS0_T1IF) break;
    }
#else
    while (!(SFR_RD(IFS0) & IFS0_T1IF)) {
    }
#endif
    tmr_after = SFR_RD(TMR1);
    done = 1;
    for (;;) IDLE();
}
