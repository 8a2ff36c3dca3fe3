#include "clog/electrostatics/static_cake_field.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/parallel.hpp"
#include "clog/core/units.hpp"
#include "clog/electrostatics/image_sum.hpp"
#include "p2p_kernel.hpp"

namespace clog::electrostatics {

namespace {
constexpr std::ptrdiff_t no_self = std::ptrdiff_t(1) << 60;
constexpr std::size_t block = 32;  // targets per parallel task
}  // namespace

void StaticCakeField::Cake::clear() {
  for (auto* v : {&x, &y, &z, &q, &r, &ex, &ey, &ez, &phi}) v->clear();
  id.clear();
  slot_of.clear();
}

void StaticCakeField::Cake::push(std::uint64_t key, const Vec3& position, double charge, double radius) {
  slot_of[key] = std::uint32_t(id.size());
  id.push_back(key);
  x.push_back(position[0]), y.push_back(position[1]), z.push_back(position[2]);
  q.push_back(charge), r.push_back(radius);
  ex.push_back(0.0), ey.push_back(0.0), ez.push_back(0.0), phi.push_back(0.0);
}

StaticCakeField::StaticCakeField(std::unique_ptr<FieldSolver> static_solver, double permittivity, double tolerance)
    : static_solver_(std::move(static_solver)),
      coulomb_constant_(1.0 / (4.0 * units::pi * permittivity)),
      tolerance_(tolerance) {
  if (!static_solver_) throw Error("StaticCakeField: null static_solver");
  require_positive("StaticCakeField", "permittivity", permittivity);
  require_non_negative("StaticCakeField", "tolerance", tolerance);
  const FieldBoundaries b = static_solver_->boundaries();
  if (b.periodic == std::array<bool, 3>{false, false, false}) return;
  const auto* images = image_sum_ = dynamic_cast<const ImageSum*>(static_solver_.get());
  if (images == nullptr)
    throw Error(fmt::format("StaticCakeField: the static solver '{}' is a periodic lattice sum; the cache sums the "
                            "mobile charges directly, so it takes open solvers and the finite image sums (ImageSum, "
                            "images open or shell)",
                            static_solver_->name()));
  if (images->params().images == ImageTreatment::open) {
    minimum_image_ = true;
    for (int a = 0; a < 3; ++a) period_[a] = b.periodic[a] ? b.hi[a] - b.lo[a] : 0.0;
  } else {
    shifts_ = images->shifts();  // the zero shift first
  }
}

StaticCakeField::~StaticCakeField() = default;

void StaticCakeField::set_static(std::span<const std::uint8_t> is_static, std::span<const std::uint64_t> ids) {
  if (!ids.empty() && ids.size() != is_static.size())
    throw Error(fmt::format("StaticCakeField::set_static: {} ids for {} static flags", ids.size(), is_static.size()));
  is_static_.assign(is_static.begin(), is_static.end());  // checked against the charges at compute()
  ids_.assign(ids.begin(), ids.end());
}

void StaticCakeField::add_field(const Targets& t, std::size_t nt, const double* const source[5], std::size_t n,
                                std::ptrdiff_t self_offset) {
  if (nt == 0 || n == 0) return;
  detail::SourceArrays s{source[0], source[1], source[2], source[3], source[4]};
  std::size_t ns = n;
  if (shifts_.size() > 1) {  // the shell: the sources at every shift, the unshifted copy first
    ns = n * shifts_.size();
    images_.resize(5 * ns);
    double *x = images_.data(), *y = x + ns, *z = y + ns, *q = z + ns, *r = q + ns;
    for (std::size_t k = 0; k < shifts_.size(); ++k)
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t o = k * n + j;
        x[o] = source[0][j] + shifts_[k][0], y[o] = source[1][j] + shifts_[k][1], z[o] = source[2][j] + shifts_[k][2];
        q[o] = source[3][j], r[o] = source[4] ? source[4][j] : 0.0;
      }
    s = {x, y, z, q, source[4] ? r : nullptr};
  }
  parallel_for((nt + block - 1) / block, 2, [&](std::size_t b) {
    const std::size_t i0 = b * block, m = std::min(block, nt - i0);
    const detail::TargetArrays tb{t.x + i0, t.y + i0, t.z + i0, t.r ? t.r + i0 : nullptr,
                                  t.ex + i0, t.ey + i0, t.ez + i0, t.phi ? t.phi + i0 : nullptr};
    const std::ptrdiff_t self = self_offset == no_self ? no_self : self_offset + std::ptrdiff_t(i0);
    if (minimum_image_) detail::p2p_minimum_image(tb, m, s, ns, self, period_);
    else detail::p2p(tb, m, s, ns, self);
  });
}

void StaticCakeField::fill(const ChargeSet& c, bool with_potential) {
  const bool spheres = !c.radius.empty();
  cake_.clear();
  for (std::uint32_t i : static_index_) {
    const std::uint64_t key = ids_.empty() ? i : ids_[i];
    if (cake_.slot_of.count(key)) {
      cake_.clear();
      throw Error(fmt::format("StaticCakeField::compute: the id {} is given to two static charges", key));
    }
    cake_.push(key, c.position[i], c.charge[i], spheres ? c.radius[i] : 0.0);
  }
  const std::size_t ns = cake_.size();
  fill_x_.resize(ns), fill_E_.resize(ns), fill_phi_.resize(with_potential ? ns : 0);
  for (std::size_t s = 0; s < ns; ++s) fill_x_[s] = Vec3(cake_.x[s], cake_.y[s], cake_.z[s]);
  if (ns > 0)
    static_solver_->compute({fill_x_, cake_.q, spheres ? std::span<const double>(cake_.r) : std::span<const double>()},
                            fill_E_, fill_phi_);
  for (std::size_t s = 0; s < ns; ++s) {
    cake_.ex[s] = fill_E_[s][0], cake_.ey[s] = fill_E_[s][1], cake_.ez[s] = fill_E_[s][2];
    cake_.phi[s] = with_potential ? fill_phi_[s] : 0.0;
  }
  cake_has_potential_ = with_potential;
  updates_since_fill_ = 0;
  slot_of_static_.resize(ns);
  for (std::size_t s = 0; s < ns; ++s) slot_of_static_[s] = std::uint32_t(s);
}

bool StaticCakeField::find_changes(const ChargeSet& c) {
  const bool spheres = !c.radius.empty();
  const std::size_t slots = cake_.size(), ns = static_index_.size();
  seen_.assign(slots, 0);
  changes_.clear();
  slot_of_static_.resize(ns);
  reorder_ = false;
  const double tol2 = tolerance_ * tolerance_;
  for (std::size_t p = 0; p < ns; ++p) {
    const std::uint32_t i = static_index_[p];
    const std::uint64_t key = ids_.empty() ? i : ids_[i];
    const double ri = spheres ? c.radius[i] : 0.0;
    const Vec3& xi = c.position[i];
    // The common case: the same static charges in the same order as at the last evaluation.
    std::uint32_t s = std::uint32_t(p);
    if (!(p < slots && cake_.id[p] == key)) {
      reorder_ = true;
      const auto it = cake_.slot_of.find(key);
      if (it == cake_.slot_of.end()) {  // a new static charge
        s = std::uint32_t(cake_.size());
        cake_.push(key, xi, c.charge[i], ri);
        seen_.push_back(1);
        changes_.push_back({s, false, false, 0, 0, 0, 0, 0});
        slot_of_static_[p] = s;
        continue;
      }
      s = it->second;
    }
    if (seen_[s]) {
      cake_.clear();
      throw Error(fmt::format("StaticCakeField::compute: the id {} is given to two static charges", key));
    }
    seen_[s] = 1;
    slot_of_static_[p] = s;
    const double dx = xi[0] - cake_.x[s], dy = xi[1] - cake_.y[s], dz = xi[2] - cake_.z[s];
    if (dx * dx + dy * dy + dz * dz <= tol2 && c.charge[i] == cake_.q[s] && ri == cake_.r[s]) continue;
    changes_.push_back({s, true, false, cake_.x[s], cake_.y[s], cake_.z[s], cake_.q[s], cake_.r[s]});
    cake_.x[s] = xi[0], cake_.y[s] = xi[1], cake_.z[s] = xi[2], cake_.q[s] = c.charge[i], cake_.r[s] = ri;
  }
  for (std::uint32_t s = 0; s < slots; ++s)
    if (!seen_[s]) {  // no longer static: its old contribution goes
      changes_.push_back({s, true, true, cake_.x[s], cake_.y[s], cake_.z[s], cake_.q[s], cake_.r[s]});
      reorder_ = true;
    }
  // Updates cost 3 N_static pairs each, a fill N_static²: a fill when a third would change, and
  // once the updates since the last fill number the static charges.
  return 3 * changes_.size() < ns && updates_since_fill_ + changes_.size() <= ns;
}

void StaticCakeField::apply_changes() {
  // The current static charges in one array, the updated ones first; then the sources of the
  // updates: each updated charge's old contribution (charge −q) and new one (+q).
  changed_.assign(cake_.size(), 0);
  order_.clear();
  for (const Change& ch : changes_)
    if (!ch.removed) changed_[ch.slot] = 1, order_.push_back(ch.slot);
  const std::size_t nc = order_.size();
  for (std::uint32_t s : slot_of_static_)
    if (!changed_[s]) order_.push_back(s);
  const std::size_t ns = order_.size();
  std::size_t nd = 0;
  for (const Change& ch : changes_) nd += std::size_t(ch.had_old) + std::size_t(!ch.removed);
  soa_.resize(9 * ns + 5 * nd);
  double *x = soa_.data(), *y = x + ns, *z = y + ns, *q = z + ns, *r = q + ns, *ex = r + ns, *ey = ex + ns,
         *ez = ey + ns, *phi = ez + ns;
  double *dx = phi + ns, *dy = dx + nd, *dz = dy + nd, *dq = dz + nd, *dr = dq + nd;
  for (std::size_t p = 0; p < ns; ++p) {
    const std::uint32_t s = order_[p];
    x[p] = cake_.x[s], y[p] = cake_.y[s], z[p] = cake_.z[s], q[p] = cake_.q[s], r[p] = cake_.r[s];
  }
  std::size_t d = 0;
  for (const Change& ch : changes_) {
    if (ch.had_old) dx[d] = ch.x, dy[d] = ch.y, dz[d] = ch.z, dq[d] = -ch.q, dr[d] = ch.r, ++d;
    if (!ch.removed) {
      const std::uint32_t s = ch.slot;
      dx[d] = cake_.x[s], dy[d] = cake_.y[s], dz[d] = cake_.z[s], dq[d] = cake_.q[s], dr[d] = cake_.r[s], ++d;
    }
  }
  std::fill(ex, ex + 4 * ns, 0.0);
  double* const potential = cake_has_potential_ ? phi : nullptr;
  const double* const all[5] = {x, y, z, q, r};
  const double* const delta[5] = {dx, dy, dz, dq, dr};
  // Updated charges: their whole field anew (themselves excluded); the others: the difference.
  add_field({x, y, z, r, ex, ey, ez, potential}, nc, all, ns, 0);
  add_field({x + nc, y + nc, z + nc, r + nc, ex + nc, ey + nc, ez + nc, potential ? phi + nc : nullptr}, ns - nc,
            delta, nd, no_self);
  const double k = coulomb_constant_;
  for (std::size_t p = 0; p < ns; ++p) {
    const std::uint32_t s = order_[p];
    const double keep = p < nc ? 0.0 : 1.0;
    cake_.ex[s] = keep * cake_.ex[s] + k * ex[p];
    cake_.ey[s] = keep * cake_.ey[s] + k * ey[p];
    cake_.ez[s] = keep * cake_.ez[s] + k * ez[p];
    cake_.phi[s] = keep * cake_.phi[s] + k * phi[p];
  }
  updates_since_fill_ += changes_.size();
  if (reorder_) reorder_cake();
}

void StaticCakeField::reorder_cake() {
  Cake& sorted = spare_;
  const std::size_t ns = slot_of_static_.size();
  sorted.slot_of.clear();
  sorted.id.resize(ns);
  for (auto* v : {&sorted.x, &sorted.y, &sorted.z, &sorted.q, &sorted.r, &sorted.ex, &sorted.ey, &sorted.ez, &sorted.phi})
    v->resize(ns);
  sorted.slot_of.reserve(ns);
  for (std::size_t p = 0; p < ns; ++p) {
    const std::uint32_t s = slot_of_static_[p];
    sorted.id[p] = cake_.id[s];
    sorted.x[p] = cake_.x[s], sorted.y[p] = cake_.y[s], sorted.z[p] = cake_.z[s];
    sorted.q[p] = cake_.q[s], sorted.r[p] = cake_.r[s];
    sorted.ex[p] = cake_.ex[s], sorted.ey[p] = cake_.ey[s], sorted.ez[p] = cake_.ez[s], sorted.phi[p] = cake_.phi[s];
    sorted.slot_of[cake_.id[s]] = std::uint32_t(p);
    slot_of_static_[p] = std::uint32_t(p);
  }
  std::swap(cake_, spare_);
}

void StaticCakeField::save(BinaryWriter& out) const {
  out.write_tag("static cake cache");
  out.write<std::uint8_t>(cake_has_potential_);
  out.write<std::uint64_t>(updates_since_fill_);
  out.write_array(std::span<const std::uint64_t>(cake_.id));
  for (const auto* v : {&cake_.x, &cake_.y, &cake_.z, &cake_.q, &cake_.r, &cake_.ex, &cake_.ey, &cake_.ez, &cake_.phi})
    out.write_array(std::span<const double>(*v));
}

void StaticCakeField::load(BinaryReader& in) {
  in.expect_tag("static cake cache");
  Cake cake;
  cake_has_potential_ = in.read<std::uint8_t>() != 0;
  updates_since_fill_ = in.read<std::uint64_t>();
  in.read_array(cake.id);
  for (auto* v : {&cake.x, &cake.y, &cake.z, &cake.q, &cake.r, &cake.ex, &cake.ey, &cake.ez, &cake.phi}) {
    in.read_array(*v);
    if (v->size() != cake.id.size()) throw Error("StaticCakeField::load: inconsistent cache");
  }
  // The slots are in the order of the static charges of the last evaluation (compute() leaves them so).
  for (std::size_t s = 0; s < cake.id.size(); ++s) cake.slot_of[cake.id[s]] = std::uint32_t(s);
  cake_ = std::move(cake);
  slot_of_static_.resize(cake_.size());
  for (std::size_t s = 0; s < cake_.size(); ++s) slot_of_static_[s] = std::uint32_t(s);
}

void StaticCakeField::compute(const ChargeSet& c, std::span<Vec3> field, std::span<double> potential) {
  check_charge_set("StaticCakeField::compute", c, field, potential);
  const std::size_t n = c.position.size();
  if (!is_static_.empty() && is_static_.size() != n)
    throw Error(fmt::format("StaticCakeField::compute: {} static flags for {} charges", is_static_.size(), n));
  const bool spheres = !c.radius.empty();
  if (image_sum_) image_sum_->require_in_period_box("StaticCakeField", c.position);  // the mobile ones too

  // 1. Which charges are static; the cache brought up to date with them.
  static_index_.clear();
  mobile_index_.clear();
  for (std::size_t i = 0; i < n; ++i)
    (!is_static_.empty() && is_static_[i] ? static_index_ : mobile_index_).push_back(std::uint32_t(i));
  const bool with_potential = !potential.empty();
  refilled_ = false;
  updated_ = 0;
  if (cake_.size() == 0 && static_index_.empty()) {
    slot_of_static_.clear();
  } else if (cake_.size() == 0 || (with_potential && !cake_has_potential_) || !find_changes(c)) {
    fill(c, with_potential);
    refilled_ = true;
  } else if (!changes_.empty()) {
    updated_ = changes_.size();
    apply_changes();
  } else if (reorder_) {  // the same charges, only their order changed
    reorder_cake();
  }

  // 2. All charges in structure of arrays: static first, then mobile (input order within each).
  if (soa_.size() < 9 * n) soa_.resize(9 * n);
  double* x = soa_.data();
  double *y = x + n, *z = y + n, *q = z + n, *r = q + n, *ex = r + n, *ey = ex + n, *ez = ey + n, *phi = ez + n;
  const std::size_t ns = static_index_.size(), nm = mobile_index_.size();
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t i = s < ns ? static_index_[s] : mobile_index_[s - ns];
    x[s] = c.position[i][0], y[s] = c.position[i][1], z[s] = c.position[i][2];
    q[s] = c.charge[i], r[s] = spheres ? c.radius[i] : 0.0;
  }
  std::fill(ex, ex + 4 * n, 0.0);
  // 3. Mobile sources → the static charges; every source → the mobile charges (themselves
  // excluded): exact P2P at the static solver's images.
  const double* const mobile[5] = {x + ns, y + ns, z + ns, q + ns, spheres ? r + ns : nullptr};
  const double* const all[5] = {x, y, z, q, spheres ? r : nullptr};
  double* const want_phi = with_potential ? phi : nullptr;
  add_field({x, y, z, spheres ? r : nullptr, ex, ey, ez, want_phi}, ns, mobile, nm, no_self);
  add_field({x + ns, y + ns, z + ns, spheres ? r + ns : nullptr, ex + ns, ey + ns, ez + ns,
             want_phi ? phi + ns : nullptr},
            nm, all, n, std::ptrdiff_t(ns));
  const double k = coulomb_constant_;
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t i = s < ns ? static_index_[s] : mobile_index_[s - ns];
    field[i] = k * Vec3(ex[s], ey[s], ez[s]);
    if (with_potential) potential[i] = k * phi[s];
    if (s >= ns) continue;
    const std::uint32_t slot = slot_of_static_[s];
    field[i] += Vec3(cake_.ex[slot], cake_.ey[slot], cake_.ez[slot]);
    if (with_potential) potential[i] += cake_.phi[slot];
  }
}

}  // namespace clog::electrostatics
