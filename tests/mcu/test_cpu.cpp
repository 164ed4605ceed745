// The CPU and interrupt controller against the PIC24F rules (FRM section 8; cpu.hpp Notes),
// running real firmware modules from tests/firmware/.
#include <doctest/doctest.h>


#include <cstring>
#include <string>

#include "pic24fj64gb004.h"
#include "support/fw_harness.hpp"

using emu::test::FwHarness;
using sc_core::sc_time;
using sc_core::SC_MS;
using sc_core::SC_NS;

TEST_CASE("cpu: Timer1 period is (PR1+1) x prescale x Tcy exactly and each ISR entry costs its latency") {
    FwHarness h("fw_timer_period");
    h.run_for(0.0205);
    const auto entries = h.rec.times("cpu.irq", IRQ_T1);
    REQUIRE(entries.size() == 10);
    // (999 + 1) * 8 * 250 ns = 2 ms between matches; the ISR starts 5 Tcy after the match
    // (interrupt entry), plus the 1-cycle IDLE instruction boundary where it is recognised.
    for (std::size_t i = 1; i < entries.size(); ++i) CHECK(entries[i] - entries[i - 1] == sc_time(2, SC_MS));
    CHECK(h.global<std::uint32_t>("t1_count") == 10);
    CHECK(h.mcu->cpu.stats().isr.at("T1").count == 10);
}

TEST_CASE("cpu: a priority-5 interrupt preempts a priority-3 ISR, a priority-1 one waits, IPL masks") {
    FwHarness h("fw_nesting");
    h.run_for(0.01);
    REQUIRE(h.global<std::uint16_t>("done") == 1);
    const char* order = const_cast<const char*>(&h.global<char>("order"));
    CHECK(std::string(order, h.global<std::uint16_t>("n")) == "TUtAMU");
    CHECK(h.mcu->cpu.stats().max_nesting == 2);
    // Latency (request pending and enabled -> first ISR instruction). AD1 waits out the rest of
    // the Timer1 ISR (CYCLES(100) after raising it, plus the U1TX ISR); U1TX's worst wait is
    // main's IPL-6 window (CYCLES(50)); Timer1 itself only pays the 3-Tcy entry.
    const auto st = h.mcu->cpu.stats();
    const double tcy_us = 1e6 / h.clock.fcy_hz();
    MESSAGE("latency us: T1 ", st.isr.at("T1").max_latency.to_seconds() * 1e6, " U1TX ",
            st.isr.at("U1TX").max_latency.to_seconds() * 1e6, " AD1 ", st.isr.at("AD1").max_latency.to_seconds() * 1e6,
            " tcy_us ", tcy_us);
    CHECK(st.isr.at("T1").max_latency.to_seconds() * 1e6 == doctest::Approx(3 * tcy_us));
    CHECK(st.isr.at("U1TX").max_latency.to_seconds() * 1e6 >= 50 * tcy_us);
    CHECK(st.isr.at("U1TX").max_latency.to_seconds() * 1e6 < 80 * tcy_us);
    CHECK(st.isr.at("AD1").max_latency.to_seconds() * 1e6 >= 100 * tcy_us);
    CHECK(st.isr.at("AD1").max_latency.to_seconds() * 1e6 < 150 * tcy_us);
}

TEST_CASE("cpu: Sleep wakes on an enabled interrupt, not on a disabled one, and Fcy timers stop in Sleep") {
    FwHarness h("fw_sleep");
    h.run_for(2.0);
    CHECK(h.global<std::uint32_t>("t1_isr") == 10);
    CHECK(h.global<std::uint32_t>("wakeups") == 10);  // U1RXIF was set but not enabled: no extra wake-up
    CHECK(h.global<std::uint32_t>("phase") == 1);     // Timer1 on Fcy cannot wake Sleep
    // 10 periods of 3277 SOSC clocks = 1.00006 s, nearly all asleep.
    CHECK(h.mcu->cpu.stats().sleep.to_seconds() > 1.9);
    CHECK(h.diag.count("CPU", "sleep-forever") == 0);  // T1IE is still enabled, so no warning
}

TEST_CASE("cpu: software RESET reloads the firmware with fresh globals and sets RCON.SWR") {
    FwHarness h("fw_reset");
    h.run_for(0.01);
    CHECK(h.global<std::uint32_t>("boots") == 1);
    CHECK(h.global<std::uint32_t>("saw_swr") == 1);
    CHECK(h.global<std::uint32_t>("second_start") == 1);
    CHECK(h.mcu->cpu.stats().resets == 1);
    CHECK(h.mcu->cpu.firmware().loads() == 2);
}

TEST_CASE("cpu: a firmware crash is reported with simulated time and ISR, and the emulator survives") {
    FwHarness h("fw_crash");
    h.run_for(0.1);
    const auto& st = h.mcu->cpu.stats();
    CHECK(st.crashed);
    CHECK(st.crash.find("SIGSEGV") != std::string::npos);
    CHECK(st.crash.find("_T1Interrupt") != std::string::npos);
    INFO(st.crash);
    CHECK(st.crash.find("t=0.006") != std::string::npos);  // third 2 ms period
    CHECK(h.diag.count("CPU", "firmware-crash") == 1);
    CHECK(sc_core::sc_time_stamp() == sc_time(100, SC_MS));  // the run went on to its end
}

TEST_CASE("cpu: an interrupt not above the IPL wakes Sleep without vectoring, lowering the IPL takes it") {
    FwHarness h("fw_wake_ipl");
    h.run_for(0.02);
    CHECK(h.global<std::uint32_t>("done") == 1);
    CHECK(h.global<std::uint32_t>("flag_after_wake") == 1);   // woke with T1IF still pending
    CHECK(h.global<std::uint32_t>("isr_before_lower") == 0);  // not vectored at IPL 7
    CHECK(h.global<std::uint32_t>("isr_runs") == 1);          // taken once the IPL dropped
    CHECK(h.mcu->cpu.stats().wakeups >= 1);
    // The wake-up is at the Timer1 match, 328 SOSC clocks after start: 10.0 ms.
    const auto entries = h.rec.times("cpu.irq", IRQ_T1);
    REQUIRE(entries.size() == 1);
    CHECK(entries[0].to_seconds() == doctest::Approx(328.0 / 32768.0).epsilon(0.002));
}

TEST_CASE("cpu: DISI holds off priority 1-6 for n+1 cycles, not priority 7, and DISICNT counts down") {
    FwHarness h("fw_disi");
    h.run_for(0.002);
    CHECK(h.global<std::uint32_t>("done") == 1);
    CHECK(h.global<std::uint32_t>("u2tx_runs_in_window") == 1);     // priority 7 not held off
    CHECK(h.global<std::uint32_t>("u1tx_pending_in_window") == 1);  // priority 5 held off
    CHECK(h.global<std::uint32_t>("u1tx_runs") == 1);               // and taken when DISI ends
    const std::uint16_t seen = h.global<std::uint16_t>("disicnt_seen");
    CHECK(seen > 980);
    CHECK(seen <= 1001);
    // The U1TX ISR starts when the 1001-cycle window closes (250.25 us after DISI) plus entry.
    const auto u1 = h.rec.times("cpu.irq", IRQ_U1TX);
    const auto u2 = h.rec.times("cpu.irq", IRQ_U2TX);
    REQUIRE(u1.size() == 1);
    REQUIRE(u2.size() == 1);
    const double gap_us = (u1[0] - u2[0]).to_seconds() * 1e6;
    CHECK(gap_us > 245.0);
    CHECK(gap_us < 252.0);
}

TEST_CASE("cpu: a poll loop is fast-forwarded to the register's change, two reads in a row are not a loop") {
    FwHarness h("fw_poll");
    h.run_for(0.0101);
    // Timer1 matches at 40000 Tcy = 10 ms; the second pair of reads must not jump to the
    // next event (the next match at 20 ms).
    CHECK(h.global<std::uint32_t>("polls_done") == 2);
    const auto& st = h.mcu->cpu.stats();
    CHECK(st.fast_forwards >= 1);
    // The loop's 40 000 reads are counted (made or skipped), in a few host steps.
    CHECK(st.sfr_accesses > 39990);
    CHECK(st.sfr_accesses < 40020);
    CHECK(st.syncs < 10);
}

namespace {
struct PollExit {
    std::uint16_t tmr_after;
    std::uint64_t sfr_accesses, fast_forwards;
};
PollExit poll_exit(const char* firmware) {
    FwHarness h(firmware);
    h.run_for(0.0011);
    REQUIRE(h.global<std::uint32_t>("done") == 1);
    return {h.global<std::uint16_t>("tmr_after"), h.mcu->cpu.stats().sfr_accesses, h.mcu->cpu.stats().fast_forwards};
}
}  // namespace

// A fast-forwarded poll must end where the loop itself ends: at the first read at or after the
// change. It ended one loop period later (the skip took the read at the change too) until
// 2026-12-24, and on time when an unrelated kernel event split the wait: the timing depended on
// such events (emu run --uart's poll events changed the walk's ISR times). The two firmware
// builds read IFS0 at the same instants (one access per cycle), so both must see the same TMR1
// after the loop and count the same reads; SystemC elaborates once per process, hence two cases
// that check the one figure the read-by-read loop gives.
constexpr std::uint16_t kTmrAfterPoll = 1;
TEST_CASE("cpu: a poll made read by read ends at the first read after the change (fw_poll_exit_plain)") {
    const PollExit plain = poll_exit("fw_poll_exit_plain");
    CHECK(plain.fast_forwards == 0);
    CHECK(plain.tmr_after == kTmrAfterPoll);
    MESSAGE("reads: " << plain.sfr_accesses);
}
TEST_CASE("cpu: a fast-forwarded poll ends at the same read as the loop made read by read (fw_poll_exit)") {
    const PollExit ff = poll_exit("fw_poll_exit");
    CHECK(ff.fast_forwards >= 1);
    CHECK(ff.tmr_after == kTmrAfterPoll);
    MESSAGE("reads: " << ff.sfr_accesses);
}

TEST_CASE("cpu: a busy loop on a C variable alone is stopped by the hang watchdog and reported") {
    FwHarness h("fw_hang");
    h.mcu->cpu.set_hang_timeout(1.0);  // host seconds; the default is 10
    h.run_for(0.01);
    CHECK(h.global<std::uint32_t>("entered") == 1);
    const auto st = h.mcu->cpu.stats();
    CHECK(st.crashed);
    CHECK(st.crash.find("hang") != std::string::npos);
    CHECK(h.diag.count("CPU", "firmware-hang") == 1);
    CHECK(sc_core::sc_time_stamp() == sc_time(10, SC_MS));  // the run still reached its end
}

TEST_CASE("cpu: the watchdog (FWDTEN = 1, 4.13 ms) wakes Sleep without a reset, resets a loop without CLRWDT (RCON.WDTO)") {
    FwHarness h("fw_wdt");
    CHECK(h.mcu->cpu.config1() == ((0x7FFF & ~0x001F) | 2));
    CHECK(h.mcu->cpu.wdt_period().to_seconds() == doctest::Approx(32.0 * 4.0 / 31000.0));
    h.run_for(0.004);
    CHECK(h.mcu->cpu.stats().wdt_wakeups == 0);  // 4.13 ms not yet over
    h.run_for(0.0045);                           // to 8.5 ms: woken at 4.13, reset at ~8.27
    CHECK(h.mcu->cpu.stats().wdt_wakeups == 1);
    CHECK(h.mcu->cpu.stats().wdt_resets == 1);
    CHECK(h.mcu->cpu.stats().resets == 1);
    h.run_for(0.03);  // the second start clears it every 250 us: no more resets
    CHECK(h.global<std::uint32_t>("saw_wdto") == 1);
    CHECK(h.global<std::uint32_t>("cleared_loops") > 100);
    CHECK(h.mcu->cpu.stats().wdt_resets == 1);
    CHECK(h.diag.count("CPU", "wdt-reset") == 1);
}

TEST_CASE("cpu: a firmware module without CONFIG1 runs with the watchdog off") {
    FwHarness h("fw_reset");
    CHECK(h.mcu->cpu.config1() == 0x7F7F);
    h.run_for(1.0);  // asleep, no CLRWDT, far longer than any WDT period short of 131 s
    CHECK(h.mcu->cpu.stats().wdt_resets == 0);
    CHECK(h.mcu->cpu.stats().wdt_wakeups == 0);
}
