/*
 * The one interface between firmware built for the host and the emu emulator.
 *
 * Firmware never uses this header directly: firmware/mcu/mcu.h maps SFR_RD, SFR_WR, ISR, SLEEP
 * and the other intrinsics onto it when the firmware is compiled for the host, and onto the real
 * registers and XC16 builtins when it is compiled for the PIC24. The emulator (emu/mcu) fills in
 * the table after loading the firmware module and before calling its main().
 *
 * Plain C, no host headers beyond <stdint.h>: it is included from C11 firmware and from C++17.
 */
#ifndef EMU_HOST_API_H
#define EMU_HOST_API_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped whenever the table below changes; the emulator refuses a module built for another. */
#define EMU_HOST_API_VERSION 2u /* 2: clrwdt */

/* PWRSAV operand, as the PIC24 instruction set defines it (PWRSAV #0 = Sleep, #1 = Idle). */
#define EMU_PWRSAV_SLEEP 0
#define EMU_PWRSAV_IDLE 1

struct emu_host_api {
    uint32_t version;
    /* Word access to a special function register at its data-memory address. */
    uint16_t (*sfr_read)(uint16_t address);
    void (*sfr_write)(uint16_t address, uint16_t value);
    /* BSET/BCLR: only the bits in mask are written. */
    void (*sfr_set)(uint16_t address, uint16_t mask);
    void (*sfr_clear)(uint16_t address, uint16_t mask);
    /* __builtin_write_OSCCONL / _OSCCONH: the unlock sequence runs inside the builtin. */
    void (*write_osccon_low)(uint8_t value);
    void (*write_osccon_high)(uint8_t value);
    /* PWRSAV #mode. Returns after wake-up (and after the ISR, if one was vectored to). */
    void (*pwrsav)(int mode);
    /* DISI #cycles: priority 1-6 interrupts held off for cycles+1 instruction cycles. */
    void (*disi)(uint16_t cycles);
    /* Charges instruction cycles for host code that stands for firmware computation. */
    void (*cycles)(uint32_t count);
    /* RESET instruction: software reset. Does not return. */
    void (*reset)(void);
    /* CLRWDT instruction: clears the watchdog timer's prescaler and postscaler. */
    void (*clrwdt)(void);
};

/* The configuration word CONFIG1 (CW1), when the firmware gives one: mcu.h's CONFIG1(word)
 * defines it; the emulator reads it once, at load (emu/mcu/cpu.cpp, Watchdog). */
extern const uint16_t emu_config1;

/* Firmware parameters (fw_param.h): a module that declares any exports emu_fw_params[]
 * (emu_fw_param_count entries) and may export emu_fw_params_check. The emulator writes each
 * value through `address` after every load, before main(), then calls the check: 0, or
 * "name: why" for values the firmware refuses (docs/firmware.md, "Firmware parameters"). */
#define EMU_FW_PARAM_INT 0u  /* int32_t */
#define EMU_FW_PARAM_REAL 1u /* double */
#define EMU_FW_PARAM_BOOL 2u /* int32_t, 0 or 1 */
#define EMU_FW_PARAM_WORD 3u /* int32_t, an index into words */

struct emu_fw_param {
    const char *name;
    uint32_t kind; /* EMU_FW_PARAM_* */
    double default_value;
    const double *choices; /* n_choices > 0: the allowed values; else min..max */
    uint32_t n_choices;
    double min, max;
    const char *const *words; /* WORD: the names of the values 0..n_words-1 */
    uint32_t n_words;
    const char *unit;
    const char *doc;
    void *address;
};

/* Defined by firmware/mcu/emu_host_runtime.c inside every host firmware module. */
extern const struct emu_host_api *emu_host;

#ifdef __cplusplus
}
#endif

#endif /* EMU_HOST_API_H */
