// CsvOut and format_fixed write what printf writes, byte for byte: the run's files must not
// change when the writer does (DESIGN: deterministic to the byte).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tools/host/csv_out.hpp"

using emu::host::CsvOut;
using emu::host::format_fixed;

namespace {

// Checks format_fixed(x, d) against snprintf("%.*f") and its as_read against strtod.
void check_fixed(double x, int d) {
    char want[512], got[emu::host::kMaxFixedChars + 1];
    std::snprintf(want, sizeof want, "%.*f", d, x);
    double as_read = 0;
    const int n = format_fixed(got, x, d, &as_read);
    got[n] = 0;
    INFO("x = ", x, " (", std::hexfloat, x, std::defaultfloat, "), decimals ", d);
    REQUIRE(std::string(got) == std::string(want));
    const double back = std::strtod(want, nullptr);
    REQUIRE(std::memcmp(&as_read, &back, sizeof back) == 0);  // bit for bit, -0.0 included
}

}  // namespace

TEST_CASE("format_fixed: ties, signs, zeros and rounding carries as printf") {
    for (int d = 0; d <= 9; ++d)
        for (double x : {0.0, -0.0, 0.5, 1.5, 2.5, -2.5, 0.0078125, -0.0078125, 0.125, 0.375, 1e-7, -1e-7, 5e-7,
                         -4e-7, 0.9999999999, 9.9999995, 99.9999995, 1.0000005, 123456.0000005, 1e9, 4.5e15, 1e300,
                         -1e300, 1e-300, 0.1, 0.2, 0.3, 1.0 / 3.0, -2.0 / 3.0})
            check_fixed(x, d);
    check_fixed(std::nan(""), 6);
    check_fixed(INFINITY, 6);
    check_fixed(-INFINITY, 9);
}

TEST_CASE("format_fixed: random doubles as printf (the decimals a run's files use)") {
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> wide(-20000.0, 20000.0), unit(-1.0, 1.0);
    for (int i = 0; i < 300000; ++i) {
        const int d = 6 + i % 4;  // truth.csv: 6, 7, 9
        check_fixed(i % 3 == 0 ? wide(rng) : i % 3 == 1 ? unit(rng) : std::ldexp(unit(rng), -(i % 30)), d);
        // Exact ties at d decimals: (2m+1)/2 / 10^d rounded to a double (a tie only when it is exact).
        const long long m = static_cast<long long>(rng() % 2000000000ull) - 1000000000ll;
        check_fixed((static_cast<double>(m) + 0.5) / std::pow(10.0, d), d);
        check_fixed(static_cast<double>(m) / 128.0, d);  // dyadic: exact ties at several d
    }
}

TEST_CASE("CsvOut writes what fprintf writes") {
    const std::string a = (std::filesystem::temp_directory_path() / "emu_csv_out_a.csv").string();
    const std::string b = (std::filesystem::temp_directory_path() / "emu_csv_out_b.csv").string();
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-3000.0, 3000.0);
    {
        CsvOut out(a);
        std::FILE* f = std::fopen(b.c_str(), "w");
        REQUIRE(f);
        out.text("t_s,x,y,n\n");
        std::fputs("t_s,x,y,n\n", f);
        for (int i = 0; i < 200000; ++i) {  // more than the 1 MiB buffer
            const double t = i / 100.0, x = u(rng), y = u(rng) * 1e-6;
            out.fixed(t, 6);
            out.put(',');
            out.g9(x);
            out.put(',');
            out.g9(y);
            out.put(',');
            out.uint(static_cast<unsigned>(i % 8));
            out.put('\n');
            std::fprintf(f, "%.6f,%.9g,%.9g,%u\n", t, x, y, static_cast<unsigned>(i % 8));
        }
        for (double x : {0.0, -0.0, 1e-9, 1e20, -1e-20, 0.5, 123456789.5, 1234567895.0}) {
            out.g9(x);
            out.put('\n');
            std::fprintf(f, "%.9g\n", x);
        }
        out.close();
        std::fclose(f);
    }
    std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
    std::stringstream sa, sb;
    sa << fa.rdbuf();
    sb << fb.rdbuf();
    CHECK(sa.str().size() > (1u << 20));
    CHECK(sa.str() == sb.str());
    std::filesystem::remove(a);
    std::filesystem::remove(b);
}

TEST_CASE("CsvOut: a file it cannot open is named") {
    CHECK_THROWS_WITH_AS(CsvOut("/nonexistent-dir/x.csv"), "/nonexistent-dir/x.csv: cannot write", std::runtime_error);
}

TEST_CASE("CsvOut: a column's memo prints and reads back what fixed() does, repeats and signed zeros included") {
    // truth.csv's rows print each column through a memo of its previous number
    // (emu/sim/truth_writer.cpp): the same bytes and values as formatting every number.
    const std::string a = (std::filesystem::temp_directory_path() / "emu_csv_memo_a.csv").string();
    const std::string b = (std::filesystem::temp_directory_path() / "emu_csv_memo_b.csv").string();
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    std::vector<double> xs;
    for (int i = 0; i < 20000; ++i) {
        const double x = u(rng);
        const int repeat = static_cast<int>(rng() % 4);  // runs of the same double, as a still wearer gives
        for (int k = 0; k <= repeat; ++k) xs.push_back(x);
    }
    for (double x : {0.0, -0.0, -0.0, 0.0, -1e-12, -1e-12, 1e-12, 0.0000005, 0.0000005, -0.0000005}) xs.push_back(x);
    std::size_t differ = 0;
    {
        CsvOut fa(a), fb(b);
        CsvOut::FixedMemo memo6, memo9;
        for (double x : xs) {
            const double plain6 = fa.fixed(x, 6), memo_6 = fb.fixed(x, 6, memo6);
            fa.put(',');
            fb.put(',');
            const double plain9 = fa.fixed(x, 9), memo_9 = fb.fixed(x, 9, memo9);
            fa.put('\n');
            fb.put('\n');
            differ += std::memcmp(&plain6, &memo_6, sizeof(double)) == 0 && std::memcmp(&plain9, &memo_9, sizeof(double)) == 0
                          ? 0
                          : 1;
        }
        fa.close();
        fb.close();
    }
    CHECK(differ == 0);
    std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
    std::stringstream sa, sb;
    sa << fa.rdbuf();
    sb << fb.rdbuf();
    CHECK(sa.str() == sb.str());
    CHECK(sa.str().find("-0.000000,-0.000000000\n") != std::string::npos);  // -0.0 stays negative
    std::filesystem::remove(a);
    std::filesystem::remove(b);
}
