// Reading and writing the PC side's CSV files (imu.csv, orientation.csv, truth.csv, BROAD):
// columns found by name, so extra columns are ignored and order does not matter.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace emu::host {

struct CsvTable {
    std::string path;                       // for error messages
    std::vector<std::string> columns;       // header names, in file order
    std::vector<std::vector<double>> rows;  // one vector per data line; "nan" reads as NaN

    // Index of a column; throws CsvError naming the file and the columns it has.
    std::size_t column(const std::string& name) const;
    bool has(const std::string& name) const;
    std::vector<double> values(const std::string& name) const;
};

struct CsvError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Throws CsvError "<path>:<line>: ..." on a missing file, a short row or a non-number.
// Bounds (issue #13: a 1 GB line, /dev/zero): a regular file of at most kMaxCsvBytes, lines of
// at most kMaxCsvLine characters, at most kMaxCsvColumns columns; beyond them CsvError says so.
inline constexpr std::uintmax_t kMaxCsvBytes = std::uintmax_t{4} << 30;  // an 8 h truth.csv is ~300 MB
inline constexpr std::size_t kMaxCsvLine = 64 * 1024;
inline constexpr std::size_t kMaxCsvColumns = 1000;
CsvTable read_csv(const std::string& path);

}  // namespace emu::host
