#include "clog/electrostatics/coulomb_effect.hpp"

#include <cmath>

#include <fmt/format.h>

#include "clog/core/error.hpp"

namespace clog::electrostatics {

CoulombEffect::CoulombEffect(std::unique_ptr<FieldSolver> solver, int refresh_period, double refresh_displacement)
    : solver_(std::move(solver)), refresh_period_(refresh_period), refresh_displacement_(refresh_displacement) {
  if (!solver_) throw Error("CoulombEffect: null solver");
  if (refresh_period < 1)
    throw_out_of_range("CoulombEffect", "refresh_period", refresh_period, "an integer >= 1");
  require_non_negative("CoulombEffect", "refresh_displacement", refresh_displacement);
  cake_ = dynamic_cast<StaticCakeField*>(solver_.get());
}

CoulombEffect::CoulombEffect(const FieldMethodParams& method, int refresh_period, double refresh_displacement)
    : CoulombEffect(make_field_solver(method), refresh_period, refresh_displacement) {}

void CoulombEffect::bind(const ParticleStore&, const Domain& domain) {
  const FieldBoundaries b = solver_->boundaries();
  const auto axes = [](const std::array<bool, 3>& p) {
    std::string s;
    for (int a = 0; a < 3; ++a)
      if (p[a]) s += "xyz"[a];
    return s.empty() ? std::string("none") : s;
  };
  const std::string who = fmt::format("CoulombEffect: solver '{}'", solver_->name());
  if (b.periodic != domain.periodic())
    throw Error(fmt::format("{} is periodic along {}, the domain along {}", who, axes(b.periodic),
                            axes(domain.periodic())));
  const auto same = [](double u, double v, double scale) { return std::abs(u - v) <= 1e-9 * scale; };
  for (int a = 0; a < 3; ++a) {
    const double L = domain.length()[a];
    if (b.periodic[a]) {
      if (!same(b.hi[a] - b.lo[a], L, L))
        throw Error(fmt::format("{} has the period {} along {}, the domain {}", who, b.hi[a] - b.lo[a],
                                "xyz"[a], L));
      if (b.origin_matters && !same(b.lo[a], domain.lo()[a], L))
        throw Error(fmt::format("{} has its period box from {} along {}, the domain from {}", who,
                                b.lo[a], "xyz"[a], domain.lo()[a]));
    } else if (b.lo[a] < b.hi[a] && (domain.lo()[a] < b.lo[a] - 1e-9 * L || domain.hi()[a] > b.hi[a] + 1e-9 * L)) {
      throw Error(fmt::format("{} holds charges in [{}, {}] along {}, the domain spans [{}, {}]", who,
                              b.lo[a], b.hi[a], "xyz"[a], domain.lo()[a], domain.hi()[a]));
    }
  }
}

void CoulombEffect::add_forces(const StepContext&, const ParticleStore& particles, ForceSink sink) {
  const std::size_t n = particles.size();
  field_.resize(n);
  if (cake_) {  // the deposited particles are the static set of the cake cache
    const auto flags = particles.flags();
    deposited_.resize(n);
    for (std::size_t i = 0; i < n; ++i) deposited_[i] = (flags[i] & flag_deposited) ? 1 : 0;
    cake_->set_static(deposited_, particles.id());
  }
  solver_->compute({particles.position(), particles.charge(), particles.radius()}, field_, {});
  const auto q = particles.charge();
  for (std::size_t i = 0; i < n; ++i) sink.force[i] += q[i] * field_[i];  // Eq. 9
}

// The cache as one byte block (empty without it), so that a run with the cache restarts from
// a checkpoint without it and the other way round (the cache then filled at the next evaluation).
void CoulombEffect::save_state(BinaryWriter& out) const {
  out.write_tag("coulomb cake cache");
  BinaryWriter cache;
  if (cake_) cake_->save(cache);
  out.write_array(std::span<const std::byte>(cache.bytes()));
}

void CoulombEffect::load_state(BinaryReader& in) {
  if (in.format_version() != 0 && in.format_version() < 3) return;  // format 2: none saved
  in.expect_tag("coulomb cake cache");
  std::vector<std::byte> bytes;
  in.read_array(bytes);
  if (!cake_ || bytes.empty()) return;
  BinaryReader cache(bytes);
  cake_->load(cache);
  if (cache.remaining() != 0) throw Error("CoulombEffect::load_state: unread bytes after the cake cache");
}

}  // namespace clog::electrostatics
