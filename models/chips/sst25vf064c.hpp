// SST25VF064C: 64 Mbit (8 MiB) SPI NOR flash (SST/Microchip; facts in chips.md section 3 and
// docs/research/sst25vf064c-facts.md, each cited at the code that uses it).
//
// Notes (what this model simplifies):
// - Byte level: the SPI master exchanges whole bytes (models/core/spi.hpp), so every CS#
//   rising edge is at a byte boundary. The rule "a write-type instruction executes on CS#
//   rising, at a byte boundary" is modelled as "on CS# rising"; a CS# raised in the middle of
//   a byte cannot happen on this bus.
// - Program and erase take effect in the array at once; the array cannot be read while BUSY
//   (only RDSR is accepted), so nobody can tell. BUSY is computed from the time: no kernel
//   events at all. WEL stays 1 while BUSY and resets when the operation completes (RDSR reads
//   03h with BP = 0, which SST's app-note Wait_Busy() polls for).
// - EWSR arms only the instruction that follows it: any other instruction before the WRSR
//   disarms it (the WRSR is then refused, no-wren, naming the instruction in between).
// - Dual-I/O instructions (3Bh, BBh, A2h) are recognised, reported as not supported here, and
//   ignored (emu's SPI has one data line each way).
// - The RST#/HOLD# pin: HOLD# function only after EHLD (AAh); as RST# (the default function)
//   driving it low resets the instruction decoder and the status register's volatile bits
//   (an operation in progress is not aborted: UNCONFIRMED).
// - Supply current: standby, read (while selected) and write (while BUSY) currents, summed
//   into charge_mAs(); the write current is assumed (see the Currents table in the .cpp).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <systemc>

#include "models/core/diagnostics.hpp"
#include "models/core/fault.hpp"
#include "models/core/net.hpp"
#include "models/core/rng.hpp"
#include "models/core/spi.hpp"
#include "models/core/trace.hpp"

namespace emu::chips {

class Sst25vf064c : public SpiTarget {
public:
    static constexpr std::uint32_t kSize = 8u * 1024 * 1024;  // 8,388,608 bytes (chips.md 3.1)
    static constexpr std::uint32_t kPage = 256;
    static constexpr std::uint32_t kSector = 4096;              // 2048 sectors
    static constexpr std::uint8_t kJedec[3] = {0xBF, 0x25, 0x4B};

    enum class Timing { typical, maximum };
    struct Config {
        Timing timing = Timing::typical;  // busy times: datasheet typical or maximum
        std::uint64_t unique_id = 0;      // the 64-bit factory-programmed security ID
    };

    // Status register bits (chips.md 3.3, SST reference driver WRSR comment [C]).
    static constexpr std::uint8_t SR_BUSY = 0x01, SR_WEL = 0x02, SR_BP_MASK = 0x3C, SR_SEC = 0x40, SR_BPL = 0x80;

    // A firmware hazard the flash saw (also reported to Diagnostics); summary.json lists them.
    struct Hazard {
        sc_core::sc_time t;
        std::string code;  // page-wrap, program-unerased, no-wren, write-protected, busy, ...
        std::uint32_t address;
        std::string what;
    };

    Sst25vf064c(std::string name, Diagnostics& diag, Config cfg, Trace* trace = nullptr);
    Sst25vf064c(std::string name, Diagnostics& diag);  // Config{} (GCC cannot default a nested aggregate here)

    // Optional pins: WP# (low + BPL = 1 locks BP and BPL) and RST#/HOLD#. Unconnected pins
    // read high (not asserted), as with the board's pull-ups.
    void connect_wp(Net* wp) { wp_ = wp; }
    void connect_hold(Net* hold);
    // The supply came back at t after a dropout: the volatile state starts over (status
    // register protected as at power-up, WEL = 0, EWSR and EHLD forgotten, no frame in
    // progress). The array keeps its data. A program or erase still BUSY when power went is
    // reported (power-lost-busy): on silicon its bytes are undefined; here they keep the
    // values the operation gave them.
    void power_cycle(const sc_core::sc_time& lost_at, const sc_core::sc_time& back_at);
    // Told when a page program or an erase starts (what: "page program", "sector erase",
    // "chip erase", ...; bytes: the page program's count, 0 for an erase; [start, end): BUSY),
    // after its bytes have changed: the board's power_cut fault counts them (supply_faults.cpp).
    std::function<void(const char* what, std::size_t bytes, const sc_core::sc_time& start, const sc_core::sc_time& end)>
        on_operation;

    // Faults (docs/scenarios.md "Faults", tools/emu/fault_kinds.cpp; sst25vf064c_faults.cpp):
    // flash_program_fail, flash_erase_fail (mode busy_stuck or bits_unchanged, every n-th
    // operation in the window), flash_bit_flips (a Poisson process over the array's bits),
    // flash_wear_out (a sector erased `erases` times no longer erases).
    void add_fault(const FaultSpec& f, FaultLog& log);
    // Applies the bit flips due by t (called at every CS# fall and by the board, so the image
    // a reader sees at t holds every flip up to t).
    void age(const sc_core::sc_time& t);
    struct Flip {
        sc_core::sc_time t;
        std::uint32_t address;
        std::uint8_t bit;
    };
    const std::vector<Flip>& flips() const { return flips_; }  // every flip applied, in order

    // SpiTarget
    std::string spi_name() const override { return name_; }
    void spi_select(const sc_core::sc_time& t) override;
    std::uint8_t spi_exchange(std::uint8_t mosi, const sc_core::sc_time& t) override;
    // RDSR clocked on while CS# stays low repeats the status (chips.md 3.2): the firmware's
    // BUSY wait (sst25_wait_ready) clocks it hundreds of times per page program. Those bytes
    // answer the same until BUSY ends, so the master may apply them in one step.
    std::uint64_t spi_repeatable(std::uint8_t mosi, std::uint8_t miso, const sc_core::sc_time& first,
                                 const sc_core::sc_time& period, std::uint64_t max_n) const override;
    void spi_repeat(std::uint8_t mosi, std::uint64_t n) override;
    void spi_deselect(const sc_core::sc_time& t) override;
    double spi_max_clock_hz() const override;

    // The array and its history.
    const std::vector<std::uint8_t>& image() const { return mem_; }
    std::vector<std::uint8_t>& image() { return mem_; }
    void save(const std::string& path) const;  // exactly kSize bytes
    void load(const std::string& path);        // throws std::runtime_error naming the file
    std::uint32_t erase_count(std::uint32_t sector) const { return erase_counts_.at(sector); }
    std::uint32_t max_erase_count() const;
    const std::vector<Hazard>& hazards() const { return hazards_; }
    std::uint64_t hazard_count() const { return hazard_count_; }
    // Page programs that ran (not those refused: write-protected, no WREN, busy, failed by a fault).
    std::uint64_t page_programs() const { return page_programs_; }

    std::uint8_t status(const sc_core::sc_time& t) const;  // as RDSR would read it at t
    bool busy(const sc_core::sc_time& t) const { return t < busy_until_; }
    sc_core::sc_time busy_until() const { return busy_until_; }
    // Protected range [first, kSize) for the current BP bits (empty: first == kSize).
    std::uint32_t protected_from() const;

    // Supply charge drawn from power-up to t, in mA·s, and the current at t in mA.
    double charge_mAs(const sc_core::sc_time& t) const;
    double current_mA(const sc_core::sc_time& t) const;

    // Busy times in force (Config::timing), for tests and docs.
    sc_core::sc_time page_program_time() const;
    sc_core::sc_time sector_erase_time() const;
    sc_core::sc_time block_erase_time() const;
    sc_core::sc_time chip_erase_time() const;

private:
    void execute(const sc_core::sc_time& t);  // on CS# rising: write-type instructions
    void hazard(const sc_core::sc_time& t, const std::string& code, std::uint32_t address, const std::string& what,
                bool warning = true);
    bool writable(std::uint32_t from, std::uint32_t to, const sc_core::sc_time& t, const char* what);
    // A program/erase starts: BUSY until t + duration, WEL reset when it ends; address and
    // what name it in a power-lost-busy hazard.
    void start_busy(const sc_core::sc_time& t, const sc_core::sc_time& duration, std::uint32_t address,
                    const char* what);
    void settle(const sc_core::sc_time& t);  // the operation ended by t: WEL reset
    void erase(std::uint32_t first, std::uint32_t size, const sc_core::sc_time& t);
    std::uint32_t address() const;  // bytes 1..3 of the instruction, MSB first
    bool pin_low(const Net* n) const { return n && n->level() == 0; }
    void account(const sc_core::sc_time& t);  // close the current-draw interval up to t
    // Faults: the failing operation (a program or an erase at t), or nullptr.
    struct OpFault {
        const FaultSpec* spec;
        bool stuck;  // busy_stuck: BUSY until the window ends; else bits_unchanged
        std::uint64_t every, seen;
    };
    const OpFault* failing(std::vector<OpFault>& faults, const sc_core::sc_time& t);
    // Starts the failed operation's BUSY time (its normal one, or stuck to the window's end).
    void fail_op(const OpFault& f, const sc_core::sc_time& t, const sc_core::sc_time& normal, std::uint32_t address,
                 const char* what);
    // flash_wear_out: the sector has had its erases, and the fault's window covers t.
    bool worn(std::uint32_t sector, const sc_core::sc_time& t) const {
        return wear_limit_ && erase_counts_[sector] >= wear_limit_ && wear_spec_->covers(t.to_seconds());
    }

    std::string name_;
    Diagnostics& diag_;
    Config cfg_;
    Trace* trace_;
    Net* wp_ = nullptr;
    Net* hold_ = nullptr;

    std::vector<std::uint8_t> mem_;
    std::vector<std::uint32_t> erase_counts_;
    std::array<std::uint8_t, 32> security_id_{};
    std::uint8_t sr_;               // BP, SEC, BPL, WEL (BUSY is computed)
    bool ewsr_ = false;             // EWSR was the last instruction: a WRSR now is allowed
    int ewsr_lost_to_ = -1;         // the instruction that disarmed EWSR before a WRSR (-1: none)
    bool wel_until_busy_ends_ = false;  // WEL resets when BUSY ends
    std::uint32_t busy_address_ = 0;    // what the BUSY operation is writing
    const char* busy_what_ = "program or erase";
    bool hold_function_ = false;    // EHLD executed: the pin is HOLD#, not RST#
    sc_core::sc_time busy_until_;

    // The instruction being received in the current CS# frame.
    bool selected_ = false;
    std::vector<std::uint8_t> frame_;  // every byte received since CS# fell
    std::uint8_t read_id_toggle_ = 0;

    std::vector<Hazard> hazards_;
    std::uint64_t hazard_count_ = 0;
    std::uint64_t page_programs_ = 0;

    FaultLog* fault_log_ = nullptr;
    std::vector<OpFault> program_faults_, erase_faults_;
    struct FlipFault {
        const FaultSpec* spec;
        Rng rng;
        double flips_per_s;   // rate_per_bit_per_s x the array's bits
        sc_core::sc_time next;  // the next flip
        std::uint32_t from, bytes;  // the area that flips: [from, from + bytes)
    };
    std::vector<FlipFault> flip_faults_;
    std::vector<Flip> flips_;
    const FaultSpec* wear_spec_ = nullptr;
    std::uint32_t wear_limit_ = 0;  // 0: no wear-out

    // Charge bookkeeping: the current in force since last_t_.
    mutable double charge_mAs_ = 0;
    sc_core::sc_time last_t_;
};

}  // namespace emu::chips
