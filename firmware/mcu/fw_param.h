/*
 * fw_param.h: firmware parameters, the build-time choices a firmware makes (a data rate, a
 * range, a write scheme), declared once as an X-macro list:
 *
 *   #define MY_PARAMS(P) \
 *       P(odr_hz, REAL, 100, FW_CHOICES(800, 400, 200, 100), "Hz", "output data rate") \
 *       P(tick_pr1, INT, 3276, FW_RANGE(32, 65535), "counts", "Timer1 PR1") \
 *       P(erase_at_start, BOOL, 0, FW_BOOL_LIMITS, "", "chip erase at power-up") \
 *       P(scheme, WORD, 0, FW_WORDS("buffered", "page_per_sample"), "", "flash write scheme")
 *   FW_PARAMS_DECLARE(MY_PARAMS)     in a header every user of the values includes
 *   FW_PARAMS_DEFINE(MY_PARAMS)      in exactly one .c file
 *   FW_PARAMS_CHECK(my_check)        optional, in that .c file: const char *my_check(void)
 *                                    returns 0, or "name: why" for a combination it rejects;
 *                                    it looks at FWP() values only (emu also calls it while it
 *                                    reads the scenario, with no hardware behind mcu.h)
 *   FWP(odr_hz)                      the value, anywhere in the firmware
 *
 * Kinds: INT (int32_t), REAL (double), BOOL (int32_t 0/1), WORD (int32_t: the index into the
 * FW_WORDS names; give the index names as #defines). Limits: FW_CHOICES(v...) the allowed
 * values, FW_RANGE(lo, hi) inclusive (INT: whole numbers), FW_WORDS("w"...), FW_BOOL_LIMITS.
 *
 * XC16 (__XC16__): each parameter is a static const of its default: the compiler folds it and
 * drops the branches it does not take, as the #ifdef options it replaces did; nothing of the
 * table is built. Host: each is a global the emulator sets from the scenario before main()
 * (after every load: a reset reloads the module), and emu_fw_params[] (emu_host_api.h) names
 * them with their defaults, limits, units and text, for `emu fw info` and the scenario's checks.
 * docs/firmware.md, "Firmware parameters".
 */
#ifndef EMU_FW_PARAM_H
#define EMU_FW_PARAM_H

#include <stdint.h>

#define FW_CTYPE_INT int32_t
#define FW_CTYPE_REAL double
#define FW_CTYPE_BOOL int32_t
#define FW_CTYPE_WORD int32_t

#define FWP(name) (fwp_##name)

#if defined(__XC16__)

#define FW_PARAM_DECLARE_ONE(name, kind, def, limits, unit, doc) static const FW_CTYPE_##kind fwp_##name = (def);
#define FW_PARAMS_DECLARE(LIST) LIST(FW_PARAM_DECLARE_ONE)
#define FW_PARAMS_DEFINE(LIST)
#define FW_PARAMS_CHECK(fn)

#else /* host: the emu emulator */

#include "emu_host_api.h"

/* The limits, as the table's fields: choices, n_choices, min, max, words, n_words. */
#define FW_CHOICES(...)                                                                                    \
    (const double[]){__VA_ARGS__}, (uint32_t)(sizeof((const double[]){__VA_ARGS__}) / sizeof(double)), 0.0, \
        0.0, 0, 0u
#define FW_RANGE(lo, hi) 0, 0u, (double)(lo), (double)(hi), 0, 0u
#define FW_WORDS(...)                                                                                      \
    0, 0u, 0.0, 0.0, (const char *const[]){__VA_ARGS__},                                                   \
        (uint32_t)(sizeof((const char *const[]){__VA_ARGS__}) / sizeof(const char *))
#define FW_BOOL_LIMITS 0, 0u, 0.0, 1.0, 0, 0u

#define FW_PARAM_DECLARE_ONE(name, kind, def, limits, unit, doc) extern FW_CTYPE_##kind fwp_##name;
#define FW_PARAM_DEFINE_ONE(name, kind, def, limits, unit, doc) FW_CTYPE_##kind fwp_##name = (def);
#define FW_PARAM_ENTRY(name, kind, def, limits, unit, doc) \
    {#name, EMU_FW_PARAM_##kind, (double)(def), limits, unit, doc, (void *)&fwp_##name},

#define FW_PARAMS_DECLARE(LIST) LIST(FW_PARAM_DECLARE_ONE)
/* Exported (dlsym "emu_fw_params", "emu_fw_param_count"); the globals themselves are not:
 * the emulator reaches them through the table's addresses. */
#define FW_PARAMS_DEFINE(LIST)                                                                   \
    LIST(FW_PARAM_DEFINE_ONE)                                                                    \
    __attribute__((visibility("default"))) const struct emu_fw_param emu_fw_params[] = {LIST(FW_PARAM_ENTRY)}; \
    __attribute__((visibility("default"))) const uint32_t emu_fw_param_count =                   \
        (uint32_t)(sizeof emu_fw_params / sizeof emu_fw_params[0]);
/* dlsym "emu_fw_params_check": called after the values are set, before main(). */
#define FW_PARAMS_CHECK(fn) \
    __attribute__((visibility("default"))) const char *emu_fw_params_check(void) { return fn(); }

#endif

#endif /* EMU_FW_PARAM_H */
