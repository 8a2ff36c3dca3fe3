#pragma once
/// @file
/// Wall time and call count per named stage of a run (the per-effect timing report).

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace clog {

/// Accumulates time per entry; entries appear in the order they were added and only if added.
class TimerTable {
 public:
  /// Adds an entry and returns its index (names need not be unique; effects of one type may repeat).
  std::size_t add(std::string name) {
    entries_.push_back({std::move(name), 0.0, 0});
    return entries_.size() - 1;
  }
  void record(std::size_t entry, double seconds) {
    entries_[entry].seconds += seconds;
    ++entries_[entry].calls;
  }
  struct Entry {
    std::string name;
    double seconds;
    std::uint64_t calls;
  };
  const std::vector<Entry>& entries() const { return entries_; }
  /// Appends the entries of `other` (calls and seconds as they are): one report of several tables.
  TimerTable& merge(const TimerTable& other) {
    entries_.insert(entries_.end(), other.entries_.begin(), other.entries_.end());
    return *this;
  }
  double total_seconds() const;
  /// The table as text: name, calls, total wall seconds, mean per call, share of the total.
  std::string format() const;
  void print(std::FILE* out = stderr) const;

 private:
  std::vector<Entry> entries_;
};

/// Times a scope into one TimerTable entry.
class ScopedTimer {
 public:
  ScopedTimer(TimerTable& table, std::size_t entry)
      : table_(table), entry_(entry), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    table_.record(entry_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  TimerTable& table_;
  std::size_t entry_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace clog
