#include "tools/host/csv.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "tools/host/input_file.hpp"

namespace emu::host {

std::size_t CsvTable::column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
        if (columns[i] == name) return i;
    std::string have;
    for (const auto& c : columns) have += (have.empty() ? "" : ",") + c;
    throw CsvError(fmt::format("{}: no column '{}' (columns: {})", path, name, have));
}

bool CsvTable::has(const std::string& name) const {
    for (const auto& c : columns)
        if (c == name) return true;
    return false;
}

std::vector<double> CsvTable::values(const std::string& name) const {
    const std::size_t i = column(name);
    std::vector<double> v;
    v.reserve(rows.size());
    for (const auto& r : rows) v.push_back(r[i]);
    return v;
}

namespace {
// A cell as spreadsheets quote it ("ax_g", " 1.5 "): the spaces around it and one pair of
// double quotes around the rest go.
std::string unquote(std::string c) {
    const auto not_space = [](char ch) { return ch != ' ' && ch != '\t'; };
    c.erase(c.begin(), std::find_if(c.begin(), c.end(), not_space));
    c.erase(std::find_if(c.rbegin(), c.rend(), not_space).base(), c.end());
    if (c.size() >= 2 && c.front() == '"' && c.back() == '"') c = c.substr(1, c.size() - 2);
    return c;
}
}  // namespace

CsvTable read_csv(const std::string& path) {
    try {
        check_input_file(path, kMaxCsvBytes, "a CSV file");
    } catch (const InputFileError& e) {
        throw CsvError(e.what());
    }
    std::ifstream f(path);
    if (!f) throw CsvError(fmt::format("{}: cannot open", path));
    CsvTable t;
    t.path = path;
    std::string line;
    std::size_t line_no = 0;
    // Lines are read into a bounded buffer: one 1 GB "line" must not take gigabytes.
    std::vector<char> buf(kMaxCsvLine + 2);
    for (;;) {
        f.getline(buf.data(), static_cast<std::streamsize>(buf.size()));
        if (f.bad()) throw CsvError(fmt::format("{}:{}: read error", path, line_no + 1));
        if (f.fail() && f.gcount() == static_cast<std::streamsize>(buf.size()) - 1)
            throw CsvError(fmt::format("{}:{}: a line longer than {} characters; a row of these files is a few hundred",
                                       path, line_no + 1, kMaxCsvLine));
        if (f.fail() && f.gcount() == 0) break;  // end of file
        line.assign(buf.data());
        const bool last = f.eof();
        f.clear();
        ++line_no;
        if (last && line.empty()) break;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        // A UTF-8 byte order mark (spreadsheets write one) before the header is not part of it.
        if (t.columns.empty() && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
        if (line.empty() || line[0] == '#') continue;
        std::vector<std::string> cells;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) cells.push_back(unquote(cell));
        if (!line.empty() && line.back() == ',') cells.emplace_back();
        if (t.columns.empty()) {
            // One column holding separators of another kind: a ';' (or tab) separated export,
            // whose header would otherwise read as one column named after all of them.
            if (cells.size() == 1 && (line.find(';') != std::string::npos || line.find('\t') != std::string::npos))
                throw CsvError(fmt::format("{}:{}: the header is separated by '{}', not ','; emu reads comma-separated "
                                           "files with '.' decimals: export with ',' as the separator",
                                           path, line_no, line.find(';') != std::string::npos ? ";" : "tab"));
            t.columns = cells;
            if (cells.size() > kMaxCsvColumns)
                throw CsvError(fmt::format("{}:{}: {} columns, more than the {} any of these files has", path, line_no,
                                           cells.size(), kMaxCsvColumns));
            continue;
        }
        if (cells.size() != t.columns.size())
            throw CsvError(fmt::format("{}:{}: {} values, the header has {} columns", path, line_no, cells.size(),
                                       t.columns.size()));
        std::vector<double> row(cells.size());
        for (std::size_t i = 0; i < cells.size(); ++i) {
            const std::string& c = cells[i];
            // An empty cell is a value not there, as "nan" (and as the replay reader takes it:
            // models/motion/replay.cpp), not a malformed number.
            if (c.empty() || c == "nan" || c == "NaN") {
                row[i] = std::nan("");
                continue;
            }
            char* end = nullptr;
            errno = 0;
            row[i] = std::strtod(c.c_str(), &end);
            if (c.empty() || end != c.c_str() + c.size() || errno == ERANGE)
                throw CsvError(fmt::format("{}:{}: column '{}': '{}' is not a number", path, line_no, t.columns[i], c));
        }
        t.rows.push_back(std::move(row));
    }
    if (t.columns.empty()) throw CsvError(fmt::format("{}: empty file (expected a header line)", path));
    return t;
}

}  // namespace emu::host
