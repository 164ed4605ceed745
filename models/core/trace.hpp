// The interface every model reports its activity through, for waveform and timeline files.
// Sinks (emu/sim: VCD for GTKWave, Chrome trace for Perfetto) decide what to keep. Calls arrive
// in simulated-time order per signal; a sink must not assume global order across signals
// because the CPU runs ahead of the kernel (DESIGN.md, Time).
#pragma once

#include <cstdint>
#include <string>

#include <systemc>

namespace emu {

class TraceSink {
public:
    virtual ~TraceSink() = default;
    // A 1-bit signal (a pin, a net) changed level. 'x' for floating is level = -1.
    virtual void wire(const std::string& signal, int level, const sc_core::sc_time& t) = 0;
    // A small integer signal changed (CPU state, IPL, ISR level, FIFO fill).
    virtual void value(const std::string& signal, std::int64_t v, unsigned width,
                       const sc_core::sc_time& t) = 0;
    // A detail of the slice that signal's current change opened, or if none is open, of the
    // next one it opens (trace.json args: I2C address, flash operation, ISR latency). Call it
    // in time order with the signal's own reports. Sinks that draw no slices ignore it.
    virtual void arg(const std::string& /*signal*/, const char* /*key*/, std::int64_t /*v*/) {}
    virtual void arg(const std::string& /*signal*/, const char* /*key*/, const std::string& /*text*/) {}
};

// Fans out to any number of sinks; does nothing when it has none (the usual, fast case).
class Trace {
public:
    void add(TraceSink* sink) { sinks_[count_++] = sink; }
    bool enabled() const { return count_ != 0; }
    void wire(const std::string& s, int level, const sc_core::sc_time& t) {
        for (unsigned i = 0; i < count_; ++i) sinks_[i]->wire(s, level, t);
    }
    void value(const std::string& s, std::int64_t v, unsigned width, const sc_core::sc_time& t) {
        for (unsigned i = 0; i < count_; ++i) sinks_[i]->value(s, v, width, t);
    }
    void arg(const std::string& s, const char* key, std::int64_t v) {
        for (unsigned i = 0; i < count_; ++i) sinks_[i]->arg(s, key, v);
    }
    void arg(const std::string& s, const char* key, const std::string& text) {
        for (unsigned i = 0; i < count_; ++i) sinks_[i]->arg(s, key, text);
    }

private:
    TraceSink* sinks_[4] = {};
    unsigned count_ = 0;
};

}  // namespace emu
