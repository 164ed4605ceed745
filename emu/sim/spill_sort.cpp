#include "spill_sort.hpp"

#include <algorithm>
#include <memory>
#include <queue>
#include <stdexcept>

#include <fmt/format.h>

namespace emu::sim {

namespace {

// At most this many runs are merged at once (file handles, read buffers); more are merged
// into bigger runs first.
constexpr std::size_t kFanIn = 64;
constexpr std::size_t kReadBuffer = 64 * 1024;

using File = std::unique_ptr<FILE, int (*)(FILE*)>;

File open_or_throw(const std::string& path, const char* mode) {
    File f(std::fopen(path.c_str(), mode), &std::fclose);
    if (!f) throw std::runtime_error(fmt::format("trace: cannot open the spill file {}", path));
    return f;
}

void put(FILE* f, std::uint64_t t, std::uint64_t seq, const char* data, std::uint32_t size) {
    std::fwrite(&t, sizeof t, 1, f);
    std::fwrite(&seq, sizeof seq, 1, f);
    std::fwrite(&size, sizeof size, 1, f);
    if (size) std::fwrite(data, 1, size, f);
}

// One sorted run being read back.
struct Reader {
    File f{nullptr, &std::fclose};
    std::vector<char> buf;
    std::uint64_t t = 0, seq = 0;
    std::string data;
    bool next() {
        std::uint32_t size = 0;
        if (std::fread(&t, sizeof t, 1, f.get()) != 1) return false;
        if (std::fread(&seq, sizeof seq, 1, f.get()) != 1 || std::fread(&size, sizeof size, 1, f.get()) != 1)
            throw std::runtime_error("trace: a spill file ends inside a record");
        data.resize(size);
        if (size && std::fread(&data[0], 1, size, f.get()) != size)
            throw std::runtime_error("trace: a spill file ends inside a record");
        return true;
    }
};

}  // namespace

SpillSort::SpillSort(std::string run_prefix, std::size_t chunk_records)
    : prefix_(std::move(run_prefix)), chunk_(std::max<std::size_t>(chunk_records, 1)) {}

SpillSort::~SpillSort() {
    for (const auto& p : runs_) std::remove(p.c_str());
}

std::string SpillSort::new_run_path() { return fmt::format("{}.run{}", prefix_, next_run_++); }

void SpillSort::push(std::uint64_t t, std::uint64_t seq, const void* data, std::size_t size) {
    recs_.push_back({t, seq, static_cast<std::uint32_t>(bytes_.size()), static_cast<std::uint32_t>(size)});
    bytes_.append(static_cast<const char*>(data), size);
    ++count_;
    if (recs_.size() >= chunk_) spill();
}

void SpillSort::spill() {
    std::sort(recs_.begin(), recs_.end(),
              [](const Rec& a, const Rec& b) { return a.t != b.t ? a.t < b.t : a.seq < b.seq; });
    const std::string path = new_run_path();
    File f = open_or_throw(path, "wb");
    runs_.push_back(path);
    for (const auto& r : recs_) put(f.get(), r.t, r.seq, bytes_.data() + r.off, r.size);
    if (std::ferror(f.get()) || std::fclose(f.release()) != 0)
        throw std::runtime_error(fmt::format("trace: cannot write the spill file {} (disk full?)", path));
    recs_.clear();
    bytes_.clear();
}

void SpillSort::merge(std::size_t first, std::size_t last, bool with_memory,
                      const std::function<void(std::uint64_t, std::uint64_t, const std::string&)>& f) {
    std::vector<Reader> readers(last - first);
    for (std::size_t i = 0; i < readers.size(); ++i) {
        readers[i].f = open_or_throw(runs_[first + i], "rb");
        readers[i].buf.resize(kReadBuffer);
        std::setvbuf(readers[i].f.get(), readers[i].buf.data(), _IOFBF, kReadBuffer);
    }
    // The memory chunk is the last source, already sorted by the caller.
    std::size_t mem_i = 0;
    const std::size_t mem_src = readers.size();
    std::string mem_data;
    auto key_less = [](std::uint64_t ta, std::uint64_t sa, std::uint64_t tb, std::uint64_t sb) {
        return ta != tb ? ta < tb : sa < sb;
    };
    struct Head {
        std::uint64_t t, seq;
        std::size_t src;
    };
    auto greater = [&](const Head& a, const Head& b) { return key_less(b.t, b.seq, a.t, a.seq); };
    std::priority_queue<Head, std::vector<Head>, decltype(greater)> heap(greater);
    for (std::size_t i = 0; i < readers.size(); ++i)
        if (readers[i].next()) heap.push({readers[i].t, readers[i].seq, i});
    if (with_memory && !recs_.empty()) heap.push({recs_[0].t, recs_[0].seq, mem_src});
    while (!heap.empty()) {
        const Head h = heap.top();
        heap.pop();
        if (h.src == mem_src) {
            const Rec& r = recs_[mem_i];
            mem_data.assign(bytes_.data() + r.off, r.size);
            f(r.t, r.seq, mem_data);
            if (++mem_i < recs_.size()) heap.push({recs_[mem_i].t, recs_[mem_i].seq, mem_src});
        } else {
            Reader& rd = readers[h.src];
            f(rd.t, rd.seq, rd.data);
            if (rd.next()) heap.push({rd.t, rd.seq, h.src});
        }
    }
}

void SpillSort::drain(const Visit& visit) {
    // Too many runs to open at once: merge the oldest into bigger runs until few are left.
    while (runs_.size() > kFanIn) {
        const std::string path = new_run_path();
        File out = open_or_throw(path, "wb");
        merge(0, kFanIn, false, [&](std::uint64_t t, std::uint64_t seq, const std::string& d) {
            put(out.get(), t, seq, d.data(), static_cast<std::uint32_t>(d.size()));
        });
        if (std::ferror(out.get()) || std::fclose(out.release()) != 0)
            throw std::runtime_error(fmt::format("trace: cannot write the spill file {} (disk full?)", path));
        for (std::size_t i = 0; i < kFanIn; ++i) std::remove(runs_[i].c_str());
        runs_.erase(runs_.begin(), runs_.begin() + kFanIn);
        runs_.push_back(path);
    }
    std::sort(recs_.begin(), recs_.end(),
              [](const Rec& a, const Rec& b) { return a.t != b.t ? a.t < b.t : a.seq < b.seq; });
    merge(0, runs_.size(), true, [&](std::uint64_t t, std::uint64_t, const std::string& d) { visit(t, d); });
    for (const auto& p : runs_) std::remove(p.c_str());
    runs_.clear();
    recs_.clear();
    recs_.shrink_to_fit();
    bytes_.clear();
    bytes_.shrink_to_fit();
    count_ = 0;
}

}  // namespace emu::sim
