// The repository's compact form of a BROAD trial (data/broad/*.cols.gz, written by
// scripts/broad_pack.py; format in data/broad/README.md): gzip-compressed text, one column
// after another, each value the difference from the previous one in units of the column's last
// decimal. It holds exactly the digits of the CSV it was made from, and reads back as the same
// doubles strtod gives for that CSV (an integer over a power of ten is rounded once, to the
// nearest double, like the decimal string), so a figure measured on either is the same.
#pragma once

#include <string>

#include "tools/host/csv.hpp"

namespace emu::host {

// True when the file starts with gzip's magic bytes (1f 8b): a .cols.gz, not a CSV.
bool is_gzip_file(const std::string& path);

// Reads a .cols.gz into the table the CSV would give (same column names and order, "nan"
// as NaN, "-0" as −0.0). Throws CsvError "<path>:<line>: ..." on a missing or cut file, a bad
// header, a column of the wrong length or a token that is not a number.
CsvTable read_broad_columns(const std::string& path);

}  // namespace emu::host
