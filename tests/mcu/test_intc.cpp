// Intc: raising a flag that is already set changes nothing (Intc::raise returns without
// recomputing; this checks that the shortcut keeps what a full update gives).
#include <doctest/doctest.h>

#include "support/mcu_harness.hpp"

using namespace emu;
using sc_core::SC_US;
using sc_core::sc_time;

TEST_CASE("intc: raising a pending flag again keeps its pending_since, the request and the wake event") {
    test::McuHarness h;
    h.run([&] {
        // T1 (IRQ 3): IEC0.T1IE = 1, IPC0.T1IP = 4 by reset.
        h.set(SFR_IEC0, IEC0_T1IE);
        h.wait_for(1, SC_US);
        const sc_time t1 = h.now();
        h.intc.raise(IRQ_T1, t1);
        CHECK(h.intc.highest().irq == IRQ_T1);
        CHECK(h.intc.highest().priority == 4);
        CHECK(h.intc.pending_since(IRQ_T1) == t1);
        // The wake event is notified only when a request appears while the CPU waits for one
        // in the kernel (counted by kernel_notifications, which the CPU's cache of the
        // kernel's next activity reads).
        h.intc.set_cpu_waiting(true);
        const std::uint64_t notified = kernel_notifications;
        h.wait_for(2, SC_US);
        h.intc.raise(IRQ_T1, h.now());  // already set: latency still counts from t1
        h.wait_for(1, SC_US);
        CHECK(h.intc.pending_since(IRQ_T1) == t1);
        CHECK(h.intc.highest().irq == IRQ_T1);
        CHECK(kernel_notifications == notified);
        // Cleared by software, raised again: a new request from the new time.
        h.clear(SFR_IFS0, IFS0_T1IF);
        CHECK(h.intc.highest().priority == 0);
        const sc_time t2 = h.now();
        h.intc.raise(IRQ_T1, t2);
        h.wait_for(1, SC_US);
        CHECK(h.intc.pending_since(IRQ_T1) == t2);
        CHECK(kernel_notifications == notified + 1);
        // With no CPU waiting (it runs, or waits through its Idle by itself and tests
        // wake_request()), a fresh request is not a kernel activity: the same request, no event.
        h.intc.set_cpu_waiting(false);
        h.clear(SFR_IFS0, IFS0_T1IF);
        const sc_time t3 = h.now();
        h.intc.raise(IRQ_T1, t3);
        CHECK(h.intc.wake_request());
        CHECK(h.intc.pending_since(IRQ_T1) == t3);
        CHECK(sc_core::sc_time_to_pending_activity() > sc_core::SC_ZERO_TIME);
        h.wait_for(1, SC_US);
        CHECK(kernel_notifications == notified + 1);
    });
}
