// PIC24F SPI module (SPI1/SPI2) in master mode: SPIxSTAT, SPIxCON1, SPIxCON2, SPIxBUF;
// standard (one-word TXB/RXB) and enhanced (8-deep FIFO) buffer modes; SPIx event and SPFx
// error interrupts; pins through PPS (DS39940 section 14 / PIC24F FRM section 23, SPI; bit
// meanings as in chips.md 4.5 and research/pic24-facts.md item 5).
//
// The module computes when the word in its shift register completes and schedules one event
// for that instant; at it the word's bytes reach the SpiBus on the net the SCK pin is on, the
// answer goes to the receive buffer and the interrupt flag is raised. Nothing ticks per bit.
//
// What the board / a chip model can ask of the master (SpiBus does not expose its targets, so
// the master cannot call SpiTarget::spi_supports_mode itself): spi_mode() and sck_hz() of the
// configuration in effect, e.g. to check them against the flash's modes 0/3 and its maximum
// clock at each select.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <functional>
#include <string>

#include <systemc>

#include "context.hpp"
#include "models/core/net.hpp"
#include "models/core/spi.hpp"

namespace emu::mcu {

class SpiMaster : public sc_core::sc_module, public Peripheral, public CpuStepped {
public:
    SC_HAS_PROCESS(SpiMaster);
    // module: 1 (SPI1, SFRs at 0x0240) or 2 (SPI2, SFRs at 0x0260).
    SpiMaster(sc_core::sc_module_name name, Context& ctx, int module);

    // SPI mode 0..3 (CPOL = CKP, CPHA = !CKE) of the current SPIxCON1 setting.
    int spi_mode() const;
    // SCK frequency of the current SPIxCON1 prescalers at the current Fcy.
    double sck_hz() const;
    // Duration of one word (8 or 16 SCK periods) at the current setting.
    sc_core::sc_time word_time() const;
    bool enabled() const { return stat_->value & 0x8000; }  // SPIxSTAT.SPIEN (b15)
    // A word is in the shift register (being shifted, or frozen by Sleep / Idle).
    bool busy() const { return shifting_; }
    // Words completed since reset (each MODE16 word counts once).
    std::uint64_t words_done() const { return words_done_; }
    const std::string& label() const { return label_; }  // "SPI1"

    void reset(const sc_core::sc_time& t) override;
    void power_changed(PowerMode m, const sc_core::sc_time& t) override;

    // CpuStepped: the word in the shift register completes at sr_end_, a function of the
    // write time and the prescalers (8/16 SCK periods, FRM section 23); its exchange with the
    // target is a synchronous call and chip select is a pin the CPU itself drives, so the CPU
    // can complete it at an instruction boundary instead of a kernel event.
    sc_core::sc_time next_step() const override {
        return shifting_ && !frozen_ ? sr_end_ : kNoStep;
    }
    void step(const sc_core::sc_time& t) override { advance(t); }
    void set_kernel_steps(bool on) override;
    // A polled loop of one word per period (write SPIxBUF, poll SPIxSTAT, read SPIxBUF), e.g.
    // the SST25 BUSY wait: repeated in one step when the target answers it the same
    // (SpiTarget::spi_repeatable).
    bool owns_sfr(std::uint16_t address) const override;
    bool repeats_loops() const override { return true; }
    // repeat_loop takes only loops of one word per period, each word the same out and in: with
    // the last two words different, no loop found from here on could start before the next
    // word (the page-program and read bytes of the logger, where the CPU's loop history was
    // 8 % of a walk tick).
    bool loop_possible() const override { return last_words_alike_; }
    std::uint64_t repeat_loop(const LoopAccess* loop, int n_accesses, const sc_core::sc_time& period,
                              std::uint64_t max_n) override;

    // Hard-wired per module: SFR addresses, IRQs, PPS function codes (spi_master.cpp).
    struct Wiring;

private:

    void on_stat_write(std::uint16_t old, const sc_core::sc_time& t);
    void on_con1_write(std::uint16_t old, const sc_core::sc_time& t);
    void on_con2_write(std::uint16_t old, const sc_core::sc_time& t);
    void on_buf_write(const sc_core::sc_time& t);
    std::uint16_t on_buf_read(const sc_core::sc_time& t);

    void check_config(const sc_core::sc_time& t);
    void clock_check(const sc_core::sc_time& t);
    void enable(const sc_core::sc_time& t);
    void disable(const sc_core::sc_time& t);
    // Completes every word whose last bit is due at or before t (the CPU may ask at a time the
    // kernel has not reached yet), then reschedules the completion event.
    void advance(const sc_core::sc_time& t);
    void complete_word(const sc_core::sc_time& t_end);
    void start_next(const sc_core::sc_time& t);
    void schedule();
    void completion_process();
    // Whether the clock runs at t's power state (Sleep stops Fcy; Idle stops it if SPISIDL).
    bool clock_running() const;
    void freeze(const sc_core::sc_time& t, const char* why);
    void thaw(const sc_core::sc_time& t);

    std::uint16_t exchange_word(std::uint16_t out, bool mode16, const sc_core::sc_time& t_start,
                                const sc_core::sc_time& t_end);
    void drive_sck_idle(const sc_core::sc_time& t);
    void update_stat();
    void sisel_event(int code, const sc_core::sc_time& t);
    bool enhanced() const { return con2_->value & 0x0001; }  // SPIxCON2.SPIBEN (b0)
    double compute_sck_hz() const;
    // sck_hz() and word_time() for the SPIxCON1 value and Fcy they were computed for.
    struct ClockCache {
        bool valid = false;
        std::uint16_t con1 = 0;
        double fcy_hz = 0, sck_hz = 0;
        sc_core::sc_time word;
    };
    mutable ClockCache clk_cache_;
    std::size_t tx_capacity() const { return enhanced() ? kFifoDepth : 1; }
    std::size_t rx_capacity() const { return enhanced() ? kFifoDepth : 1; }

    // A condition reported once when it appears; re-armed when it goes away.
    // Where a word goes: resolved from CON1 and the PPS mapping, cached between changes.
    struct Route {
        bool valid = false;
        std::uint64_t generation = 0;
        std::uint16_t con1 = 0;
        SpiBus* bus = nullptr;  // nullptr: the word reaches nothing
        bool mosi_ok = false, miso_ok = false;
    };
    Route resolve_route(std::uint16_t none, const sc_core::sc_time& t_end);
    Route route_;
    // The message is any callable, called only when reported: not a std::function, whose
    // construction from a lambda with several captures allocated on the heap for every word.
    template <class Message>
    void condition(int id, bool present, const sc_core::sc_time& t, const char* code, const Message& message) {
        const std::uint32_t bit = 1u << id;
        if (!present) {
            reported_ &= ~bit;
            return;
        }
        if (reported_ & bit) return;
        reported_ |= bit;
        report(t, code, message());  // formatted only when reported: this runs per word
    }
    void report(const sc_core::sc_time& t, const char* code, const std::string& message);

    // Enhanced buffer depth: 8 words each way (research item 5: STILL-UNCONFIRMED).
    static constexpr std::size_t kFifoDepth = 8;

    Context& ctx_;
    const Wiring& w_;
    const std::string label_;
    Sfr* stat_ = nullptr;
    Sfr* con1_ = nullptr;
    Sfr* con2_ = nullptr;
    Sfr* buf_ = nullptr;

    // A buffer of at most kFifoDepth words (a write beyond tx_capacity() / a word beyond
    // rx_capacity() is refused before push_back), as a ring: std::deque's push and pop were a
    // tenth of an SPI byte's host cost.
    class WordFifo {
    public:
        bool empty() const { return n_ == 0; }
        std::size_t size() const { return n_; }
        std::uint16_t front() const { return w_[head_]; }
        void push_back(std::uint16_t v) {
            if (n_ == kFifoDepth) throw std::logic_error("SpiMaster: word buffer overrun");
            w_[(head_ + n_++) % kFifoDepth] = v;
        }
        void pop_front() {
            head_ = (head_ + 1) % kFifoDepth;
            --n_;
        }
        void clear() { head_ = n_ = 0; }

    private:
        std::uint16_t w_[kFifoDepth] = {};
        std::size_t head_ = 0, n_ = 0;
    };
    WordFifo tx_;  // TXB (standard) or TX FIFO (enhanced)
    WordFifo rx_;  // RXB (standard) or RX FIFO (enhanced)
    std::uint16_t last_rx_ = 0;     // what SPIxBUF reads when nothing is buffered

    bool shifting_ = false;
    std::uint16_t sr_word_ = 0;
    bool sr_mode16_ = false;
    sc_core::sc_time sr_start_, sr_end_;
    bool frozen_ = false;
    sc_core::sc_time frozen_left_;  // remaining shift time while the clock is stopped
    std::uint64_t words_done_ = 0;
    // The last word completed: when, what went out (after DISSDO / routing) and what came in.
    sc_core::sc_time last_word_end_;
    std::uint16_t last_word_out_ = 0, last_word_in_ = 0;
    bool last_words_alike_ = false;  // the last word went out and came in as the one before
    PowerMode power_ = PowerMode::run;

    TimedEvent completion_;
    bool kernel_steps_ = true;  // see CpuStepped: false while the CPU steps the module
    std::uint32_t reported_ = 0;  // bit per condition id
};

}  // namespace emu::mcu
