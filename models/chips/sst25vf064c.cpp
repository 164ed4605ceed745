#include "sst25vf064c.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace emu::chips {

using sc_core::sc_time;
using sc_core::SC_MS;

namespace {

// Opcodes (chips.md 3.2, from SST's own app-note driver and the datasheet command table [C]).
enum Op : std::uint8_t {
    READ = 0x03, HS_READ = 0x0B, DUAL_OUT_READ = 0x3B, DUAL_IO_READ = 0xBB,
    SECTOR_ERASE = 0x20, BLOCK_ERASE_32K = 0x52, BLOCK_ERASE_64K = 0xD8, CHIP_ERASE = 0x60, CHIP_ERASE_ALT = 0xC7,
    PAGE_PROGRAM = 0x02, DUAL_PAGE_PROGRAM = 0xA2,
    RDSR = 0x05, EWSR = 0x50, WRSR = 0x01, WREN = 0x06, WRDI = 0x04,
    JEDEC_ID = 0x9F, READ_ID = 0x90, READ_ID_ALT = 0xAB, EHLD = 0xAA,
    READ_SID = 0x88, PROGRAM_SID = 0xA5, LOCKOUT_SID = 0x85,
};

// Busy times (chips.md 3.4). Page program 1.5 ms typical is on the SST25VF064C front page [C];
// its maximum, and the erase times, are the family's (SST25VF040B/020B typical 18 ms, SST26VF064B
// 18/25 ms and chip 35/50 ms [F]); the 2.5 ms page-program maximum is UNCONFIRMED.
struct BusyTimes {
    double page_program_ms, sector_erase_ms, block_erase_ms, chip_erase_ms;
};
constexpr BusyTimes kTypical{1.5, 18, 18, 35};
constexpr BusyTimes kMaximum{2.5, 25, 25, 50};

// Supply currents, mA (chips.md 3.1): standby 5 uA typical and read 12 mA typical at 80 MHz
// [C]; the program/erase current is not in the retrieved pages: assumed equal to the read
// current (UNCONFIRMED). Read current is charged whenever CS# is low.
constexpr double kStandbyMa = 0.005, kReadMa = 12.0, kWriteMa = 12.0;

std::string hex24(std::uint32_t a) { return fmt::format("0x{:06X}", a); }

}  // namespace

Sst25vf064c::Sst25vf064c(std::string name, Diagnostics& diag, Config cfg, Trace* trace)
    : name_(std::move(name)), diag_(diag), cfg_(cfg), trace_(trace), mem_(kSize, 0xFF),
      erase_counts_(kSize / kSector, 0),
      // Power-up: write-protected. The family's status table gives BP bits 1 at power-up
      // (SST25VF020B Table 3 [F]) and Linux marks this part's protection volatile,
      // "power-up in a write-protected state" (SPI_NOR_SWP_IS_VOLATILE [F]); BP3..0 = 1111,
      // BPL = 0, WEL = 0 (exact SST25VF064C value UNCONFIRMED).
      sr_(SR_BP_MASK) {
    // Security ID: bytes 0x00-0x07 factory-unique, 0x08-0x1F user area, erased (chips.md 3.1).
    security_id_.fill(0xFF);
    for (int i = 0; i < 8; ++i) security_id_[i] = static_cast<std::uint8_t>(cfg_.unique_id >> (56 - 8 * i));
}

Sst25vf064c::Sst25vf064c(std::string name, Diagnostics& diag) : Sst25vf064c(std::move(name), diag, Config{}) {}

void Sst25vf064c::power_cycle(const sc_time& lost_at, const sc_time& back_at) {
    account(lost_at);
    if (busy_until_ > lost_at)
        hazard(lost_at, "power-lost-busy", busy_address_,
               fmt::format("power lost while a {} at {} was in progress (BUSY until {}): the bytes it was "
                           "writing are undefined on the real part",
                           busy_what_, hex24(busy_address_), format_time(busy_until_)));
    sr_ = SR_BP_MASK;  // as the constructor: power-up protected
    wel_until_busy_ends_ = false;
    ewsr_ = false;
    hold_function_ = false;
    busy_until_ = std::min(busy_until_, lost_at);
    selected_ = false;
    frame_.clear();
    (void)back_at;  // the array needs no start-up time before the first instruction (TPU-READ is
                    // the MCU's concern: the logger waits longer than that after its reset)
}

void Sst25vf064c::connect_hold(Net* hold) {
    hold_ = hold;
    if (!hold_) return;
    hold_->listen([this](int level, const sc_time& t) {
        // As RST# (the pin's function until EHLD): low resets the instruction decoder.
        if (!hold_function_ && level == 0) {
            frame_.clear();
            ewsr_ = false;
            sr_ &= static_cast<std::uint8_t>(~SR_WEL);
            wel_until_busy_ends_ = false;
            diag_.info(t, name_, "reset-pin", "RST# driven low: the instruction in progress is dropped, WEL cleared");
        }
    });
}

// ---- state ------------------------------------------------------------------------------------

std::uint8_t Sst25vf064c::status(const sc_time& t) const {
    std::uint8_t s = static_cast<std::uint8_t>((sr_ & ~SR_BUSY) | (busy(t) ? SR_BUSY : 0));
    // WEL stays 1 while the program/erase runs and resets at its completion (see start_busy).
    if (wel_until_busy_ends_ && !busy(t)) s &= static_cast<std::uint8_t>(~SR_WEL);
    return s;
}

void Sst25vf064c::settle(const sc_time& t) {
    if (wel_until_busy_ends_ && !busy(t)) {
        sr_ &= static_cast<std::uint8_t>(~SR_WEL);
        wel_until_busy_ends_ = false;
    }
}

std::uint32_t Sst25vf064c::protected_from() const {
    // BP level -> protected top fraction: 0 none, 1 upper 1/128, 2 1/64, ... 7 upper 1/2, >= 8
    // all (NuttX sst25xx encoding [F]; the SST25VF064C table itself UNCONFIRMED).
    const int level = (sr_ & SR_BP_MASK) >> 2;
    if (level == 0) return kSize;
    if (level >= 8) return 0;
    return kSize - (kSize >> (8 - level));
}

sc_time Sst25vf064c::page_program_time() const {
    return sc_time((cfg_.timing == Timing::typical ? kTypical : kMaximum).page_program_ms, SC_MS);
}
sc_time Sst25vf064c::sector_erase_time() const {
    return sc_time((cfg_.timing == Timing::typical ? kTypical : kMaximum).sector_erase_ms, SC_MS);
}
sc_time Sst25vf064c::block_erase_time() const {
    return sc_time((cfg_.timing == Timing::typical ? kTypical : kMaximum).block_erase_ms, SC_MS);
}
sc_time Sst25vf064c::chip_erase_time() const {
    return sc_time((cfg_.timing == Timing::typical ? kTypical : kMaximum).chip_erase_ms, SC_MS);
}

std::uint32_t Sst25vf064c::max_erase_count() const {
    return *std::max_element(erase_counts_.begin(), erase_counts_.end());
}

double Sst25vf064c::current_mA(const sc_time& t) const {
    if (busy(t)) return kWriteMa;
    return selected_ ? kReadMa : kStandbyMa;
}

double Sst25vf064c::charge_mAs(const sc_time& t) const {
    if (t <= last_t_) return charge_mAs_;
    // Piecewise: the BUSY period may end inside (last_t_, t].
    double q = charge_mAs_;
    sc_time from = last_t_;
    if (busy(from)) {
        const sc_time end = std::min(busy_until_, t);
        q += kWriteMa * (end - from).to_seconds();
        from = end;
    }
    if (t > from) q += (selected_ ? kReadMa : kStandbyMa) * (t - from).to_seconds();
    return q;
}

void Sst25vf064c::account(const sc_time& t) {
    charge_mAs_ = charge_mAs(t);
    if (t > last_t_) last_t_ = t;
}

void Sst25vf064c::hazard(const sc_time& t, const std::string& code, std::uint32_t address, const std::string& what,
                         bool warning) {
    ++hazard_count_;
    if (hazards_.size() < 1000) hazards_.push_back({t, code, address, what});
    if (warning)
        diag_.warning(t, name_, code, what);
    else
        diag_.info(t, name_, code, what);
}

// ---- SPI ----------------------------------------------------------------------------------------

void Sst25vf064c::spi_select(const sc_time& t) {
    if (!flip_faults_.empty()) age(t);
    account(t);
    settle(t);
    selected_ = true;
    frame_.clear();
}

double Sst25vf064c::spi_max_clock_hz() const {
    // Read 03h: 33 MHz; High-Speed Read 0Bh and the others: 80 MHz (chips.md 3.2 [C]).
    if (!frame_.empty() && frame_[0] == READ) return 33e6;
    return 80e6;
}

std::uint32_t Sst25vf064c::address() const {
    return (static_cast<std::uint32_t>(frame_[1]) << 16 | static_cast<std::uint32_t>(frame_[2]) << 8 | frame_[3]) &
           (kSize - 1);
}

std::uint8_t Sst25vf064c::spi_exchange(std::uint8_t mosi, const sc_time& t) {
    if (!selected_) return 0xFF;
    // HOLD# low (after EHLD) pauses the serial sequence: the byte is not seen, SO floats.
    if (hold_function_ && pin_low(hold_)) return 0xFF;
    frame_.push_back(mosi);
    const std::size_t n = frame_.size();  // this byte is frame_[n - 1]
    const std::uint8_t op = frame_[0];

    // While BUSY only RDSR is accepted (family datasheet text [F], chips.md 3.3).
    if (busy(t) && op != RDSR) {
        if (n == 1)
            hazard(t, "busy", 0,
                   fmt::format("instruction 0x{:02X} while BUSY (a program or erase runs until t={}): ignored; poll RDSR "
                               "until BUSY = 0 first",
                               op, format_time(busy_until_)));
        frame_[0] = 0x00;  // the rest of this frame is ignored
        return 0xFF;
    }
    switch (op) {
        case RDSR: return n >= 2 ? status(t) : 0xFF;  // repeats while clocked (chips.md 3.2)
        case JEDEC_ID: return n >= 2 && n <= 4 ? kJedec[n - 2] : 0xFF;
        case READ_ID:
        case READ_ID_ALT:
            // 3 address bytes; A0 = 0 gives BFh first, A0 = 1 4Bh first, then alternating
            // (chips.md 3.2 [C]; alternation beyond two bytes UNCONFIRMED).
            if (n <= 4) return 0xFF;
            {
                const bool device_first = frame_[3] & 1;
                const bool device = ((n - 5) % 2 == 0) == device_first;
                return device ? kJedec[2] : kJedec[0];
            }
        case READ:
            // 3 address bytes, then data from the address, incrementing and wrapping at the top.
            if (n <= 4) return 0xFF;
            return mem_[(address() + static_cast<std::uint32_t>(n - 5)) & (kSize - 1)];
        case HS_READ:
            // 3 address bytes and one dummy byte, then data (chips.md 3.2 [C]).
            if (n <= 5) return 0xFF;
            return mem_[(address() + static_cast<std::uint32_t>(n - 6)) & (kSize - 1)];
        case READ_SID:
            // One address byte (0x00-0x1F) and a dummy byte, then the ID (chips.md 3.2 [C]).
            if (n <= 3) return 0xFF;
            return security_id_[(frame_[1] + (n - 4)) & 0x1F];
        case DUAL_OUT_READ:
        case DUAL_IO_READ:
            if (n == 1)
                hazard(t, "unsupported", 0,
                       fmt::format("dual-I/O read 0x{:02X} is not supported by emu's single-line SPI: the data lines "
                                   "read 0xFF",
                                   op));
            return 0xFF;
        default: return 0xFF;  // write-type instructions act on CS# rising (execute)
    }
}

std::uint64_t Sst25vf064c::spi_repeatable(std::uint8_t, std::uint8_t miso, const sc_time& first,
                                          const sc_time& period, std::uint64_t max_n) const {
    // Only RDSR past its opcode: what spi_exchange does for it is push the byte and answer
    // status(t), which changes only when BUSY ends (status() and start_busy).
    if (!selected_ || frame_.size() < 2 || frame_[0] != RDSR) return 0;
    if (hold_function_ && pin_low(hold_)) return 0;
    if (period <= sc_time() || status(first) != miso) return 0;
    if (!busy(first)) return max_n;  // BUSY over: the status stays as it is
    // Exchanges at first + k * period, k = 0..n-1, all before BUSY ends.
    const std::uint64_t left = (busy_until_ - first).value(), per = period.value();
    const std::uint64_t n = (left + per - 1) / per;
    return n < max_n ? n : max_n;
}

void Sst25vf064c::spi_repeat(std::uint8_t mosi, std::uint64_t n) { frame_.insert(frame_.end(), n, mosi); }

void Sst25vf064c::spi_deselect(const sc_time& t) {
    account(t);
    settle(t);
    selected_ = false;
    if (!frame_.empty()) execute(t);
    frame_.clear();
}

// ---- write-type instructions, on CS# rising -------------------------------------------------------

bool Sst25vf064c::writable(std::uint32_t from, std::uint32_t to, const sc_time& t, const char* what) {
    if (!(sr_ & SR_WEL)) {
        hazard(t, "no-wren", from,
               fmt::format("{} at {} without WREN (WEL = 0): ignored. Send WREN (06h) before each program, erase "
                           "and WRSR",
                           what, hex24(from)));
        return false;
    }
    const std::uint32_t p = protected_from();
    if (to > p) {
        hazard(t, "write-protected", from,
               fmt::format("{} at {} inside the block-protected area ({}..0x7FFFFF, BP = {}): ignored. The part "
                           "powers up protected: clear BP3..0 with EWSR/WREN + WRSR 00h first",
                           what, hex24(from), hex24(p), (sr_ & SR_BP_MASK) >> 2));
        sr_ &= static_cast<std::uint8_t>(~SR_WEL);  // the instruction is rejected; WEL resets (UNCONFIRMED)
        return false;
    }
    return true;
}

void Sst25vf064c::start_busy(const sc_time& t, const sc_time& duration, std::uint32_t address, const char* what) {
    account(t);
    busy_until_ = t + duration;
    busy_address_ = address;
    busy_what_ = what;
    if (trace_ && trace_->enabled()) {
        trace_->arg(name_ + ".busy", "operation", what);  // trace.json: the BUSY slice's args
        trace_->arg(name_ + ".busy", "address", fmt::format("0x{:06X}", address));
        trace_->wire(name_ + ".busy", 1, t);
        trace_->wire(name_ + ".busy", 0, busy_until_);
    }
    // WEL is reset on the instruction's *completion* (datasheet status-register table, WEL row:
    // "reset ... upon completion of" Page-Program, Sector-/Block-/Chip-Erase), so RDSR reads
    // BUSY = 1 and WEL = 1 (03h with BP = 0) until the operation ends. SST's app-note driver
    // relies on it: Wait_Busy() loops while RDSR == 03h.
    wel_until_busy_ends_ = true;
}

void Sst25vf064c::erase(std::uint32_t first, std::uint32_t size, const sc_time& t) {
    first &= ~(size - 1);  // the address selects the sector/block that holds it
    const char* what = size == kSector ? "sector erase" : size == 32768 ? "32 KB block erase"
                       : size == 65536 ? "64 KB block erase" : "chip erase";
    if (!writable(first, first + size, t, what)) return;
    const sc_time busy_for =
        size == kSize ? chip_erase_time() : size == kSector ? sector_erase_time() : block_erase_time();
    if (const OpFault* f = erase_faults_.empty() ? nullptr : failing(erase_faults_, t)) {
        fail_op(*f, t, busy_for, first, what);  // flash_erase_fail: nothing erased, not counted
        return;
    }
    std::uint32_t worn_sectors = 0, first_worn = 0;
    for (std::uint32_t s = first / kSector; s < (first + size) / kSector; ++s) {
        // flash_wear_out: a sector past its endurance keeps its programmed bits (chips.md 3.1:
        // 100,000 cycles typical; the scenario sets the limit).
        if (worn(s, t)) {
            if (!worn_sectors++) first_worn = s;
            continue;
        }
        std::fill(mem_.begin() + s * kSector, mem_.begin() + (s + 1) * kSector, 0xFF);
        ++erase_counts_[s];
    }
    if (worn_sectors) {
        const std::string note = fmt::format("{} at {}: {} sector(s) from {} worn out after {} erases: not erased",
                                             what, hex24(first), worn_sectors, hex24(first_worn * kSector), wear_limit_);
        fault_log_->injected(*wear_spec_, t, note);
        hazard(t, "erase-worn", first_worn * kSector, note, false);
    }
    start_busy(t, busy_for, first, what);
    if (on_operation) on_operation(what, 0, t, busy_until_);
}

void Sst25vf064c::execute(const sc_time& t) {
    const std::uint8_t op = frame_[0];
    const std::size_t n = frame_.size();
    // EWSR arms only the instruction right after it: "the WRSR instruction must be executed
    // immediately after the execution of the EWSR instruction" (datasheet, Enable-Write-
    // Status-Register instruction). Any other instruction in between (RDSR included) disarms it.
    if (ewsr_ && op != WRSR && op != EWSR) {
        ewsr_ = false;
        ewsr_lost_to_ = op;
    }
    switch (op) {
        case WREN:
            sr_ |= SR_WEL;
            return;
        case WRDI:
            sr_ &= static_cast<std::uint8_t>(~SR_WEL);
            return;
        case EWSR:
            ewsr_ = true;  // enables the next instruction, if it is WRSR (chips.md 3.2)
            ewsr_lost_to_ = -1;
            return;
        case WRSR: {
            if (n < 2) return;
            // Allowed right after EWSR, or with WEL = 1 (chips.md 3.2 [C]).
            if (!ewsr_ && !(sr_ & SR_WEL)) {
                hazard(t, "no-wren", 0,
                       ewsr_lost_to_ >= 0
                           ? fmt::format("WRSR ignored: EWSR was given, but instruction 0x{:02X} came between them and "
                                         "disarmed it. WRSR must immediately follow EWSR (or WREN)",
                                         ewsr_lost_to_)
                           : std::string("WRSR without EWSR or WREN first: ignored"));
                ewsr_lost_to_ = -1;
                return;
            }
            ewsr_ = false;
            ewsr_lost_to_ = -1;
            // BPL = 1 with WP# low makes BP3..0 and BPL read-only (chips.md 3.3 [C]).
            if ((sr_ & SR_BPL) && pin_low(wp_)) {
                hazard(t, "status-locked", 0, "WRSR while BPL = 1 and WP# is low: the status register is locked, ignored");
                sr_ &= static_cast<std::uint8_t>(~SR_WEL);
                return;
            }
            // Only BP0-BP3 and BPL are writable ("only bits 2, 3, 4, 5, 7", SST driver [C]).
            const std::uint8_t w = SR_BP_MASK | SR_BPL;
            sr_ = static_cast<std::uint8_t>((sr_ & ~w) | (frame_[1] & w));
            sr_ &= static_cast<std::uint8_t>(~SR_WEL);  // WEL clears after WRSR (chips.md 3.2)
            return;
        }
        case PAGE_PROGRAM: {
            if (n < 5) {
                if (n > 1) hazard(t, "short-program", 0, "page program with fewer than 3 address bytes and 1 data byte: ignored");
                return;
            }
            const std::uint32_t a = address();
            const std::uint32_t page = a & ~(kPage - 1);
            const std::size_t count = n - 4;
            if (!writable(page, page + kPage, t, "page program")) return;
            if (const OpFault* f = program_faults_.empty() ? nullptr : failing(program_faults_, t)) {
                fail_op(*f, t, page_program_time(), a, "page program");  // flash_program_fail
                return;
            }
            // The address wraps inside its 256-byte page: bytes past the page end go to its
            // start (chips.md 3.2, standard for page-program parts; UNCONFIRMED sentence).
            if ((a & (kPage - 1)) + count > kPage)
                hazard(t, "page-wrap", a,
                       fmt::format("page program of {} bytes at {} crosses the end of its 256-byte page: the last "
                                   "{} bytes wrap to {} and overwrite the start of the same page. Split writes at "
                                   "page boundaries",
                                   count, hex24(a), (a & (kPage - 1)) + count - kPage, hex24(page)));
            if (count > kPage)
                hazard(t, "page-overflow", a,
                       fmt::format("page program of {} bytes: more than 256, only the last 256 are programmed", count));
            bool unerased = false;
            const std::size_t skip = count > kPage ? count - kPage : 0;  // only the last 256 count
            for (std::size_t i = skip; i < count; ++i) {
                const std::uint32_t addr = page | ((a + static_cast<std::uint32_t>(i)) & (kPage - 1));
                const std::uint8_t d = frame_[4 + i];
                // Program only clears bits: a 1 over a 0 stays 0 (NOR flash; erase sets 0xFF).
                if (d & ~mem_[addr]) unerased = true;
                mem_[addr] &= d;
            }
            if (unerased)
                hazard(t, "program-unerased", a,
                       fmt::format("page program at {} writes 1s over programmed 0s: those bits stay 0 (program only "
                                   "clears bits). Erase the sector first",
                                   hex24(a)));
            ++page_programs_;
            start_busy(t, page_program_time(), a, "page program");
            if (on_operation) on_operation("page program", count, t, busy_until_);
            return;
        }
        case SECTOR_ERASE:
            if (n >= 4) erase(address(), kSector, t);
            return;
        case BLOCK_ERASE_32K:
            if (n >= 4) erase(address(), 32768, t);
            return;
        case BLOCK_ERASE_64K:
            if (n >= 4) erase(address(), 65536, t);
            return;
        case CHIP_ERASE:
        case CHIP_ERASE_ALT:
            erase(0, kSize, t);
            return;
        case EHLD:
            hold_function_ = true;  // the RST#/HOLD# pin becomes HOLD# (chips.md 3.2)
            return;
        case PROGRAM_SID: {
            // Address >= 08h (user area 08h-1Fh), then data; WEL needed; locked by 85h (chips.md 3.2).
            if (n < 3) return;
            if (sr_ & SR_SEC) {
                hazard(t, "sid-locked", 0, "program security ID after lockout (SEC = 1): ignored");
                return;
            }
            if (!writable(0, 0, t, "program security ID")) return;
            for (std::size_t i = 2; i < n; ++i) {
                const std::size_t at = (frame_[1] + (i - 2)) & 0x1F;
                if (at < 8) continue;  // the factory-unique part is not writable
                security_id_[at] &= frame_[i];
            }
            start_busy(t, page_program_time(), frame_[1], "security ID program");  // assumed like a page program (UNCONFIRMED)
            return;
        }
        case LOCKOUT_SID:
            if (!writable(0, 0, t, "lockout security ID")) return;
            sr_ |= SR_SEC;
            start_busy(t, page_program_time(), 0, "security ID lockout");  // assumed (UNCONFIRMED)
            return;
        case DUAL_PAGE_PROGRAM:
            hazard(t, "unsupported", 0, "dual-input page program (A2h) is not supported by emu's single-line SPI: ignored");
            return;
        case RDSR: case JEDEC_ID: case READ_ID: case READ_ID_ALT: case READ: case HS_READ: case READ_SID:
        case DUAL_OUT_READ: case DUAL_IO_READ: case 0x00:
            return;  // reads end with CS#; 0x00 marks a frame ignored while BUSY
        default:
            hazard(t, "unknown-instruction", 0, fmt::format("instruction 0x{:02X} is not an SST25VF064C instruction: ignored", op));
            return;
    }
}

// ---- image files ------------------------------------------------------------------------------------

void Sst25vf064c::save(const std::string& path) const {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(mem_.data()), static_cast<std::streamsize>(mem_.size()));
    if (!f) throw std::runtime_error(fmt::format("{}: cannot write the flash image", path));
}

void Sst25vf064c::load(const std::string& path) {
    std::ifstream f(path, std::ios::binary | std::ios::ate);
    if (!f) throw std::runtime_error(fmt::format("{}: cannot open the flash image", path));
    const auto size = static_cast<std::uint64_t>(f.tellg());
    if (size != kSize)
        throw std::runtime_error(fmt::format("{}: a flash image is exactly {} bytes (8 MiB), this file has {}", path,
                                             kSize, size));
    f.seekg(0);
    f.read(reinterpret_cast<char*>(mem_.data()), kSize);
}

}  // namespace emu::chips
