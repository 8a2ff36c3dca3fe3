clog_add_module(electrostatics
  SOURCES
    coulomb_effect.cpp
    direct_sum.cpp
    ewald.cpp
  PUBLIC_DEPENDS clog::core)
