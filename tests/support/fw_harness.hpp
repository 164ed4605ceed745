// A whole PIC24FJ64GB004 running a test firmware module (tests/firmware/NAME.c, built to
// <build>/bin/firmware/NAME.so), with a trace recorder so tests can see when ISRs ran and
// pins changed. One per TEST_CASE (SystemC elaborates once per process).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <systemc>

#include "emu/mcu/pic24fj64gb004.hpp"
#include "models/core/trace.hpp"

namespace emu::test {

struct TraceEvent {
    std::string signal;
    std::int64_t v;
    sc_core::sc_time t;
};

struct RecordingSink : TraceSink {
    std::vector<TraceEvent> events;
    void wire(const std::string& s, int level, const sc_core::sc_time& t) override { events.push_back({s, level, t}); }
    void value(const std::string& s, std::int64_t v, unsigned, const sc_core::sc_time& t) override {
        events.push_back({s, v, t});
    }
    // Times at which signal took value v, in order.
    std::vector<sc_core::sc_time> times(const std::string& signal, std::int64_t v) const {
        std::vector<sc_core::sc_time> out;
        for (const auto& e : events)
            if (e.signal == signal && e.v == v) out.push_back(e.t);
        return out;
    }
};

struct FwHarness {
    Diagnostics diag;
    Trace trace;
    RecordingSink rec;
    mcu::Clock clock;
    std::unique_ptr<mcu::Pic24fj64gb004> mcu;

    // params: firmware parameters (emu/mcu/fw_params.hpp), set before main() and after every reset.
    explicit FwHarness(const std::string& firmware_name, mcu::FwParamValues params = {}) {
        trace.add(&rec);
        mcu = std::make_unique<mcu::Pic24fj64gb004>("mcu", diag, trace, clock,
                                                     std::string(EMU_FIRMWARE_DIR) + "/" + firmware_name + ".so");
        mcu->cpu.firmware().set_params(std::move(params));
    }
    void run_for(double seconds) { sc_core::sc_start(sc_core::sc_time(seconds, sc_core::SC_SEC)); }
    template <class T>
    T& global(const std::string& name) {
        void* p = mcu->cpu.firmware().symbol(name);
        if (!p) throw std::runtime_error("firmware has no global " + name);
        return *static_cast<T*>(p);
    }
};

}  // namespace emu::test
