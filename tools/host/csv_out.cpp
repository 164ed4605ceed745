#include "tools/host/csv_out.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <fmt/compile.h>
#include <fmt/format.h>

namespace emu::host {

namespace {

constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12,
                             1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr int kMaxExactDecimals = 14;
// Below 2^52 every double is a multiple of at most half a unit, so the fraction's comparison
// with 0.5 below is exact, and the integer fits.
constexpr double kExactLimit = 4503599627370496.0;  // 2^52

// Writes v in decimal at p (at least one digit), returns the count.
int put_uint(char* p, std::uint64_t v) {
    char tmp[20];
    int n = 0;
    do {
        tmp[n++] = static_cast<char>('0' + v % 10);
        v /= 10;
    } while (v);
    for (int i = 0; i < n; ++i) p[i] = tmp[n - 1 - i];
    return n;
}

constexpr char kPairs[] =
    "0001020304050607080910111213141516171819202122232425262728293031323334353637383940414243444546474849"
    "5051525354555657585960616263646566676869707172737475767778798081828384858687888990919293949596979899";

// v's last n decimal digits at [p, p + n) (leading zeros kept), written from the end two at a time.
inline void put_digits(char* p, std::uint64_t v, int n) {
    while (n >= 2) {
        const auto r = static_cast<unsigned>(v % 100);
        v /= 100;
        n -= 2;
        std::memcpy(p + n, kPairs + 2 * r, 2);
    }
    if (n) p[0] = static_cast<char>('0' + v % 10);
}

// How many decimal digits v has (at least one).
inline int digit_count(std::uint64_t v) {
    int n = 1;
    for (; v >= 10000; v /= 10000) n += 4;
    return n + (v >= 10) + (v >= 100) + (v >= 1000);
}

// The text of k · 10^-D (and the sign): the integer part (at least one digit), and for D > 0
// the point and D decimals. D a constant, so that the divisions are multiplications.
template <int D>
int write_fixed(char* out, bool negative, std::uint64_t k) {
    constexpr std::uint64_t kScale = [] {
        std::uint64_t s = 1;
        for (int i = 0; i < D; ++i) s *= 10;
        return s;
    }();
    char* p = out;
    if (negative) *p++ = '-';
    const std::uint64_t ip = k / kScale;
    const int ni = digit_count(ip);
    put_digits(p, ip, ni);
    p += ni;
    if (D > 0) {
        *p++ = '.';
        put_digits(p, k % kScale, D);
        p += D;
    }
    return static_cast<int>(p - out);
}

using FixedWriter = int (*)(char*, bool, std::uint64_t);
constexpr FixedWriter kFixedWriters[kMaxExactDecimals + 1] = {
    write_fixed<0>, write_fixed<1>, write_fixed<2>,  write_fixed<3>,  write_fixed<4>,
    write_fixed<5>, write_fixed<6>, write_fixed<7>,  write_fixed<8>,  write_fixed<9>,
    write_fixed<10>, write_fixed<11>, write_fixed<12>, write_fixed<13>, write_fixed<14>};

}  // namespace

int format_fixed(char* out, double x, int decimals, double* as_read) {
    const double a = std::fabs(x);
    if (decimals < 0 || decimals > kMaxExactDecimals || !(a * kPow10[decimals] < kExactLimit)) {
        // Large, non-finite or unusual: printf itself (rare; never in a run's files).
        const int n = std::snprintf(out, kMaxFixedChars, "%.*f", decimals, x);
        if (n < 0 || n >= kMaxFixedChars) throw std::runtime_error("format_fixed: number too long");
        if (as_read) *as_read = std::strtod(out, nullptr);
        return n;
    }
    // k = a·10^d rounded half to even, from the rounded product r and its exact error e
    // (a·10^d = r + e; 10^d is exact for d <= 22). frac and 0.5 are multiples of r's unit, so
    // frac != 0.5 decides alone (|e| is at most half a unit); at 0.5 the sign of e decides, and
    // e == 0 is a true tie.
    const double p10 = kPow10[decimals];
    const double r = a * p10;
    const double e = std::fma(a, p10, -r);
    const double f = std::floor(r);
    const double frac = r - f;
    auto k = static_cast<std::uint64_t>(f);
    if (frac > 0.5 || (frac == 0.5 && (e > 0 || (e == 0 && (k & 1))))) ++k;
    const int n = kFixedWriters[decimals](out, std::signbit(x), k);
    if (as_read) *as_read = std::copysign(static_cast<double>(k) / p10, x);
    return n;
}

CsvOut::CsvOut(const std::string& path) : path_(path), buf_(new char[kBufferBytes]) {
    f_ = std::fopen(path.c_str(), "wb");
    if (!f_) throw std::runtime_error(fmt::format("{}: cannot write", path));
}

CsvOut::~CsvOut() {
    if (!f_) return;
    try {
        close();
    } catch (...) {
    }
}

void CsvOut::flush() {
    if (used_ && std::fwrite(buf_.get(), 1, used_, f_) != used_) failed_ = true;
    used_ = 0;
}

void CsvOut::text(std::string_view s) {
    if (s.size() > kBufferBytes) {
        flush();
        if (std::fwrite(s.data(), 1, s.size(), f_) != s.size()) failed_ = true;
        return;
    }
    std::memcpy(room(s.size()), s.data(), s.size());
    used_ += s.size();
}

double CsvOut::fixed(double x, int decimals) {
    double v = 0;
    used_ += static_cast<std::size_t>(format_fixed(room(kMaxFixedChars), x, decimals, &v));
    return v;
}

double CsvOut::fixed(double x, int decimals, FixedMemo& memo) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    if (!memo.set || bits != memo.bits) {
        memo.len = format_fixed(memo.text, x, decimals, &memo.as_read);
        memo.bits = bits;
        memo.set = true;
    }
    std::memcpy(room(static_cast<std::size_t>(memo.len)), memo.text, static_cast<std::size_t>(memo.len));
    used_ += static_cast<std::size_t>(memo.len);
    return memo.as_read;
}

void CsvOut::g9(double x) {
    // fmt's "{:.9g}" is printf's "%.9g" (checked against glibc in tests/host/test_csv_out.cpp);
    // compiled, so that the format string is not parsed again for each of imu.csv's 3.5 M
    // numbers (it was most of the time the call took).
    char* p = room(64);
    used_ += static_cast<std::size_t>(fmt::format_to(p, FMT_COMPILE("{:.9g}"), x) - p);
}

void CsvOut::uint(std::uint64_t v) { used_ += static_cast<std::size_t>(put_uint(room(24), v)); }

void CsvOut::close() {
    if (!f_) return;
    flush();
    const bool bad = failed_ || std::ferror(f_);
    const bool close_bad = std::fclose(f_) != 0;
    f_ = nullptr;
    if (bad || close_bad) throw std::runtime_error(fmt::format("{}: write failed", path_));
}

}  // namespace emu::host
