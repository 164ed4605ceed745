#include "cpu.hpp"

#include <signal.h>
#include <sys/time.h>
#include <string.h>
#include <ucontext.h>

#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#include <fmt/format.h>

#include "pic24fj64gb004.h"

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/asan_interface.h>
#endif

namespace emu::mcu {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

namespace {

// One CPU runs at a time in a process (SystemC elaborates once per process); the C API
// trampolines reach it through this pointer.
Cpu* active_cpu = nullptr;

// The read's call site in the firmware tells a poll loop (the same statement again) from two
// different statements that happen to read the same register in a row.
std::uint16_t tramp_read(std::uint16_t a) { return active_cpu->api_read(a, __builtin_return_address(0)); }
void tramp_write(std::uint16_t a, std::uint16_t v) { active_cpu->api_write(a, v, 0xFFFF); }
void tramp_set(std::uint16_t a, std::uint16_t m) { active_cpu->api_write(a, m, m); }
void tramp_clear(std::uint16_t a, std::uint16_t m) { active_cpu->api_write(a, 0, m); }
void tramp_osccon_low(std::uint8_t v) { active_cpu->api_osccon(false, v); }
void tramp_osccon_high(std::uint8_t v) { active_cpu->api_osccon(true, v); }
void tramp_pwrsav(int mode) { active_cpu->api_pwrsav(mode); }
void tramp_disi(std::uint16_t n) { active_cpu->api_disi(n); }
void tramp_cycles(std::uint32_t n) { active_cpu->api_cycles(n); }
void tramp_reset() { active_cpu->api_reset(); }
void tramp_clrwdt() { active_cpu->api_clrwdt(); }

// Latencies (research/pic24-facts.md items 1 and 9; FAMILY, see the Notes in cpu.hpp).
// Entry: 4 cycles from the end of the interrupted instruction's cycle, the first ISR
// instruction in the 5th; the interrupted instruction's own cycle is already charged by the
// access that ends it, so 3 more (PIC24F FRM DS39707A section 8.3.1, Fig. 8-3, CONFIRMED).
constexpr int interrupt_entry_cycles = 3;
// cpu.irq in traces: the vector being serviced, or this when none is (0 is INT0).
constexpr int kNoIrq = 255;
constexpr int retfie_cycles = 3;
constexpr int sfr_access_cycles = 1;
constexpr int pwrsav_cycles = 1;
// Wake-up from Sleep on FRC: regulator wake-up TVREG 10 us typical (PIC24FJ GC010 sibling,
// FAMILY, research item 1); the GB004 figure with VREGS = 0 was not found (UNCONFIRMED).
const sc_time wake_from_sleep(10, sc_core::SC_US);  // with RCON.VREGS = 0 only (see api_pwrsav)
// How far the CPU may run ahead of the kernel with nothing due: long enough that a compute
// loop costs one kernel switch per millisecond, short enough that a run's end is on time.
const sc_time quantum(1, sc_core::SC_MS);
// The same in a run that ends on a kernel event (emu run: RunControl's sc_stop, which the CPU
// synchronises before whatever the quantum; set_ends_on_kernel_event) with the fast paths on. A sync with nothing due
// in the kernel changes nothing but kernel time, so outputs do not depend on the quantum;
// a longer one saves the round trip per character of a busy-polled 9600-baud UART (1.04 ms).
const sc_time long_quantum(100, sc_core::SC_MS);

// Watchdog (DS39940 section 26.4; the PIC24FJ64GA004 family's DS39881E 24.3 and the
// PIC24FJ128GA010's DS39747F 24.3 read the same): the LPRC's nominal 31 kHz into a prescaler of
// 1:32 (FWPSA = 0) or 1:128 (FWPSA = 1), nominally 1 ms or 4 ms, then a postscaler of 1:1 to
// 1:32,768 (WDTPS<3:0>), so 1 ms to 131 s. CONFIG1 (CW1) bits: FWDTEN b7, WINDIS b6, FWPSA b4,
// WDTPS<3:0> b3-0 (CW1<6> and CW1<3:0> from DS39881E 24.3; b7 and b4 from the family's XC16
// header, FWDTEN_OFF 0xFF7F, FWPSA_PR32 0xFFEF: FAMILY, the GB004's own CW1 table was not
// retrieved).
constexpr double kLprcHz = 31000.0;
constexpr std::uint16_t kCw1Fwdten = 1u << 7, kCw1Fwpsa = 1u << 4, kCw1WdtpsMask = 0x000F;
// No CONFIG1 in the module: FWDTEN off, the rest erased (cpu.hpp, Notes).
constexpr std::uint16_t kCw1Default = 0x7F7F;

#if defined(__SANITIZE_ADDRESS__)
// Where the firmware was stopped: the lowest address of the stack frames the siglongjmp back
// to run_firmware abandons. ASan poisons each frame's redzones on entry and clears them on
// return; frames left by a jump keep them. Its longjmp clean-up clears only the stack it runs
// on, and a crash jumps from the alternate signal stack ("ASan is ignoring requested
// __asan_handle_no_return"), so the emulator's next calls there reported overflows that were
// not. run_firmware clears the abandoned part itself.
std::uintptr_t asan_stopped_sp = 0;
#endif

void crash_handler(int sig, siginfo_t*, void* context) {
    if (active_cpu) {
        if (sigjmp_buf* jb = active_cpu->crash_point()) {
#if defined(__SANITIZE_ADDRESS__) && defined(__x86_64__)
            asan_stopped_sp = static_cast<std::uintptr_t>(static_cast<ucontext_t*>(context)->uc_mcontext.gregs[REG_RSP]);
#else
            (void)context;
#endif
            siglongjmp(*jb, sig);
        }
    }
    // Not inside firmware: the emulator itself failed. Die the ordinary way.
    signal(sig, SIG_DFL);
    raise(sig);
}

// Hang watchdog: native code between two API calls costs no simulated time, so a firmware
// loop on a C variable alone (no SFR access, no CYCLES/NOP) never ends and never sees its ISR.
// A host interval timer checks that the CPU made progress while it ran firmware code; if it
// did not for the hang timeout, the firmware is stopped as if it had crashed. Host time only
// decides when a run that would never end is stopped, never what a run outputs.
std::uint64_t hang_last_progress = 0;
double hang_stalled_s = 0;
constexpr double hang_check_interval_s = 0.5;

void hang_check(int) {
    Cpu* cpu = active_cpu;
    if (!cpu || !cpu->running_native()) {
        hang_stalled_s = 0;
        return;
    }
    const std::uint64_t p = cpu->progress();
    if (p != hang_last_progress) {
        hang_last_progress = p;
        hang_stalled_s = 0;
        return;
    }
    hang_stalled_s += hang_check_interval_s;
    if (hang_stalled_s >= cpu->hang_timeout_s())
        if (sigjmp_buf* jb = cpu->crash_point()) {
#if defined(__SANITIZE_ADDRESS__)
            // This handler runs on the firmware's own stack, below the frames it abandons.
            asan_stopped_sp = reinterpret_cast<std::uintptr_t>(__builtin_frame_address(0));
#endif
            siglongjmp(*jb, SIGALRM);
        }
}

void install_hang_watchdog() {
    static bool installed = false;
    if (installed) return;
    installed = true;
    struct sigaction sa{};
    sa.sa_handler = hang_check;
    sa.sa_flags = SA_RESTART;  // file writes and other system calls carry on
    sigemptyset(&sa.sa_mask);
    sigaction(SIGALRM, &sa, nullptr);
    itimerval it{};
    it.it_interval.tv_sec = 0;
    it.it_interval.tv_usec = static_cast<suseconds_t>(hang_check_interval_s * 1e6);
    it.it_value = it.it_interval;
    setitimer(ITIMER_REAL, &it, nullptr);
}

void install_crash_handlers() {
    static bool installed = false;
    if (installed) return;
    installed = true;
    // The handler runs on its own stack so that a firmware stack overflow is reported too.
    static std::unique_ptr<char[]> alt(new char[1 << 16]);
    stack_t ss{};
    ss.ss_sp = alt.get();
    ss.ss_size = 1 << 16;
    sigaltstack(&ss, nullptr);
    struct sigaction sa{};
    sa.sa_sigaction = crash_handler;
    sa.sa_flags = SA_SIGINFO | SA_ONSTACK | SA_NODEFER;
    sigemptyset(&sa.sa_mask);
    for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) sigaction(s, &sa, nullptr);
}

}  // namespace

Cpu::Cpu(sc_core::sc_module_name name, Context& ctx, std::string firmware_path)
    : sc_module(name), ctx_(ctx), api_(new emu_host_api{}), tcy_(ctx.clock.tcy()) {
    api_->version = EMU_HOST_API_VERSION;
    api_->sfr_read = tramp_read;
    api_->sfr_write = tramp_write;
    api_->sfr_set = tramp_set;
    api_->sfr_clear = tramp_clear;
    api_->write_osccon_low = tramp_osccon_low;
    api_->write_osccon_high = tramp_osccon_high;
    api_->pwrsav = tramp_pwrsav;
    api_->disi = tramp_disi;
    api_->cycles = tramp_cycles;
    api_->reset = tramp_reset;
    api_->clrwdt = tramp_clrwdt;
    fw_ = std::make_unique<FirmwareModule>(std::move(firmware_path), api_.get());
    // Loaded here, at elaboration, so a missing or foreign module is a plain error before the
    // run starts (FirmwareError) rather than an exception inside the simulation.
    fw_->load();
    loaded_fresh_ = true;
    // The configuration words are programmed with the code: read once (mcu.h CONFIG1).
    const auto* cw1 = static_cast<const std::uint16_t*>(fw_->symbol("emu_config1"));
    config1_ = cw1 ? *cw1 : kCw1Default;
    const double prescale = (config1_ & kCw1Fwpsa) ? 128.0 : 32.0;
    const double postscale = static_cast<double>(1u << (config1_ & kCw1WdtpsMask));
    wdt_period_ = sc_time(prescale * postscale / kLprcHz, sc_core::SC_SEC);

    // SR (DS39940 Register 3-1): IPL<2:0> b7:5 is what the emulator models; the ALU flags
    // are not maintained by native code.
    sr_ = &ctx.sfrs.declare({"SR", SFR_SR, 0, "- - - - - - - DC IPL2 IPL1 IPL0 RA N OV Z C",
                             SR_IPL_MASK | SR_DC | SR_N | SR_OV | SR_Z | SR_C, 0,
                             SR_DC | SR_RA | SR_N | SR_OV | SR_Z | SR_C});
    sr_->on_write = [this](std::uint16_t old, std::uint16_t, const sc_time& t) {
        if ((old ^ sr_->value) & SR_IPL_MASK && ctx_.trace.enabled()) ctx_.trace.value("cpu.ipl", ipl(), 4, t);
    };
    // CORCON: IPL3 b3 (read-only; set by traps), PSV b2 (program space visibility).
    corcon_ = &ctx.sfrs.declare({"CORCON", SFR_CORCON, 0, "- - - - - - - - - - - - IPL3 PSV - -",
                                 CORCON_PSV, 0, CORCON_PSV});
    disicnt_ = &ctx.sfrs.declare({"DISICNT", SFR_DISICNT, 0,
                                  "- - DISICNT13 DISICNT12 DISICNT11 DISICNT10 DISICNT9 DISICNT8 DISICNT7 DISICNT6 DISICNT5 DISICNT4 DISICNT3 DISICNT2 DISICNT1 DISICNT0",
                                  0x3FFF, 0, 0, true});
    disicnt_->on_read = [this](const sc_time& t) -> std::uint16_t {
        if (t >= disi_until_) return 0;
        return static_cast<std::uint16_t>(((disi_until_ - t) / tcy_));
    };
    disicnt_->on_write = [this](std::uint16_t, std::uint16_t, const sc_time& t) {
        // Writing DISICNT changes an open window's length; with no window open (count 0) it
        // disables nothing: only a DISI instruction opens one (FRM DS39707A p.8-7, CONFIRMED).
        if (t >= disi_until_) return;
        disi_until_ = t + cycles_time(disicnt_->value);
        disi_active_ = disicnt_->value != 0;
        ctx_.intc.set_disi_status(disi_active_);
    };
    // RCON (DS39940 Register 6-1): reset-cause flags, set by hardware, cleared by software.
    rcon_ = &ctx.sfrs.declare({"RCON", SFR_RCON, RCON_POR | RCON_BOR,
                               "TRAPR IOPUWR - - - DPSLP CM VREGS EXTR SWR SWDTEN WDTO SLEEP IDLE BOR POR",
                               RCON_VREGS | RCON_SWDTEN | RCON_DPSLP,
                               RCON_TRAPR | RCON_IOPUWR | RCON_CM | RCON_EXTR | RCON_SWR | RCON_WDTO |
                                   RCON_SLEEP | RCON_IDLE | RCON_BOR | RCON_POR,
                               RCON_DPSLP});  // SWDTEN: the watchdog below
    // SWDTEN: the software enable, which counts only with FWDTEN = 0 (DS39940 26.4.2). The
    // count starts from zero when it is enabled.
    rcon_->on_write = [this](std::uint16_t old, std::uint16_t, const sc_time& t) {
        if (!((old ^ rcon_->value) & RCON_SWDTEN)) return;
        wdt_clear(t);
    };

    for (std::uint64_t n = 0; n < kCycleTable; ++n) cycle_table_[n] = sc_time::from_value(tcy_.value() * n);
    if (const char* e = std::getenv("EMU_FAST_PATHS")) {
        const std::string v = e;
        if (v != "0" && v != "1")
            throw std::invalid_argument(fmt::format("EMU_FAST_PATHS={}: expected 0 (every step in full, for "
                                                    "comparison) or 1 (the default)", v));
        fast_paths_ = v == "1";
    }
    SC_THREAD(thread);
    // Native firmware, sanitizers and nested ISRs need far more stack than the PIC's 8 KB.
    set_stack_size(64 * 1024 * 1024);
    install_crash_handlers();
    install_hang_watchdog();
}

Cpu::~Cpu() {
    if (active_cpu == this) active_cpu = nullptr;
}

int Cpu::ipl() const {
    return ((sr_->value & SR_IPL_MASK) >> SR_IPL_POS) | (corcon_->test(CORCON_IPL3) ? 8 : 0);
}

void Cpu::request_reset(ResetKind kind, const sc_time& release_at) {
    reset_pending_ = true;
    reset_kind_ = kind;
    release_at_ = release_at;
    reset_event_.notify(SC_ZERO_TIME);
}

void Cpu::stop_here() {
    in_kernel_ = true;
    for (;;) wait();  // no static sensitivity: never resumed
}

void Cpu::sync() {
    ++stats_.syncs;
    hand_to_kernel(local_time());  // the kernel runs up to local time: steps due by then are its
    if (offset_ != SC_ZERO_TIME) {
        const sc_time d = offset_;
        offset_ = SC_ZERO_TIME;
        in_kernel_ = true;
        wait(d);
        resumed();
    }
    // Every process due at this instant acts before the CPU does.
    while (sc_core::sc_pending_activity_at_current_time()) {
        in_kernel_ = true;
        wait(SC_ZERO_TIME);
        resumed();
    }
    take_back();
}

CpuStepped* Cpu::earliest_peripheral_slow(sc_time& at) const {
    if (!steps_valid_) refresh_steps();
    if (!min_valid_) {
        min_at_ = never_;
        min_index_ = next_steps_.size();
        for (std::size_t i = 0; i < next_steps_.size(); ++i) {
            if (next_steps_[i] < min_at_) {
                min_at_ = next_steps_[i];
                min_index_ = i;
            }
        }
        min_valid_ = true;
    }
    at = min_at_;
    return min_index_ < next_steps_.size() ? ctx_.cpu_stepped[min_index_] : nullptr;
}

bool Cpu::peripheral_step_pending() const {
    // Whoever runs the steps (the CPU or, without the fast paths, the kernel).
    for (const CpuStepped* p : stepped_all_)
        if (p->next_step() != never_) return true;
    return false;
}

sc_time Cpu::next_peripheral_step() const {
    sc_time at;
    earliest_peripheral(at);
    return at;
}

void Cpu::step_peripherals() {
    // A step due by local time and strictly before the kernel's next activity: nothing in the
    // kernel acts in between, so running it here gives what the kernel would, without the
    // round trip (context.hpp, CpuStepped). At the same instant as a kernel event, or later,
    // the CPU synchronises instead and the kernel orders the two as it always did.
    for (;;) {
        sc_time at;
        CpuStepped* first = earliest_peripheral(at);
        if (!first || at > local_time() || at - now_ >= time_to_pending_activity()) return;
        const std::size_t i = min_index_;  // first's index (earliest_peripheral)
        first->step(at);
        refresh_step(i);  // a step changes its own peripheral's next step only
    }
}

void Cpu::hand_to_kernel(const sc_time& until) {
    // Steps due by `until` must run in the kernel, in time order with its other events.
    for (CpuStepped* p : ctx_.cpu_stepped) {
        if (p->next_step() > until) continue;  // the kernel stops before it: the CPU keeps it
        p->set_kernel_steps(true);
        handed_.push_back(p);
    }
}

void Cpu::take_back() {
    for (CpuStepped* p : handed_) p->set_kernel_steps(false);
    handed_.clear();
}

sc_time Cpu::time_to_pending_activity_slow() const {
    // Cached between kernel notifications (context.hpp, kernel_notifications): asked at
    // every instruction boundary, and the kernel's answer walks its queues.
    const sc_time& now = now_;
    if (pending_cache_.notifications != kernel_notifications || pending_cache_.kernel_time != now ||
        !pending_cache_.valid) {
        pending_cache_.next_abs = now + sc_core::sc_time_to_pending_activity();
        pending_cache_.notifications = kernel_notifications;
        pending_cache_.kernel_time = now;
        pending_cache_.valid = true;
    }
#ifndef NDEBUG
    // A model that notified an event without notify_at would make the cache late, which is
    // wrong (the CPU would run past the event). Early is harmless: a cancelled event only
    // costs one sync.
    if (sc_core::sc_time_to_pending_activity() < pending_cache_.next_abs - now)
        throw std::logic_error(fmt::format("emu: a model notified a kernel event without notify_at "
                                           "(emu/mcu/context.hpp): cached next activity in {}, real in {}",
                                           (pending_cache_.next_abs - now).to_string(),
                                           sc_core::sc_time_to_pending_activity().to_string()));
#endif
    return pending_cache_.next_abs - now;
}

sc_time Cpu::time_to_next_boundary() const {
    // The kernel's next activity, or the end of a DISI window that holds off a pending
    // interrupt: the CPU's own event, which no kernel process announces.
    sc_time to_next = time_to_pending_activity();
    const sc_time& now = now_;
    // A peripheral step the CPU runs itself is a boundary like a kernel event.
    const sc_time step = next_peripheral_step();
    if (step != never_) {
        const sc_time to_step = step > now ? step - now : SC_ZERO_TIME;
        if (to_step < to_next) to_next = to_step;
    }
    if (disi_until_ > local_time() && ctx_.intc.highest().priority > ipl()) {
        const sc_time to_disi_end = disi_until_ - now;
        if (to_disi_end < to_next) to_next = to_disi_end;
    }
    // The watchdog's time-out (or a hang) is the CPU's own event too.
    if (cpu_due_ != never_) {
        const sc_time to_due = cpu_due_ > now ? cpu_due_ - now : SC_ZERO_TIME;
        if (to_due < to_next) to_next = to_due;
    }
    return to_next;
}

void Cpu::end_disi() {
    disi_active_ = false;
    ctx_.intc.set_disi_status(false);
}

void Cpu::throw_reset() { throw ResetRequest{}; }

void Cpu::take_interrupts() {
    for (;;) {
        const auto req = ctx_.intc.highest();
        if (req.priority == 0 || req.priority <= ipl()) return;
        // DISI holds off priority 1-6 (FRM section 8; research item 9, UNCONFIRMED count).
        if (req.priority < 7 && local_time() < disi_until_) return;
        dispatch(req.irq, req.priority);
        if (reset_pending_) throw ResetRequest{};
    }
}

void Cpu::dispatch(int irq, int priority) {
    const IrqInfo* info = ctx_.intc.info(irq);
    const bool alt = ctx_.intc.alternate_vectors();
    // The handler and the stats entry, looked up once per vector table and firmware load: the
    // lookups by name (two string-keyed maps) were a third of an interrupt's host cost, and the
    // logger's transfer takes one interrupt per character.
    IsrSlot* slot = irq >= 0 && irq < kIsrSlots ? &isr_slots_[irq] : nullptr;
    FirmwareModule::Handler h = nullptr;
    if (slot && slot->looked_up[alt]) {
        h = slot->handler[alt];
    } else {
        if (info) h = fw_->handler(alt ? info->alt_isr_name : info->isr_name);
        if (!h) h = fw_->handler(alt ? "_AltDefaultInterrupt" : "_DefaultInterrupt");
        if (slot) {
            slot->handler[alt] = h;
            slot->looked_up[alt] = true;
        }
    }
    if (!h) {
        const std::string name = info ? info->short_name : fmt::format("IRQ{}", irq);
        // XC16's default handler executes RESET (a stray interrupt resets the part).
        ctx_.diag.error(local_time(), name, "no-isr",
                        fmt::format("interrupt {} (IRQ {}, priority {}) taken but the firmware defines no {} "
                                    "and no _DefaultInterrupt: XC16's default handler resets the device",
                                    name, irq, priority, info ? (alt ? info->alt_isr_name.c_str() : info->isr_name) : "handler"));
        request_reset(ResetKind::software);
        return;
    }
    charge(interrupt_entry_cycles);
    const sc_time t0 = local_time();
    const sc_time latency = t0 > ctx_.intc.pending_since(irq) ? t0 - ctx_.intc.pending_since(irq) : sc_time();
    const std::uint16_t saved_sr = sr_->value;
    const int saved_irq = current_irq_;
    // The CPU priority becomes the source's (or 7 with nesting disabled, INTCON1.NSTDIS).
    const int new_ipl = ctx_.intc.nesting_disabled() ? 7 : priority;
    sr_->value = static_cast<std::uint16_t>((sr_->value & ~SR_IPL_MASK) | ((new_ipl & 7) << SR_IPL_POS));
    current_irq_ = irq;
    ctx_.intc.set_current_vector(irq, priority);
    ++isr_depth_;
    if (isr_depth_ > stats_.max_nesting) stats_.max_nesting = isr_depth_;
    last_read_addr_ = 0xFFFF;
    break_loop();
    if (ctx_.trace.enabled()) {
        // trace.json: the ISR slice's latency, from the flag's rise to the first instruction.
        ctx_.trace.arg("cpu.irq", "latency_ns", static_cast<std::int64_t>(latency.value() / 1000));
        ctx_.trace.value("cpu.irq", irq, 8, t0);
        ctx_.trace.value("cpu.ipl", ipl(), 4, t0);
    }
    update_due();  // a hang due in main code waits for main code
    if (next_hang_ < hangs_.size() && hangs_[next_hang_].in_isr && t0 >= hangs_[next_hang_].at) hang_here();
    h();
    charge(retfie_cycles);
    --isr_depth_;
    update_due();
    const sc_time t1 = local_time();
    sr_->value = static_cast<std::uint16_t>((sr_->value & ~SR_IPL_MASK) | (saved_sr & SR_IPL_MASK));
    current_irq_ = saved_irq;
    ctx_.intc.set_current_vector(saved_irq, saved_irq >= 0 ? ipl() : 0);
    last_read_addr_ = 0xFFFF;
    break_loop();
    if (slot && !slot->stats) slot->stats = &stats_.isr[info ? info->short_name : fmt::format("IRQ{}", irq)];
    auto& s = slot ? *slot->stats : stats_.isr[info ? info->short_name : fmt::format("IRQ{}", irq)];
    if (s.count == 0) s.first = t0;
    if (s.count == 0 || s.start != stats_.resets) s.first_per_start.push_back(t0);
    s.start = stats_.resets;
    ++s.count;
    s.total += t1 - t0;
    if (t1 - t0 > s.max) s.max = t1 - t0;
    s.total_latency += latency;
    if (latency > s.max_latency) s.max_latency = latency;
    if (ctx_.trace.enabled()) {
        ctx_.trace.value("cpu.irq", saved_irq < 0 ? kNoIrq : saved_irq, 8, t1);
        ctx_.trace.value("cpu.ipl", ipl(), 4, t1);
    }
}

std::uint16_t Cpu::api_read(std::uint16_t address, const void* site) {
    const std::uint64_t ff_before = stats_.fast_forwards;
    reads_skipped_now_ = 0;
    ++stats_.sfr_accesses;
    charge(sfr_access_cycles);
    instruction_boundary();
    const sc_time t = local_time();
    const std::uint16_t v = ctx_.sfrs.read(address, t);
    accessed(address);  // an access to a CPU-stepped peripheral's register may start or end its step
    if (address == last_read_addr_ && site == last_read_site_ && v == last_read_value_ &&
        !ctx_.sfrs.time_varying(address)) {
        // The firmware is polling a register that has not changed. Nothing can change it
        // before the kernel's next event: jump there in whole loop periods.
        const sc_time period = t - last_read_time_;
        const sc_time to_next = time_to_next_boundary();
        // A word still shifting on SPI, I2C or the UART (a CpuStepped step pending, due at or after the
        // horizon) will change the status bits: the poll is waiting for it, not stuck, and the
        // run merely ends first (a 1500 s run ended 3 us into an SPI1STAT.SPIRBF wait and
        // reported a hang). Such a poll fast-forwards to the end like any other.
        if (now_ + to_next >= ctx_.horizon && !peripheral_step_pending()) {
            ctx_.diag.error(t, SfrFile::name_of(address), "poll-forever",
                            fmt::format("firmware polls {} (reads 0x{:04X}) and nothing in the simulation "
                                        "changes it before the run ends: the CPU is stuck here. Check the "
                                        "peripheral is enabled and clocked, or add a timeout",
                                        SfrFile::name_of(address), v));
            stats_.halted = true;
            in_firmware_ = false;
            hand_to_kernel(sc_core::sc_max_time());
            for (;;) wait();  // only the end of the run follows
        }
        if (period > SC_ZERO_TIME && to_next > offset_) {
            // Skip the reads that would sample before the boundary, and only those: reads at
            // t + period, ..., t + n * period, all before it. The next read, at the first loop
            // point at or after the boundary, is made, and sees what the boundary changed. (It
            // skipped one read more, ceil(gap / period), until 2026-12-24: a poll ended one
            // period after the status changed, and ended on time when an unrelated kernel event
            // fell inside the wait and split the skip, so the timing depended on such events:
            // tests/mcu/test_cpu.cpp "a poll ends at the first read after the change".)
            const std::uint64_t gap = (to_next - offset_).value(), per = period.value();
            const std::uint64_t n = (gap - 1) / per;
            if (n > 0) {
                offset_ += sc_time::from_value(per * n);  // whole loop periods
                // The firmware's reads, made or skipped: a count that no sync in the middle of a
                // wait changes (the loop skip counts them too, try_skip_loop).
                stats_.sfr_accesses += n;
                reads_skipped_now_ = n;
                ++stats_.fast_forwards;
            }
        }
    }
    last_read_addr_ = address;
    last_read_site_ = site;
    last_read_value_ = v;
    last_read_time_ = local_time();
    if (!ctx_.cpu_stepped.empty()) note_access(false, address, v, 0xFFFF, site, ff_before);
    return v;
}

void Cpu::api_write(std::uint16_t address, std::uint16_t value, std::uint16_t mask) {
    ++stats_.sfr_accesses;
    charge(sfr_access_cycles);
    instruction_boundary();
    last_read_addr_ = 0xFFFF;
    ctx_.sfrs.write(address, value, mask, local_time());
    accessed(address);  // as in api_read
    // An instruction that enables a pending source or lowers the IPL lets it in right after.
    if (ctx_.intc.highest().priority > 0) take_interrupts();  // as in instruction_boundary
    if (!ctx_.cpu_stepped.empty()) note_access(true, address, value, mask, nullptr, stats_.fast_forwards);
}

void Cpu::api_osccon(bool high, std::uint8_t value) {
    break_loop();
    // __builtin_write_OSCCONL/H: the MOV #0x46 / #0x57 unlock sequence plus the byte write.
    charge(4);
    instruction_boundary();
    last_read_addr_ = 0xFFFF;
    auto& hook = high ? on_osccon_high : on_osccon_low;
    steps_valid_ = false;
    if (hook) hook(value, local_time());
    else ctx_.diag.warning(local_time(), "OSCCON", "unmodelled-sfr", "OSCCON byte write: no oscillator model attached");
}

void Cpu::api_disi(std::uint16_t cycles) {
    break_loop();
    charge(1);
    instruction_boundary();
    last_read_addr_ = 0xFFFF;
    // DISI #lit14: priority 1-6 held off for lit14+1 cycles; DISICNT counts down.
    disi_until_ = local_time() + cycles_time((cycles & 0x3FFF) + 1u);
    disi_active_ = true;
    ctx_.intc.set_disi_status(true);
}

void Cpu::api_cycles(std::uint32_t count) {
    break_loop();
    last_read_addr_ = 0xFFFF;
    // Computation that interrupts can preempt: advance to each due event, take what it raised.
    sc_time left = cycles_time(count);
    while (left > SC_ZERO_TIME) {
        const sc_time to_next = time_to_next_boundary();
        if (to_next > offset_ + left) {
            offset_ += left;
            break;
        }
        const sc_time step = to_next > offset_ ? to_next - offset_ : SC_ZERO_TIME;
        // Round the step up to whole cycles so interrupts land on instruction boundaries.
        const double cyc = std::ceil(step / tcy_);
        const sc_time adv = std::min(left, tcy_ * (cyc < 1 ? 1 : cyc));
        offset_ += adv;
        left -= adv;
        instruction_boundary();
    }
    instruction_boundary();
}

void Cpu::note_access_loop(bool write, std::uint16_t address, std::uint16_t value, std::uint16_t mask,
                           const void* site, std::uint64_t ff_before) {
    // A poll loop of several accesses (write SPIxBUF, poll SPIxSTAT, read SPIxBUF) is found as
    // accesses equal to the one L before, at the same distance in time, L = 2..kLoopMax.
    // (note_access has already checked that the address is one a loop skip can take.)
    const unsigned k = static_cast<unsigned>(history_n_ % kHistory);
    Access& a = history_[k];
    const std::uint64_t t_ps = local_time().value();  // times as integer ps: cheaper to compare
    a = {write, address, value, mask, site, t_ps, static_cast<std::uint32_t>(stats_.fast_forwards - ff_before),
         static_cast<std::uint32_t>(1 + (write ? 0 : reads_skipped_now_)),
         (std::uint64_t{write} << 48) | (std::uint64_t{address} << 32) | (std::uint64_t{mask} << 16) | value};
    ++history_n_;
    int found = 0;
    // Lengths with no access L before (a history shorter than L) have no run; the rest compare.
    const int lmax = history_n_ > static_cast<std::uint64_t>(kLoopMax) ? kLoopMax : static_cast<int>(history_n_) - 1;
    for (int len = lmax < 1 ? 2 : lmax + 1; len <= kLoopMax; ++len) run_[len] = 0;
    static_assert((kHistory & (kHistory - 1)) == 0, "kHistory: a power of two (index by mask)");
    for (int len = 2; len <= lmax; ++len) {
        const Access& b = history_[(k - static_cast<unsigned>(len)) & (kHistory - 1)];
        if (a.key != b.key || a.site != b.site) {
            run_[len] = 0;
            continue;
        }
        const std::uint64_t period = a.t_ps - b.t_ps;
        if (run_[len] > 0 && period == run_period_[len]) {
            ++run_[len];
        } else {
            run_[len] = 1;
            run_period_[len] = period;
        }
        // Three periods alike (two equal to the one before): a loop, not a coincidence.
        if (!found && run_[len] >= 2 * len) found = len;
    }
    if (found) try_skip_loop(found);
}

void Cpu::try_skip_loop(int len) {
    // The loop's next periods are computed in one step when nothing but the loop can act
    // before they end: no kernel activity (a sync then would be a no-op), no other CPU-stepped
    // step, no DISI window ending, no interrupt that could be taken, no reset, no trace to
    // write. The peripheral that owns the loop's registers says how many periods it can
    // repeat with the same answers (context.hpp, CpuStepped::repeat_loop).
    if (!fast_paths_ || ctx_.trace.enabled() || reset_pending_ || ctx_.power != PowerMode::run) return;
    const sc_time t = local_time();
    if (disi_active_ || t < disi_until_) return;
    if (ctx_.intc.highest().priority > ipl()) return;
    if (run_period_[len] == 0) return;
    const sc_time period = sc_time::from_value(run_period_[len]);
    const int k = static_cast<int>((history_n_ - 1) % kHistory);
    CpuStepped::LoopAccess loop[kLoopMax];
    std::uint32_t ffs = 0;
    std::uint64_t accesses = 0;  // per period, the fast-forwarded reads in it included
    CpuStepped* owner = nullptr;
    for (int i = 0; i < len; ++i) {
        const Access& a = history_[(k + kHistory - (len - 1 - i)) % kHistory];
        loop[i] = {a.write, a.address, a.value, a.mask, sc_time::from_value(a.t_ps)};
        ffs += a.fast_forwards;
        accesses += a.accesses;
        if (i == 0) {
            for (CpuStepped* p : ctx_.cpu_stepped)
                if (p->owns_sfr(a.address)) owner = p;
            if (!owner) return;
        } else if (!owner->owns_sfr(a.address)) {
            return;
        }
    }
    // Every access of the n skipped periods lies before `limit`: the last at t + n * period.
    sc_time limit = now_ + time_to_pending_activity();
    for (CpuStepped* p : ctx_.cpu_stepped) {
        if (p == owner) continue;
        const sc_time s = p->next_step();
        if (s < limit) limit = s;
    }
    if (ctx_.horizon < limit) limit = ctx_.horizon;
    if (cpu_due_ < limit) limit = cpu_due_;  // the watchdog's time-out
    if (limit <= t) return;
    const std::uint64_t max_n = ((limit - t).value() - 1) / period.value();
    if (max_n == 0) return;
    const std::uint64_t n = owner->repeat_loop(loop, len, period, max_n);
    if (n == 0) return;
    const sc_time skipped = sc_time::from_value(period.value() * n);
    offset_ += skipped;
    stats_.sfr_accesses += n * accesses;
    stats_.fast_forwards += n * ffs;
    last_read_time_ += skipped;
    loops_skipped_ += n;
    steps_valid_ = false;
    break_loop();
}

void Cpu::api_reset() {
    charge(1);
    sync();
    reset_pending_ = true;
    reset_kind_ = ResetKind::software;
    throw ResetRequest{};
}

void Cpu::set_power(PowerMode m) {
    if (ctx_.power == m) return;
    ctx_.power = m;
    steps_valid_ = false;
    if (on_power) on_power(m, local_time());
    trace_state();
}

void Cpu::trace_state() {
    if (!ctx_.trace.enabled()) return;
    int s = 0;
    switch (ctx_.power) {
        case PowerMode::run: s = stats_.halted || stats_.crashed ? 3 : 0; break;
        case PowerMode::idle: s = 1; break;
        case PowerMode::sleep: s = 2; break;
    }
    ctx_.trace.value("cpu.state", s, 2, local_time());
}

void Cpu::api_pwrsav(int mode) {
    break_loop();
    charge(pwrsav_cycles);
    instruction_boundary();
    last_read_addr_ = 0xFFFF;
    const bool sleep = mode == EMU_PWRSAV_SLEEP;
    if (mode != EMU_PWRSAV_SLEEP && mode != EMU_PWRSAV_IDLE)
        ctx_.diag.warning(local_time(), "CPU", "pwrsav-operand", fmt::format("PWRSAV #{}: only 0 (Sleep) and 1 (Idle) exist", mode));
    // Waiting without the kernel (wait_locally): the mode starts at local time. Nothing in the
    // kernel is due by then (instruction_boundary synchronised otherwise) and every peripheral
    // takes the power change's time from its argument, so the kernel need not be there first.
    const bool local = wait_locally();
    if (!local) sync();
    if (!ctx_.intc.any_enabled())
        ctx_.diag.warning(local_time(), "CPU", "sleep-forever",
                          fmt::format("{} entered with no interrupt enabled (IECx with priority > 0): "
                                      "only a reset can wake the device", sleep ? "Sleep" : "Idle"));
    // RCON.SLEEP / RCON.IDLE record the mode (DS39940 Register 6-1).
    rcon_->value |= sleep ? RCON_SLEEP : RCON_IDLE;
    const sc_time t0 = local_time();
    pwrsav_since_ = t0;
    // PWRSAV clears the WDT; it keeps counting in Sleep and Idle (DS39940 26.4).
    wdt_clear(t0);
    wdt_woke_ = false;
    set_power(sleep ? PowerMode::sleep : PowerMode::idle);
    // An interrupt that coincides with PWRSAV is held off until the mode is entered, then
    // wakes it (FRM, Power-Saving; research item 1): so test after entering.
    if (local) {
        wait_for_wake_locally();
    } else {
        hand_to_kernel(sc_core::sc_max_time());  // e.g. SPI still shifting in Idle
        wait_for_wake_in_kernel();
        take_back();
    }
    ++stats_.wakeups;
    (sleep ? stats_.sleep : stats_.idle) += local_time() - t0;
    if (reset_pending_) {
        set_power(PowerMode::run);
        throw ResetRequest{};
    }
    // A WDT time-out in Sleep or Idle wakes the device, which goes on after PWRSAV with
    // RCON.WDTO set, no reset (DS39940 26.4: "the device will wake-up and code execution will
    // continue from where the PWRSAV instruction was executed"); the exit clears the WDT.
    if (wdt_woke_) {
        ++stats_.wdt_wakeups;
        rcon_->value |= RCON_WDTO;
    }
    // The clock restarts (Sleep only; Idle resumes at once), then the CPU runs again: it
    // vectors if the source's priority is above the IPL, else continues after PWRSAV (FAMILY,
    // research item 1).
    // VREGS = 1 keeps the regulator on in Sleep: no TVREG wait (DS39969B p.355, FAMILY).
    if (sleep && !(rcon_->value & RCON_VREGS)) offset_ += wake_from_sleep;
    set_power(PowerMode::run);
    wdt_clear(local_time());
    instruction_boundary();
}

void Cpu::wait_for_wake_in_kernel() {
    // The kernel runs every step (the handed-over peripherals' too) until a wake request or a
    // reset; the CPU resumes at the kernel's time of it.
    ctx_.intc.set_cpu_waiting(true);
    while (!ctx_.intc.wake_request() && !reset_pending_) {
        if (wdt_deadline_ != never_ && local_time() >= wdt_deadline_) {
            wdt_woke_ = true;  // the WDT's time-out wakes it (api_pwrsav)
            break;
        }
        in_kernel_ = true;
        if (wdt_deadline_ != never_) wait(wdt_deadline_ - now_, ctx_.intc.request_event() | reset_event_);
        else wait(ctx_.intc.request_event() | reset_event_);
        resumed();
    }
    ctx_.intc.set_cpu_waiting(false);
}

void Cpu::wait_for_wake_locally() {
    // Sleep or Idle with the next wake-up found without the kernel where the CPU can: while
    // the next thing that can happen is a CPU-stepped peripheral's step (the UART
    // transmitter in Idle, which keeps its clock unless USIDL: PIC24F FRM DS39698A section 10,
    // Power-Saving Features; DS39940 UxMODE.USIDL; in Sleep its BRG stops and only a frame
    // already in the TSR ends, uart.hpp), the CPU moves its local time to that step and runs
    // it, exactly as the kernel would have (context.hpp, CpuStepped: nothing else can act
    // before it), then tests for a wake request again. The logger's transfer waits in Idle for
    // U1TX's interrupt after each character: 7.8 M characters, each a kernel round trip when
    // the kernel ran the step. When the kernel's next activity comes first, the CPU catches
    // the kernel up to local time and waits there as before.
    for (;;) {
        if (ctx_.intc.wake_request() || reset_pending_) return;
        if (local_time() >= wdt_deadline_) {
            wdt_woke_ = true;
            return;
        }
        sc_time at;
        CpuStepped* first = earliest_peripheral(at);
        if (first && at < wdt_deadline_) {
            if (at < local_time()) at = local_time();  // not expected: steps due by now have run
            const sc_time ahead = at - now_;
            // Strictly before the kernel's next activity (a step at the same instant as a kernel
            // event is the kernel's to order), before the run's end, within the quantum.
            if (ahead < time_to_pending_activity() && at < ctx_.horizon && ahead <= quantum_) {
                offset_ = ahead;
                const std::size_t i = min_index_;  // first's index (earliest_peripheral)
                first->step(at);
                refresh_step(i);
                ++idle_steps_;
                continue;
            }
        }
        sync();  // the kernel to local time: nothing is due before it
        if (ctx_.intc.wake_request() || reset_pending_) return;
        hand_to_kernel(sc_core::sc_max_time());
        wait_for_wake_in_kernel();
        take_back();
    }
}

Cpu::PowerTimes Cpu::power_times() const {
    PowerTimes p{stats_.sleep, stats_.idle};
    // A Sleep or Idle still going on counts up to now.
    if (ctx_.power == PowerMode::sleep) p.sleep += sc_core::sc_time_stamp() - pwrsav_since_;
    if (ctx_.power == PowerMode::idle) p.idle += sc_core::sc_time_stamp() - pwrsav_since_;
    return p;
}

Cpu::Stats Cpu::stats() const {
    Stats s = stats_;
    const PowerTimes p = power_times();
    s.sleep = p.sleep;
    s.idle = p.idle;
    return s;
}

void Cpu::crashed(int sig) {
    stats_.crashed = true;
    in_firmware_ = false;
    const char* what = sig == SIGSEGV ? "SIGSEGV (bad memory access)"
                       : sig == SIGBUS ? "SIGBUS"
                       : sig == SIGFPE ? "SIGFPE (arithmetic fault, e.g. division by zero)"
                       : sig == SIGILL ? "SIGILL"
                       : sig == SIGABRT ? "SIGABRT (abort/assert)"
                       : sig == SIGALRM ? "a hang (no SFR access or intrinsic for the hang timeout: a busy loop on a C "
                                          "variable alone never sees interrupts in emu, put NOP() or CYCLES(1) in it)"
                                        : "signal";
    const IrqInfo* info = current_irq_ >= 0 ? ctx_.intc.info(current_irq_) : nullptr;
    stats_.crash = fmt::format("firmware {} {} at t={} {}", sig == SIGALRM ? "stopped:" : "crashed with", what, format_time(local_time()),
                               info ? fmt::format("in {}", info->isr_name) : std::string("in main code"));
    if (sig == SIGALRM)
        ctx_.diag.error(local_time(), "CPU", "firmware-hang", stats_.crash + ": the CPU halts here");
    else
        ctx_.diag.error(local_time(), "CPU", "firmware-crash",
                        stats_.crash + ": the CPU halts here; run emu under gdb (gdb --args emu run ...) to see where");
}

void Cpu::reset_state() {
    break_loop();
    offset_ = SC_ZERO_TIME;
    disi_until_ = SC_ZERO_TIME;
    disi_active_ = false;
    isr_depth_ = 0;
    current_irq_ = -1;
    last_read_addr_ = 0xFFFF;
    reset_pending_ = false;
    ctx_.power = PowerMode::run;
}

void Cpu::run_firmware() {
    // The firmware's stack frames live on this thread's stack; a crash jumps back here.
    if (int sig = sigsetjmp(crash_jmp_, 1)) {
#if defined(__SANITIZE_ADDRESS__)
        // Clear the poison of the abandoned frames (asan_stopped_sp, above), from the stopped
        // firmware's stack pointer less the x86-64 red zone up to this frame.
        const auto top = reinterpret_cast<std::uintptr_t>(__builtin_frame_address(0));
        if (asan_stopped_sp != 0 && asan_stopped_sp < top) {
            const std::uintptr_t bottom = asan_stopped_sp - 128;
            __asan_unpoison_memory_region(reinterpret_cast<void*>(bottom), top - bottom);
        }
        asan_stopped_sp = 0;
#endif
        crashed(sig);
        return;
    }
    in_firmware_ = true;
    try {
        fw_->main_entry()();
        in_firmware_ = false;
        // XC16's start-up code: when main returns the device resets? It executes a RESET in
        // crt0 only for some versions; report and halt, the safe reading.
        ctx_.diag.warning(local_time(), "CPU", "main-returned", "main() returned: firmware for a device should never return; the CPU halts");
        stats_.halted = true;
    } catch (ResetRequest&) {
        in_firmware_ = false;
    }
}

void Cpu::thread() {
    active_cpu = this;
    resumed();
    // From here on the CPU steps these peripherals while it runs (context.hpp, CpuStepped).
    // Without the fast paths the kernel keeps every step, as for models driven by tests.
    stepped_all_ = ctx_.cpu_stepped;
    if (!fast_paths_) ctx_.cpu_stepped.clear();
    quantum_ = fast_paths_ && ends_on_kernel_event_ ? long_quantum : quantum;
    if (ctx_.cpu_stepped.size() >= 255) throw std::logic_error("Cpu: more than 254 CPU-stepped peripherals");
    for (std::size_t i = 0; i < ctx_.cpu_stepped.size(); ++i) {
        CpuStepped* p = ctx_.cpu_stepped[i];
        p->set_kernel_steps(false);
        for (std::uint16_t a = 0; a < sizeof loop_sfr_; a += 2)
            if (p->owns_sfr(a)) {
                stepped_owner_[a] = static_cast<std::uint8_t>(i + 1);
                if (p->repeats_loops()) loop_sfr_[a] = true;
            }
    }
    steps_valid_ = false;
    ResetKind kind = ResetKind::power_on;
    for (;;) {
        reset_state();
        const std::uint16_t rcon_before = rcon_->value;
        ctx_.sfrs.reset_all();
        // RCON records the cause (DS39940 Register 6-1): POR/BOR at power-on, SWR for RESET,
        // EXTR for MCLR, BOR for a brown-out, WDTO for a watchdog time-out; the other flags keep
        // their values across non-power-on resets, but SWDTEN "is cleared on any device Reset"
        // (DS39940 26.4.2).
        if (kind == ResetKind::power_on) {
            rcon_->value = RCON_POR | RCON_BOR;
        } else {
            const std::uint16_t cause = kind == ResetKind::software ? RCON_SWR
                                        : kind == ResetKind::mclr   ? RCON_EXTR
                                        : kind == ResetKind::watchdog ? RCON_WDTO
                                                                      : RCON_BOR;
            rcon_->value = static_cast<std::uint16_t>((rcon_before & ~RCON_SWDTEN) | cause);
        }
        // Every reset clears the WDT; with FWDTEN = 1 it counts from here.
        wdt_clear(local_time());
        steps_valid_ = false;
        if (on_reset) on_reset(kind, local_time());
        trace_state();
        if (ctx_.trace.enabled()) {
            ctx_.trace.value("cpu.ipl", 0, 4, local_time());
            ctx_.trace.value("cpu.irq", kNoIrq, 8, local_time());
        }
        if (loaded_fresh_) loaded_fresh_ = false;  // the constructor's load: globals are fresh
        else fw_->load();                         // a reset: reload so C globals start fresh
        for (IsrSlot& slot : isr_slots_) slot.looked_up[0] = slot.looked_up[1] = false;  // new addresses
        run_firmware();
        if (reset_pending_) {
            kind = reset_kind_;
            ++stats_.resets;
            sync();
            hold_in_reset();
            continue;
        }
        trace_state();
        // Halted (crash or main returned): nothing runs until an external reset.
        hand_to_kernel(sc_core::sc_max_time());
        while (!reset_pending_) {
            wait(reset_event_);
            resumed();
        }
        take_back();
        kind = reset_kind_;
        stats_.halted = stats_.crashed = false;
        hold_in_reset();
    }
}

bool Cpu::wdt_enabled() const { return (config1_ & kCw1Fwdten) || (rcon_->value & RCON_SWDTEN); }

void Cpu::wdt_clear(const sc_time& t) {
    wdt_deadline_ = wdt_enabled() ? t + wdt_period_ : never_;
    update_due();
}

void Cpu::update_due() {
    cpu_due_ = wdt_deadline_;
    // A hang in main code is due at its time, but only while main code runs (dispatch).
    if (next_hang_ < hangs_.size() && !hangs_[next_hang_].in_isr && isr_depth_ == 0 && hangs_[next_hang_].at < cpu_due_)
        cpu_due_ = hangs_[next_hang_].at;
}

void Cpu::arm_hang(const sc_time& at, bool in_isr, std::function<void(const sc_time&)> on_hang) {
    hangs_.push_back({at, in_isr, std::move(on_hang)});
    update_due();
}

void Cpu::cpu_due() {
    const sc_time t = local_time();
    if (next_hang_ < hangs_.size() && !hangs_[next_hang_].in_isr && isr_depth_ == 0 && t >= hangs_[next_hang_].at)
        hang_here();
    if (t >= wdt_deadline_ && !reset_pending_) {
        // A time-out while the CPU runs resets the device (DS39940 26.4), RCON.WDTO set.
        ++stats_.wdt_resets;
        ctx_.diag.info(t, "CPU", "wdt-reset",
                       fmt::format("watchdog time-out ({} without CLRWDT): the device resets (RCON.WDTO)",
                                   format_time(wdt_period_)));
        wdt_deadline_ = never_;
        reset_pending_ = true;
        reset_kind_ = ResetKind::watchdog;
        release_at_ = SC_ZERO_TIME;
    }
    update_due();
}

void Cpu::hang_here() {
    Hang& h = hangs_[next_hang_++];
    update_due();
    const sc_time t = local_time();
    const IrqInfo* info = current_irq_ >= 0 ? ctx_.intc.info(current_irq_) : nullptr;
    const std::string where = info ? fmt::format("in {}", info->isr_name) : std::string("in main code");
    if (wdt_enabled())
        ctx_.diag.warning(t, "CPU", "firmware-stuck",
                          fmt::format("the firmware is stuck {} (firmware_hang): the watchdog resets it {} after its "
                                      "last clear",
                                      where, format_time(wdt_period_)));
    else
        ctx_.diag.error(t, "CPU", "firmware-hang",
                        fmt::format("the firmware is stuck {} (firmware_hang) with the watchdog off (CONFIG1.FWDTEN = 0, "
                                    "RCON.SWDTEN = 0): nothing but a power cycle ends it",
                                    where));
    if (h.on_hang) h.on_hang(t);
    // A stuck loop: cycles go by, interrupts above the IPL are still taken, a reset (the
    // watchdog's, a power cycle) throws out of here to thread().
    for (;;) {
        instruction_boundary();  // an interrupt already pending is taken now, not after the next chunk
        api_cycles(1u << 30);
    }
}

void Cpu::api_clrwdt() {
    break_loop();
    charge(1);  // CLRWDT: 1 cycle
    instruction_boundary();
    last_read_addr_ = 0xFFFF;
    wdt_clear(local_time());
}

void Cpu::hold_in_reset() {
    if (release_at_ <= local_time()) return;
    ctx_.power = PowerMode::sleep;  // nothing runs; the supply model sees the part off
    trace_state();
    in_kernel_ = true;
    hand_to_kernel(sc_core::sc_max_time());
    wait(release_at_ - local_time());
    resumed();
    take_back();
    release_at_ = SC_ZERO_TIME;
}

}  // namespace emu::mcu
