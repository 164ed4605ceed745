// Writing the PC side's and the run's CSV files fast and byte for byte as printf would: one
// fopen, one large buffer flushed with fwrite, numbers formatted straight into it. A run writes
// millions of rows (truth.csv of full_flash: 1.4 M rows of 20 numbers), and "%.9f" through
// fprintf costs about 0.3 µs a number on this VM; the exact integer path below about a tenth.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace emu::host {

// The text printf("%.<decimals>f", x) gives, appended at `out` (which must have room for
// kMaxFixedChars), and the number of characters. Exact: the same bytes as glibc's printf
// (round half to even on the exact binary value; "-0.000" for a negative that rounds to zero).
// `as_read` (if not null) gets the double that text reads back as (strtod of it), without
// parsing: the decimal digits k as an integer, k / 10^decimals correctly rounded.
constexpr int kMaxFixedChars = 400;
int format_fixed(char* out, double x, int decimals, double* as_read = nullptr);

class CsvOut {
public:
    // Opens path for writing (truncating); throws std::runtime_error "<path>: cannot write".
    explicit CsvOut(const std::string& path);
    ~CsvOut();  // flushes and closes; errors then are lost: call close() to see them
    CsvOut(const CsvOut&) = delete;
    CsvOut& operator=(const CsvOut&) = delete;

    void text(std::string_view s);
    static constexpr std::size_t kBufferBytes = 1 << 20;

    void put(char c) {
        if (kBufferBytes - used_ < 1) flush();
        buf_[used_++] = c;
    }
    // printf "%.<decimals>f"; returns the value as the file will read back (format_fixed).
    double fixed(double x, int decimals);
    // The last number a column printed, to print the same double again by copying its text
    // (truth.csv of a sleeping wearer repeats most columns row after row: 2.9 M rows in night_sleep).
    struct FixedMemo {
        std::uint64_t bits = 0;
        bool set = false;
        int len = 0;
        double as_read = 0;
        char text[kMaxFixedChars];
    };
    // fixed(x, decimals), through `memo`: the same bytes and value, formatted only when x's bits
    // differ from the previous x given with this memo (always with the same decimals).
    double fixed(double x, int decimals, FixedMemo& memo);
    // printf "%.9g".
    void g9(double x);
    void uint(std::uint64_t v);
    // Flushes and closes; throws std::runtime_error "<path>: write failed".
    void close();

private:
    void flush();
    char* room(std::size_t n) {
        if (kBufferBytes - used_ < n) flush();
        return buf_.get() + used_;
    }
    std::string path_;
    std::FILE* f_ = nullptr;
    std::unique_ptr<char[]> buf_;  // kBufferBytes, not cleared (a vector would memset it)
    std::size_t used_ = 0;
    bool failed_ = false;
};

}  // namespace emu::host
