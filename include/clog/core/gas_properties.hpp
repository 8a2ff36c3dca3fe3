#pragma once
/// @file
/// The carrier gas's properties, one type for every module that needs them (the gas solver, the
/// drag laws, the capture measurement). Give them by name, `{.viscosity = μ, .density = ρ}`: a
/// designator out of order does not compile.

namespace clog {

/// Properties of the gas (Table I of the paper: μ_f = 1.79e-5 Pa·s, ρ_f = 1.25 kg/m³).
struct GasProperties {
  double viscosity = 1.79e-5;  ///< dynamic viscosity μ_f, Pa·s (> 0)
  double density = 1.25;       ///< density ρ_f, kg/m³ (>= 0)
};

}  // namespace clog
