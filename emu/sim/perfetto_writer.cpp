#include "perfetto_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "pic24fj64gb004.h"

namespace emu::sim {

namespace {

constexpr std::int64_t kNoIrq = 255;  // cpu.irq when no ISR runs (emu/mcu/cpu.cpp)
// Events get sequence numbers from here; below it are the counters' values at the window's start.
constexpr std::uint64_t kSeqBase = std::uint64_t{1} << 40;

std::string irq_name(std::int64_t irq) {
    switch (irq) {
#define EMU_IRQ_CASE(n, shortname, isr) \
    case n: return #shortname;
        PIC24_IRQ_LIST(EMU_IRQ_CASE)
#undef EMU_IRQ_CASE
        default: return fmt::format("IRQ{}", irq);
    }
}

bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The track a slice signal draws on.
std::string track_of(const std::string& signal) {
    if (signal == "cpu.irq") return "CPU";
    if (signal == "cpu.state") return "power";
    if (ends_with(signal, ".event")) return signal.substr(0, signal.size() - 6);
    if (ends_with(signal, ".busy")) return signal.substr(0, signal.size() - 5);
    return signal;
}

// ts in microseconds with nanosecond digits: exact and identical on every run.
std::string ts(std::uint64_t ps) {
    const std::uint64_t ns = ps / 1000;
    return fmt::format("{}.{:03}", ns / 1000, ns % 1000);
}

// s as JSON string content (escaped, without the quotes).
std::string json_text(const std::string& s) {
    const std::string q = nlohmann::json(s).dump();
    return q.substr(1, q.size() - 2);
}

}  // namespace

PerfettoWriter::PerfettoWriter(std::string spill_prefix, std::size_t chunk_events, TraceWindow window)
    : window_(window), sorter_(std::move(spill_prefix), chunk_events), seq_(kSeqBase) {}

int PerfettoWriter::tid(const std::string& track) {
    const auto it = tids_.emplace(track, static_cast<int>(tids_.size()) + 1);
    if (it.second) tracks_.push_back(track);
    return it.first->second;
}

void PerfettoWriter::emit(std::uint64_t t_ps, std::uint64_t seq, char ph, const std::string& track,
                          const std::string& name, const std::string& tail) {
    sorter_.push(t_ps, seq,
                 fmt::format("{{\"ph\":\"{}\",\"pid\":1,\"tid\":{},\"ts\":{},\"name\":\"{}\"{}}}", ph, tid(track),
                             ts(t_ps), name, tail));
}

void PerfettoWriter::begin(const std::string& track, const std::string& name, const std::string& signal,
                           std::uint64_t t_ps) {
    Open o{t_ps, seq_++, name};
    const auto p = pending_.find(signal);
    if (p != pending_.end()) {
        o.args = std::move(p->second);
        pending_.erase(p);
    }
    open_[track].push_back(std::move(o));
}

void PerfettoWriter::end(const std::string& track, std::uint64_t t_ps) {
    auto& stack = open_[track];
    if (stack.empty()) return;
    Open o = std::move(stack.back());
    stack.pop_back();
    const std::uint64_t e_seq = seq_++;
    if (t_ps < window_.from_ps || o.t_ps > window_.to_ps) return;  // wholly outside the window
    if (o.addresses) {
        o.args["bytes_written"] = o.bytes_tx - o.addresses;  // the address bytes are transmits too
        o.args["bytes_read"] = o.bytes_rx;
    }
    const std::string tail = o.args.empty() ? "" : ",\"args\":" + o.args.dump();
    emit(std::max(o.t_ps, window_.from_ps), o.seq, 'B', track, o.name, tail);
    emit(std::min(t_ps, window_.to_ps), e_seq, 'E', track, o.name, "");
}

nlohmann::ordered_json& PerfettoWriter::args_for(const std::string& signal) {
    auto& stack = open_[track_of(signal)];
    return stack.empty() ? pending_[signal] : stack.back().args;
}

void PerfettoWriter::arg(const std::string& signal, const char* key, std::int64_t v) {
    auto& stack = open_[track_of(signal)];
    if (ends_with(signal, ".event") && !stack.empty() && std::string(key) == "read") {
        // I2C: one R/W bit per address phase; a write then a Repeated Start read is "write+read".
        Open& o = stack.back();
        const std::string dir = v ? "read" : "write";
        const std::string had = o.args.value("direction", "");
        if (had.empty()) o.args["direction"] = dir;
        else if (had.size() < dir.size() || had.compare(had.size() - dir.size(), dir.size(), dir) != 0)
            o.args["direction"] = had + "+" + dir;
        ++o.addresses;
        return;
    }
    // An ISR's latency is of the ISR it enters, not of one it interrupts (nesting).
    if (signal == "cpu.irq") pending_[signal][key] = v;
    else args_for(signal)[key] = v;
}

void PerfettoWriter::arg(const std::string& signal, const char* key, const std::string& text) {
    auto& a = args_for(signal);
    if (!a.contains(key)) a[key] = text;  // an I2C transaction: its first address
}

void PerfettoWriter::wire(const std::string& signal, int level, const sc_core::sc_time& t) {
    // Only BUSY-like wires make slices; pins are for the VCD.
    if (!ends_with(signal, ".busy")) return;
    const std::string track = track_of(signal);
    const auto t_ps = static_cast<std::uint64_t>(t.value());
    if (level == 1) begin(track, "busy", signal, t_ps);
    else end(track, t_ps);
}

void PerfettoWriter::value(const std::string& signal, std::int64_t v, unsigned, const sc_core::sc_time& t) {
    const auto t_ps = static_cast<std::uint64_t>(t.value());
    const auto it = last_.find(signal);
    const bool had = it != last_.end();
    const std::int64_t old = had ? it->second : 0;
    const bool changed = !had || old != v;
    last_[signal] = v;
    if (signal == "cpu.irq") {
        // Entry pushes the vector; a change back to the one below (or to none) is the exit.
        if (v == kNoIrq || (isr_stack_.size() >= 2 && v == isr_stack_[isr_stack_.size() - 2])) {
            if (!isr_stack_.empty()) {
                end("CPU", t_ps);
                isr_stack_.pop_back();
            }
        } else if (isr_stack_.empty() || v != isr_stack_.back()) {
            isr_stack_.push_back(v);
            begin("CPU", irq_name(v), signal, t_ps);
        }
        return;
    }
    if (signal == "cpu.state") {  // 0 run, 1 idle, 2 sleep, 3 halted
        if (!changed) return;
        static const char* names[] = {"run", "Idle", "Sleep", "halted"};
        if (had && old > 0 && old <= 3) end("power", t_ps);
        if (v > 0 && v <= 3) begin("power", names[v], signal, t_ps);
        return;
    }
    if (ends_with(signal, ".event")) {  // I2C master ops (emu/mcu/i2c_master.hpp Op): 1 start, 2 restart, 3 stop
        const std::string bus = track_of(signal);
        auto& stack = open_[bus];
        if (v == 1 && stack.empty()) {
            begin(bus, "transaction", signal, t_ps);
        } else if (!stack.empty()) {
            if (v == 6) ++stack.back().bytes_tx;  // transmit
            if (v == 4) ++stack.back().bytes_rx;  // receive
            if (v == 0 && had && old == 3) end(bus, t_ps);
        }
        return;
    }
    if (!changed || t_ps > window_.to_ps) return;
    if (t_ps < window_.from_ps) {
        at_from_[signal] = v;
        return;
    }
    emit(t_ps, seq_++, 'C', "counters", signal, fmt::format(",\"args\":{{\"value\":{}}}", v));
}

void PerfettoWriter::write(const std::string& path, const sc_core::sc_time& end_t, const std::vector<Finding>& findings) {
    const auto end_ps = static_cast<std::uint64_t>(end_t.value());
    // Close what is still open at the end of the run (innermost first), tracks in name order.
    for (auto& [track, stack] : open_)
        while (!stack.empty()) end(track, end_ps);
    isr_stack_.clear();
    std::uint64_t i = 0;
    for (const auto& [signal, v] : at_from_)
        emit(window_.from_ps, i++, 'C', "counters", signal, fmt::format(",\"args\":{{\"value\":{}}}", v));
    for (const auto& f : findings) {
        const auto t_ps = static_cast<std::uint64_t>(f.t.value());
        if (!window_.contains(t_ps)) continue;
        const nlohmann::ordered_json a = {
            {"severity", to_string(f.severity)}, {"source", f.source}, {"message", f.message}};
        emit(t_ps, seq_++, 'i', "findings", json_text(f.code),
             ",\"s\":\"t\",\"args\":" + a.dump());
    }
    std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
    if (!f) throw std::runtime_error(fmt::format("cannot write {}", path));
    std::fputs("{\"displayTimeUnit\":\"ns\",\"traceEvents\":[\n", f.get());
    std::fputs("{\"ph\":\"M\",\"pid\":1,\"name\":\"process_name\",\"args\":{\"name\":\"emu\"}}", f.get());
    for (std::size_t k = 0; k < tracks_.size(); ++k)
        std::fprintf(f.get(), ",\n{\"ph\":\"M\",\"pid\":1,\"tid\":%zu,\"name\":\"thread_name\",\"args\":{\"name\":\"%s\"}}",
                     k + 1, tracks_[k].c_str());
    sorter_.drain([&](std::uint64_t, const std::string& line) {
        std::fputs(",\n", f.get());
        std::fwrite(line.data(), 1, line.size(), f.get());
    });
    std::fputs("\n]}\n", f.get());
    if (std::ferror(f.get()) || std::fclose(f.release()) != 0)
        throw std::runtime_error(fmt::format("cannot write {} (disk full?)", path));
}

}  // namespace emu::sim
