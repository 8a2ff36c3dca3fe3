#pragma once
/// @file
/// libclog works in SI units throughout (m, kg, s, A; forces in N, charges in C, energies in J).
/// This header fixes the physical constants the models need; nothing is rescaled behind the API.

namespace clog::units {

inline constexpr double pi = 3.14159265358979323846;
/// Vacuum permittivity ε0, F/m (CODATA 2018).
inline constexpr double vacuum_permittivity = 8.8541878128e-12;
/// Boltzmann constant k_B, J/K (exact, SI 2019).
inline constexpr double boltzmann = 1.380649e-23;
/// Elementary charge e, C (exact, SI 2019).
inline constexpr double elementary_charge = 1.602176634e-19;

inline constexpr double micrometre = 1e-6;  ///< 1 μm in m
inline constexpr double millijoule = 1e-3;  ///< 1 mJ in J (surface energies are quoted in mJ/m²)
inline constexpr double microcoulomb = 1e-6;  ///< 1 μC in C

}  // namespace clog::units
