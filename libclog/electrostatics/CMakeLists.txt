clog_add_module(electrostatics
  SOURCES
    coulomb_effect.cpp
    direct_sum.cpp
    p2p_kernel.cpp
    ewald.cpp
    fast_multipole.cpp
    field_method.cpp
    field_solver.cpp
    image_sum.cpp
    fmm_expansions.cpp
    fmm_rotation.cpp
    particle_mesh_ewald.cpp
    slab_ewald.cpp
    static_cake_field.cpp
  PUBLIC_DEPENDS clog::core
  PRIVATE_DEPENDS FFTW3::fftw3
  PACKAGES FFTW3)  # cmake/FindFFTW3.cmake (smooth PME)
