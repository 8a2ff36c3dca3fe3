#include "clog/io/csv_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <system_error>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "clog/core/error.hpp"

namespace clog::io {

namespace {

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> cells_of(std::string_view line) {
  std::vector<std::string_view> cells;
  for (std::size_t at = 0; at <= line.size();) {
    const std::size_t end = std::min(line.find(',', at), line.size());
    cells.push_back(trim(line.substr(at, end - at)));
    at = end + 1;
  }
  return cells;
}

bool read_number(std::string_view cell, double& v) {
  if (cell.size() > 1 && cell[0] == '+') cell.remove_prefix(1);
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  return ec == std::errc() && end == cell.data() + cell.size() && !cell.empty() && std::isfinite(v);
}

std::string valid_range(const CsvColumn& col) {
  constexpr double big = std::numeric_limits<double>::max();
  if (col.hi >= big) return fmt::format(">= {:g}", col.lo);
  if (col.lo <= -big) return fmt::format("<= {:g}", col.hi);
  return fmt::format("[{:g}, {:g}]", col.lo, col.hi);
}

}  // namespace

CsvTable CsvTable::read(const std::filesystem::path& path, const std::vector<CsvColumn>& columns,
                        OtherColumns others) {
  CsvTable t;
  t.path_ = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("cannot open '{}'", t.path_));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  std::vector<int> wanted;  // per file column: index into `columns`, or -1 (ignored)
  std::size_t line_no = 0, row = 0;
  bool have_header = false;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string_view line = trim(std::string_view(text).substr(at, end - at));
    at = end + 1;
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    const auto cells = cells_of(line);
    const auto where = [&](std::size_t c) {
      return fmt::format("'{}' line {} (data row {}), column {} '{}'", t.path_, line_no, row + 1, c + 1,
                         c < t.names_.size() ? t.names_[c] : std::string("?"));
    };
    if (!have_header) {
      have_header = true;
      for (std::size_t c = 0; c < cells.size(); ++c) {
        const std::string name(cells[c]);
        if (name.empty()) throw Error(fmt::format("'{}' line {}: column {} of the header has no name", t.path_, line_no, c + 1));
        if (std::find(t.names_.begin(), t.names_.end(), name) != t.names_.end())
          throw Error(fmt::format("'{}' line {}: the header names column '{}' twice", t.path_, line_no, name));
        t.names_.push_back(name);
        const auto k = std::find_if(columns.begin(), columns.end(), [&](const CsvColumn& col) { return col.name == name; });
        if (k == columns.end()) {
          if (others == OtherColumns::refuse) {
            std::vector<std::string> known;
            for (const CsvColumn& col : columns) known.push_back(col.name);
            throw Error(fmt::format("'{}' line {}: unknown column '{}' (valid columns: {})", t.path_, line_no, name,
                                    fmt::join(known, ", ")));
          }
          t.ignored_.push_back(name);
          wanted.push_back(-1);
        } else {
          wanted.push_back(int(k - columns.begin()));
        }
      }
      for (const CsvColumn& col : columns)
        if (col.required && std::find(t.names_.begin(), t.names_.end(), col.name) == t.names_.end())
          throw Error(fmt::format("'{}': the header has no column '{}'{} (it has: {})", t.path_, col.name,
                                  col.meaning.empty() ? "" : " (" + col.meaning + ")", fmt::join(t.names_, ", ")));
      t.values_.resize(t.names_.size());
      continue;
    }
    if (cells.size() != t.names_.size())
      throw Error(fmt::format("'{}' line {} (data row {}): {} cells, but the header has {} columns", t.path_,
                              line_no, row + 1, cells.size(), t.names_.size()));
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (wanted[c] < 0) continue;
      const CsvColumn& col = columns[std::size_t(wanted[c])];
      double v = 0.0;
      if (!read_number(cells[c], v))
        throw Error(fmt::format("{}: '{}' is not a finite number", where(c), cells[c]));
      if (!(v >= col.lo && v <= col.hi))
        throw Error(fmt::format("{}: {} is out of range (valid: {}{})", where(c), cells[c], valid_range(col),
                                col.meaning.empty() ? "" : "; " + col.meaning));
      t.values_[c].push_back(v);
    }
    ++row;
  }
  if (!have_header) throw Error(fmt::format("'{}': empty file (no header line)", t.path_));
  t.rows_ = row;
  // Keep only the requested columns.
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;
  for (std::size_t c = 0; c < t.names_.size(); ++c)
    if (wanted[c] >= 0) names.push_back(t.names_[c]), values.push_back(std::move(t.values_[c]));
  t.names_ = std::move(names);
  t.values_ = std::move(values);
  return t;
}

bool CsvTable::has(std::string_view name) const {
  return std::find(names_.begin(), names_.end(), name) != names_.end();
}

const std::vector<double>& CsvTable::column(std::string_view name) const {
  const auto k = std::find(names_.begin(), names_.end(), name);
  if (k == names_.end()) throw Error(fmt::format("'{}': no column '{}'", path_, name));
  return values_[std::size_t(k - names_.begin())];
}

}  // namespace clog::io
