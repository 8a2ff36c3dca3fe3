clog_add_module(electrostatics
  SOURCES
    coulomb_effect.cpp
    direct_sum.cpp
    ewald.cpp
    particle_mesh_ewald.cpp
  PUBLIC_DEPENDS clog::core
  PRIVATE_DEPENDS FFTW3::fftw3)
