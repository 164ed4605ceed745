// Decoding the logger's data (docs/formats.md, the contract with firmware/app/logger.c and
// flash_log.c): an 8 MiB flash image (flash.bin) or the bytes a PC received over the UART
// (uart.bin) into the tick records and raw sample words of each sensor, with every damage
// found and the exact tick numbers lost. Units and time bases come after this
// (tools/host/units.hpp, timebase.hpp); this file only reads bytes.
//
// Parsing is by position, as the format says: a region's first record is a tick record, its
// count says how many samples follow, the record after them is the next tick record. A tick
// is accepted only when the record after its samples confirms the step (a valid tick record
// numbered one higher, a gap record, an erased record, or the end of the data). After damage
// the parser searches byte by byte for the next valid tick (or gap) record (magic, checksum,
// count within the sensor's maximum, a plausible tick number) confirmed by the record after
// it, and carries on from there; an erased record at a tick position ends a region only when
// no valid, confirmed record follows at a later page boundary (the firmware resumes at the next
// erased page after damage). docs/decode.md has the rules and examples.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace emu::host {

// Timer1 on the 32.768 kHz SOSC with PR1 = 3276 (logger.c): a tick every 3277 / 32768 s.
constexpr double kTickPeriod_s = 3277.0 / 32768.0;  // 0.100006103515625 s
// The ISR time of tick number k since Timer1 started (the first ISR comes one period after the
// start) in a log without gaps: (k + 1) · period. The one place this formula lives
// (timebase.hpp's convention); DecodedLog::tick_time_s adds the gaps the log records.
inline double tick_time_s(std::uint32_t tick, double period_s = kTickPeriod_s) {
    return (static_cast<double>(tick) + 1.0) * period_s;
}
// Timer1 counts per second (SOSC, 32.768 kHz nominal): the unit of a gap record's length.
constexpr double kTimer1Hz = 32768.0;
// A gap record's length field when the gap is not known (a reset or power loss: no clock survived).
constexpr std::uint32_t kGapUnknown = 0xFFFFFFFF;

// docs/formats.md, "Flash": regions [start, end).
constexpr std::uint32_t kFlashSize = 0x800000;
constexpr std::uint32_t kGyroStart = 0x000000, kGyroEnd = 0x400000;
constexpr std::uint32_t kAccelStart = 0x400001, kAccelEnd = 0x800000;
// The most sample records one tick can hold (docs/formats.md, tick record byte 4).
constexpr unsigned kMaxGyroPerTick = 63, kMaxAccelPerTick = 36;

enum class LogFormat { flash, uart };
const char* format_name(LogFormat f);

// Input that cannot be decoded at all (not a flash image and no transfer in it, no tick).
struct DecodeError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// One tick of one sensor: its tick record and the sample records that follow it.
struct TickData {
    std::uint32_t tick = 0;     // tick number (24 bits)
    bool overflow = false;      // byte 4 bit 7: the FIFO lost samples before this tick
    std::uint64_t offset = 0;   // byte offset of the tick record in the input file
    std::vector<std::array<std::int16_t, 3>> samples;  // X, Y, Z register words, as read
};

// A gap record (docs/formats.md): time during which nothing was recorded, before tick
// `before_tick`. length_counts in Timer1 counts, nullopt when unknown (a reset or power loss).
struct GapData {
    std::uint32_t before_tick = 0;
    std::optional<std::uint32_t> length_counts;
    std::uint64_t offset = 0;  // of the gap record in the input file
    double length_s() const { return length_counts ? *length_counts / kTimer1Hz : 0.0; }
};
// The ISR time of tick k: (k + 1) · period plus the known gaps at or before k (`gaps` in tick
// order; an unknown gap counts as zero). DecodedLog::tick_time_s and the time bases use it.
double tick_time_s(std::uint32_t tick, const std::vector<GapData>& gaps, double period_s = kTickPeriod_s);

// An event record (docs/formats.md, "Event record"): what the firmware saw go wrong, before tick
// `before_tick` (the tick record it stands before, like a gap record).
struct EventData {
    std::uint32_t before_tick = 0;
    std::uint8_t cause = 0;
    std::uint32_t detail = 0;  // 24 bits, cause-specific
    std::uint64_t offset = 0;  // of the event record in the input file
};
// The name of an event cause ("i2c-bus-recovered"), or "cause-0xNN" for a code the table lacks.
std::string event_cause_name(std::uint8_t cause);

// Something wrong in the input, where it is (byte offset in the input file) and what.
struct Damage {
    std::uint64_t offset = 0;
    std::string region;  // "gyro", "accel" or "transfer"
    std::string what;
};

// What one sensor's region (flash) or section (UART) gave.
struct SensorLog {
    bool present = false;                   // the region or section was found at all
    // Counts per g (accelerometer) or per °/s (gyro) at the range the firmware configured; the
    // log does not record it: 0 = the logger's default (±2 g, ±250 °/s), else from
    // PipelineOptions (emu run) or summary.json's firmware_params (emu tune).
    double counts_per_unit = 0;
    std::vector<TickData> ticks;            // accepted ticks, tick numbers strictly increasing
    std::vector<std::uint32_t> lost_ticks;  // tick numbers in the log's range with no data here
    std::vector<std::uint32_t> overflow_ticks;  // accepted ticks with the overflow bit
    std::vector<GapData> gaps;              // accepted gap records, in order
    std::vector<EventData> events;          // accepted event records, in order
    std::uint64_t bytes = 0;                // flash: bytes up to the region's end (or where parsing
                                            // stopped); UART: the section's data bytes received
    // UART only: the section header's length and whether the CRC matched (nullopt: the CRC was
    // not received, e.g. a capture cut by `s`, an ABORT, or a missing section).
    std::optional<std::uint32_t> declared_len;
    std::optional<bool> crc_ok;
    std::size_t sample_count() const;
};

// One "LOG1" or "LOG2" transfer found in a UART capture (by default the decoder uses the last complete one).
struct TransferInfo {
    std::uint64_t offset = 0;  // of "LOG1" / "LOG2"
    bool complete = false;     // "END\r\n" where expected and every CRC good (LOG2: every block)
    bool aborted = false;      // "\r\nABORT\r\n" cut it
};

// The CRC state of a capture (both sections) or of one section.
//   ok: every CRC received and matching; mismatch: one failed; not_received: none failed but one
//   (or both) never arrived (a cut capture, ABORT, a missing section); none: a flash image.
enum class CrcState { ok, mismatch, not_received, none };
const char* crc_state_name(CrcState c);  // "ok", "mismatch", "not received", "none"
// A UART section's CRC: ok, mismatch, or not received (SensorLog::crc_ok empty).
CrcState section_crc(const SensorLog& s);

// One run of ticks whose times are known relative to each other: the log is split at every
// gap of unknown length (a restart). Times in a segment after an unknown gap are placed as if
// the gap were zero (a lower bound).
struct LogSegment {
    std::uint32_t first_tick = 0, last_tick = 0;
    bool after_unknown_gap = false;  // false for the first segment
};

// LOG2 transfers: a run of consecutive blocks that did not arrive intact (a CRC failed, bytes
// were dropped or added, or they never came: a cut transfer), by flash address [addr, end), and
// the ticks whose bytes lay there: first_tick..last_tick (last_tick empty: to the end of what the
// region held, their number unknown; first_tick > last_tick: the run held no tick's bytes).
struct LostBlocks {
    std::string region;        // "gyro" or "accel"
    std::uint32_t addr = 0, end = 0;
    std::uint32_t blocks = 0;  // how many of the firmware's blocks (page-aligned) it covers
    std::uint64_t offset = 0;  // where in the capture they would have stood (after the last intact block)
    std::uint32_t first_tick = 0;
    std::optional<std::uint32_t> last_tick;
};

struct DecodedLog {
    LogFormat format = LogFormat::flash;
    SensorLog gyro, accel;
    std::vector<Damage> damaged;          // in the order found
    std::vector<std::string> warnings;    // not damage, but the decode is not clean (docs/decode.md)
    std::vector<TransferInfo> transfers;  // UART only
    std::uint64_t transfer_offset = 0;    // UART only: the "LOG1" decoded
    std::size_t transfer_index = 0;       // UART only: its index in `transfers`
    bool log2 = false;                    // UART only: the transfer decoded is a "LOG2" (blocks)
    std::vector<LostBlocks> lost_blocks;  // LOG2 only: what did not arrive intact, in address order
    CrcState crc = CrcState::none;        // flash: none
    std::uint32_t first_tick = 0, last_tick = 0;  // the range of tick numbers seen (either sensor)
    // The gaps the log records, merged over both regions (a gap record stands in both), in tick order.
    std::vector<GapData> gaps;
    // The events the log records, merged over both regions (an event record stands in both), in tick order.
    std::vector<EventData> events;
    std::vector<LogSegment> segments;     // split at unknown gaps; one when there is none
    std::size_t tick_count() const;       // distinct tick numbers decoded in either sensor
    // The firmware's tick period: kTickPeriod_s unless the run says otherwise (the logger's
    // parameter tick_pr1: PipelineOptions::tick_period_s). The log itself does not record it.
    double tick_period_s = kTickPeriod_s;
    // The ISR time of tick k: (k + 1) · tick_period_s + the known gaps at or before k (an
    // unknown gap counts as zero). Time 0 is the first Timer1 start.
    double tick_time_s(std::uint32_t tick) const;
    // No damage, no warning, no lost tick, every CRC received and good (UART).
    bool clean() const;
};

// Which transfer of a UART capture to decode: by default the last complete one (with a
// warning if a later, cut one exists); `last`: the last one, complete or not; `index`: that one
// (0-based, as listed in `transfers`).
struct UartOptions {
    enum class Pick { last_complete, last, index } pick = Pick::last_complete;
    std::size_t index = 0;
};

// Where the two regions lie, [start, end) (docs/formats.md's defaults; a logger built with
// other LOGGER_*_START/END options declares its own, emu/sim/flash_layout.hpp).
struct FlashRegions {
    std::uint32_t gyro_start = kGyroStart, gyro_end = kGyroEnd;
    std::uint32_t accel_start = kAccelStart, accel_end = kAccelEnd;
};

// The 8 MiB SST25VF064C image. A shorter image decodes as far as it goes (reported as
// damage). Never throws on damaged content.
DecodedLog decode_flash(const std::vector<std::uint8_t>& image, const FlashRegions& regions = {});

// Every byte a PC received: any text before and after ("logger\r\n", "OK r\r\n",
// "FULL\r\n"), then "LOG1" 'G' len data crc "ACCEL\n" 'A' len data crc "END\r\n". Lengths and
// CRC-16/CCITT-FALSE are checked; dropped or extra bytes, a cut or aborted transfer are
// reported and what is intact is decoded. Throws DecodeError if there is no "LOG1" at all.
// Throws DecodeError too if options ask for a transfer that is not there.
DecodedLog decode_uart(const std::vector<std::uint8_t>& bytes, const UartOptions& options = {});

// flash if the input is exactly 8 MiB, else uart if it holds "LOG1", else flash if it is
// larger than 4 MiB (a cut image); throws DecodeError otherwise.
LogFormat detect_format(const std::vector<std::uint8_t>& bytes);

// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, MSB first, no final XOR): "123456789" -> 0x29B1.
std::uint16_t crc16_ccitt_false(const std::uint8_t* data, std::size_t n);

// A run of consecutive ticks lost alike (docs/decode.md, "Lost ticks"): for each tick number in
// the log's range, a sensor's data is lost when its region has no whole tick of that number
// (`missing`: damage, a bad CRC, a cut transfer) or the tick was recorded empty with the lost
// flag (`empty`: the firmware could not read the sensor). `cause`: the name of the first event
// record standing before the run's first tick; for a missing run without one, the first event
// before the tick after it (the firmware says what it saw with the next tick it writes whole);
// empty if none says why. Consecutive ticks lost alike with the same cause are one run.
struct LostRun {
    std::uint32_t first_tick = 0, last_tick = 0;
    bool accel = false, gyro = false;  // which sensors' data are lost
    bool missing = false;              // missing in a region (else recorded empty)
    std::string cause;
    std::size_t ticks() const { return static_cast<std::size_t>(last_tick - first_tick) + 1; }
};
std::vector<LostRun> lost_runs(const DecodedLog& log);
// Tick numbers with either sensor's data lost (the sum of lost_runs' ticks).
std::size_t lost_tick_count(const std::vector<LostRun>& runs);

// ticks.csv: one row per tick number from first_tick to last_tick: tick, t_s (the ISR time,
// DecodedLog::tick_time_s), accel_samples, gyro_samples, accel_overflow, gyro_overflow
// (0/1); a sensor's columns are nan for a tick lost in its region. Throws DecodeError if
// the file cannot be written.
void write_ticks_csv(const std::string& path, const DecodedLog& log);

// The decode part of `emu decode --json`: format, ticks, per sensor samples, per_tick
// {min, mean, max}, lost_ticks, overflow_ticks (and for UART the section length and CRC),
// damaged [{offset, region, what}], warnings, gaps, segments, crc, crc_ok, clean.
// docs/decode.md lists the fields.
nlohmann::ordered_json decode_report(const DecodedLog& log);

// "3, 7-12, 40": tick lists for messages.
std::string tick_ranges(const std::vector<std::uint32_t>& ticks);

// One 6-byte record read as a tick record (docs/formats.md): magic 0xA5, 24-bit tick number,
// count (bits 6..0) and lost flag (bit 7), checksum making the six bytes sum to 0. nullopt when
// it is not one, or its count exceeds max_count. The one reader of the record, shared with
// the emulator's own read-back (emu/sim/flash_layout.cpp).
struct TickRecordFields {
    std::uint32_t tick = 0;
    unsigned count = 0;
    bool lost = false;
};
std::optional<TickRecordFields> parse_tick_record(const std::uint8_t* r, unsigned max_count = 0x7F);
// Six bytes of 0xFF: erased flash (at a tick position, the end of a region unless the log
// resumes at a later page boundary).
bool erased_record(const std::uint8_t* r);
// One 6-byte record read as a gap record: magic 0xA6, 32-bit length in Timer1 counts
// (0xFFFFFFFF = unknown), checksum making the six bytes sum to 0. nullopt when it is not one.
struct GapRecordFields {
    std::uint32_t length_counts = 0;
    bool unknown() const { return length_counts == kGapUnknown; }
};
std::optional<GapRecordFields> parse_gap_record(const std::uint8_t* r);
// The SST25VF064C's page (docs/formats.md): the firmware never programs across one, and after a
// damaged record it resumes at the next page boundary that reads erased.
constexpr std::uint32_t kFlashPage = 256;

// Reads a whole file; throws DecodeError if it cannot.
std::vector<std::uint8_t> read_file_bytes(const std::string& path);

}  // namespace emu::host
