#pragma once
/// @file
/// Which contact laws a contact model is made of: one sub-model per slot (normal, damping,
/// tangential, twisting, rolling), as LAMMPS's `pair granular` composes its GranularModel from
/// one sub-model per family (src/GRANULAR/gran_sub_mod_*.cpp). A slot set to `none` is not
/// evaluated at all.
///
/// The normal model is chosen once per ContactEffect and dispatched outside the pair loop (see
/// evaluate_contact in contact_model.hpp); the other slots are plain branches inside it.
///
/// Compatibility of the slots (ContactLaws::validate):
///   * rolling = marshall needs normal = jkr: its stiffness 4 F_C â^{3/2} is the JKR neck's
///     (Marshall 2009, Sec. 3, after Dominik & Tielens 1995), which neither Hertz (no neck) nor
///     DMT (no â = a/a_0 scale) defines. With normal = hertz or dmt, set rolling = none.
///   * With normal = jkr and γ = 0 the contact is Hertz's and the rolling torque vanishes (F_C = 0),
///     as before the slots existed.

#include <string_view>

namespace clog::contact {

/// Normal elastic force F_ne (> 0 repulsive) and contact radius a.
enum class NormalModel {
  hertz,  ///< Hertz: F = (4/3) E* √R δ^{3/2}, a = √(R δ); no adhesion (γ is ignored)
  jkr,    ///< Johnson–Kendall–Roberts (jkr.hpp): the paper's Eq. 6, pull-off 3πγR, neck to δ = −δ_C
  dmt,    ///< Derjaguin–Muller–Toporov (dmt.hpp): Hertz − 4πγR, contact for δ >= 0 only
};

/// Normal (and tangential) dashpot.
enum class DampingModel {
  none,         ///< no dissipation in the normal or tangential direction
  restitution,  ///< η_N = α(e) √(2 m* k_N) with the Tsuji et al. (1992) fit (damping.hpp; LAMMPS `tsuji`)
};

/// Sliding resistance.
enum class TangentialModel {
  none,
  /// Spring-dashpot-slider, k_T = 8 G* a, η_T = η_N, limit τ_f |F_ne + 2 F_C| (the paper's Eqs.
  /// 7–8; Marshall 2009, Eqs. 18–19; LAMMPS `tangential mindlin`).
  mindlin,
};

/// Twisting resistance.
enum class TwistingModel {
  none,
  /// Spring-dashpot-slider, k_Q = k_T a²/2, η_Q = η_T a²/2, limit 3π a F_S,crit/16 (the paper's
  /// Eqs. 7–8; Marshall 2009, Sec. 3; LAMMPS `twisting marshall` has the same k_Q).
  marshall,
};

/// Rolling resistance.
enum class RollingModel {
  none,
  /// Spring-slider, M_R = 4 F_C â^{3/2} (n × ξ_R), |ξ_R| <= θ_crit R (the paper's Eqs. 7–8;
  /// Marshall 2009, Sec. 3). Needs normal = jkr.
  marshall,
};

/// The laws of a contact model, one per slot. The default is the paper's model: JKR with damping,
/// sliding, twisting and rolling.
struct ContactLaws {
  NormalModel normal = NormalModel::jkr;
  DampingModel damping = DampingModel::restitution;
  TangentialModel tangential = TangentialModel::mindlin;
  TwistingModel twisting = TwistingModel::marshall;
  RollingModel rolling = RollingModel::marshall;

  /// clog::Error naming the slot, its value and the valid choices if a slot holds no model or the
  /// slots do not fit together (rolling = marshall without normal = jkr).
  void validate(std::string_view who = "ContactLaws") const;
};

/// The keyword of a normal model: "hertz", "jkr" or "dmt".
std::string_view name(NormalModel model);
/// The normal model of a keyword (as name()); clog::Error naming `who`, the value and the choices
/// for anything else.
NormalModel normal_model_from_name(std::string_view keyword, std::string_view who = "normal model");

}  // namespace clog::contact
