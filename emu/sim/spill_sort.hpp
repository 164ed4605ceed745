// Records put in any order and read back sorted by (time, sequence), in memory that does not
// grow with their number: every chunk_records records are sorted and written to a run file
// beside the output (the staging folder), and drain() merges the runs. Trace writers need it
// because models report in time order per signal only (models/core/trace.hpp), and a run of
// hours makes more changes than RAM should hold. The sequence numbers must be unique: then the
// order, and so the output, is the same whatever the chunk size.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace emu::sim {

class SpillSort {
public:
    // Run files are named run_prefix + ".run<N>"; chunk_records >= 1.
    SpillSort(std::string run_prefix, std::size_t chunk_records);
    ~SpillSort();
    SpillSort(const SpillSort&) = delete;
    SpillSort& operator=(const SpillSort&) = delete;

    // Throws std::runtime_error (naming the run file) if a chunk cannot be written.
    void push(std::uint64_t t, std::uint64_t seq, const void* data, std::size_t size);
    void push(std::uint64_t t, std::uint64_t seq, const std::string& data) { push(t, seq, data.data(), data.size()); }

    // Calls f for every record in (t, seq) order, then forgets them and removes the run files.
    using Visit = std::function<void(std::uint64_t t, const std::string& data)>;
    void drain(const Visit& f);

    std::size_t size() const { return count_; }
    std::size_t runs() const { return runs_.size(); }

private:
    struct Rec {
        std::uint64_t t, seq;
        std::uint32_t off, size;
    };
    void spill();
    std::string new_run_path();
    // Merges runs [first, last) of runs_ (plus the memory chunk if with_memory) into f, in order.
    void merge(std::size_t first, std::size_t last, bool with_memory,
               const std::function<void(std::uint64_t, std::uint64_t, const std::string&)>& f);

    std::string prefix_;
    std::size_t chunk_;
    std::vector<Rec> recs_;
    std::string bytes_;
    std::vector<std::string> runs_;  // run file paths, oldest first
    std::size_t next_run_ = 0;
    std::size_t count_ = 0;
};

}  // namespace emu::sim
