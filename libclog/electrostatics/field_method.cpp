#include "clog/electrostatics/field_method.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <vector>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/rng.hpp"
#include "clog/electrostatics/direct_sum.hpp"
#include "clog/electrostatics/ewald.hpp"
#include "clog/electrostatics/fast_multipole.hpp"
#include "clog/electrostatics/image_sum.hpp"
#include "clog/electrostatics/particle_mesh_ewald.hpp"
#include "clog/electrostatics/slab_ewald.hpp"
#include "clog/electrostatics/static_cake_field.hpp"

namespace clog::electrostatics {

namespace {
constexpr std::size_t mesh_from_charges = 1000;  // below: classic Ewald is cheaper than PME
const char* periodicity_name(Periodicity p) {
  return p == Periodicity::none ? "none" : p == Periodicity::yz ? "yz" : "xyz";
}
}  // namespace

std::size_t fmm_crossover_charges(double accuracy) {
  require_accuracy("fmm_crossover_charges", accuracy);
  static std::mutex guard;
  static std::map<double, std::size_t> known;
  const std::lock_guard lock(guard);
  if (const auto it = known.find(accuracy); it != known.end()) return it->second;
  // the FMM's modeled time minus the direct sum's, on n uniform random charges in a unit cube
  auto fmm_minus_direct = [accuracy](std::size_t n) {
    Rng rng(20261218);
    std::vector<Vec3> x(n);
    std::vector<double> q(n);
    for (std::size_t i = 0; i < n; ++i)
      x[i] = Vec3(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1)), q[i] = rng.uniform(-1, 1);
    FastMultipole fmm(FmmParams{.accuracy = accuracy});
    return fmm.modeled_seconds({x, q, {}}) - FastMultipole::modeled_direct_seconds(double(n) * double(n - 1));
  };
  // up from 1000 charges in steps of 1.5 until the FMM is the cheaper, then bisection in ln n to 5 %
  double lo = 1000, hi = 1000;
  while (hi < 1e6 && fmm_minus_direct(std::size_t(hi)) > 0.0) lo = hi, hi *= 1.5;
  while (hi > 1.05 * lo) {
    const double mid = std::sqrt(lo * hi);
    (fmm_minus_direct(std::size_t(mid)) > 0.0 ? lo : hi) = mid;
  }
  return known[accuracy] = std::size_t(std::lround(hi));
}

std::unique_ptr<FieldSolver> make_field_solver(const FieldMethodParams& p) {
  require_accuracy("make_field_solver", p.accuracy);  // one rule, whichever method is picked
  if (p.cache_deposited) {
    if (p.periodicity != Periodicity::none && p.images == ImageTreatment::all)
      throw Error(fmt::format("make_field_solver: cache_deposited works with open boundaries or the finite image "
                              "sums (images open or shell), not periodicity {} with images all",
                              periodicity_name(p.periodicity)));
    require_non_negative("make_field_solver", "cache_tolerance", p.cache_tolerance);
    FieldMethodParams inner = p;
    inner.cache_deposited = false;
    return std::make_unique<StaticCakeField>(make_field_solver(inner), p.permittivity, p.cache_tolerance);
  }
  std::string method = p.method;
  if (p.periodicity != Periodicity::none && p.images != ImageTreatment::all) {
    if (method != "auto" && method != "direct")
      throw Error(fmt::format("make_field_solver: images = {} is a finite image sum (method direct "
                              "or auto), not method {}", image_treatment_name(p.images), method));
    const bool x = p.periodicity == Periodicity::xyz;
    return std::make_unique<ImageSum>(ImageSumParams{.images = p.images, .periodic = {x, true, true},
                                                     .box_lo = p.box_lo, .box_hi = p.box_hi,
                                                     .permittivity = p.permittivity});
  }
  const bool big = p.expected_charges >= mesh_from_charges;
  if (method == "auto") {
    if (p.periodicity == Periodicity::none) method = p.expected_charges > fmm_crossover_charges(p.accuracy) ? "fmm" : "direct";
    else method = big ? "pme" : "ewald";
  }
  const Vec3 box = p.box_hi - p.box_lo;
  if (method == "direct" || method == "fmm") {
    if (p.periodicity != Periodicity::none)
      throw Error(fmt::format("make_field_solver: method {} has open boundaries, periodicity {} "
                              "needs ewald or pme (images all) or images open or shell", method,
                              periodicity_name(p.periodicity)));
    if (method == "direct") return std::make_unique<DirectSum>(p.permittivity);
    return std::make_unique<FastMultipole>(FmmParams{.permittivity = p.permittivity, .accuracy = p.accuracy,
                                                     .reuse_distance = p.reuse_distance});
  }
  if (method == "ewald" || method == "pme") {
    if (p.periodicity == Periodicity::none)
      throw Error(fmt::format("make_field_solver: method {} needs a periodicity (yz or xyz)", method));
    if (p.periodicity == Periodicity::yz)
      return std::make_unique<SlabEwald>(SlabParams{.x_min = p.box_lo[0], .x_max = p.box_hi[0],
                                                    .period_y = box[1], .period_z = box[2],
                                                    .permittivity = p.permittivity,
                                                    .accuracy = p.accuracy, .mesh = method == "pme"});
    const EwaldParams e{.box = box, .permittivity = p.permittivity, .accuracy = p.accuracy};
    if (method == "ewald") return std::make_unique<Ewald>(e);
    return std::make_unique<ParticleMeshEwald>(PmeParams{.ewald = e});
  }
  throw Error(fmt::format("make_field_solver: method '{}' is not one of direct, fmm, ewald, pme, auto", method));
}

}  // namespace clog::electrostatics
