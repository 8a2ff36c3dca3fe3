#pragma once
/// @file
/// Reading a numeric CSV table (charges, spheres, a deposit): the one reader of every tool.

#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace clog::io {

/// A column the reader expects, with the valid range of its values (every value must be finite).
struct CsvColumn {
  std::string name;
  bool required = true;
  double lo = -std::numeric_limits<double>::max();
  double hi = std::numeric_limits<double>::max();
  std::string meaning = {};  ///< for errors, e.g. "radius, m"
};

/// What to do with columns the table has but the reader did not ask for.
enum class OtherColumns { refuse, ignore };

/// A table of reals read whole from a CSV file: a header line of column names, then one row of
/// numbers per line. Tolerates CRLF line ends, spaces around names and cells, blank lines, and
/// comment lines starting with '#' (before the header and between rows). Refuses, with a
/// clog::Error that names the file, the line and the column: a missing required column, a
/// duplicate or empty column name, an unknown column (OtherColumns::refuse), a row with too few
/// or too many cells, and a cell that is not a complete finite number ("1e-15x", "nan", "inf")
/// or lies outside its column's range.
class CsvTable {
 public:
  static CsvTable read(const std::filesystem::path& path, const std::vector<CsvColumn>& columns,
                       OtherColumns others = OtherColumns::refuse);

  std::size_t rows() const { return rows_; }
  /// Whether the file has the column (a requested one; ignored columns are not kept).
  bool has(std::string_view name) const;
  /// The values of a column, one per row; clog::Error if the file has no such column.
  const std::vector<double>& column(std::string_view name) const;
  /// The names of the columns the file had but the reader ignored (OtherColumns::ignore).
  const std::vector<std::string>& ignored() const { return ignored_; }

 private:
  std::string path_;
  std::size_t rows_ = 0;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> values_;
  std::vector<std::string> ignored_;
};

}  // namespace clog::io
