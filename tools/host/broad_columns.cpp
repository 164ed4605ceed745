#include "tools/host/broad_columns.hpp"

#include <zlib.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <fmt/format.h>

namespace emu::host {
namespace {

constexpr const char* kMagic = "emu-broad-columns 1";
constexpr int kMaxDecimals = 15;  // 10^15 < 2^53: the divisor is exact

// Lines of a gzip file (gzgets), without the line end, with their numbers for messages.
class GzLines {
public:
    explicit GzLines(const std::string& path) : path_(path), f_(gzopen(path.c_str(), "rb"), &gzclose) {
        if (!f_) throw CsvError(fmt::format("{}: cannot open", path));
    }
    bool next(std::string& line) {
        line.clear();
        char buf[256];
        while (gzgets(f_.get(), buf, sizeof buf)) {
            line += buf;
            if (!line.empty() && line.back() == '\n') {
                line.pop_back();
                ++no_;
                return true;
            }
        }
        int err = Z_OK;
        const char* msg = gzerror(f_.get(), &err);
        if (err != Z_OK && err != Z_STREAM_END)
            throw CsvError(fmt::format("{}:{}: cannot decompress ({}): the file is damaged, take it again from git", path_,
                                       no_ + 1, msg));
        if (line.empty()) return false;
        ++no_;  // a last line without '\n'
        return true;
    }
    std::size_t line_no() const { return no_; }

private:
    std::string path_;
    std::unique_ptr<gzFile_s, int (*)(gzFile)> f_;
    std::size_t no_ = 0;
};

bool parse_long(const std::string& s, long long& v) {
    if (s.empty()) return false;
    char* end = nullptr;
    errno = 0;
    v = std::strtoll(s.c_str(), &end, 10);
    return end == s.c_str() + s.size() && errno != ERANGE;
}

}  // namespace

bool is_gzip_file(const std::string& path) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!f) return false;
    unsigned char m[2] = {0, 0};
    return std::fread(m, 1, 2, f.get()) == 2 && m[0] == 0x1f && m[1] == 0x8b;
}

CsvTable read_broad_columns(const std::string& path) {
    GzLines in(path);
    CsvTable t;
    t.path = path;
    std::string line;
    auto fail = [&](const std::string& what) {
        return CsvError(fmt::format("{}:{}: {} (format: data/broad/README.md)", path, in.line_no(), what));
    };
    if (!in.next(line) || line != kMagic) throw fail(fmt::format("expected '{}' on the first line", kMagic));
    // Comment lines (#), then "rows N".
    long long rows = -1;
    while (in.next(line)) {
        if (!line.empty() && line[0] == '#') continue;
        if (line.rfind("rows ", 0) != 0 || !parse_long(line.substr(5), rows) || rows < 0)
            throw fail(fmt::format("expected 'rows N', got '{}'", line));
        break;
    }
    if (rows < 0) throw fail("the file ends before 'rows N'");
    std::vector<std::vector<double>> cols;
    while (true) {
        if (!in.next(line)) throw fail("the file ends without 'end' (it is cut)");
        if (line == "end") break;
        // "column NAME DECIMALS"
        const std::size_t a = line.find(' '), b = line.rfind(' ');
        long long dec = -1;
        if (line.rfind("column ", 0) != 0 || a == b || !parse_long(line.substr(b + 1), dec) || dec < 0 ||
            dec > kMaxDecimals)
            throw fail(fmt::format("expected 'column NAME DECIMALS' (0..{}) or 'end', got '{}'", kMaxDecimals, line));
        const std::string name = line.substr(a + 1, b - a - 1);
        double scale = 1;
        for (long long i = 0; i < dec; ++i) scale *= 10;
        std::vector<double> v;
        v.reserve(static_cast<std::size_t>(rows));
        long long prev = 0;
        for (long long k = 0; k < rows; ++k) {
            if (!in.next(line)) throw fail(fmt::format("column '{}' ends after {} of {} values", name, k, rows));
            long long d = 0;
            if (line == "nan") {
                v.push_back(std::nan(""));
            } else if (line == "-0") {
                prev = 0;
                v.push_back(-0.0);
            } else if (parse_long(line, d)) {
                prev += d;
                // One correctly rounded division: the same double as strtod of the decimal text.
                v.push_back(static_cast<double>(prev) / scale);
            } else {
                throw fail(fmt::format("column '{}': '{}' is not an integer, 'nan' or '-0'", name, line));
            }
        }
        t.columns.push_back(name);
        cols.push_back(std::move(v));
    }
    if (t.columns.empty()) throw fail("no columns");
    t.rows.assign(static_cast<std::size_t>(rows), std::vector<double>(cols.size()));
    for (std::size_t c = 0; c < cols.size(); ++c)
        for (std::size_t k = 0; k < t.rows.size(); ++k) t.rows[k][c] = cols[c][k];
    return t;
}

}  // namespace emu::host
