#pragma once
/// @file
/// CSV time series of scalar diagnostics (one row per output time).

#include <filesystem>
#include <string>
#include <vector>

namespace clog::io {

/// A CSV file with a fixed header, filled row by row. Rows are kept in memory and the whole file
/// is rewritten atomically at flush() (and on destruction), so a reader never sees a torn row and
/// an interrupted run leaves the last flushed version intact.
class CsvSeries {
 public:
  /// `comment`, if not empty, is written first as lines starting with '#'.
  CsvSeries(std::filesystem::path path, std::vector<std::string> columns, std::string comment = {});
  ~CsvSeries();
  CsvSeries(const CsvSeries&) = delete;
  CsvSeries& operator=(const CsvSeries&) = delete;

  /// Continues an existing file after a restart: keeps its data rows whose first column is below
  /// `time` (no-op if the file does not exist; clog::Error if its header differs).
  void resume_before(double time);
  /// Appends a row; clog::Error if the number of values differs from the number of columns.
  void add_row(const std::vector<double>& values);
  void flush();
  std::size_t rows() const { return rows_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::size_t columns_;
  std::string header_;  // comment lines and the column line
  std::string text_;
  std::size_t rows_ = 0;
  bool dirty_ = true;
};

}  // namespace clog::io
