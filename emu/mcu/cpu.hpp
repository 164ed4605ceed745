// The PIC24 CPU as the firmware sees it: the firmware's main() runs natively in one SystemC
// thread; each SFR access, intrinsic and CYCLES() annotation is an instruction boundary where
// time is charged and interrupts are taken (DESIGN.md, Time).
//
// Notes (what this model simplifies):
// - Native code costs no time by itself. An SFR access costs 1 Tcy (MOV/BSET/BCLR to a file
//   register are 1-cycle instructions, research/pic24-facts.md item 9); everything else the
//   firmware computes costs what its CYCLES(n) annotations say. Interrupt entry: the first ISR
//   instruction runs in the 5th cycle counted from the interrupted instruction's own cycle,
//   i.e. 3 Tcy after the access that ends it (FRM DS39707A 8.3.1, CONFIRMED); RETFIE 3 Tcy
//   (FAMILY). Wake from Sleep waits TVREG (10 us assumed, UNCONFIRMED) unless RCON.VREGS = 1.
// - Interrupts are recognised only at instruction boundaries the emulator sees (SFR accesses,
//   intrinsics, CYCLES). A busy loop on a C variable with none of these never sees its ISR:
//   put CYCLES(1) or NOP() in it.
// - The CPU runs ahead of the kernel on local time and synchronises when an event is due
//   before its local time. A loop reading the same SFR from the same call site (return address) and seeing the same value is
//   fast-forwarded to the next event (in whole loop periods, so the phase is exact); the loop
//   body's own C side effects are not multiplied (a counting timeout loop times out later
//   than on silicon: use a timer).
// - Traps (address error, stack error, math error) are reported, not vectored.
// - Watchdog (DS39940 section 26.4, wdt in cpu.cpp): its LPRC runs at its nominal 31 kHz
//   exactly (the datasheet's tolerance is not modelled); the windowed mode (WINDIS = 0) is not
//   modelled. The CONFIG1 word is the firmware's emu_config1 (mcu.h CONFIG1()); a module that
//   gives none runs with FWDTEN = 0 (every configuration seen in real GB004 code, chips.md 4.1),
//   not with the erased word's FWDTEN = 1.
#pragma once

#include <setjmp.h>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <systemc>

#include "context.hpp"
#include "firmware_module.hpp"
#include "intc.hpp"

namespace emu::mcu {

enum class ResetKind { power_on, software, mclr, brown_out, watchdog };

class Cpu : public sc_core::sc_module {
public:
    SC_HAS_PROCESS(Cpu);
    Cpu(sc_core::sc_module_name name, Context& ctx, std::string firmware_path);
    ~Cpu() override;

    // CPU local time: the kernel's time plus how far the firmware has run ahead.
    // (now_ is the kernel time when this thread last resumed: it cannot change while the
    // firmware runs, and sc_time_stamp() is a library call on the hottest path.)
    sc_core::sc_time local_time() const { return now_ + offset_; }
    PowerMode power() const { return ctx_.power; }
    int ipl() const;  // SR.IPL<2:0> with CORCON.IPL3

    // Called by the platform.
    std::function<void(ResetKind, const sc_core::sc_time&)> on_reset;       // reset every peripheral
    std::function<void(PowerMode, const sc_core::sc_time&)> on_power;       // tell peripherals
    std::function<void(std::uint8_t, const sc_core::sc_time&)> on_osccon_low;   // Osc::write_low_byte
    std::function<void(std::uint8_t, const sc_core::sc_time&)> on_osccon_high;
    // An external reset (MCLR, brown-out): taken at the next instruction boundary.
    // With release_at later than the reset, the device stays in reset until then (the supply
    // is gone: no instruction runs, no current is counted) and starts from the reset vector.
    void request_reset(ResetKind kind, const sc_core::sc_time& release_at = sc_core::SC_ZERO_TIME);

    struct IsrStats {
        std::uint64_t count = 0;
        sc_core::sc_time first;  // entry of the first one
        // Entry of the first one after each start (power-on, then each reset that was followed
        // by one), in time order: where a restarted firmware's time base begins.
        std::vector<sc_core::sc_time> first_per_start;
        std::uint64_t start = 0;  // Stats::resets when the last one ran
        sc_core::sc_time total, max;  // inclusive of nested ISRs
        // Latency: request pending and enabled (Intc::pending_since) -> first ISR instruction,
        // so it includes the 3-Tcy entry, a wake from Sleep, a DISI window and any ISR of
        // equal or higher priority that kept it waiting.
        sc_core::sc_time total_latency, max_latency;
    };
    struct Stats {
        std::map<std::string, IsrStats> isr;  // by vector short name ("T1"), ordered
        sc_core::sc_time sleep, idle;
        std::uint64_t sfr_accesses = 0, fast_forwards = 0, syncs = 0, wakeups = 0, resets = 0;
        std::uint64_t wdt_resets = 0, wdt_wakeups = 0;  // watchdog time-outs awake / in Sleep or Idle
        int max_nesting = 0;
        bool crashed = false, halted = false;
        std::string crash;  // what happened, for the summary
    };
    Stats stats() const;  // a copy, with a Sleep/Idle still in progress counted up to now
    // Only the Sleep and Idle totals (as stats() counts them), without copying the ISR table:
    // the supply model asks for them several times per 50 ms.
    struct PowerTimes {
        sc_core::sc_time sleep, idle;
    };
    PowerTimes power_times() const;
    const FirmwareModule& firmware() const { return *fw_; }
    // To set its parameters (FirmwareModule::set_params) before the simulation starts.
    FirmwareModule& firmware() { return *fw_; }

    // The host API entry points (emu_host_api.h); public for the C trampolines.
    std::uint16_t api_read(std::uint16_t address, const void* site = nullptr);
    void api_write(std::uint16_t address, std::uint16_t value, std::uint16_t mask);
    void api_pwrsav(int mode);
    void api_disi(std::uint16_t cycles);
    void api_cycles(std::uint32_t count);
    [[noreturn]] void api_reset();
    void api_osccon(bool high, std::uint8_t value);
    void api_clrwdt();

    // Watchdog: the CONFIG1 word in force and the time-out period it and FWPSA/WDTPS give.
    std::uint16_t config1() const { return config1_; }
    sc_core::sc_time wdt_period() const { return wdt_period_; }
    // A firmware hang (the firmware_hang fault): from `at`, at the next instruction boundary in
    // main code (in_isr false) or at the entry of the next ISR (true), the CPU stops returning to
    // the firmware and spins, taking interrupts above its IPL, until a reset (the watchdog's,
    // or a power cycle). on_hang is told when it starts. Hangs are taken in the order armed.
    void arm_hang(const sc_core::sc_time& at, bool in_isr, std::function<void(const sc_core::sc_time&)> on_hang);

    // Crash handling (signal handler -> here).
    void crashed(int signal);
    sigjmp_buf* crash_point() { return in_firmware_ ? &crash_jmp_ : nullptr; }

    // Hang watchdog (cpu.cpp): firmware code running without touching the MCU.
    bool running_native() const { return in_firmware_ && !in_kernel_; }
    std::uint64_t progress() const { return local_time().value() + stats_.sfr_accesses; }
    double hang_timeout_s() const { return hang_timeout_s_; }
    void set_hang_timeout(double seconds) { hang_timeout_s_ = seconds; }

    // The host-side shortcuts that give the same outputs as doing every step (docs/
    // performance.md, "Switching the fast paths off"): CPU-stepped peripherals and the loop
    // skip. On by default; EMU_FAST_PATHS=0 in the environment turns them off, so that a test
    // can compare every output file of both.
    bool fast_paths() const { return fast_paths_; }
    void set_fast_paths(bool on) { fast_paths_ = on; }
    // The run ends on a kernel event (emu run: RunControl's sc_stop), not at the end of a
    // bounded sc_start: then the CPU, which syncs before every kernel event, may use a long
    // quantum (cpu.cpp, long_quantum). A bounded sc_start stops the kernel between events, so
    // where the CPU is suspended depends on the quantum. Set before the run starts.
    void set_ends_on_kernel_event(bool on) { ends_on_kernel_event_ = on; }
    std::uint64_t loops_skipped() const { return loops_skipped_; }  // periods skipped in all
    // CPU-stepped steps run by a sleeping or idle CPU without the kernel (wait_for_wake_locally).
    std::uint64_t idle_steps() const { return idle_steps_; }

private:
    struct ResetRequest {};  // thrown through the firmware's frames back to thread()

    void thread();
    void run_firmware();
    // Integer picoseconds: sc_time * double goes through a rounding conversion each time.
    sc_core::sc_time cycles_time(std::uint64_t n) const {
        return n < kCycleTable ? cycle_table_[n] : sc_core::sc_time::from_value(tcy_.value() * n);
    }
    static constexpr std::uint64_t kCycleTable = 16;
    sc_core::sc_time cycle_table_[kCycleTable];  // 0..15 Tcy, the costs of single instructions
    sc_core::sc_time now_;                       // see local_time()
    void resumed() {  // after every wait(): the kernel ran
        in_kernel_ = false;
        // sc_stop() in this instant (the run's end, RunControl): SystemC still resumes the
        // processes due in the current delta, and a CPU resumed so would run on ahead on its
        // local time, past the end, with no kernel to stop it (it did: a poll that met the end
        // exactly at a loop point sent 100 ms of UART characters after it). Nothing follows.
        if (sc_core::sc_get_curr_simcontext()->sim_status() == sc_core::SC_SIM_USER_STOP) stop_here();
        now_ = sc_core::sc_time_stamp();
        pending_cache_.valid = false;
        steps_valid_ = false;
    }
    [[noreturn]] void stop_here();  // the run has ended: wait for nothing, for ever
    void charge(std::uint64_t cycles) { offset_ += cycles_time(cycles); }
    void sync();
    // Inline: it runs at every SFR access (cpu.cpp, instruction_boundary).
    void sync_if_due() {
        // Also at each quantum: a loop with no SFR traffic must still let the kernel reach the
        // end of the run (DESIGN.md, Time: "a quantum boundary").
        if (!ctx_.cpu_stepped.empty()) {
            // step_peripherals' own first test: at most boundaries no step is due yet.
            sc_core::sc_time at;
            if (earliest_peripheral(at) && at <= local_time()) step_peripherals();
        }
        if (offset_ >= quantum_ || time_to_pending_activity() <= offset_) sync();
    }
    // Peripherals the CPU steps itself (context.hpp, CpuStepped).
    sc_core::sc_time next_peripheral_step() const;  // absolute; sc_max_time() if none
    // A word, frame or bus event still in progress on any of them, CPU- or kernel-stepped:
    // a poll on its status at the run's end is waiting for it, not stuck.
    bool peripheral_step_pending() const;
    std::vector<CpuStepped*> stepped_all_;  // ctx_.cpu_stepped as registered
    // The CPU-stepped peripheral due first and when (never_ and nullptr if none).
    CpuStepped* earliest_peripheral(sc_core::sc_time& at) const {
        if (steps_valid_ && min_valid_) {  // the common case, inline: asked at every boundary
            at = min_at_;
            return min_index_ < next_steps_.size() ? ctx_.cpu_stepped[min_index_] : nullptr;
        }
        return earliest_peripheral_slow(at);
    }
    CpuStepped* earliest_peripheral_slow(sc_core::sc_time& at) const;
    void step_peripherals();  // runs the steps due before the kernel's next activity
    void hand_to_kernel(const sc_core::sc_time& until);  // before waiting in the kernel
    void take_back();                                     // after it
    std::vector<CpuStepped*> handed_;
    // Each CPU-stepped peripheral's next step, asked several times per access: it changes only
    // in an access to the peripheral's own registers (owns_sfr), its step, a power change, a
    // reset or while the kernel runs (resumed()); each of those refreshes it (refresh_steps).
    mutable std::vector<sc_core::sc_time> next_steps_;  // by index in ctx_.cpu_stepped
    mutable bool steps_valid_ = false;                  // false: refresh all before use
    mutable bool min_valid_ = false;                    // min_at_/min_index_ are the earliest
    mutable sc_core::sc_time min_at_;
    mutable std::size_t min_index_ = 0;
    void refresh_step(std::size_t i) const {
        const sc_core::sc_time t = ctx_.cpu_stepped[i]->next_step();
        if (t == next_steps_[i]) return;
        next_steps_[i] = t;
        if (!min_valid_) return;
        // Kept exact without a scan where the answer is known: the earliest is the lowest
        // index among the smallest times (what earliest_peripheral_slow finds). An entry
        // that becomes earlier than the minimum, or as early at a lower index, is the new
        // one; the minimum's own entry moving later needs the scan; any other change leaves
        // the minimum as it is.
        if (t < min_at_ || (t == min_at_ && i < min_index_)) {
            min_at_ = t;
            min_index_ = i;
        } else if (i == min_index_) {
            min_valid_ = false;
        }
    }
    void refresh_steps() const {
        next_steps_.resize(ctx_.cpu_stepped.size());
        for (std::size_t i = 0; i < next_steps_.size(); ++i) next_steps_[i] = ctx_.cpu_stepped[i]->next_step();
        steps_valid_ = true;
        min_valid_ = false;
    }
    void accessed(std::uint16_t address) {  // after an SFR access
        if (address >= sizeof stepped_owner_) steps_valid_ = false;
        else if (stepped_owner_[address] && steps_valid_) refresh_step(stepped_owner_[address] - 1u);
    }
    // Addresses (SFR space 0..0x7FF) of registers a CPU-stepped peripheral owns: its index + 1
    // (0: none); loop_sfr_: owned by one that can repeat a polled loop (the loop skip looks
    // only at accesses to those).
    std::uint8_t stepped_owner_[0x800] = {};
    bool loop_sfr_[0x800] = {};
    const sc_core::sc_time never_ = sc_core::sc_max_time();  // a library call: asked once
    sc_core::sc_time time_to_next_boundary() const;  // from kernel time
    sc_core::sc_time time_to_pending_activity() const {
#ifdef NDEBUG  // the cache hit, inline (debug builds check the cache on every call)
        if (pending_cache_.valid && pending_cache_.notifications == kernel_notifications &&
            pending_cache_.kernel_time == now_)
            return pending_cache_.next_abs - now_;
#endif
        return time_to_pending_activity_slow();
    }
    sc_core::sc_time time_to_pending_activity_slow() const;
    struct PendingCache {
        bool valid = false;
        std::uint64_t notifications = 0;
        sc_core::sc_time kernel_time, next_abs;
    };
    mutable PendingCache pending_cache_;
    // Loop skip: the last accesses, to find a poll loop of several accesses that repeats
    // exactly (context.hpp, CpuStepped::repeat_loop).
    struct Access {
        bool write;
        std::uint16_t address, value, mask;
        const void* site;
        std::uint64_t t_ps;  // local time after the access
        std::uint32_t fast_forwards;  // poll fast-forwards during it
        std::uint32_t accesses;       // the firmware's accesses it stands for: 1 + reads its fast-forward skipped
        std::uint64_t key;            // write, address, mask, value packed: one compare
    };
    static constexpr int kLoopMax = 8;          // longest loop looked for, in accesses
    static constexpr int kHistory = 4 * kLoopMax;
    Access history_[kHistory];
    std::uint64_t history_n_ = 0;               // accesses recorded since the last break
    int run_[kLoopMax + 1] = {};                // accesses equal to the one L before, in a row
    std::uint64_t run_period_[kLoopMax + 1] = {};  // ps
    // Its first test inline: most accesses are to registers no loop skip can take, and only
    // break the loop history (note_access_loop does the same for them).
    void note_access(bool write, std::uint16_t address, std::uint16_t value, std::uint16_t mask, const void* site,
                     std::uint64_t ff_before) {
        if (address >= sizeof loop_sfr_ || !loop_sfr_[address]) break_loop();
        else if (!ctx_.cpu_stepped[stepped_owner_[address] - 1u]->loop_possible()) break_loop();
        else note_access_loop(write, address, value, mask, site, ff_before);
    }
    void note_access_loop(bool write, std::uint16_t address, std::uint16_t value, std::uint16_t mask,
                          const void* site, std::uint64_t ff_before);
    void break_loop() { history_n_ = 0; }     // something else happened: no loop across it
    std::uint64_t reads_skipped_now_ = 0;      // by the current api_read's poll fast-forward
    void try_skip_loop(int len);
    bool fast_paths_ = true;
    bool ends_on_kernel_event_ = false;
    sc_core::sc_time quantum_;  // see quantum in cpu.cpp
    std::uint64_t loops_skipped_ = 0;
    // Sync if due, take pending interrupts, honour reset requests. Inline: every SFR access
    // runs it, and at most of them none of the three has anything to do.
    void instruction_boundary() {
        sync_if_due();
        // The watchdog's time-out or a hang due (cpu_due_: the earlier of the two, else never).
        if (local_time() >= cpu_due_) cpu_due();
        // INTCON2.DISI reads 1 while a DISI window is open (FRM section 8).
        if (disi_active_ && local_time() >= disi_until_) end_disi();
        if (reset_pending_) throw_reset();
        // take_interrupts' own first test: nothing pending and enabled at most boundaries.
        if (ctx_.intc.highest().priority > 0) take_interrupts();
    }
    void end_disi();
    // Watchdog and hangs (cpu.cpp).
    void cpu_due();
    void update_due();
    void wdt_clear(const sc_core::sc_time& t);  // CLRWDT, PWRSAV entry and exit, enable
    bool wdt_enabled() const;
    [[noreturn]] void hang_here();
    std::uint16_t config1_ = 0;
    sc_core::sc_time wdt_period_;
    sc_core::sc_time wdt_deadline_ = sc_core::sc_max_time();
    sc_core::sc_time cpu_due_ = sc_core::sc_max_time();
    bool wdt_woke_ = false;  // the last Sleep/Idle ended by a WDT time-out
    struct Hang {
        sc_core::sc_time at;
        bool in_isr;
        std::function<void(const sc_core::sc_time&)> on_hang;
    };
    std::vector<Hang> hangs_;
    std::size_t next_hang_ = 0;
    [[noreturn]] void throw_reset();
    void take_interrupts();
    void dispatch(int irq, int priority);
    // Per vector (IRQ 0..117, DS39940 Table 7-2): the handler for each table (ALTIVT 0, 1) once
    // looked up in this firmware load, and the ISR's stats entry (std::map nodes do not move).
    struct IsrSlot {
        FirmwareModule::Handler handler[2] = {};
        bool looked_up[2] = {};
        IsrStats* stats = nullptr;
    };
    static constexpr int kIsrSlots = 128;
    IsrSlot isr_slots_[kIsrSlots];
    void set_power(PowerMode m);
    // Sleep and Idle (api_pwrsav). Without the kernel where the next wake-up is a CPU-stepped
    // step: with the fast paths and a run that ends on a kernel event (a bounded sc_start stops
    // the kernel between events, where a CPU that ran on by itself would be too far).
    bool wait_locally() const { return fast_paths_ && ends_on_kernel_event_; }
    void wait_for_wake_locally();
    void wait_for_wake_in_kernel();
    std::uint64_t idle_steps_ = 0;
    void trace_state();
    void reset_state();

    Context& ctx_;
    std::unique_ptr<emu_host_api> api_;
    std::unique_ptr<FirmwareModule> fw_;
    Sfr* sr_ = nullptr;
    Sfr* corcon_ = nullptr;
    Sfr* disicnt_ = nullptr;
    Sfr* rcon_ = nullptr;
    sc_core::sc_time offset_;
    sc_core::sc_time tcy_;
    sc_core::sc_time disi_until_;
    bool disi_active_ = false;
    sc_core::sc_event reset_event_;
    bool reset_pending_ = false;
    void hold_in_reset();  // waits out release_at_, if any
    ResetKind reset_kind_ = ResetKind::power_on;
    sc_core::sc_time release_at_;  // end of a held reset (request_reset)
    int isr_depth_ = 0;
    int current_irq_ = -1;
    // Poll fast-forward: the previous API call, if it was a read.
    std::uint16_t last_read_addr_ = 0xFFFF;
    std::uint16_t last_read_value_ = 0;
    const void* last_read_site_ = nullptr;
    sc_core::sc_time last_read_time_;
    sc_core::sc_time pwrsav_since_;
    bool in_firmware_ = false;
    bool loaded_fresh_ = false;
    bool in_kernel_ = false;  // waiting in the kernel (sync, Sleep): not running firmware code
    double hang_timeout_s_ = 10.0;
    sigjmp_buf crash_jmp_;
    Stats stats_;
};

}  // namespace emu::mcu
