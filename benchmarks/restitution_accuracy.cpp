/// @file
/// The price of accuracy: the effective coefficient of restitution of a binary impact
/// (clog::contact::simulate_impact, the full engine) against the time step, and what each step
/// size costs in wall time.
///
/// Cases (two equal spheres head-on, r = 1 um, density 2500 kg/m^3, Table I material, all laws):
///   adhesive      gamma = 10 mJ/m^2 (JKR), relative speed v = 0.5, 1 and 2 m/s (at 0.5 m/s the
///                 spheres are captured at every step size: e_eff = 0, a check of the capture);
///   non-adhesive  gamma = 0 (Hertz), v = 0.5 and 2 m/s.
/// time step = collision time / safety_factor (simulate_impact sets max_impact_speed = v), for
/// safety_factor in {5, 10, 20, 50, 100, 200, 500, 1000}; the reference is safety_factor 4000.
/// abs_error = |e_eff - e_eff(reference)|. wall_seconds is the median wall time of one
/// simulate_impact over repetitions (at least 5, and at least ~0.2 s in all).
///
/// Usage: clog_bench_restitution [--out DIR] [--wait-idle S]
/// Writes DIR/restitution_accuracy.csv (columns case,speed,safety_factor,time_step,e_eff,
/// abs_error,wall_seconds,stuck; the reference rows have abs_error 0) and prints a table.

#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <cmath>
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

#include "clog/contact/impact.hpp"

#ifndef CLOG_SOURCE_DIR
#define CLOG_SOURCE_DIR "."
#endif

namespace {

using Clock = std::chrono::steady_clock;

constexpr double reference_factor = 4000.0;
constexpr double factors[] = {5, 10, 20, 50, 100, 200, 500, 1000};

struct Options {
  std::string out = ".";
  int wait_idle = 0;
};

[[noreturn]] void usage(const char* argv0, int rc) {
  std::cerr << "usage: " << argv0 << " [--out DIR] [--wait-idle S]\n";
  std::exit(rc);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) usage(argv[0], 2);
      return argv[++k];
    };
    if (a == "--out") o.out = value();
    else if (a == "--wait-idle") o.wait_idle = std::stoi(value());
    else if (a == "-h" || a == "--help") usage(argv[0], 0);
    else usage(argv[0], 2);
  }
  return o;
}

std::string run_command(const std::string& cmd) {
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    if (pclose(p) != 0) out.clear();
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string machine_description() {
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

std::string commit() {
  const std::string dir = CLOG_SOURCE_DIR;
  std::string c = run_command("git -C '" + dir + "' rev-parse --short HEAD 2>/dev/null");
  if (c.empty()) return "unknown";
  if (!run_command("git -C '" + dir + "' status --porcelain --untracked-files=no 2>/dev/null")
           .empty())
    c += "+dirty";
  return c;
}

std::pair<long long, long long> cpu_jiffies() {
  std::ifstream stat("/proc/stat");
  std::string cpu;
  long long user = 0, nice = 0, sys = 0, idle = 0, iowait = 0, irq = 0, softirq = 0;
  if (!(stat >> cpu >> user >> nice >> sys >> idle >> iowait >> irq >> softirq)) return {0, 0};
  const long long busy = user + nice + sys + irq + softirq;
  return {busy, busy + idle + iowait};
}

/// Waits until the CPUs have been < 10 % busy for 2 consecutive seconds, at most max_s seconds.
bool wait_idle(int max_s) {
  int quiet = 0;
  for (int s = 0; s < max_s; ++s) {
    const auto a = cpu_jiffies();
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const auto b = cpu_jiffies();
    const long long total = b.second - a.second;
    if (total <= 0) return true;
    quiet = 10 * (b.first - a.first) < total ? quiet + 1 : 0;
    if (quiet >= 2) return true;
  }
  return false;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

struct Case {
  const char* name;
  double surface_energy;
  double speed;
};

struct Measured {
  clog::contact::ImpactResult result;
  double wall_seconds;
};

Measured measure(const Case& c, double factor) {
  clog::contact::ImpactSetup s;
  s.material.surface_energy = c.surface_energy;
  s.speed = c.speed;
  s.safety_factor = factor;
  Measured m{clog::contact::simulate_impact(s), 0.0};  // also the warm-up
  std::vector<double> t;
  double total = 0.0;
  while (t.size() < 5 || (total < 0.2 && t.size() < 1000)) {
    const auto t0 = Clock::now();
    m.result = clog::contact::simulate_impact(s);
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    total += t.back();
  }
  m.wall_seconds = median(t);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  omp_set_num_threads(1);  // two particles: serial anyway (below every parallel threshold)
  std::filesystem::create_directories(opt.out);
  const auto csv_path = std::filesystem::path(opt.out) / "restitution_accuracy.csv";
  std::ofstream csv(csv_path);
  if (!csv) {
    std::cerr << "cannot write " << csv_path << "\n";
    return 1;
  }
  std::string load = "unknown";
  if (std::ifstream la("/proc/loadavg"); la) la >> load;
  csv << "# machine=" << machine_description() << ", threads=1, commit=" << commit()
      << ", load=" << load << ", reference safety_factor=" << reference_factor << "\n";
  csv << "case,speed,safety_factor,time_step,e_eff,abs_error,wall_seconds,stuck\n";
  csv.precision(10);

  const Case cases[] = {{"adhesive", 10e-3, 0.5}, {"adhesive", 10e-3, 1.0}, {"adhesive", 10e-3, 2.0},
                        {"non-adhesive", 0.0, 0.5}, {"non-adhesive", 0.0, 2.0}};
  std::printf("%-13s %5s %7s %11s %9s %10s %11s %6s\n", "case", "v", "factor", "dt_s", "e_eff",
              "abs_error", "wall_s", "stuck");
  for (const Case& c : cases) {
    if (opt.wait_idle > 0 && !wait_idle(opt.wait_idle))
      std::fprintf(stderr, "warning: machine still busy after %d s, measuring anyway\n",
                   opt.wait_idle);
    const Measured ref = measure(c, reference_factor);
    auto row = [&](double factor, const Measured& m) {
      const double err = std::abs(m.result.restitution - ref.result.restitution);
      csv << c.name << "," << c.speed << "," << factor << "," << m.result.time_step << ","
          << m.result.restitution << "," << err << "," << m.wall_seconds << ","
          << int(m.result.stuck) << "\n"
          << std::flush;
      std::printf("%-13s %5.2f %7g %11.4g %9.6f %10.3e %11.4g %6s\n", c.name, c.speed, factor,
                  m.result.time_step, m.result.restitution, err, m.wall_seconds,
                  m.result.stuck ? "yes" : "no");
      std::fflush(stdout);
    };
    for (const double f : factors) row(f, measure(c, f));
    row(reference_factor, ref);
  }
  std::printf("wrote %s\n", csv_path.c_str());
  return 0;
}
