// =================================================================================================
// Example 05 — local volume fraction of a particle cake by Voronoi tessellation (`clog_voronoi`)
// =================================================================================================
//
// What this example shows
// -----------------------
// The paper characterises the structure of a clog by each deposited particle's local volume
// fraction φ_L = V_p / W_i, where W_i is the particle's Voronoi cell (Chen, Liu & Li 2016, Sec. III D
// and Fig. 8). clog::analysis computes W_i with voro++ as a *radical* (power) tessellation, so that
// a big particle owns more of the space between it and a small neighbour, and bounds the cells by
// the box (open axes), periodic images (periodic axes) and fibers. This driver reads spheres from a
// CSV file, writes φ_L per particle and prints the distribution in bins of 0.1 (Fig. 8a) and the
// mean (Fig. 8a's dashed lines).
//
// Builds on: nothing. Expected output: README.md beside this file.
//
// Run: build/bin/clog_voronoi --input particles.csv --output phi.csv   (--help lists the options)
//        [--box XMIN XMAX YMIN YMAX ZMIN ZMAX] [--periodic none|yz|xyz]
//        [--fiber X Y RADIUS]   (a fiber along z through (X, Y), e.g. the paper's fiber)
//        [--quadrature N]       (points per axis measuring cell parts inside a fiber; 4…256, default 32)
// Input: CSV with header x,y,z,r (SI, any column order). Output: CSV with header
// phi_local,reaches_box, one row per input particle in input order, written atomically;
// reaches_box is 1 for a cell with a face on the box along an open axis (a particle on the free
// surface of its deposit, owning the gas out to the box), 0 inside.
// =================================================================================================

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include <clog/analysis.hpp>  // voronoi_cells, local_volume_fraction, volume_fraction_histogram
#include <clog/core.hpp>      // Domain, Error
#include <clog/io.hpp>        // CommandLine, CsvTable, write_file_atomically

using namespace clog;

// -------------------------------------------------------------------------------------------------
// Step 0: options, on the shared command line (io::CommandLine).
// -------------------------------------------------------------------------------------------------
struct Options {
  std::string input, output;
  bool box_given = false;
  double box[6] = {0, 0, 0, 0, 0, 0};
  std::string periodic = "none";
  bool fiber = false;
  double fiber_x = 0, fiber_y = 0, fiber_radius = 0;
  int quadrature = 32;
  bool allow_long = false;
};

Options parse(int argc, char** argv, bool& help) {
  Options o;
  io::CommandLine cli("clog_voronoi", "Local volume fraction phi_L = V_p / W_i of spheres (x,y,z,r from a CSV file) "
                                      "by radical Voronoi tessellation (the paper's Sec. III D, Fig. 8a).");
  cli.add("--input", o.input, "CSV file of spheres: columns x,y,z,r (m); other columns are ignored").metavar("FILE").required();
  cli.add("--output", o.output, "CSV file written: phi_local per sphere, in input order").metavar("FILE").required();
  cli.add_reals("--box", 6, "the box XMIN XMAX YMIN YMAX ZMIN ZMAX (m); default: the spheres' bounding box",
                [&](const std::vector<double>& v) { std::copy(v.begin(), v.end(), o.box), o.box_given = true; })
      .metavar("XMIN XMAX YMIN YMAX ZMIN ZMAX");
  cli.add("--periodic", o.periodic, "periodic axes of the box").choices({"none", "yz", "xyz"});
  cli.add_reals("--fiber", 3, "a fiber along z through (X, Y) with radius R (m), e.g. the paper's fiber",
                [&](const std::vector<double>& v) {
                  o.fiber = true, o.fiber_x = v[0], o.fiber_y = v[1], o.fiber_radius = v[2];
                  require_positive("clog_voronoi: option --fiber", "R", o.fiber_radius);
                })
      .metavar("X Y R");
  // 256³ points per cut cell is already 1.7e7 per particle touching a fiber (minutes per cake).
  cli.add("--quadrature", o.quadrature, "points per axis measuring the part of a cell inside a fiber").range(4, 256);
  cli.flag("--allow-long", o.allow_long, "run even when the estimated time exceeds a minute");
  help = !cli.parse(argc, argv);
  if (help) return o;
  if (o.box_given)
    for (int a = 0; a < 3; ++a)
      if (!(o.box[2 * a + 1] > o.box[2 * a]))
        throw Error(fmt::format("clog_voronoi: option --box: axis {} has max {} <= min {} (valid: max > min)", "xyz"[a],
                                o.box[2 * a + 1], o.box[2 * a]));
  if (o.periodic != "none" && !o.box_given) throw Error("clog_voronoi: option --periodic needs --box (the period is the box)");
  return o;
}

// -------------------------------------------------------------------------------------------------
// Step 1: read x,y,z,r in any column order (a run's deposit also has q: ignored).
// -------------------------------------------------------------------------------------------------
struct Spheres {
  std::vector<Vec3> x;
  std::vector<double> r;
};

Spheres read_spheres(const std::string& path) {
  const auto t = io::CsvTable::read(path, {{"x"}, {"y"}, {"z"}, {"r", true, 1e-300, 1.0, "radius, m, > 0"}},
                                    io::OtherColumns::ignore);
  Spheres s;
  for (std::size_t i = 0; i < t.rows(); ++i) s.x.emplace_back(t.column("x")[i], t.column("y")[i], t.column("z")[i]);
  s.r = t.column("r");
  return s;
}

// -------------------------------------------------------------------------------------------------
// Step 2: the domain. Given, or the spheres' bounding box grown by the largest radius (open).
// -------------------------------------------------------------------------------------------------
Domain make_domain(const Options& o, const Spheres& s) {
  const std::array<bool, 3> periodic{o.periodic == "xyz", o.periodic != "none", o.periodic != "none"};
  if (o.box_given)
    return Domain(Vec3(o.box[0], o.box[2], o.box[4]), Vec3(o.box[1], o.box[3], o.box[5]), periodic);
  if (s.x.empty()) throw Error("no particles in the input and no --box");
  Vec3 lo = s.x[0], hi = s.x[0];
  double rmax = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    lo = lo.cwiseMin(s.x[i]);
    hi = hi.cwiseMax(s.x[i]);
    rmax = std::max(rmax, s.r[i]);
  }
  return Domain(lo - Vec3::Constant(rmax), hi + Vec3::Constant(rmax), periodic);
}

int main(int argc, char** argv) try {
  bool help = false;
  const Options o = parse(argc, argv, help);
  if (help) return 0;
  const Spheres s = read_spheres(o.input);
  // The fiber's quadrature is O(n³) per cell it cuts; at most every cell, about 2 ns a point.
  if (o.fiber)
    io::confirm_cost("clog_voronoi", fmt::format("the fiber quadrature ({}^3 points in up to {} cells)", o.quadrature,
                                                 s.x.size()),
                     double(s.x.size()) * std::pow(double(o.quadrature), 3) * 2e-9, o.allow_long, "--allow-long",
                     "or use a smaller --quadrature");
  const Domain domain = make_domain(o, s);

  // Step 3: the tessellation. A fiber along z, if given, bounds the cells (see voronoi.hpp for how
  // a cell cut by a fiber is measured).
  analysis::VoronoiOptions vo;
  vo.fiber_quadrature = o.quadrature;
  if (o.fiber) vo.fibers.push_back({Vec3(o.fiber_x, o.fiber_y, 0.0), Vec3(0, 0, 1), o.fiber_radius});
  const analysis::VoronoiCells cells = analysis::voronoi_cells(domain, s.x, s.r, vo);
  const std::vector<double> phi = analysis::local_volume_fraction(cells.volume, s.r);  // φ_L = V_p / W_i (Sec. III D)
  std::vector<double> inside;
  for (std::size_t i = 0; i < phi.size(); ++i)
    if (!cells.reaches_box[i]) inside.push_back(phi[i]);

  // Step 4: the output, written atomically (no half-written file on failure).
  std::string text = "phi_local,reaches_box\n";
  for (std::size_t i = 0; i < phi.size(); ++i) text += fmt::format("{:.17g},{}\n", phi[i], int(cells.reaches_box[i]));
  io::write_file_atomically(o.output, text);

  // Step 5: the distribution of Fig. 8a on stderr, of every sphere and of those inside.
  const auto h = analysis::volume_fraction_histogram(phi, 0.1);
  const auto h_inside = analysis::volume_fraction_histogram(inside, 0.1);
  std::fprintf(stderr, "clog_voronoi: %zu particles, box %s, periodic %s%s\n", phi.size(),
               fmt::format("[{:.4g}, {:.4g}] x [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}]", domain.lo()[0],
                           domain.hi()[0], domain.lo()[1], domain.hi()[1], domain.lo()[2],
                           domain.hi()[2]).c_str(),
               o.periodic.c_str(), o.fiber ? ", one fiber" : "");
  std::fprintf(stderr, "  phi_local     count  fraction   inside: count  fraction\n");
  for (std::size_t k = 0; k < h.counts.size(); ++k)
    std::fprintf(stderr, "  [%.1f, %.1f%c  %6zu  %8.4f           %6zu  %8.4f\n", double(k) * h.bin_width,
                 double(k + 1) * h.bin_width, k + 1 == h.counts.size() ? ']' : ')', h.counts[k], h.fraction(k),
                 h_inside.counts[k], h_inside.fraction(k));
  std::fprintf(stderr, "  mean phi_local = %.4f; inside (%zu of %zu cells do not reach the box along an open axis): %.4f\n",
               h.mean, inside.size(), phi.size(), h_inside.mean);
  const auto empty = std::size_t(std::count_if(phi.begin(), phi.end(), [](double p) { return std::isinf(p); }));
  if (empty)  // a sphere swallowed by a larger overlapping one (voronoi.hpp)
    std::fprintf(stderr, "  warning: %zu spheres have an empty power cell (phi_local = inf, left out of the mean): "
                 "each lies inside a larger overlapping sphere\n", empty);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
