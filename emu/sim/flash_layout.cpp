#include "flash_layout.hpp"

#include <algorithm>
#include <limits>

#include "emu/mcu/firmware_module.hpp"
#include "tools/host/log_decode.hpp"

namespace emu::sim {

FirmwareRegions firmware_regions(const mcu::FirmwareModule& fw) {
    FirmwareRegions r;
    // Mirrors flog_region in firmware/app/flash_log.h: three uint32_t, start, end, pos.
    struct FlogRegion {
        std::uint32_t start, end, pos;
    };
    const auto* g = static_cast<const FlogRegion*>(fw.symbol("logger_gyro"));
    const auto* a = static_cast<const FlogRegion*>(fw.symbol("logger_accel"));
    if (g && a) {
        r.gyro = {g->start, g->end};
        r.accel = {a->start, a->end};
        r.from_firmware = true;
    }
    return r;
}

std::uint64_t overlap_bytes(const FirmwareRegions& r) {
    const std::uint32_t lo = std::max(r.gyro.start, r.accel.start), hi = std::min(r.gyro.limit, r.accel.limit);
    return hi > lo ? hi - lo : 0;
}

namespace {

// The bytes of the step starting at `at` (a gap record, or a tick record and its samples that
// fit before `limit`), 0 if there is none there.
std::uint32_t step_bytes(const std::vector<std::uint8_t>& img, std::uint32_t at, std::uint32_t limit) {
    if (at + 6 > limit || at + 6 > img.size()) return 0;
    if (host::parse_gap_record(&img[at])) return 6;
    const auto rec = host::parse_tick_record(&img[at]);
    if (!rec || at + 6u * (1 + rec->count) > limit) return 0;
    return 6u * (1 + rec->count);
}

// After damage at `from` - 1: where the log goes on, by the rule the firmware's own start-up
// scan follows (flash_log.c, resync): the next step the record after it confirms (a step, an
// erased record or the region's end), unless a page boundary that reads erased comes first
// (then that is the end).
std::uint32_t resync(const std::vector<std::uint8_t>& img, std::uint32_t from, std::uint32_t limit) {
    for (std::uint32_t p = from; p + 6 <= limit && p + 6 <= img.size(); ++p) {
        if (p % host::kFlashPage == 0 && host::erased_record(&img[p])) return p;
        const std::uint32_t n = step_bytes(img, p, limit);
        if (!n) continue;
        const std::uint32_t q = p + n;
        if (q + 6 > limit || q + 6 > img.size() || host::erased_record(&img[q]) || step_bytes(img, q, limit)) return p;
    }
    return limit;
}

}  // namespace

RegionLayout read_region(const std::vector<std::uint8_t>& img, std::uint32_t start, std::uint32_t limit) {
    RegionLayout r;
    r.start = r.end = start;
    r.per_tick_min = std::numeric_limits<std::uint32_t>::max();
    std::uint64_t sum = 0;
    auto straddles = [](std::uint32_t a) { return (a & 0xFF) > 0xFA; };  // a 6-byte record crosses a page
    std::uint32_t at = start;
    while (at + 6 <= limit && at + 6 <= img.size()) {
        const std::uint8_t* b = &img[at];
        if (host::erased_record(b)) break;  // erased: the end
        if (host::parse_gap_record(b)) {  // time not recorded (docs/formats.md)
            ++r.gap_records;
            r.straddling += straddles(at) ? 1 : 0;
            at += 6;
            r.end = at;
            continue;
        }
        const auto rec = host::parse_tick_record(b);
        if (!rec || at + 6u * (1 + rec->count) > limit) {  // damage (a power loss): go on past it
            r.damaged = true;
            at = resync(img, at + 1, limit);
            continue;
        }
        const std::uint32_t n = rec->count;
        if (rec->lost) ++r.overflow_ticks;
        for (std::uint32_t k = 0; k <= n; ++k) r.straddling += straddles(at + 6 * k) ? 1 : 0;
        ++r.ticks;
        r.records += n;
        sum += n;
        r.per_tick_min = std::min(r.per_tick_min, n);
        r.per_tick_max = std::max(r.per_tick_max, n);
        at += 6 * (1 + n);
        r.end = at;
    }
    if (r.ticks == 0) r.per_tick_min = 0;
    else r.per_tick_mean = static_cast<double>(sum) / static_cast<double>(r.ticks);
    return r;
}

}  // namespace emu::sim
