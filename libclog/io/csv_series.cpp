#include "clog/io/csv_series.hpp"

#include <fstream>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/io/atomic_file.hpp"

namespace clog::io {

CsvSeries::CsvSeries(std::filesystem::path path, std::vector<std::string> columns,
                     std::string comment)
    : path_(std::move(path)), columns_(columns.size()) {
  if (columns.empty()) throw Error("CsvSeries: at least one column is needed");
  std::size_t start = 0;
  while (!comment.empty() && start <= comment.size()) {
    const std::size_t end = comment.find('\n', start);
    text_ += "# " + comment.substr(start, end - start) + "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
  text_ += fmt::format("{}\n", fmt::join(columns, ","));
  header_ = text_;
}

void CsvSeries::resume_before(double time) {
  std::ifstream in(path_);
  if (!in) return;
  std::string line, column_line = header_.substr(header_.rfind('\n', header_.size() - 2) + 1);
  column_line.pop_back();  // without its newline
  bool header_seen = false;
  text_ = header_;
  rows_ = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      if (line != column_line)
        throw Error(fmt::format("CsvSeries::resume_before: '{}' has columns '{}', expected '{}'",
                                path_.string(), line, column_line));
      header_seen = true;
      continue;
    }
    if (std::stod(line.substr(0, line.find(','))) >= time) break;
    text_ += line + "\n";
    ++rows_;
  }
  dirty_ = true;
}

CsvSeries::~CsvSeries() {
  try {
    flush();
  } catch (...) {  // a destructor must not throw; the last flushed file stays in place
  }
}

void CsvSeries::add_row(const std::vector<double>& values) {
  if (values.size() != columns_)
    throw_out_of_range("CsvSeries::add_row", "number of values", double(values.size()),
                       fmt::format("{} (the number of columns)", columns_));
  text_ += fmt::format("{}\n", fmt::join(values, ","));  // shortest form that reads back exactly
  ++rows_;
  dirty_ = true;
}

void CsvSeries::flush() {
  if (!dirty_) return;
  write_file_atomically(path_, text_);
  dirty_ = false;
}

}  // namespace clog::io
