// The one CSV reader of the tools (clog::io::CsvTable): tolerant of layout, strict about numbers.
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <clog/core/error.hpp>
#include <clog/io/csv_table.hpp>

using namespace clog;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  const auto dir = fs::temp_directory_path() / "clog_tests_csv_table";
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << text;
  return dir / name;
}

const std::vector<io::CsvColumn> charges{{"x"}, {"y"}, {"z"}, {"q"}, {"r", false, 0.0, 1.0, "radius, m"}};

std::string error_of(const std::string& text, io::OtherColumns others = io::OtherColumns::refuse) {
  try {
    io::CsvTable::read(write("bad.csv", text), charges, others);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("CRLF, spaces, comments, blank lines and any column order are read alike") {
  const auto plain = io::CsvTable::read(write("plain.csv", "x,y,z,q\n1,2,3,4\n5,6,7,8\n"), charges);
  const auto messy = io::CsvTable::read(
      write("messy.csv", "# written by a test\r\n q , z ,y, x\r\n\r\n4, 3 ,2,1\r\n# between rows\r\n 8,7,6,+5 \r\n\r\n"), charges);
  for (const auto* t : {&plain, &messy}) {
    REQUIRE(t->rows() == 2);
    CHECK(t->column("x") == std::vector<double>{1, 5});
    CHECK(t->column("q") == std::vector<double>{4, 8});
    CHECK_FALSE(t->has("r"));  // optional and absent
  }
  const auto header_only = io::CsvTable::read(write("empty.csv", "x,y,z,q\n"), charges);
  CHECK(header_only.rows() == 0);
}

TEST_CASE("other columns are refused, or ignored and listed") {
  CHECK_THAT(error_of("x,y,z,q,id\n1,2,3,4,7\n"), Contains("unknown column 'id' (valid columns: x, y, z, q, r)"));
  const auto t = io::CsvTable::read(write("extra.csv", "x,y,z,q,id\n1,2,3,4,seven\n"), charges, io::OtherColumns::ignore);
  CHECK(t.ignored() == std::vector<std::string>{"id"});
  CHECK(t.column("z") == std::vector<double>{3});
}

TEST_CASE("bad tables name the file, the line, the row and the column") {
  // Issue 15, items 6 and 13: "1e-15x", NaN, Inf, 1e300 beyond a range, duplicate names, short rows.
  CHECK_THAT(error_of("x,y,z,q\n1,2,3,1e-15x\n"),
             Contains("bad.csv' line 2 (data row 1), column 4 'q': '1e-15x' is not a finite number"));
  CHECK_THAT(error_of("x,y,z,q\n1,2,3,4\n1,nan,3,4\n"), Contains("line 3 (data row 2), column 2 'y': 'nan' is not a finite number"));
  CHECK_THAT(error_of("x,y,z,q\ninf,2,3,4\n"), Contains("'inf' is not a finite number"));
  CHECK_THAT(error_of("x,y,z,q\n1e999,2,3,4\n"), Contains("'1e999' is not a finite number"));
  CHECK_THAT(error_of("x,y,z,q,r\n1,2,3,4,-1e-6\n"),
             Contains("column 5 'r': -1e-6 is out of range (valid: [0, 1]; radius, m)"));
  CHECK_THAT(error_of("x,y,z,q\n1,2,3\n"), Contains("line 2 (data row 1): 3 cells, but the header has 4 columns"));
  CHECK_THAT(error_of("x,y,z,q\n1,2,3,4,5\n"), Contains("5 cells, but the header has 4 columns"));
  CHECK_THAT(error_of("x,y,z,q\n1,2,3,\n"), Contains("column 4 'q': '' is not a finite number"));
  CHECK_THAT(error_of("x,y,x,q\n"), Contains("line 1: the header names column 'x' twice"));
  CHECK_THAT(error_of("x,y,,q\n"), Contains("column 3 of the header has no name"));
  CHECK_THAT(error_of("x,y,q\n1,2,3\n"), Contains("the header has no column 'z' (it has: x, y, q)"));
  CHECK_THAT(error_of(""), Contains("empty file"));
  CHECK_THROWS_WITH(io::CsvTable::read("/nonexistent/charges.csv", charges), Contains("cannot open '/nonexistent/charges.csv'"));
}
