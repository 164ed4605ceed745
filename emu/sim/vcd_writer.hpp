// Value Change Dump (IEEE 1364 section 18) of pins and CPU state. The CPU reports from ahead
// of the kernel (DESIGN.md, Time) and lazily computed FIFO levels report late, but VCD needs
// one ascending time line: changes go to a SpillSort (sorted runs in the staging folder, so
// memory stays flat however long the run) and are merged into the files at the end.
//
// Two forms from the same changes, with one scope per chip or peripheral (the part of the
// name before its first '.'; pins, bare names, in `pins`) under the top scope `emu`:
// - trace.vcd, for GTKWave: multi-bit signals as vectors (`b101 id`);
// - trace_logic.vcd (`--trace logic`), for sigrok/PulseView: libsigrok 0.5 stops reading a
//   VCD at its first vector value, so every vector is split into 1-bit wires `name [n]`.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "emu/sim/spill_sort.hpp"
#include "emu/sim/trace_window.hpp"
#include "models/core/trace.hpp"

namespace emu::sim {

class VcdWriter : public TraceSink {
public:
    // Run files go to spill_prefix.run<N>; chunk_changes changes are kept in memory at most.
    static constexpr std::size_t kDefaultChunk = 1u << 18;
    explicit VcdWriter(std::string spill_prefix, std::size_t chunk_changes = kDefaultChunk,
                       TraceWindow window = {});

    void wire(const std::string& signal, int level, const sc_core::sc_time& t) override;
    void value(const std::string& signal, std::int64_t v, unsigned width, const sc_core::sc_time& t) override;

    // Writes the files (an empty path: that form is not written); timescale 1 ns. Throws
    // std::runtime_error naming the file if it cannot. Call once.
    void write(const std::string& vcd_path, const std::string& logic_path, const sc_core::sc_time& end);
    std::size_t changes() const { return changes_; }
    std::size_t spill_runs() const { return sorter_.runs(); }

private:
    struct Signal {
        std::string name;
        unsigned width;
        std::int64_t at_from;  // the value at the window's start (-1: x)
    };
    int id_of(const std::string& name, unsigned width);
    void change(const std::string& name, unsigned width, std::int64_t v, const sc_core::sc_time& t);

    TraceWindow window_;
    std::map<std::string, int> ids_;
    std::vector<Signal> signals_;  // by id: the order of first report
    SpillSort sorter_;
    std::uint64_t seq_ = 0;
    std::size_t changes_ = 0;
};

}  // namespace emu::sim
