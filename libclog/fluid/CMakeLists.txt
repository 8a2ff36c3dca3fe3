clog_add_module(fluid
  SOURCES
    cylinder_array.cpp
    gas_solver.cpp
    multigrid_cg.cpp
    staggered_grid.cpp
    velocity_stencil.cpp
    z_invariant_steady.cpp
  PUBLIC_DEPENDS clog::core)
