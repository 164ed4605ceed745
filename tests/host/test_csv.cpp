#include <cmath>
#include <cstdio>
#include <fstream>

#include <doctest/doctest.h>

#include "tools/host/csv.hpp"

TEST_CASE("read_csv: columns by name, nan, and errors that name file and line") {
    const std::string p = "/tmp/emu_host_test_csv.csv";
    {
        std::ofstream f(p);
        f << "t_s,ax_g,extra\n0,1.5,nan\n0.01,-2,3\n";
    }
    const auto t = emu::host::read_csv(p);
    CHECK(t.rows.size() == 2);
    CHECK(t.values("ax_g")[1] == -2.0);
    CHECK(std::isnan(t.values("extra")[0]));
    CHECK_THROWS_WITH_AS(t.column("gx_dps"), doctest::Contains("no column 'gx_dps'"), emu::host::CsvError);
    {
        std::ofstream f(p);
        f << "t_s,ax_g\n0,1\n0.01,x1\n";
    }
    CHECK_THROWS_WITH_AS(emu::host::read_csv(p), doctest::Contains(":3: column 'ax_g'"), emu::host::CsvError);
    std::remove(p.c_str());
}

// Files from spreadsheets and other tools (issue #15): a UTF-8 byte order mark, quoted headers
// and cells, an empty cell; a ';'-separated export is refused with a message that says so (its
// header read as one column named "t_s;ax_g;...", and "no column 'ax_g'" looked wrong).
TEST_CASE("read_csv: a BOM and quoted headers are read, an empty cell is a missing value, semicolon separators are named") {
    const std::string p = "/tmp/emu_host_test_csv_bom.csv";
    {
        std::ofstream f(p, std::ios::binary);
        f << "\xEF\xBB\xBF\"t_s\",\"ax_g\", gx_dps\r\n0,\"1.5\",2\r\n0.01,,3\r\n";
    }
    const auto t = emu::host::read_csv(p);
    CHECK(t.columns == std::vector<std::string>{"t_s", "ax_g", "gx_dps"});
    CHECK(t.values("ax_g")[0] == 1.5);
    CHECK(std::isnan(t.values("ax_g")[1]));  // as "nan", and as the replay reader takes an empty cell
    CHECK(t.values("gx_dps")[1] == 3.0);
    {
        std::ofstream f(p);
        f << "t_s;ax_g;ay_g\n0;1,5;0\n";
    }
    CHECK_THROWS_WITH_AS(emu::host::read_csv(p), doctest::Contains("separated by ';', not ','"), emu::host::CsvError);
    std::remove(p.c_str());
}
