/* poll-forever at the run's end (issue #10): main starts an SPI1 word at the slowest clock
 * (PPRE 00 = 64:1, SPRE 000 = 8:1: SCK = Fcy / 512 = 7.8 kHz, 8 bits = 1.024 ms; PIC24F FRM
 * section 23, SPIxCON1) and polls SPIRBF until it completes. With `no_word` = 1 (set by the
 * test) it polls without writing SPI1BUF: nothing can ever set SPIRBF, a real hang. */
#include <stdint.h>

#include "mcu.h"

volatile uint32_t no_word;
volatile uint32_t done;

int main(void) {
    SFR_WR(SPI1STAT, 0);
    SFR_WR(SPI1CON1, (uint16_t)(SPI1CON1_MSTEN | SPI1CON1_CKE)); /* PPRE = 00, SPRE = 000 */
    SFR_WR(SPI1STAT, SPI1STAT_SPIEN);
    if (!no_word) SFR_WR(SPI1BUF, 0xA5);
    while (!(SFR_RD(SPI1STAT) & SPI1STAT_SPIRBF)) {
    }
    done = 1;
    for (;;) IDLE();
}
