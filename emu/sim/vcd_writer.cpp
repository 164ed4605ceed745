#include "vcd_writer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace emu::sim {

namespace {

std::string vcd_id(int n) {
    // Identifiers from the printable range '!'..'~' (IEEE 1364 18.2.1).
    std::string s;
    do {
        s += static_cast<char>('!' + n % 94);
        n /= 94;
    } while (n);
    return s;
}

using File = std::unique_ptr<FILE, int (*)(FILE*)>;

// The scope tree: "cpu.ipl" is ipl in scope cpu, "SCK1" is SCK1 in scope pins.
struct Scope {
    std::map<std::string, Scope> scopes;
    std::map<std::string, int> vars;  // name -> signal id
};

void place(Scope& top, std::string name, int id) {
    std::replace(name.begin(), name.end(), ' ', '_');
    Scope* s = &top;
    if (name.find('.') == std::string::npos) s = &top.scopes["pins"];
    std::size_t dot;
    while ((dot = name.find('.')) != std::string::npos) {
        s = &s->scopes[name.substr(0, dot)];
        name.erase(0, dot + 1);
    }
    s->vars[name] = id;
}

// One output form: its file, its identifiers, and how it writes a value.
struct Form {
    File f{nullptr, &std::fclose};
    std::string path;
    bool split = false;           // vectors as 1-bit wires (trace_logic.vcd)
    std::vector<int> first_code;  // per signal id: its identifier number (split: of bit 0)
    std::vector<std::int64_t> last;  // split: the last value written per signal (-1: x)

    // flat: the scope path before a var's name in the split form, "cpu_" for cpu.ipl: sigrok
    // ignores scopes, and gyro.fifo and mma8451q.fifo would both be "fifo" there.
    void declare(const Scope& s, const std::string& name, const std::vector<unsigned>& widths,
                 const std::string& flat) {
        std::fprintf(f.get(), "$scope module %s $end\n", name.c_str());
        for (const auto& [var_name, id] : s.vars) {
            const std::string var = split ? flat + var_name : var_name;
            const unsigned w = widths[id];
            if (!split || w == 1) {
                std::fprintf(f.get(), "$var wire %u %s %s $end\n", w, vcd_id(first_code[id]).c_str(), var.c_str());
            } else {
                for (unsigned b = 0; b < w; ++b)
                    std::fprintf(f.get(), "$var wire 1 %s %s [%u] $end\n", vcd_id(first_code[id] + b).c_str(),
                                 var.c_str(), b);
            }
        }
        for (const auto& [sub, child] : s.scopes)
            declare(child, sub, widths, flat.empty() && name == "emu" && sub == "pins" ? "" : flat + sub + "_");
        std::fputs("$upscope $end\n", f.get());
    }
    static char bit(std::int64_t v, unsigned b) { return v < 0 ? 'x' : (((v >> b) & 1) ? '1' : '0'); }
    void put(int id, unsigned w, std::int64_t v, bool all) {
        if (w == 1) {
            std::fprintf(f.get(), "%c%s\n", bit(v, 0), vcd_id(first_code[id]).c_str());
        } else if (!split) {
            if (v < 0) {
                std::fprintf(f.get(), "bx %s\n", vcd_id(first_code[id]).c_str());
                return;
            }
            char bits[65];
            for (unsigned i = 0; i < w; ++i) bits[i] = bit(v, w - 1 - i);
            bits[w] = 0;
            std::fprintf(f.get(), "b%s %s\n", bits, vcd_id(first_code[id]).c_str());
        } else {
            const std::int64_t old = last[id];
            for (unsigned b = 0; b < w; ++b)
                if (all || old < 0 || v < 0 || bit(old, b) != bit(v, b))
                    std::fprintf(f.get(), "%c%s\n", bit(v, b), vcd_id(first_code[id] + b).c_str());
            last[id] = v;
        }
    }
};

}  // namespace

VcdWriter::VcdWriter(std::string spill_prefix, std::size_t chunk_changes, TraceWindow window)
    : window_(window), sorter_(std::move(spill_prefix), chunk_changes) {}

int VcdWriter::id_of(const std::string& name, unsigned width) {
    auto it = ids_.find(name);
    if (it != ids_.end()) return it->second;
    const int id = static_cast<int>(signals_.size());
    ids_.emplace(name, id);
    signals_.push_back({name, width, -1});
    return id;
}

void VcdWriter::change(const std::string& name, unsigned width, std::int64_t v, const sc_core::sc_time& t) {
    const auto t_ps = static_cast<std::uint64_t>(t.value());
    if (t_ps > window_.to_ps) return;  // past the window: a signal that only changes there is left out
    const int id = id_of(name, width);
    if (t_ps < window_.from_ps) {
        // Reports come in time order per signal: the last one before FROM is the value at FROM.
        signals_[id].at_from = v;
        return;
    }
    char rec[sizeof(std::int32_t) + sizeof(std::int64_t)];
    const std::int32_t id32 = id;
    std::memcpy(rec, &id32, sizeof id32);
    std::memcpy(rec + sizeof id32, &v, sizeof v);
    sorter_.push(t_ps / 1000, seq_++, rec, sizeof rec);
    ++changes_;
}

void VcdWriter::wire(const std::string& signal, int level, const sc_core::sc_time& t) { change(signal, 1, level, t); }

void VcdWriter::value(const std::string& signal, std::int64_t v, unsigned width, const sc_core::sc_time& t) {
    change(signal, width, v, t);
}

void VcdWriter::write(const std::string& vcd_path, const std::string& logic_path, const sc_core::sc_time& end) {
    std::vector<Form> forms;
    for (const auto* p : {&vcd_path, &logic_path}) {
        if (p->empty()) continue;
        Form fm;
        fm.path = *p;
        fm.split = p == &logic_path;
        fm.f = File(std::fopen(p->c_str(), "w"), &std::fclose);
        if (!fm.f) throw std::runtime_error(fmt::format("cannot write {}", *p));
        int code = 0;
        for (const auto& s : signals_) {
            fm.first_code.push_back(code);
            code += fm.split ? static_cast<int>(s.width) : 1;
        }
        fm.last.assign(signals_.size(), -1);
        forms.push_back(std::move(fm));
    }
    Scope top;
    std::vector<unsigned> widths;
    for (std::size_t id = 0; id < signals_.size(); ++id) {
        place(top, signals_[id].name, static_cast<int>(id));
        widths.push_back(signals_[id].width);
    }
    const std::uint64_t from_ns = window_.from_ps / 1000;
    for (auto& fm : forms) {
        // No date: the file must be byte-identical between runs (DESIGN.md, Determinism).
        std::fputs("$version emu $end\n$timescale 1 ns $end\n", fm.f.get());
        fm.declare(top, "emu", widths, "");
        std::fputs("$enddefinitions $end\n", fm.f.get());
        // Initial values: x until the first change (VCD's own convention for unknown), or the
        // value at the window's start.
        std::fprintf(fm.f.get(), "#%llu\n$dumpvars\n", static_cast<unsigned long long>(from_ns));
        for (std::size_t id = 0; id < signals_.size(); ++id)
            fm.put(static_cast<int>(id), signals_[id].width, signals_[id].at_from, true);
        std::fputs("$end\n", fm.f.get());
    }
    std::uint64_t last = from_ns;
    sorter_.drain([&](std::uint64_t t_ns, const std::string& rec) {
        std::int32_t id = 0;
        std::int64_t v = 0;
        std::memcpy(&id, rec.data(), sizeof id);
        std::memcpy(&v, rec.data() + sizeof id, sizeof v);
        for (auto& fm : forms) {
            if (t_ns != last) std::fprintf(fm.f.get(), "#%llu\n", static_cast<unsigned long long>(t_ns));
            fm.put(id, signals_[id].width, v, false);
        }
        last = t_ns;
    });
    const std::uint64_t end_ns = std::min<std::uint64_t>(static_cast<std::uint64_t>(end.value()), window_.to_ps) / 1000;
    for (auto& fm : forms) {
        if (end_ns > last) std::fprintf(fm.f.get(), "#%llu\n", static_cast<unsigned long long>(end_ns));
        if (std::ferror(fm.f.get()) || std::fclose(fm.f.release()) != 0)
            throw std::runtime_error(fmt::format("cannot write {} (disk full?)", fm.path));
    }
}

}  // namespace emu::sim
