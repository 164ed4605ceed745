// trace.json: a Chrome trace-event file that Perfetto (ui.perfetto.dev) and chrome://tracing
// open. From the trace signals models emit it makes:
// - slices: ISRs per vector on the "CPU" track (nested as they nest; args: latency_ns), Sleep
//   and Idle on "power", I2C transactions (Start to Stop) per bus (args: address, direction,
//   bytes_written, bytes_read), flash BUSY periods (args: operation, address);
// - counters: FIFO fill per sensor, the battery voltage, the CPU's IPL, any other value signal;
// - instant events: the run's findings, on the "findings" track.
// A slice is written when it closes (with the args it gathered); every slice still open at the
// run's end is closed there. Events go through a SpillSort (memory flat in the run's length)
// and come out sorted by time, then by arrival, so the file is byte-identical between runs.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "emu/sim/spill_sort.hpp"
#include "emu/sim/trace_window.hpp"
#include "models/core/diagnostics.hpp"
#include "models/core/trace.hpp"

namespace emu::sim {

class PerfettoWriter : public TraceSink {
public:
    static constexpr std::size_t kDefaultChunk = 1u << 16;
    explicit PerfettoWriter(std::string spill_prefix, std::size_t chunk_events = kDefaultChunk,
                            TraceWindow window = {});

    void wire(const std::string& signal, int level, const sc_core::sc_time& t) override;
    void value(const std::string& signal, std::int64_t v, unsigned width, const sc_core::sc_time& t) override;
    void arg(const std::string& signal, const char* key, std::int64_t v) override;
    void arg(const std::string& signal, const char* key, const std::string& text) override;

    // Closes what is open, adds the findings, writes the file. Throws std::runtime_error
    // naming the file if it cannot. Call once.
    void write(const std::string& path, const sc_core::sc_time& end, const std::vector<Finding>& findings);
    std::size_t events() const { return sorter_.size(); }

private:
    struct Open {
        std::uint64_t t_ps, seq;
        std::string name;
        nlohmann::ordered_json args = nlohmann::ordered_json::object();
        int bytes_tx = 0, bytes_rx = 0, addresses = 0;  // I2C transactions
    };
    int tid(const std::string& track);
    void begin(const std::string& track, const std::string& name, const std::string& signal, std::uint64_t t_ps);
    void end(const std::string& track, std::uint64_t t_ps);
    void emit(std::uint64_t t_ps, std::uint64_t seq, char ph, const std::string& track, const std::string& name,
              const std::string& tail);
    nlohmann::ordered_json& args_for(const std::string& signal);

    TraceWindow window_;
    SpillSort sorter_;
    std::uint64_t seq_;
    std::map<std::string, int> tids_;
    std::vector<std::string> tracks_;                       // by tid - 1: order of first event
    std::map<std::string, std::vector<Open>> open_;         // per track, innermost last
    std::map<std::string, nlohmann::ordered_json> pending_;  // per signal: args for its next slice
    std::vector<std::int64_t> isr_stack_;
    std::map<std::string, std::int64_t> last_;       // last value per value signal
    std::map<std::string, std::int64_t> at_from_;    // counters: the value at the window's start
};

}  // namespace emu::sim
