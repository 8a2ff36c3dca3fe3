/// @file
/// Helpers shared by the benchmark programs (neighbor_build.cpp, contact_cake.cpp,
/// restitution_accuracy.cpp): the machine/commit description of the CSV headers, waiting for
/// idle CPUs, medians, the command line (parse_or_exit). Header-only; CLOG_SOURCE_DIR (set in benchmarks/CMakeLists.txt) names the
/// source tree whose commit is reported.
#pragma once

#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <omp.h>

#include <clog/io/command_line.hpp>

#ifndef CLOG_SOURCE_DIR
#define CLOG_SOURCE_DIR "."
#endif

namespace clog::bench {

/// The options every benchmark has: its output folder and the wait for idle cores.
inline void add_common_options(clog::io::CommandLine& cli, std::string& out, int& wait_idle) {
  cli.add("--out", out, "output folder").metavar("DIR");
  cli.add("--wait-idle", wait_idle, "wait up to so many seconds for idle cores before each timing").range(0, 86400);
}

/// Parses the command line with `cli` (clog::io::CommandLine, shared with every tool): --help
/// prints the options and exits 0; a bad option prints "error: …" and exits 2.
inline void parse_or_exit(clog::io::CommandLine& cli, int argc, char** argv) {
  try {
    if (!cli.parse(argc, argv)) std::exit(0);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    std::exit(2);
  }
}

/// Standard output of a shell command with trailing newlines removed ("" if it failed).
inline std::string run_command(const std::string& cmd) {
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    if (pclose(p) != 0) out.clear();
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

/// "host CPU-model (N cores)" for the CSV headers.
inline std::string machine_description() {
  std::string host = "unknown";
  utsname u{};
  if (uname(&u) == 0) host = u.nodename;
  std::string cpu = "unknown CPU";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) cpu = line.substr(line.find_first_not_of(' ', colon + 1));
      break;
    }
  return host + " " + cpu + " (" + std::to_string(omp_get_num_procs()) + " cores)";
}

/// Short commit of CLOG_SOURCE_DIR, "+dirty" if tracked files are modified, "unknown" if no git.
inline std::string commit() {
  const std::string dir = CLOG_SOURCE_DIR;
  std::string c = run_command("git -C '" + dir + "' rev-parse --short HEAD 2>/dev/null");
  if (c.empty()) return "unknown";
  if (!run_command("git -C '" + dir + "' status --porcelain --untracked-files=no 2>/dev/null")
           .empty())
    c += "+dirty";
  return c;
}

/// The 1-minute load average (first field of /proc/loadavg), or "unknown".
inline std::string load_average() {
  std::string load = "unknown";
  if (std::ifstream la("/proc/loadavg"); la) la >> load;
  return load;
}

/// The common start of the CSV headers: "# machine=..., threads=<threads>, commit=..., load=...".
inline std::string csv_header(const std::string& threads) {
  const std::string load = load_average();
  return "# machine=" + machine_description() + ", threads=" + threads + ", commit=" + commit() +
         ", load=" + load;
}

/// Creates the directory of path and opens path for writing; on failure says so on stderr (the
/// stream then tests false).
inline std::ofstream open_csv(const std::filesystem::path& path) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream csv(path);
  if (!csv) std::cerr << "cannot write " << path << "\n";
  return csv;
}

/// Thread counts joined with ';' (as in the CSV headers: "1;2").
inline std::string join_threads(const std::vector<int>& threads) {
  std::string list;
  for (int t : threads) {
    if (!list.empty()) list += ';';
    list += std::to_string(t);
  }
  return list;
}

/// Busy and total jiffies of all CPUs so far (/proc/stat), or {0, 0} if unreadable.
inline std::pair<long long, long long> cpu_jiffies() {
  std::ifstream stat("/proc/stat");
  std::string cpu;
  long long user = 0, nice = 0, sys = 0, idle = 0, iowait = 0, irq = 0, softirq = 0;
  if (!(stat >> cpu >> user >> nice >> sys >> idle >> iowait >> irq >> softirq)) return {0, 0};
  const long long busy = user + nice + sys + irq + softirq;
  return {busy, busy + idle + iowait};
}

/// Waits until the CPUs have been < 10 % busy for 2 consecutive seconds, at most max_s seconds;
/// returns false on time-out (the measurement then goes ahead on a busy machine).
inline bool wait_idle(int max_s) {
  int quiet = 0;
  for (int s = 0; s < max_s; ++s) {
    const auto a = cpu_jiffies();
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const auto b = cpu_jiffies();
    const long long total = b.second - a.second;
    if (total <= 0) return true;  // no /proc/stat: nothing to wait for
    quiet = 10 * (b.first - a.first) < total ? quiet + 1 : 0;
    if (quiet >= 2) return true;
  }
  return false;
}

/// wait_idle(max_s) if max_s > 0, with a warning on stderr when the machine stays busy.
inline void wait_idle_or_warn(int max_s) {
  if (max_s > 0 && !wait_idle(max_s))
    std::fprintf(stderr, "warning: machine still busy after %d s, measuring anyway\n", max_s);
}

/// Median of the values (the mean of the middle two for an even count; v must not be empty).
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace clog::bench
