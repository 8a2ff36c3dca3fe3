#include "contact_batch.hpp"

#include <cstddef>

#if defined(__AVX__)
#include <immintrin.h>
#endif

#include "contact_kernel.hpp"

namespace clog::contact {

namespace {

// The structs a batch reads four doubles at a time: doubles only, no padding.
static_assert(sizeof(ContactConstants) == 11 * sizeof(double));
static_assert(sizeof(ContactState) == 8 * sizeof(double) &&
              offsetof(ContactState, rolling) == 3 * sizeof(double) &&
              offsetof(ContactState, twisting) == 6 * sizeof(double));
static_assert(sizeof(Vec3) == 3 * sizeof(double));

#if defined(__AVX__)
constexpr bool transposed_gathers = Lanes::size() == 4;

// rows r[l] = four doubles of lane l's struct → out[f] = field f of every lane (a 4 × 4 transpose;
// its own inverse).
CLOG_LANES_INLINE void transpose(const __m256d r[4], __m256d out[4]) {
  const __m256d t0 = _mm256_unpacklo_pd(r[0], r[1]), t1 = _mm256_unpackhi_pd(r[0], r[1]);
  const __m256d t2 = _mm256_unpacklo_pd(r[2], r[3]), t3 = _mm256_unpackhi_pd(r[2], r[3]);
  out[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  out[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  out[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  out[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}
// Fields first … first + 3 of the four lanes' structs *s[l], as four lanes each.
template <class S>
CLOG_LANES_INLINE void gather_fields(const S* const s[4], std::size_t first, Lanes out[4]) {
  __m256d r[4], t[4];
  for (int l = 0; l < 4; ++l) r[l] = _mm256_loadu_pd(reinterpret_cast<const double*>(s[l]) + first);
  transpose(r, t);
  for (int f = 0; f < 4; ++f) out[f] = Lanes(t[f]);
}
// The three components of four Vec3 (the fourth double of each row masked: never read).
CLOG_LANES_INLINE LaneVec<Lanes> gather_vec3(const Vec3* const v[4]) {
  const __m256i xyz = _mm256_setr_epi64x(-1, -1, -1, 0);
  __m256d r[4], t[4];
  for (int l = 0; l < 4; ++l) r[l] = _mm256_maskload_pd(v[l]->data(), xyz);
  transpose(r, t);
  return {Lanes(t[0]), Lanes(t[1]), Lanes(t[2])};
}
#endif

using Column = std::array<double, ContactBatch::width>;  // one double per lane

Lanes load(const Column& a) {
  return Lanes(a.data(), stdx::vector_aligned);
}
LaneVec<Lanes> load(const std::array<Column, 3>& a) {
  return {load(a[0]), load(a[1]), load(a[2])};
}
void store(const Lanes& v, Column& a) {
  v.copy_to(a.data(), stdx::vector_aligned);
}
void store(const LaneVec<Lanes>& v, std::array<Column, 3>& a) {
  store(v.x, a[0]);
  store(v.y, a[1]);
  store(v.z, a[2]);
}

}  // namespace

template <NormalModel N>
void ContactBatch::evaluate(const ContactLaws& laws, const BatchInputs& in, double dt,
                            bool advance) {
  // Lanes past size_ repeat the first pair: they compute what it does and are not delivered.
  for (std::size_t lane = size_; lane < width; ++lane) {
    pairs_[lane] = pairs_[0];
    for (auto& axis : displacement_) axis[lane] = axis[0];
    touch_[lane] = touch_[0];
  }
  // One double, or one Vec3, of each lane's pair, read through `of(pair)`.
  const auto gather = [&](auto&& of) { return Lanes([&](auto lane) { return of(pairs_[lane]); }); };
  const auto gather_vector = [&](auto&& of) {
    return LaneVec<Lanes>{gather([&](const Pair& p) { return of(p)[0]; }),
                          gather([&](const Pair& p) { return of(p)[1]; }),
                          gather([&](const Pair& p) { return of(p)[2]; })};
  };
  const auto constant = [&](double ContactConstants::*field) {
    return gather([&](const Pair& p) { return in.constants[p.k].*field; });
  };
  using C = ContactConstants;
  const LaneVec<Lanes> d = load(displacement_);
  const Lanes distance = sqrt(squared_norm(d));
  const Lanes lever_i = gather([&](const Pair& p) { return in.radius[p.i]; });
  const Lanes lever_j = gather([&](const Pair& p) { return in.radius[p.j]; });
  LaneConstants<Lanes> c;
  LaneKinematics<Lanes> k;
  LaneState<Lanes> state;
#if defined(__AVX__)
  if constexpr (transposed_gathers) {
    // Four doubles of each lane's struct per load, transposed into lanes: the constants at fields
    // 0–3, 4–7 and 7–10 (α twice), the history at 0–3 and 4–7, the velocities as rows of three.
    const ContactConstants* constants[4];
    const ContactState* history[4];
    const Vec3 *v_i[4], *v_j[4], *w_i[4], *w_j[4];
    for (int l = 0; l < 4; ++l) {
      const Pair& p = pairs_[std::size_t(l)];
      constants[l] = &in.constants[p.k];
      history[l] = &in.history[p.k];
      v_i[l] = &in.velocity[p.i];
      v_j[l] = &in.velocity[p.j];
      w_i[l] = &in.angular_velocity[p.i];
      w_j[l] = &in.angular_velocity[p.j];
    }
    Lanes f[4];
    gather_fields(constants, 0, f);
    c.radius = f[0], c.mass = f[1], c.modulus = f[2], c.shear_modulus = f[3];
    gather_fields(constants, 4, f);
    c.pull_off_force = f[0], c.a0 = f[1], c.critical_overlap = f[2];
    gather_fields(constants, 7, f);
    c.alpha = f[0], c.damping_scale = f[1], c.friction = f[2], c.rolling_limit = f[3];
    gather_fields(history, 0, f);
    state.sliding = {f[0], f[1], f[2]};
    state.rolling.x = f[3];
    gather_fields(history, 4, f);
    state.rolling.y = f[0], state.rolling.z = f[1], state.twisting = f[2], state.root = f[3];
    k = {d / distance,     load(touch_) - distance, gather_vec3(v_i) - gather_vec3(v_j),
         gather_vec3(w_i), gather_vec3(w_j),        lever_i,
         lever_j};
  } else
#endif
  {
    c = {constant(&C::radius),           constant(&C::mass),           constant(&C::modulus),
         constant(&C::shear_modulus),    constant(&C::pull_off_force), constant(&C::a0),
         constant(&C::critical_overlap), constant(&C::alpha),          constant(&C::damping_scale),
         constant(&C::friction),         constant(&C::rolling_limit)};
    k = {d / distance,
         load(touch_) - distance,
         gather_vector([&](const Pair& p) { return in.velocity[p.i] - in.velocity[p.j]; }),
         gather_vector([&](const Pair& p) -> const Vec3& { return in.angular_velocity[p.i]; }),
         gather_vector([&](const Pair& p) -> const Vec3& { return in.angular_velocity[p.j]; }),
         lever_i,
         lever_j};
    state = {gather_vector([&](const Pair& p) -> const Vec3& { return in.history[p.k].sliding; }),
             gather_vector([&](const Pair& p) -> const Vec3& { return in.history[p.k].rolling; }),
             gather([&](const Pair& p) { return in.history[p.k].twisting; }),
             gather([&](const Pair& p) { return in.history[p.k].contact_radius_root; })};
  }

  const LaneResult<Lanes> r = evaluate_lanes<N>(c, laws, k, state, dt);
  store(r.force, force_);
  store(r.torque_i, torque_i_);
  store(r.torque_j, torque_j_);
  if (!advance) return;
#if defined(__AVX__)
  if constexpr (transposed_gathers) {  // the history back, two transposes and a row per lane
    const __m256d lo[4] = {
        static_cast<__m256d>(state.sliding.x), static_cast<__m256d>(state.sliding.y),
        static_cast<__m256d>(state.sliding.z), static_cast<__m256d>(state.rolling.x)};
    const __m256d hi[4] = {static_cast<__m256d>(state.rolling.y),
                           static_cast<__m256d>(state.rolling.z),
                           static_cast<__m256d>(state.twisting), static_cast<__m256d>(state.root)};
    __m256d rows_lo[4], rows_hi[4];
    transpose(lo, rows_lo);
    transpose(hi, rows_hi);
    for (std::size_t lane = 0; lane < size_; ++lane) {
      double* row = reinterpret_cast<double*>(&in.history[pairs_[lane].k]);
      _mm256_storeu_pd(row, rows_lo[lane]);
      _mm256_storeu_pd(row + 4, rows_hi[lane]);
    }
    return;
  }
#endif
  std::array<Column, 3> sliding, rolling;
  Column twisting, root;
  store(state.sliding, sliding);
  store(state.rolling, rolling);
  store(state.twisting, twisting);
  store(state.root, root);
  for (std::size_t lane = 0; lane < size_; ++lane)
    in.history[pairs_[lane].k] = {Vec3(sliding[0][lane], sliding[1][lane], sliding[2][lane]),
                                  Vec3(rolling[0][lane], rolling[1][lane], rolling[2][lane]),
                                  twisting[lane], root[lane]};
}

template void ContactBatch::evaluate<NormalModel::hertz>(const ContactLaws&, const BatchInputs&,
                                                         double, bool);
template void ContactBatch::evaluate<NormalModel::jkr>(const ContactLaws&, const BatchInputs&,
                                                       double, bool);
template void ContactBatch::evaluate<NormalModel::dmt>(const ContactLaws&, const BatchInputs&,
                                                       double, bool);

}  // namespace clog::contact
