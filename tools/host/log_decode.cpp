#include "tools/host/input_file.hpp"
#include "tools/host/log_decode.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <set>

#include <fmt/format.h>

#include "tools/host/csv_out.hpp"
#include "tools/host/log2_transfer.hpp"
#include "tools/host/units.hpp"

namespace emu::host {

namespace {
// Event causes (docs/formats.md, "Event record"; firmware/app/flash_log.h has the same codes).
// Each part of the firmware owns a range: 0x01-0x0F the log, 0x10-0x1F the I2C bus, 0x20-0x2F
// the sensors, 0x30-0x3F the flash, 0x40-0x4F the UART, 0x50-0x5F supply and resets.
struct EventCause {
    std::uint8_t code;
    const char* name;
};
constexpr EventCause kEventCauses[] = {
    {0x01, "events-dropped"},
    // ---- I2C bus (0x10-0x1F) ----
    {0x10, "i2c-failed"},     // detail: addr7 << 16 | error << 8 | attempts (firmware/drivers/i2c2.h)
    {0x11, "i2c-recovered"},  // the same, error of the first attempt
    // ---- sensors (0x20-0x2F; firmware/app/sensor_health.c) ----
    {0x20, "sensor-lost"},
    {0x21, "sensor-reinit"},
    {0x22, "sensor-bad-id"},
    {0x23, "sensor-frozen"},
    {0x24, "sensor-fifo-count"},
    // ---- flash (0x30-0x3F) ----
    {0x30, "flash-program-failed"},  // detail: the page (address >> 8) whose read-back differed
    {0x31, "flash-busy-timeout"},    // detail: the page being programmed when BUSY did not clear
    {0x32, "flash-erase-failed"},    // detail: the first page a chip erase left programmed
    // ---- UART (0x40-0x4F) ----
    {0x40, "uart-rx-error"},
    // ---- supply and resets (0x50-0x5F) ----
    {0x50, "reset-wdt"},
    {0x51, "reset-bor"},
    {0x52, "reset-por"},
};
}  // namespace

std::string event_cause_name(std::uint8_t cause) {
    for (const auto& c : kEventCauses)
        if (c.code == cause) return c.name;
    return fmt::format("cause-0x{:02X}", cause);
}

const char* format_name(LogFormat f) { return f == LogFormat::flash ? "flash" : "uart"; }

std::size_t SensorLog::sample_count() const {
    std::size_t n = 0;
    for (const auto& t : ticks) n += t.samples.size();
    return n;
}

std::size_t DecodedLog::tick_count() const {
    std::set<std::uint32_t> s;
    for (const auto& t : gyro.ticks) s.insert(t.tick);
    for (const auto& t : accel.ticks) s.insert(t.tick);
    return s.size();
}

bool DecodedLog::clean() const {
    return damaged.empty() && warnings.empty() && gyro.present && accel.present && gyro.lost_ticks.empty() &&
           accel.lost_ticks.empty() && (crc == CrcState::ok || crc == CrcState::none);
}

double tick_time_s(std::uint32_t tick, const std::vector<GapData>& gaps, double period_s) {
    double t = tick_time_s(tick, period_s);
    for (const auto& g : gaps) {
        if (g.before_tick > tick) break;
        t += g.length_s();
    }
    return t;
}

double DecodedLog::tick_time_s(std::uint32_t tick) const { return host::tick_time_s(tick, gaps, tick_period_s); }

const char* crc_state_name(CrcState c) {
    switch (c) {
        case CrcState::ok: return "ok";
        case CrcState::mismatch: return "mismatch";
        case CrcState::not_received: return "not received";
        case CrcState::none: break;
    }
    return "none";
}

CrcState section_crc(const SensorLog& s) {
    return !s.crc_ok ? CrcState::not_received : *s.crc_ok ? CrcState::ok : CrcState::mismatch;
}

namespace {

// The bit-by-bit CRC below for each byte value, once: a table lookup per byte instead of eight
// shifts (a 7.7 MB transfer's CRC was a tenth of the PC side's time).
struct CrcTable {
    std::uint16_t t[256];
    CrcTable() {
        for (unsigned b = 0; b < 256; ++b) {
            auto c = static_cast<std::uint16_t>(b << 8);
            for (int k = 0; k < 8; ++k) c = static_cast<std::uint16_t>(c & 0x8000 ? (c << 1) ^ 0x1021 : c << 1);
            t[b] = c;
        }
    }
};

}  // namespace

std::uint16_t crc16_ccitt_false(const std::uint8_t* d, std::size_t n) {
    static const CrcTable table;
    std::uint16_t c = 0xFFFF;
    for (std::size_t i = 0; i < n; ++i) c = static_cast<std::uint16_t>((c << 8) ^ table.t[(c >> 8) ^ d[i]]);
    return c;
}

std::vector<LostRun> lost_runs(const DecodedLog& log) {
    std::vector<LostRun> out;
    if (log.tick_count() == 0 && log.gyro.lost_ticks.empty() && log.accel.lost_ticks.empty()) return out;
    // Per sensor: tick number -> recorded empty with the lost flag; missing = in lost_ticks.
    auto empty_lost = [](const SensorLog& s) {
        std::set<std::uint32_t> e;
        for (const auto& t : s.ticks)
            if (t.overflow && t.samples.empty()) e.insert(t.tick);
        return e;
    };
    const std::set<std::uint32_t> ea = empty_lost(log.accel), eg = empty_lost(log.gyro);
    const std::set<std::uint32_t> ma(log.accel.lost_ticks.begin(), log.accel.lost_ticks.end());
    const std::set<std::uint32_t> mg(log.gyro.lost_ticks.begin(), log.gyro.lost_ticks.end());
    std::map<std::uint32_t, std::string> cause;
    for (const auto& e : log.events) cause.emplace(e.before_tick, event_cause_name(e.cause));
    for (std::uint64_t k = log.first_tick; k <= log.last_tick; ++k) {
        const auto t = static_cast<std::uint32_t>(k);
        const bool a = ma.count(t) || ea.count(t), g = mg.count(t) || eg.count(t);
        if (!a && !g) continue;
        const bool missing = ma.count(t) || mg.count(t);
        const auto c = cause.find(t);
        LostRun* last = out.empty() ? nullptr : &out.back();
        if (last && last->last_tick + 1 == t && last->accel == a && last->gyro == g && last->missing == missing &&
            (c == cause.end() || c->second == last->cause)) {
            last->last_tick = t;  // the same loss goes on (an event repeating its cause is no new one)
            continue;
        }
        out.push_back({t, t, a, g, missing, c == cause.end() ? std::string() : c->second});
    }
    // A missing run's own event records are lost with it; the firmware writes what it saw with
    // the next tick it writes whole (a failed page: flash-program-failed), so that tick's first
    // event names the cause when the run's own ticks give none.
    for (auto& r : out)
        if (r.missing && r.cause.empty())
            if (const auto c = cause.find(r.last_tick + 1); c != cause.end()) r.cause = c->second;
    return out;
}

std::size_t lost_tick_count(const std::vector<LostRun>& runs) {
    std::size_t n = 0;
    for (const auto& r : runs) n += r.ticks();
    return n;
}

std::string tick_ranges(const std::vector<std::uint32_t>& t) {
    std::string s;
    for (std::size_t i = 0; i < t.size();) {
        std::size_t j = i;
        while (j + 1 < t.size() && t[j + 1] == t[j] + 1) ++j;
        if (!s.empty()) s += ", ";
        s += j == i ? fmt::format("{}", t[i]) : fmt::format("{}-{}", t[i], t[j]);
        i = j + 1;
    }
    return s;
}

std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
    // One read of the whole file (an 8 MiB image byte by byte through istreambuf_iterator is
    // slow, and ASan mistakes that iterator's stack use after SystemC's coroutines for an overflow).
    // A folder or /dev/zero is refused before its "size" is allocated (issue #13).
    try {
        check_input_file(path, 64u << 20, "a flash image (8 MiB) or a UART capture");
    } catch (const InputFileError& e) {
        throw DecodeError(e.what());
    }
    std::ifstream f(path, std::ios::binary | std::ios::ate);
    if (!f) throw DecodeError(fmt::format("{}: cannot open", path));
    const std::streamoff size = f.tellg();
    if (size < 0) throw DecodeError(fmt::format("{}: cannot tell its size", path));
    std::vector<std::uint8_t> v(static_cast<std::size_t>(size));
    f.seekg(0);
    if (size > 0) f.read(reinterpret_cast<char*>(v.data()), size);
    if (!f) throw DecodeError(fmt::format("{}: read error", path));
    return v;
}

namespace {

constexpr std::uint32_t kTickMask = 0xFFFFFF;
// During a resynchronisation, a candidate tick number may be at most this far beyond what the
// skipped bytes could hold (each lost tick takes at least one 6-byte record). Generous, so that
// a UART capture that dropped a whole buffer still resynchronises; the confirmation by the
// next record is what rules out samples that look like tick records.
constexpr long long kMaxExtraTickJump = 10000;

struct Rec {
    std::uint32_t num = 0;
    unsigned count = 0;
    bool overflow = false;
};

bool erased6(const std::uint8_t* r) {
    for (int i = 0; i < 6; ++i)
        if (r[i] != 0xFF) return false;
    return true;
}

std::uint8_t sum6(const std::uint8_t* r) {
    unsigned s = 0;
    for (int i = 0; i < 6; ++i) s += r[i];
    return static_cast<std::uint8_t>(s);
}

std::optional<Rec> tick_rec(const std::uint8_t* r, unsigned max_count) {
    if (r[0] != 0xA5 || sum6(r) != 0) return std::nullopt;
    Rec x;
    x.num = static_cast<std::uint32_t>(r[1]) << 16 | static_cast<std::uint32_t>(r[2]) << 8 | r[3];
    x.count = r[4] & 0x7Fu;
    x.overflow = (r[4] & 0x80u) != 0;
    if (x.count > max_count) return std::nullopt;
    return x;
}

std::optional<std::uint32_t> gap_rec(const std::uint8_t* r) {
    if (r[0] != 0xA6 || sum6(r) != 0) return std::nullopt;
    return static_cast<std::uint32_t>(r[1]) << 24 | static_cast<std::uint32_t>(r[2]) << 16 |
           static_cast<std::uint32_t>(r[3]) << 8 | r[4];
}

bool event_rec(const std::uint8_t* r) { return r[0] == 0xA7 && sum6(r) == 0; }

// The most event records that stand before one tick record (logger_event.h: 4 and one
// "dropped"), and so the longest run of them the parser follows.
constexpr int kMaxEventsPerTick = 5;

}  // namespace

std::optional<TickRecordFields> parse_tick_record(const std::uint8_t* r, unsigned max_count) {
    const std::optional<Rec> x = tick_rec(r, max_count);
    if (!x) return std::nullopt;
    return TickRecordFields{x->num, x->count, x->overflow};
}

bool erased_record(const std::uint8_t* r) { return erased6(r); }

std::optional<GapRecordFields> parse_gap_record(const std::uint8_t* r) {
    const auto g = gap_rec(r);
    if (!g) return std::nullopt;
    return GapRecordFields{*g};
}

namespace {

std::string hex6(const std::uint8_t* r, std::size_t avail) {
    std::string s;
    for (std::size_t i = 0; i < 6 && i < avail; ++i) s += fmt::format("{}{:02X}", i ? " " : "", r[i]);
    return s;
}

// Parses one region (flash) or section (UART) of tick records, gap records and samples, by
// position.
class RegionParser {
public:
    struct Config {
        std::uint64_t base = 0;        // byte offset of d[0] in the input file (for messages)
        std::uint32_t flash_addr = 0;  // flash address of d[0] (page boundaries; a UART section's data are the
                                       // region's bytes from its start)
        const char* name = "gyro";
        bool accel = false;            // the accelerometer region: an erased (FF) LSB byte cannot be data
        bool flash = true;
        // `may_shift`: bytes may have been dropped or added (a UART section whose length is not the
        // one its header gives, or whose CRC fails or never arrived: a drop and an addition can leave
        // the length right). Then a tick followed by a broken record cannot be shown intact: its last
        // samples may hold the next record's bytes. In the flash damage is in place, and such a tick
        // is used when the broken record is where the next tick record belongs.
        bool may_shift = false;
        // `end_trusted`: the data end is where the section really ends (found by the marker after
        // it, by its CRC, by its length when the capture was cut after it, or where a cut capture
        // stops), so a tick that ends exactly there is confirmed.
        bool end_trusted = true;
        // `cut`: a UART section whose bytes stop where the capture was cut (the capture ends, or
        // ABORT): a tick followed by the first bytes of the next tick record is confirmed by them.
        bool cut = false;
        unsigned max_count = kMaxGyroPerTick;
        // `holes`: [begin, end) of d that were not received intact (a LOG2 transfer's blocks whose
        // CRC failed or that never arrived), sorted, disjoint. Every other byte is the flash's
        // own, in place. A record in a hole is unknown; a tick whose bytes touch one is lost; a
        // record whose successor lies in a hole is confirmed by its position alone.
        std::vector<std::pair<std::size_t, std::size_t>> holes;
    };

    RegionParser(const std::uint8_t* d, std::size_t n, const Config& c, SensorLog& out, std::vector<Damage>& dmg)
        : d_(d), n_(n), c_(c), out_(out), dmg_(dmg) {}

    struct Result {
        bool damaged_before_first = false;   // damage came before the first accepted tick
        std::vector<std::uint32_t> rejected; // valid tick records whose samples were unusable
    };

    Result run() {
        std::size_t p = 0;
        bool after_resync = false;
        while (p < n_) {
            if (p + 6 > n_) {
                if (!c_.flash) damage(p, fmt::format("{} stray bytes after the last tick", n_ - p));
                break;  // flash: the region's last bytes, too few for a record
            }
            if (const auto h = hole_in(p, p + 6)) {
                // This record was in a block that did not arrive intact: resume after the hole.
                // (The loss is reported by the caller, per run of lost blocks.)
                if (out_.ticks.empty()) damaged_before_first_ = true;
                const auto found = resync(h->second);
                if (!found) {
                    damage(p, fmt::format("the record at 0x{:X} was not received intact; {}", c_.base + p,
                                          nothing_after(h->second)));
                    break;
                }
                p = found->q;
                after_resync = true;
                continue;
            }
            const std::uint8_t* r = d_ + p;
            if (erased6(r)) {
                // The end of the region, unless the firmware resumed at a later page boundary after
                // damage (docs/formats.md): then this is an erased gap.
                const auto found = resume_at_page(p);
                if (found) {
                    damage(p, fmt::format("erased gap at a tick position: {} bytes of FF from offset 0x{:X} to the page "
                                          "boundary 0x{:X}, where the log resumes with {} (the firmware continues at the "
                                          "next erased page after a damaged record)",
                                          found->q - p, c_.base + p, c_.base + found->q, found->what()));
                    p = found->q;
                    after_resync = true;
                    continue;
                }
                if (c_.flash) break;
                // A UART section ends at the write position: erased bytes inside it are damage.
            }
            if (const auto gap = gap_rec(r)) {
                if (next_ok(p + 6, last_num_, 2)) {
                    accept_gap(p, *gap);
                    p += 6;
                    continue;
                }
            }
            if (event_rec(r) && next_ok(p + 6, last_num_, 2)) {
                accept_event(p);
                p += 6;
                continue;
            }
            const std::optional<Rec> rec = erased6(r) ? std::nullopt : tick_rec(r, c_.max_count);
            if (!rec || (last_num_ >= 0 && rec->num <= static_cast<std::uint32_t>(last_num_))) {
                const std::string why = describe(r, rec);
                const auto found = resync(p + 1);
                if (!found) {
                    damage(p, why + "; " + nothing_after(p));
                    break;
                }
                damage(p, why + fmt::format("; resumed at {} at offset 0x{:X} ({} bytes skipped)", found->what(),
                                            c_.base + found->q, found->q - p));
                p = found->q;
                after_resync = true;
                continue;
            }
            const std::size_t end = p + 6 * (1 + static_cast<std::size_t>(rec->count));
            if (end > n_) {
                damage(p, fmt::format("tick {}: its record counts {} samples but only {} bytes follow (the data ends): "
                                      "tick not used",
                                      rec->num, rec->count, n_ - p - 6));
                reject(rec->num, std::nullopt);
                p = n_;
                break;
            }
            if (const auto h = hole_in(p + 6, end)) {
                // Its samples reach into a block that did not arrive intact: the tick is lost.
                reject(rec->num, std::nullopt);
                const auto found = resync(h->second);
                if (!found) {
                    damage(p, fmt::format("tick {}: its samples were not all received intact; {}", rec->num,
                                          nothing_after(h->second)));
                    break;
                }
                last_num_ = rec->num;  // its record stands: the ticks after it follow it
                last_end_ = end;
                p = found->q;
                after_resync = true;
                continue;
            }
            if (confirmed(p, *rec)) {
                if (last_num_ >= 0 && !after_resync && rec->num != static_cast<std::uint32_t>(last_num_) + 1)
                    damage(p, fmt::format("tick numbers jump from {} to {}", last_num_, rec->num));
                take(p, *rec);
                if (end < n_ && end + 6 > n_ && !c_.flash) {
                    // A cut capture: the next record's first bytes arrived, and confirm this tick.
                    damage(end, fmt::format("the data end {} bytes into tick {}'s record (the transfer was cut)", n_ - end,
                                            rec->num + 1));
                    reject(rec->num + 1, std::nullopt);
                    p = n_;
                    break;
                }
                p = end;
                after_resync = false;
                continue;
            }
            // The record after this tick's samples is not the next tick: either bytes were
            // dropped or added inside this tick (its samples are shifted: not usable), or the
            // damage starts after it (the next record is damaged in place: this tick is fine).
            const std::string next =
                end + 6 <= n_ ? describe(d_ + end, tick_rec(d_ + end, c_.max_count), end) : describe(d_ + end, std::nullopt, end);
            const auto found = resync(p + 6);
            if (!found) {
                if (c_.may_shift) {
                    reject(rec->num, std::nullopt);
                    damage(end, fmt::format("after tick {}: {}; {}; tick {} is not used (bytes were dropped or added in "
                                            "this section, so its samples may be shifted)",
                                            rec->num, next, nothing_after(end), rec->num));
                } else {
                    take(p, *rec);
                    damage(end, fmt::format("after tick {}: {}; {}", rec->num, next, nothing_after(end)));
                }
                break;
            }
            const std::size_t q = found->q;
            if (!c_.may_shift && in_place(end, q, *rec, found->num)) {
                take(p, *rec);
                damage(end, fmt::format("after tick {}: {}; resumed at {} at offset 0x{:X} ({} bytes skipped)", rec->num,
                                        next, found->what(), c_.base + q, q - end));
            } else {
                reject(rec->num, found->num);
                const std::uint32_t m = found->num;
                damage(end, fmt::format("tick {} at offset 0x{:X}: the record after its {} samples is {}: {}, so its "
                                        "samples are not used; resumed at {} at offset 0x{:X}",
                                        rec->num, c_.base + p, rec->count, next,
                                        m == rec->num + 1 ? (q < end ? "bytes were dropped inside the tick"
                                                                     : "bytes were added inside the tick")
                                                          : "bytes were dropped or added in this section and the "
                                                            "tick's end cannot be shown intact",
                                        found->what(), c_.base + q));
            }
            p = q;
            after_resync = true;
        }
        out_.bytes = c_.flash ? std::min(p, n_) : n_;
        return {damaged_before_first_, rejected_};
    }

private:
    // A record found by a search: a tick record, or a gap record (then `num` is the tick after it).
    struct Found {
        std::size_t q = 0;
        std::uint32_t num = 0;
        bool gap = false;    // it starts with a gap or event record (then `num` is the tick after it)
        bool event = false;  // an event record
        std::string what() const {
            return gap ? fmt::format("{} before tick {}", event ? "an event record" : "a gap record", num)
                       : fmt::format("tick {}", num);
        }
    };

    bool page_boundary(std::size_t q) const { return (c_.flash_addr + q) % kFlashPage == 0; }

    // The first hole that [a, b) touches (b clipped to the data), or nullptr.
    const std::pair<std::size_t, std::size_t>* hole_in(std::size_t a, std::size_t b) const {
        if (c_.holes.empty()) return nullptr;
        b = std::min(b, n_);
        const auto it = std::upper_bound(c_.holes.begin(), c_.holes.end(), a,
                                         [](std::size_t x, const std::pair<std::size_t, std::size_t>& h) { return x < h.second; });
        return it != c_.holes.end() && it->first < b ? &*it : nullptr;
    }

    // A tick whose record was read but whose samples are not used is listed as lost, if its
    // number fits between its neighbours (a record read out of step may hold any number).
    void reject(std::uint32_t num, std::optional<std::uint32_t> next_good) {
        const bool fits = last_num_ >= 0 ? num == static_cast<std::uint32_t>(last_num_) + 1
                                         : (next_good ? num + 1 == *next_good : num == 0);
        if (fits) rejected_.push_back(num);
    }

    // A confirmed tick: used, unless its last page(s) were never programmed (torn_tail).
    void take(std::size_t p, const Rec& r) {
        const std::size_t end = p + 6 * (1 + static_cast<std::size_t>(r.count));
        if (const auto b = torn_tail(p, r)) {
            damage(*b, fmt::format("tick {}: its samples are erased (FF) from the page boundary at offset 0x{:X} to their "
                                   "end ({} bytes): the programming of the tick was cut (a power loss), tick not used",
                                   r.num, c_.base + *b, end - *b));
            reject(r.num, std::nullopt);
            last_num_ = r.num;  // its record stands: the next tick follows it
            last_end_ = end;
            return;
        }
        TickData t;
        t.tick = r.num;
        t.overflow = r.overflow;
        t.offset = c_.base + p;
        t.samples.reserve(r.count);
        for (unsigned k = 0; k < r.count; ++k) {
            const std::uint8_t* s = d_ + p + 6 * (1 + k);
            t.samples.push_back({units::be16(s), units::be16(s + 2), units::be16(s + 4)});
        }
        out_.ticks.push_back(std::move(t));
        last_num_ = r.num;
        last_end_ = end;
    }

    // The tick record after the gap and event records that start at q (what they stand before).
    std::optional<Rec> tick_after_prefix(std::size_t q) const {
        for (int k = 0; k <= kMaxEventsPerTick + 1 && q + 6 <= n_; ++k, q += 6) {
            const std::uint8_t* r = d_ + q;
            if (gap_rec(r) || event_rec(r)) continue;
            return tick_rec(r, c_.max_count);
        }
        return std::nullopt;
    }

    void accept_event(std::size_t p) {
        EventData e;
        e.offset = c_.base + p;
        const std::uint8_t* r = d_ + p;
        e.cause = r[1];
        e.detail = static_cast<std::uint32_t>(r[2]) << 16 | static_cast<std::uint32_t>(r[3]) << 8 | r[4];
        const auto nx = tick_after_prefix(p + 6);
        e.before_tick = nx ? nx->num : static_cast<std::uint32_t>(last_num_ + 1);
        out_.events.push_back(e);
    }

    void accept_gap(std::size_t p, std::uint32_t length) {
        GapData g;
        g.offset = c_.base + p;
        const auto nx = tick_after_prefix(p + 6);
        g.before_tick = nx ? nx->num : static_cast<std::uint32_t>(last_num_ + 1);
        if (length != kGapUnknown) g.length_counts = length;
        out_.gaps.push_back(g);
    }

    void damage(std::size_t p, std::string what) {
        if (out_.ticks.empty()) damaged_before_first_ = true;
        dmg_.push_back({c_.base + p, c_.name, std::move(what)});
    }

    // Does what stands at tick position `at` confirm the step from a record numbered `prev` (-1:
    // none yet)? The exact data end (if trusted); in the flash a region's last bytes; in a cut
    // capture the first bytes of the next tick record; an erased record; a gap record that is
    // itself followed by what may follow `prev`; the tick record numbered prev + 1; in the flash
    // (damage in place) a higher number confirmed in turn (ticks that never reached this region).
    // Event records before the tick record are stepped over (at most kMaxEventsPerTick in a row).
    bool next_ok(std::size_t at, long long prev, int depth, int events_left = kMaxEventsPerTick) const {
        if (at == n_) return c_.end_trusted;
        if (hole_in(at, at + 6)) return true;  // received intact up to here; what follows was not
        if (at + 6 > n_) return c_.flash || (c_.cut && partial_record(at, prev));
        const std::uint8_t* r = d_ + at;
        if (erased6(r)) return true;
        if (event_rec(r)) return events_left > 0 && next_ok(at + 6, prev, depth, events_left - 1);
        if (gap_rec(r)) return depth > 0 && next_ok(at + 6, prev, depth - 1);
        const auto t = tick_rec(r, c_.max_count);
        if (!t) return false;
        if (prev < 0 || t->num == ((static_cast<std::uint32_t>(prev) + 1) & kTickMask)) return true;
        if (c_.may_shift || t->num <= prev || t->num - prev > kMaxExtraTickJump) return false;
        const std::size_t e = at + 6 * (1 + static_cast<std::size_t>(t->count));
        return depth > 0 && e <= n_ && next_ok(e, t->num, depth - 1);
    }

    // The tick at q is followed by what the format says comes next.
    bool confirmed(std::size_t q, const Rec& r) const {
        const std::size_t end = q + 6 * (1 + static_cast<std::size_t>(r.count));
        return end <= n_ && next_ok(end, r.num, 2);
    }

    // The 1..5 bytes at `at` (the data end) are the start of the record that may follow `prev`:
    // a tick record numbered prev + 1 (as far as its bytes go), or a gap record.
    bool partial_record(std::size_t at, long long prev) const {
        const std::size_t k = n_ - at;
        if (d_[at] == 0xA6 || d_[at] == 0xA7) return true;
        if (prev < 0) return d_[at] == 0xA5;
        const std::uint32_t want = (static_cast<std::uint32_t>(prev) + 1) & kTickMask;
        const std::uint8_t e[4] = {0xA5, static_cast<std::uint8_t>(want >> 16), static_cast<std::uint8_t>(want >> 8),
                                   static_cast<std::uint8_t>(want)};
        for (std::size_t i = 0; i < k && i < 4; ++i)
            if (d_[at + i] != e[i]) return false;
        return true;
    }

    // A tick found by a search: confirmed by the record after it, or, in the flash, by the next
    // tick's record damaged in place there (after that tick's whole gap and event records): the
    // tick after it failed to program or was cut by a power loss, and was written again later.
    bool found_confirmed(std::size_t q, const Rec& r) const {
        if (confirmed(q, r)) return true;
        if (c_.may_shift || !c_.flash) return false;
        std::size_t b = q + 6 * (1 + static_cast<std::size_t>(r.count));
        for (int k = 0; k < kMaxEventsPerTick + 2 && b + 6 <= n_ && (gap_rec(d_ + b) || event_rec(d_ + b)); ++k) b += 6;
        return b + 6 <= n_ && (resembles(b, (r.num + 1) & kTickMask, n_) || torn_at_page(b, n_));
    }

    // The record at `at` (a tick, gap or event record's magic) was cut where a page program
    // failed: erased from a page boundary inside it to its end (before `limit`).
    bool torn_at_page(std::size_t at, std::size_t limit) const {
        if (at + 6 > std::min(n_, limit) || (d_[at] != 0xA5 && d_[at] != 0xA6 && d_[at] != 0xA7)) return false;
        std::size_t c = at + 1;
        while (c < at + 6 && !page_boundary(c)) ++c;
        if (c == at + 6) return false;
        for (std::size_t i = c; i < at + 6; ++i)
            if (d_[i] != 0xFF) return false;
        return true;
    }

    // The record at `at` is tick `want`'s record damaged in place: its first four bytes (magic
    // and number) within two flipped bits of A5 and the number, or a prefix of them followed by
    // erased bytes (a program cut by a power loss). Only the bytes before `limit` count (where the
    // log resumed: the firmware may have written there after a restart).
    bool resembles(std::size_t at, std::uint32_t want, std::size_t limit) const {
        const std::uint8_t e[4] = {0xA5, static_cast<std::uint8_t>(want >> 16), static_cast<std::uint8_t>(want >> 8),
                                   static_cast<std::uint8_t>(want)};
        const std::size_t avail = std::min<std::size_t>({6, n_ - at, limit - at});
        int bits = 0;
        for (std::size_t i = 0; i < 4 && i < avail; ++i) bits += __builtin_popcount(static_cast<unsigned>(d_[at + i] ^ e[i]));
        if (bits <= 2) return true;
        std::size_t k = 0;
        while (k < 4 && k < avail && d_[at + k] == e[k]) ++k;
        if (k == 0) return false;
        for (std::size_t i = k; i < avail; ++i)
            if (d_[at + i] != 0xFF) return false;
        return true;
    }

    // Tick r (ending at `end`, not confirmed) is intact when the damage after it is in place:
    // the record at `end` is the next tick's record damaged where it stands, and the search
    // resumed at a place the damage explains: a whole number of records later (more records
    // damaged in place), or a page boundary (the firmware resumed there after a power loss); or
    // the next tick follows one record later (the record between was a gap record).
    // The next tick's gap and event records may stand whole before its broken record: a tick
    // whose record or samples failed to program keeps them, and the firmware wrote all of it
    // again at the next page boundary (flash_log.c, flog_write).
    bool in_place(std::size_t end, std::size_t q, const Rec& r, std::uint32_t found_num) const {
        if (q < end) return false;
        if (q == end) return true;  // nothing skipped
        if (q == end + 6 && found_num == r.num + 1) return true;
        std::size_t b = end;
        for (unsigned k = 0; k < kMaxEventsPerTick + 2 && b + 6 <= q && (gap_rec(d_ + b) || event_rec(d_ + b)); ++k) b += 6;
        if (b == q) return found_num >= r.num + 1;
        if (!resembles(b, r.num + 1, q) && !torn_at_page(b, q)) return false;
        if (q >= b + 6 && (q - b) % 6 == 0 && found_num >= r.num + 2) return true;
        return page_boundary(q) && found_num >= r.num + 1;
    }

    // The samples of tick r at p end in erased bytes from a page boundary on: the tick's last
    // page program never happened (power lost between two programs of one tick). Returns that
    // boundary. The accelerometer's LSB bytes have bits 1..0 clear, so an erased last byte is
    // never data; a gyro sample may hold FF bytes, so there at least a whole erased record is
    // required, or fewer bytes when no tick record follows (a restart's gap record, erased
    // flash or the data end: the firmware stopped or restarted here).
    std::optional<std::size_t> torn_tail(std::size_t p, const Rec& r) const {
        const std::size_t first = p + 6, end = p + 6 * (1 + static_cast<std::size_t>(r.count));
        if (end == first) return std::nullopt;
        std::size_t b = end;
        while (b > first && d_[b - 1] == 0xFF) --b;
        if (b == end) return std::nullopt;
        while (b < end && !page_boundary(b)) ++b;
        if (b >= end) return std::nullopt;
        if (c_.accel || end - b >= 6) return b;
        const bool tick_follows = end + 6 <= n_ && (tick_rec(d_ + end, c_.max_count) || event_rec(d_ + end));
        const auto g = end + 6 <= n_ ? gap_rec(d_ + end) : std::nullopt;
        const bool unknown_gap = g && *g == kGapUnknown;
        return !tick_follows && (unknown_gap || !g) ? std::optional<std::size_t>(b) : std::nullopt;
    }

    bool plausible(std::size_t q, std::uint32_t num) const {
        if (last_num_ >= 0 && num <= static_cast<std::uint32_t>(last_num_)) return false;
        const long long skipped_ticks = static_cast<long long>(num) - (last_num_ + 1);
        return skipped_ticks <= static_cast<long long>((q - std::min(q, last_end_)) / 6) + 1 + kMaxExtraTickJump;
    }

    // A tick or gap record at q that may continue the log: valid, a plausible number, confirmed.
    std::optional<Found> candidate(std::size_t q) const {
        if (q + 6 > n_ || hole_in(q, q + 6)) return std::nullopt;
        const std::uint8_t* r = d_ + q;
        if (r[0] == 0xA5) {
            const auto t = tick_rec(r, c_.max_count);
            if (t && plausible(q, t->num) && found_confirmed(q, *t)) return Found{q, t->num, false};
        } else if ((r[0] == 0xA6 && gap_rec(r)) || (r[0] == 0xA7 && event_rec(r))) {
            // A gap and/or event records, then the tick record they stand before.
            std::size_t t_at = q + 6;
            while (t_at + 6 <= n_ && t_at - q <= 6 * (kMaxEventsPerTick + 1) && (gap_rec(d_ + t_at) || event_rec(d_ + t_at)))
                t_at += 6;
            const auto t = t_at + 6 <= n_ ? tick_rec(d_ + t_at, c_.max_count) : std::nullopt;
            if (t && plausible(t_at, t->num) && found_confirmed(t_at, *t)) return Found{q, t->num, true, r[0] == 0xA7};
        }
        return std::nullopt;
    }

    // Byte by byte from `from` (damage: bytes may be shifted).
    std::optional<Found> resync(std::size_t from) const {
        for (std::size_t q = from; q + 6 <= n_; ++q)
            if (const auto f = candidate(q)) return f;
        return std::nullopt;
    }

    // At the page boundaries after an erased record at p (the firmware resumes only there).
    std::optional<Found> resume_at_page(std::size_t p) const {
        std::size_t q = p + 1;
        while (q < n_ && !page_boundary(q)) ++q;
        for (; q + 6 <= n_; q += kFlashPage)
            if (const auto f = candidate(q)) return f;
        return std::nullopt;
    }

    std::string describe(const std::uint8_t* r, const std::optional<Rec>& rec, std::size_t at = ~std::size_t{0}) const {
        const std::size_t avail = at == ~std::size_t{0} ? 6 : (at < n_ ? n_ - at : 0);
        const std::string bytes = hex6(r, avail);
        if (avail < 6) return fmt::format("the data ends ({} bytes left)", avail);
        if (erased6(r)) return fmt::format("erased bytes ({}) where a tick record was expected", bytes);
        if (r[0] == 0xA6 && sum6(r) == 0) return fmt::format("a gap record ({}) not followed by a tick record", bytes);
        if (r[0] == 0xA7 && sum6(r) == 0) return fmt::format("an event record ({}) not followed by a tick record", bytes);
        if (r[0] != 0xA5) return fmt::format("not a tick record ({}: byte 0 is not A5)", bytes);
        if (sum6(r) != 0) return fmt::format("tick record checksum fails ({}: the bytes sum to 0x{:02X}, not 0)", bytes, sum6(r));
        if (!rec) return fmt::format("tick record count {} is over the {} maximum of {} ({})", r[4] & 0x7F, c_.name, c_.max_count, bytes);
        if (last_num_ >= 0 && rec->num <= static_cast<std::uint32_t>(last_num_))
            return fmt::format("tick record number {} does not follow tick {} ({})", rec->num, last_num_, bytes);
        return fmt::format("tick record {} where tick {} was expected ({})", rec->num, last_num_ + 1, bytes);
    }

    std::string nothing_after(std::size_t p) const {
        bool all_erased = true;  // after the broken record itself
        for (std::size_t i = p + 6; i < n_ && all_erased; ++i) all_erased = d_[i] == 0xFF;
        if (c_.flash && all_erased) return "the rest of the region is erased (a tick cut short, e.g. by a power loss)";
        return fmt::format("no valid tick record in the remaining {} bytes", n_ - p);
    }

    const std::uint8_t* d_;
    std::size_t n_;
    Config c_;
    SensorLog& out_;
    std::vector<Damage>& dmg_;
    long long last_num_ = -1;  // the last accepted tick number
    std::size_t last_end_ = 0; // where its samples end
    bool damaged_before_first_ = false;
    std::vector<std::uint32_t> rejected_;
};

// Tick ranges, lost ticks and overflow lists once both sensors are parsed; the gaps of both
// regions merged, the segments between unknown gaps, the warnings, the CRC state.
// A tick whose record was read but whose samples were not usable counts in the range (so it is
// listed as lost); a region whose start is damaged is taken to start at tick 0.
void finish(DecodedLog& log, const RegionParser::Result& gr, const RegionParser::Result& ar) {
    long long lo = -1, hi = -1;
    const auto take = [&](long long k) {
        lo = lo < 0 ? k : std::min(lo, k);
        hi = std::max(hi, k);
    };
    const auto range = [&](const SensorLog& s, const RegionParser::Result& r) {
        if (!s.present) return;
        if (r.damaged_before_first) take(0);  // a region starts at tick 0 (after an erase, docs/formats.md)
        for (const auto k : r.rejected) take(k);
        if (s.ticks.empty()) return;
        take(s.ticks.front().tick);
        take(s.ticks.back().tick);
    };
    range(log.gyro, gr);
    range(log.accel, ar);
    // The gaps: a gap record stands in both regions; one damaged in one region is still known
    // from the other. Unknown dominates; of two known lengths the longer.
    std::map<std::uint32_t, GapData> gaps;
    for (const SensorLog* s : {&log.gyro, &log.accel})
        for (const auto& g : s->gaps) {
            auto it = gaps.find(g.before_tick);
            if (it == gaps.end()) {
                gaps.emplace(g.before_tick, g);
            } else if (it->second.length_counts) {
                if (!g.length_counts) it->second.length_counts.reset();
                else it->second.length_counts = std::max(*it->second.length_counts, *g.length_counts);
            }
        }
    log.gaps.clear();
    for (const auto& kv : gaps) log.gaps.push_back(kv.second);
    // The events: the firmware writes each into both regions; one damaged in one region is still
    // known from the other. Kept in tick order, each (tick, cause, detail) once, in the order the
    // firmware wrote them within a tick.
    std::map<std::uint32_t, std::vector<EventData>> events;
    for (const SensorLog* s : {&log.gyro, &log.accel})
        for (const auto& e : s->events) {
            auto& at = events[e.before_tick];
            const bool seen = std::any_of(at.begin(), at.end(), [&](const EventData& x) {
                return x.cause == e.cause && x.detail == e.detail;
            });
            if (!seen) at.push_back(e);
        }
    log.events.clear();
    for (const auto& kv : events) log.events.insert(log.events.end(), kv.second.begin(), kv.second.end());
    if (hi >= 0) {
        log.first_tick = static_cast<std::uint32_t>(lo);
        log.last_tick = static_cast<std::uint32_t>(hi);
        for (SensorLog* s : {&log.gyro, &log.accel}) {
            std::size_t i = 0;
            s->lost_ticks.clear();
            s->overflow_ticks.clear();
            for (long long k = lo; k <= hi; ++k) {
                while (i < s->ticks.size() && s->ticks[i].tick < k) ++i;
                if (i < s->ticks.size() && s->ticks[i].tick == k) {
                    if (s->ticks[i].overflow) s->overflow_ticks.push_back(static_cast<std::uint32_t>(k));
                } else {
                    s->lost_ticks.push_back(static_cast<std::uint32_t>(k));
                }
            }
        }
        // Segments: split before every unknown gap inside the range.
        LogSegment seg{log.first_tick, log.last_tick, false};
        for (const auto& g : log.gaps) {
            if (g.length_counts || g.before_tick <= seg.first_tick || g.before_tick > log.last_tick) continue;
            seg.last_tick = g.before_tick - 1;
            log.segments.push_back(seg);
            seg = LogSegment{g.before_tick, log.last_tick, true};
        }
        log.segments.push_back(seg);
        for (const auto& g : log.gaps)
            if (!g.length_counts)
                log.warnings.push_back(fmt::format(
                    "the device restarted before tick {} (gap record at offset 0x{:X}): the time between tick {} and "
                    "tick {} is unknown; the ticks from {} on are timed as if the gap were zero (a lower bound)",
                    g.before_tick, g.offset, static_cast<long long>(g.before_tick) - 1, g.before_tick, g.before_tick));
    }
    for (const SensorLog* s : {&log.accel, &log.gyro})
        if (s->present && !s->ticks.empty() && s->sample_count() == 0)
            log.warnings.push_back(fmt::format(
                "{}: {} ticks but no samples: the sensor gave no data (not answering, not connected or not started); "
                "its rate is not measured and its imu.csv columns are nan",
                s == &log.accel ? "accel" : "gyro", s->ticks.size()));
    if (log.format == LogFormat::uart) {
        const CrcState g = section_crc(log.gyro), a = section_crc(log.accel);
        log.crc = g == CrcState::mismatch || a == CrcState::mismatch ? CrcState::mismatch
                  : g == CrcState::ok && a == CrcState::ok           ? CrcState::ok
                                                                     : CrcState::not_received;
    } else {
        log.crc = CrcState::none;
    }
}

// ---- UART -------------------------------------------------------------------------------

constexpr std::size_t npos = ~std::size_t{0};

bool match_at(const std::vector<std::uint8_t>& s, std::size_t p, const char* lit) {
    const std::size_t n = std::strlen(lit);
    return p + n <= s.size() && std::memcmp(s.data() + p, lit, n) == 0;
}

std::size_t find_lit(const std::vector<std::uint8_t>& s, const char* lit, std::size_t from, std::size_t to = npos) {
    const std::size_t n = std::strlen(lit);
    to = std::min(to, s.size());
    if (from >= to || to - from < n) return npos;
    const auto it = std::search(s.begin() + static_cast<long>(from), s.begin() + static_cast<long>(to), lit, lit + n);
    return it == s.begin() + static_cast<long>(to) ? npos : static_cast<std::size_t>(it - s.begin());
}

// The occurrence of lit in [from, to) nearest to `want`.
std::size_t find_nearest(const std::vector<std::uint8_t>& s, const char* lit, std::size_t from, std::size_t to,
                         std::size_t want) {
    std::size_t best = npos;
    for (std::size_t p = find_lit(s, lit, from, to); p != npos; p = find_lit(s, lit, p + 1, to)) {
        const std::size_t dist = p > want ? p - want : want - p;
        if (best == npos || dist < (best > want ? best - want : want - best)) best = p;
    }
    return best;
}

// A LOG2 gyro section header whose CRC holds at p (docs/formats.md), within the flash.
bool log2_gyro_header(const std::vector<std::uint8_t>& b, std::size_t p) {
    if (p + kLog2HeaderSize > b.size() || b[p] != 'G') return false;
    const std::uint8_t* h = b.data() + p;
    const auto u32 = [&](int i) {
        return static_cast<std::uint32_t>(h[i]) << 24 | static_cast<std::uint32_t>(h[i + 1]) << 16 |
               static_cast<std::uint32_t>(h[i + 2]) << 8 | h[i + 3];
    };
    return u32(1) < kFlashSize && u32(5) <= kFlashSize &&
           crc16_ccitt_false(h, 9) == static_cast<std::uint16_t>(h[9] << 8 | h[10]);
}

// The next "LOG1" or "LOG2" from `from`; or, where "LOG2" itself was damaged (a bit error in
// its four bytes), the gyro header after it: the transfer is taken to start 4 bytes before.
std::size_t find_transfer(const std::vector<std::uint8_t>& b, std::size_t from) {
    const std::size_t lit = std::min(find_lit(b, "LOG1", from), find_lit(b, "LOG2", from));
    const std::size_t to = std::min(lit, b.size());
    for (std::size_t p = from + 4; p < to; ++p)
        if (b[p] == 'G' && log2_gyro_header(b, p)) return p - 4;
    return lit;
}

std::uint32_t be32(const std::vector<std::uint8_t>& s, std::size_t p) {
    return static_cast<std::uint32_t>(s[p]) << 24 | static_cast<std::uint32_t>(s[p + 1]) << 16 |
           static_cast<std::uint32_t>(s[p + 2]) << 8 | s[p + 3];
}

struct SectionSpan {
    bool present = false;
    std::size_t begin = 0, end = 0;  // data bytes
    std::uint32_t declared = 0;
    std::optional<bool> crc_ok;
    bool end_trusted = true;  // the end was found (marker, END, cut), not assumed from the length
    bool cut = false;         // the data stop where the capture was cut (the capture ends, ABORT)
};

struct TransferParse {
    TransferInfo info;
    SectionSpan gyro, accel;
    std::vector<Damage> damage;
    std::size_t end = 0;  // where the next transfer may start
    std::optional<Log2Scan> log2;  // a "LOG2" transfer: its blocks (gyro/accel spans unused)
};

// Checks a section's length and CRC once its data [begin, end) and CRC position are known.
void check_section(const std::vector<std::uint8_t>& s, SectionSpan& sec, std::size_t crc_at, const char* name,
                   std::vector<Damage>& dmg) {
    const std::size_t got = sec.end - sec.begin;
    if (got != sec.declared)
        dmg.push_back({sec.begin, name,
                       fmt::format("the {} section has {} data bytes where its header says {} ({} bytes {})", name, got,
                                   sec.declared, got < sec.declared ? sec.declared - got : got - sec.declared,
                                   got < sec.declared ? "dropped" : "added")});
    if (crc_at + 2 > s.size()) return;
    const std::uint16_t rx = static_cast<std::uint16_t>(s[crc_at] << 8 | s[crc_at + 1]);
    const std::uint16_t calc = crc16_ccitt_false(s.data() + sec.begin, got);
    sec.crc_ok = rx == calc;
    if (!*sec.crc_ok)
        dmg.push_back({crc_at, name,
                       fmt::format("{} section CRC mismatch: received {:04X}, computed {:04X} over {} bytes (some bytes "
                                   "are wrong; which cannot be told from the CRC)",
                                   name, rx, calc, got)});
}

// The "ACCEL\n" marker is not there (a byte of it lost or changed): an 'A' header close to
// where the section should start, with a length that fits the capture and data that start with
// a tick record (or no data), stands in for it. Returns the position of that 'A' or npos.
std::size_t damaged_marker(const std::vector<std::uint8_t>& s, std::size_t want, std::size_t from, std::size_t limit,
                           std::vector<Damage>& dmg) {
    std::size_t best = npos;
    for (long d = 0; d <= 6 && best == npos; ++d)
        for (long sign : {-1L, 1L}) {
            if (d == 0 && sign > 0) continue;
            const long long a = static_cast<long long>(want) + 6 + sign * d;
            if (a < static_cast<long long>(from) + 6 || static_cast<std::size_t>(a) + 5 > limit) continue;
            const std::size_t ap = static_cast<std::size_t>(a);
            if (s[ap] != 'A') continue;
            const std::uint32_t len = be32(s, ap + 1);
            if (len > kAccelEnd - kAccelStart || ap + 5 + len > limit + 7) continue;
            if (len > 0 && !(ap + 11 <= limit && tick_rec(s.data() + ap + 5, kMaxAccelPerTick))) continue;
            best = ap;
            break;
        }
    if (best != npos)
        dmg.push_back({want, "transfer",
                       fmt::format("the \"ACCEL\\n\" marker after the gyro section is damaged; the accelerometer section "
                                   "header was found at offset 0x{:X}",
                                   best)});
    return best;
}

// The two sections of a transfer differ only in their header letter and what follows their CRC.
struct SectionSpec {
    const char* name;        // "gyro", "accel": the damage's region
    const char* long_name;   // "gyro", "accelerometer": for messages
    const char* after;       // what follows the CRC, as matched: "ACCEL\nA" (with the next header), "END\r\n"
    std::size_t after_len;   // bytes of it before what comes next: 6, 5
    const char* after_text;  // for messages
    bool damaged_marker;     // a damaged "ACCEL\n" marker may be found by the header after it
};
const SectionSpec kGyroSection{"gyro", "gyro", "ACCEL\nA", 6, "\"ACCEL\\n\" marker", true};
const SectionSpec kAccelSection{"accel", "accelerometer", "END\r\n", 5, "\"END\\r\\n\"", false};

// One section from its header at `hdr` (the letter; the caller has checked it and that the
// header is within `limit`). Returns where what follows it starts (the next header, or the byte
// after END), or npos when the transfer ends within or right after this section.
std::size_t parse_section(const std::vector<std::uint8_t>& s, std::size_t hdr, std::size_t limit, bool aborted,
                          const SectionSpec& spec, SectionSpan& sec, TransferParse& t) {
    auto& dmg = t.damage;
    sec.present = true;
    sec.declared = be32(s, hdr + 1);
    sec.begin = hdr + 5;
    const std::size_t d = sec.begin;
    const std::size_t want = d + static_cast<std::size_t>(sec.declared) + 2;
    const std::size_t after_n = std::strlen(spec.after);
    std::size_t m = match_at(s, want, spec.after) && want + after_n <= limit ? want : npos;
    if (m == npos) m = find_nearest(s, spec.after, d + 2, limit, want);
    std::size_t next = m == npos ? npos : m + spec.after_len;
    if (m == npos && spec.damaged_marker) {
        next = damaged_marker(s, want, d + 2, limit, dmg);
        // The marker itself is damaged, not the data before it (else it would be found whole,
        // shifted): the section ends where its header says, if that fits.
        if (next != npos) m = want <= next ? want : std::max(next - 6, d + 2);
    }
    if (m == npos) {
        // Nothing after this section: the transfer was cut within (or right after) it.
        const std::size_t full = d + sec.declared;
        sec.end = std::min(full, limit);
        if (full + 2 <= limit) {
            check_section(s, sec, full, spec.name, dmg);
            sec.end_trusted = sec.crc_ok == true;
            dmg.push_back({full + 2, "transfer", fmt::format("no {} after the {} section", spec.after_text, spec.long_name)});
        } else {
            t.info.aborted = aborted;
            const char* why = aborted ? "transfer aborted (ABORT)" : "capture ends";
            if (limit < full)
                dmg.push_back({sec.end, spec.name,
                               fmt::format("{} after {} of {} {} bytes", why, sec.end - d, sec.declared, spec.name)});
            else
                dmg.push_back({sec.end, spec.name,
                               fmt::format("{} after all {} {} bytes, within the section's CRC (not received)", why,
                                           sec.declared, spec.name)});
            // The bytes stop where the capture was cut, or all the header's bytes arrived and
            // the cut came after them: either way the data end is known.
            sec.end_trusted = true;
            sec.cut = limit < full;
        }
        return npos;
    }
    const bool marker_damaged = !(m + after_n <= s.size() && match_at(s, m, spec.after));
    sec.end = m - 2;
    check_section(s, sec, m - 2, spec.name, dmg);
    if (marker_damaged) sec.end_trusted = sec.crc_ok == true;  // the end was inferred
    return next;
}

TransferParse parse_transfer(const std::vector<std::uint8_t>& s, std::size_t log1) {
    TransferParse t;
    t.info.offset = log1;
    auto& dmg = t.damage;
    const std::size_t abort_at = find_lit(s, "\r\nABORT\r\n", log1 + 4);
    const std::size_t limit = std::min(s.size(), abort_at);
    const bool aborted = abort_at != npos;
    const std::size_t p = log1 + 4;
    if (p + 5 > limit || s[p] != 'G') {
        dmg.push_back({p, "transfer", "no 'G' gyro section header after \"LOG1\""});
        t.end = p;
        return t;
    }
    const std::size_t a = parse_section(s, p, limit, aborted, kGyroSection, t.gyro, t);
    if (a == npos) {
        dmg.push_back({t.gyro.end, "accel", "no accelerometer section in the transfer"});
        t.end = limit;
        return t;
    }
    if (a + 5 > limit) {
        t.info.aborted = aborted;
        dmg.push_back({a, "accel", fmt::format("the accelerometer section header is cut ({})",
                                               aborted ? "transfer aborted (ABORT)" : "capture ends")});
        t.end = limit;
        return t;
    }
    const std::size_t e = parse_section(s, a, limit, aborted, kAccelSection, t.accel, t);
    t.end = e == npos ? limit : e;
    t.info.complete = e != npos && dmg.empty();
    return t;
}

// A "LOG2" transfer: complete when both headers, the marker and END arrived, nothing in it is
// junk and the blocks cover both regions.
bool log2_covers(const Log2Scan& sc, const std::optional<Log2Header>& h) {
    if (!h) return false;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> got;
    for (const auto& b : sc.blocks)
        if (b.tag == h->tag) got.emplace_back(b.addr, b.addr + b.n);
    std::sort(got.begin(), got.end());
    std::uint32_t at = h->start;
    for (const auto& g : got) {
        if (g.first > at) return false;
        at = std::max(at, g.second);
    }
    return at >= h->start + h->len;
}

TransferParse parse_transfer2(const std::vector<std::uint8_t>& s, std::size_t log2) {
    TransferParse t;
    t.info.offset = log2;
    t.log2 = scan_log2(s, log2);
    const Log2Scan& sc = *t.log2;
    t.end = sc.end;
    t.info.aborted = sc.aborted;
    t.info.complete = sc.end_marker && sc.accel_marker && sc.junk.empty() && log2_covers(sc, sc.gyro) &&
                      log2_covers(sc, sc.accel);
    for (const auto& j : sc.junk)
        t.damage.push_back({j.begin, "transfer",
                            fmt::format("{} bytes that are no block whose CRC holds (bit errors, or bytes dropped or "
                                        "added): skipped to the next block",
                                        j.end - j.begin)});
    if (!sc.end_marker)
        t.damage.push_back({sc.end, "transfer",
                            sc.aborted ? "transfer aborted (ABORT)"
                                       : "no \"END\\r\\n\" (the transfer was cut: the capture ends, the device reset, or a "
                                         "new transfer began)"});
    return t;
}

}  // namespace

void write_ticks_csv(const std::string& path, const DecodedLog& log) {
    std::unique_ptr<CsvOut> f;
    try {
        f = std::make_unique<CsvOut>(path);
    } catch (const std::runtime_error&) {
        throw DecodeError(fmt::format("{}: cannot write", path));
    }
    f->text("tick,t_s,accel_samples,gyro_samples,accel_overflow,gyro_overflow\n");
    if (log.tick_count() == 0) return;
    std::size_t ia = 0, ig = 0;
    const auto& A = log.accel.ticks;
    const auto& G = log.gyro.ticks;
    for (std::uint64_t k = log.first_tick; k <= log.last_tick; ++k) {
        while (ia < A.size() && A[ia].tick < k) ++ia;
        while (ig < G.size() && G[ig].tick < k) ++ig;
        const TickData* a = ia < A.size() && A[ia].tick == k ? &A[ia] : nullptr;
        const TickData* g = ig < G.size() && G[ig].tick == k ? &G[ig] : nullptr;
        // "{},{:.6f},{},{},{},{}": tick, time, samples (nan: no record), overflow flags.
        f->uint(k);
        f->put(',');
        f->fixed(log.tick_time_s(static_cast<std::uint32_t>(k)), 6);
        for (const TickData* t : {a, g}) {
            f->put(',');
            if (t) f->uint(t->samples.size());
            else f->text("nan");
        }
        for (const TickData* t : {a, g}) {
            f->put(',');
            f->text(t ? (t->overflow ? "1" : "0") : "nan");
        }
        f->put('\n');
    }
    try {
        f->close();
    } catch (const std::runtime_error&) {
        throw DecodeError(fmt::format("{}: write failed", path));
    }
}

nlohmann::ordered_json decode_report(const DecodedLog& log) {
    nlohmann::ordered_json j;
    j["format"] = format_name(log.format);
    j["ticks"] = log.tick_count();
    j["first_tick"] = log.first_tick;
    j["last_tick"] = log.last_tick;
    const auto sensor = [&](const SensorLog& s) {
        nlohmann::ordered_json o;
        o["present"] = s.present;
        o["ticks"] = s.ticks.size();
        o["samples"] = s.sample_count();
        nlohmann::ordered_json pt;
        if (!s.ticks.empty()) {
            std::size_t mn = ~std::size_t{0}, mx = 0;
            for (const auto& t : s.ticks) {
                mn = std::min(mn, t.samples.size());
                mx = std::max(mx, t.samples.size());
            }
            pt["min"] = mn;
            pt["mean"] = static_cast<double>(s.sample_count()) / static_cast<double>(s.ticks.size());
            pt["max"] = mx;
        }
        o["per_tick"] = pt;
        o["lost_ticks"] = s.lost_ticks;
        o["overflow_ticks"] = s.overflow_ticks;
        o["bytes"] = s.bytes;
        if (log.format == LogFormat::uart) {
            if (s.declared_len) o["declared_bytes"] = *s.declared_len;
            o["crc"] = crc_state_name(section_crc(s));
            o["crc_ok"] = s.crc_ok ? nlohmann::ordered_json(*s.crc_ok) : nlohmann::ordered_json(nullptr);
        }
        return o;
    };
    j["accel"] = sensor(log.accel);
    j["gyro"] = sensor(log.gyro);
    nlohmann::ordered_json d = nlohmann::ordered_json::array();
    for (const auto& x : log.damaged) d.push_back({{"offset", x.offset}, {"region", x.region}, {"what", x.what}});
    j["damaged"] = d;
    j["warnings"] = log.warnings;
    nlohmann::ordered_json gaps = nlohmann::ordered_json::array();
    for (const auto& g : log.gaps)
        gaps.push_back({{"before_tick", g.before_tick},
                        {"length_s", g.length_counts ? nlohmann::ordered_json(g.length_s()) : nlohmann::ordered_json(nullptr)},
                        {"t_s", log.tick_time_s(g.before_tick)},
                        {"offset", g.offset}});
    j["gaps"] = gaps;
    nlohmann::ordered_json events = nlohmann::ordered_json::array();
    for (const auto& e : log.events)
        events.push_back({{"before_tick", e.before_tick},
                          {"t_s", log.tick_time_s(e.before_tick)},
                          {"cause", event_cause_name(e.cause)},
                          {"code", e.cause},
                          {"detail", e.detail},
                          {"offset", e.offset}});
    j["events"] = events;
    const auto runs = lost_runs(log);
    nlohmann::ordered_json lost = nlohmann::ordered_json::array();
    for (const auto& r : runs)
        lost.push_back({{"first_tick", r.first_tick},
                        {"last_tick", r.last_tick},
                        {"t_first_s", log.tick_time_s(r.first_tick)},
                        {"t_last_s", log.tick_time_s(r.last_tick)},
                        {"accel", r.accel},
                        {"gyro", r.gyro},
                        {"how", r.missing ? "missing" : "empty"},
                        {"cause", r.cause.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.cause)}});
    j["lost"] = {{"ticks", lost_tick_count(runs)}, {"runs", lost}};
    nlohmann::ordered_json segs = nlohmann::ordered_json::array();
    for (const auto& s : log.segments)
        segs.push_back({{"first_tick", s.first_tick},
                        {"last_tick", s.last_tick},
                        {"t_first_s", log.tick_time_s(s.first_tick)},
                        {"after_unknown_gap", s.after_unknown_gap}});
    j["segments"] = segs;
    if (log.format == LogFormat::uart) {
        j["transfer_offset"] = log.transfer_offset;
        j["transfer"] = log.transfer_index + 1;
        nlohmann::ordered_json t = nlohmann::ordered_json::array();
        for (std::size_t i = 0; i < log.transfers.size(); ++i) {
            const auto& x = log.transfers[i];
            t.push_back({{"number", i + 1}, {"offset", x.offset}, {"complete", x.complete}, {"aborted", x.aborted}});
        }
        j["transfers"] = t;
        j["transfer_format"] = log.log2 ? "LOG2" : "LOG1";
        if (log.log2) {
            nlohmann::ordered_json lb = nlohmann::ordered_json::array();
            for (const auto& x : log.lost_blocks)
                lb.push_back({{"region", x.region},
                              {"addr", x.addr},
                              {"end", x.end},
                              {"blocks", x.blocks},
                              {"offset", x.offset},
                              {"first_tick", x.first_tick},
                              {"last_tick", x.last_tick ? nlohmann::ordered_json(*x.last_tick) : nlohmann::ordered_json(nullptr)}});
            j["lost_blocks"] = lb;
        }
    }
    j["crc"] = crc_state_name(log.crc);
    // true: every CRC received and good; false: one failed; null: none to check (flash) or not received.
    j["crc_ok"] = log.crc == CrcState::ok         ? nlohmann::ordered_json(true)
                  : log.crc == CrcState::mismatch ? nlohmann::ordered_json(false)
                                                  : nlohmann::ordered_json(nullptr);
    j["clean"] = log.clean();
    return j;
}

namespace {
// The first bytes as text, for messages: "logger\r\nOK r\r\n".
std::string printable_start(const std::vector<std::uint8_t>& b) {
    std::string s = "\"";
    for (std::size_t i = 0; i < b.size() && i < 40; ++i) {
        const auto c = b[i];
        if (c == '\r') s += "\\r";
        else if (c == '\n') s += "\\n";
        else if (c >= 0x20 && c < 0x7F) s += static_cast<char>(c);
        else s += fmt::format("\\x{:02X}", c);
    }
    return s + (b.size() > 40 ? "...\"" : "\"");
}
}  // namespace

LogFormat detect_format(const std::vector<std::uint8_t>& b) {
    if (b.size() == kFlashSize) return LogFormat::flash;
    if (std::min(find_lit(b, "LOG1", 0), find_lit(b, "LOG2", 0)) != npos) return LogFormat::uart;
    if (b.size() > kAccelStart) return LogFormat::flash;
    // A LOG2 transfer whose magic a bit error changed: its gyro header (CRC good) says what it is.
    // (Not before the size test: a cut flash image's samples could hold such 11 bytes by chance.)
    if (find_transfer(b, 0) != npos) return LogFormat::uart;
    throw DecodeError(fmt::format("{} bytes ({}): not an 8 MiB flash image and no \"LOG1\" or \"LOG2\" transfer in it (did the PC "
                                  "send t?); give --format flash|uart to decode it anyway",
                                  b.size(), printable_start(b)));
}

DecodedLog decode_flash(const std::vector<std::uint8_t>& image, const FlashRegions& regions) {
    DecodedLog log;
    log.format = LogFormat::flash;
    if (image.size() != kFlashSize)
        log.damaged.push_back({image.size(), "flash",
                               fmt::format("the image is {} bytes; an SST25VF064C image is {} (decoded as far as it goes)",
                                           image.size(), kFlashSize)});
    const auto region = [&](SensorLog& s, std::uint32_t start, std::uint32_t end, const char* name, bool accel) {
        if (image.size() <= start) return RegionParser::Result{};
        s.present = true;
        const std::size_t n = std::min<std::size_t>(image.size(), end) - start;
        s.bytes = n;
        RegionParser::Config c;
        c.base = start;
        c.flash_addr = start;
        c.name = name;
        c.accel = accel;
        // An image of the wrong size has lost or gained bytes somewhere: damage may not be in place.
        c.may_shift = image.size() != kFlashSize;
        c.max_count = accel ? kMaxAccelPerTick : kMaxGyroPerTick;
        RegionParser rp(image.data() + start, n, c, s, log.damaged);
        return rp.run();
    };
    const auto gd = region(log.gyro, regions.gyro_start, regions.gyro_end, "gyro", false);
    const auto ad = region(log.accel, regions.accel_start, regions.accel_end, "accel", true);
    finish(log, gd, ad);
    return log;
}

namespace {

// Region bytes `sec` of a LOG2 transfer, rebuilt from the blocks whose CRC holds: the holes are
// what did not arrive intact. Parsed with the flash's rules (the bytes are in place); offsets in
// the messages are flash addresses, those of ticks and damage become capture offsets.
struct Log2Section {
    std::uint32_t start = 0, len = 0;
    bool header = false;
    std::vector<const Log2Block*> blocks;  // of this region, by address
    // The capture offset of flash address a (in a hole: right after the last intact byte before it).
    std::uint64_t offset_of(std::uint32_t a, std::uint64_t fallback) const {
        // The last block that starts at or before a.
        const auto it = std::upper_bound(blocks.begin(), blocks.end(), a,
                                         [](std::uint32_t x, const Log2Block* b) { return x < b->addr; });
        if (it == blocks.begin()) return fallback;
        const Log2Block* b = *(it - 1);
        return a < b->addr + b->n ? b->data + (a - b->addr) : b->data + b->n + 2;
    }
};

Log2Section log2_section(const Log2Scan& sc, char tag, std::uint32_t default_start, const char* name,
                         std::vector<Damage>& dmg) {
    Log2Section r;
    const auto& h = tag == 'G' ? sc.gyro : sc.accel;
    for (const auto& b : sc.blocks)
        if (b.tag == tag) r.blocks.push_back(&b);
    std::stable_sort(r.blocks.begin(), r.blocks.end(), [](const Log2Block* a, const Log2Block* b) { return a->addr < b->addr; });
    r.header = h.has_value();
    r.start = h ? h->start : default_start;
    if (h) {
        r.len = h->len;
    } else {
        std::uint32_t end = r.start;
        for (const Log2Block* b : r.blocks)
            if (b->addr >= r.start) end = std::max(end, b->addr + b->n);
        r.len = end - r.start;
        if (!r.blocks.empty())
            dmg.push_back({r.blocks.front()->offset, name,
                           fmt::format("the {} section header was not received intact: the region is taken to start at "
                                       "0x{:06X} and to end after the last block received (0x{:06X}); blocks after it "
                                       "may be missing",
                                       name, r.start, r.start + r.len)});
    }
    // Blocks outside the region, or a second one for the same bytes, are not used.
    std::vector<const Log2Block*> used;
    std::uint32_t at = r.start;
    for (const Log2Block* b : r.blocks) {
        if (b->addr < at || b->addr + b->n > r.start + r.len) {
            dmg.push_back({b->offset, name,
                           fmt::format("block 0x{:06X}-0x{:06X} lies outside the {} region's bytes [0x{:06X}, 0x{:06X}) "
                                       "or repeats bytes: not used",
                                       b->addr, b->addr + b->n - 1, name, r.start, r.start + r.len)});
            continue;
        }
        used.push_back(b);
        at = b->addr + b->n;
    }
    r.blocks = used;
    return r;
}

// How many of the firmware's blocks [a, e) spans: they end at page boundaries.
std::uint32_t blocks_in(std::uint32_t a, std::uint32_t e) {
    std::uint32_t n = 0;
    while (a < e) {
        a = std::min(e, (a / kFlashPage + 1) * kFlashPage);
        ++n;
    }
    return n;
}
}  // namespace

DecodedLog decode_uart(const std::vector<std::uint8_t>& bytes, const UartOptions& opt) {
    std::vector<TransferParse> all;
    for (std::size_t p = find_transfer(bytes, 0); p != npos;) {
        const bool log1 = match_at(bytes, p, "LOG1");
        all.push_back(log1 ? parse_transfer(bytes, p) : parse_transfer2(bytes, p));
        if (!log1 && !match_at(bytes, p, "LOG2")) {
            all.back().damage.push_back({p, "transfer", "the \"LOG2\" magic is damaged: the transfer was found by its gyro "
                                                        "section header"});
            all.back().info.complete = false;
        }
        all.back().info.offset = p;
        p = find_transfer(bytes, std::max(all.back().end, p + 4));
    }
    if (all.empty())
        throw DecodeError(fmt::format("no transfer in {} bytes ({}): neither \"LOG1\" nor \"LOG2\" found (the PC must send t; or decode "
                                      "flash.bin)",
                                      bytes.size(), printable_start(bytes)));
    std::size_t pick = all.size() - 1;
    if (opt.pick == UartOptions::Pick::index) {
        if (opt.index >= all.size())
            throw DecodeError(fmt::format("transfer {} asked for, but the capture holds {} transfer{} (1..{})", opt.index + 1,
                                          all.size(), all.size() == 1 ? "" : "s", all.size()));
        pick = opt.index;
    } else if (opt.pick == UartOptions::Pick::last_complete) {
        for (std::size_t i = all.size(); i-- > 0;)
            if (all[i].info.complete) {
                pick = i;
                break;
            }
    }
    TransferParse& t = all[pick];
    DecodedLog log;
    log.format = LogFormat::uart;
    for (const auto& x : all) log.transfers.push_back(x.info);
    log.transfer_offset = t.info.offset;
    log.transfer_index = pick;
    log.damaged = t.damage;
    if (opt.pick == UartOptions::Pick::last_complete && pick + 1 < all.size()) {
        const auto& later = all.back().info;
        log.warnings.push_back(fmt::format(
            "a later transfer ({} of {}, at offset 0x{:X}) is {} and was not decoded; transfer {} (at offset 0x{:X}, "
            "complete) was. The later one may hold newer data: decode it with --transfer {} (or --transfer last)",
            all.size(), all.size(), later.offset, later.aborted ? "aborted" : "cut or damaged", pick + 1, t.info.offset,
            all.size()));
    }
    RegionParser::Result res[2];
    const auto section = [&](SensorLog& s, const SectionSpan& sec, const char* name, bool accel, RegionParser::Result& r) {
        s.present = sec.present;
        if (!sec.present) return;
        s.declared_len = sec.declared;
        s.crc_ok = sec.crc_ok;
        s.bytes = sec.end - sec.begin;
        RegionParser::Config c;
        c.base = sec.begin;
        c.flash_addr = accel ? kAccelStart : kGyroStart;  // the section holds the region's bytes from its start
        c.name = name;
        c.accel = accel;
        c.flash = false;
        c.may_shift = sec.end - sec.begin != sec.declared || sec.crc_ok != true || !sec.end_trusted;
        c.end_trusted = sec.end_trusted;
        c.cut = sec.cut;
        c.max_count = accel ? kMaxAccelPerTick : kMaxGyroPerTick;
        RegionParser rp(bytes.data() + sec.begin, sec.end - sec.begin, c, s, log.damaged);
        r = rp.run();
    };
    const auto section2 = [&](SensorLog& s, char tag, std::uint32_t default_start, const char* name, bool accel,
                              RegionParser::Result& r) {
        const Log2Scan& sc = *t.log2;
        const Log2Section sec = log2_section(sc, tag, default_start, name, log.damaged);
        s.present = sec.header || !sec.blocks.empty();
        if (!s.present) {
            log.damaged.push_back({sc.end, name, fmt::format("no {} section in the transfer", name)});
            return;
        }
        if (sec.header) s.declared_len = sec.len;
        // The region rebuilt: intact blocks in place, the rest holes.
        std::vector<std::uint8_t> d(sec.len, 0);
        RegionParser::Config c;
        std::uint32_t at = sec.start;
        std::uint64_t received = 0;
        const std::uint64_t header_end = (tag == 'G' ? sc.gyro : sc.accel) ? (tag == 'G' ? sc.gyro : sc.accel)->offset + kLog2HeaderSize
                                                                            : t.info.offset + 4;
        for (const Log2Block* b : sec.blocks) {
            if (b->addr > at) c.holes.emplace_back(at - sec.start, b->addr - sec.start);
            std::copy(bytes.begin() + static_cast<long>(b->data), bytes.begin() + static_cast<long>(b->data + b->n),
                      d.begin() + (b->addr - sec.start));
            received += b->n;
            at = b->addr + b->n;
        }
        if (at < sec.start + sec.len) c.holes.emplace_back(at - sec.start, sec.len);
        // CRC state: every block good; one inside failed, or the last one and what follows the
        // section arrived (so it was sent): mismatch; only the end missing (a cut): not received.
        const bool inner_hole = !c.holes.empty() && c.holes.front().second < sec.len;
        const bool after_arrived = tag == 'G' ? (sc.accel_marker || sc.accel.has_value()) : sc.end_marker;
        if (sec.header && c.holes.empty()) s.crc_ok = true;
        else if (inner_hole || (!c.holes.empty() && after_arrived)) s.crc_ok = false;
        c.base = sec.start;  // messages give flash addresses
        c.flash_addr = sec.start;
        c.name = name;
        c.accel = accel;
        c.flash = false;
        c.may_shift = false;  // every byte used is the flash's own, in place (its block's CRC holds)
        c.end_trusted = sec.header;
        c.max_count = accel ? kMaxAccelPerTick : kMaxGyroPerTick;
        const std::size_t dmg0 = log.damaged.size();
        RegionParser rp(d.data(), d.size(), c, s, log.damaged);
        r = rp.run();
        s.bytes = received;  // the region bytes that arrived intact
        const std::size_t dmg1 = log.damaged.size();
        // The ticks each run of lost blocks held: after the last intact tick before it, up to the
        // first intact tick after it (the ticks between touch it: they would be intact otherwise).
        std::vector<LostBlocks> lost;
        for (const auto& h : c.holes) {
            LostBlocks lb;
            lb.region = name;
            lb.addr = sec.start + static_cast<std::uint32_t>(h.first);
            lb.end = sec.start + static_cast<std::uint32_t>(h.second);
            lb.blocks = blocks_in(lb.addr, lb.end);
            lb.offset = sec.offset_of(lb.addr, header_end);
            // Ticks are in address order (tk.offset is still the flash address here).
            const auto after = std::lower_bound(s.ticks.begin(), s.ticks.end(), lb.end,
                                                [](const TickData& tk, std::uint32_t a) { return tk.offset < a; });
            if (after != s.ticks.end()) lb.last_tick = after->tick - 1;
            lb.first_tick = 0;  // a region starts at tick 0 (docs/formats.md)
            for (auto it = after; it != s.ticks.begin();) {
                --it;
                if (it->offset + 6 * (1 + it->samples.size()) <= lb.addr) {
                    lb.first_tick = it->tick + 1;
                    break;
                }
            }
            lost.push_back(lb);
        }
        // Flash addresses to capture offsets.
        for (auto& tk : s.ticks) tk.offset = sec.offset_of(static_cast<std::uint32_t>(tk.offset), header_end);
        for (auto& g : s.gaps) g.offset = sec.offset_of(static_cast<std::uint32_t>(g.offset), header_end);
        for (std::size_t i = dmg0; i < dmg1; ++i)
            log.damaged[i].offset = sec.offset_of(static_cast<std::uint32_t>(log.damaged[i].offset), header_end);
        for (const LostBlocks& lb : lost) {
            const std::string ticks =
                lb.last_tick && *lb.last_tick < lb.first_tick ? std::string("they held no tick's bytes")
                : lb.last_tick ? (lb.first_tick == *lb.last_tick ? fmt::format("tick {} lost", lb.first_tick)
                                                                 : fmt::format("ticks {}-{} lost", lb.first_tick, *lb.last_tick))
                               : fmt::format("ticks from {} on lost (how many is not known)", lb.first_tick);
            log.damaged.push_back({lb.offset, name,
                                   fmt::format("{} block{} 0x{:06X}-0x{:06X} ({} bytes) not received intact: {}", lb.blocks,
                                               lb.blocks == 1 ? "" : "s", lb.addr, lb.end - 1, lb.end - lb.addr, ticks)});
            log.lost_blocks.push_back(lb);
        }
    };
    if (t.log2) {
        log.log2 = true;
        section2(log.gyro, 'G', kGyroStart, "gyro", false, res[0]);
        section2(log.accel, 'A', kAccelStart, "accel", true, res[1]);
    } else {
        section(log.gyro, t.gyro, "gyro", false, res[0]);
        section(log.accel, t.accel, "accel", true, res[1]);
    }
    std::stable_sort(log.damaged.begin(), log.damaged.end(),
                     [](const Damage& a, const Damage& b) { return a.offset < b.offset; });
    finish(log, res[0], res[1]);
    return log;
}

}  // namespace emu::host
