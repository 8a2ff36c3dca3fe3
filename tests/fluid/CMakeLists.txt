clog_add_test_suite(fluid
  SOURCES
    test_channel.cpp
    test_cylinder_array.cpp
    test_pore.cpp
    test_pressure_solver.cpp
    test_z_invariant_steady.cpp
  LIBS clog::fluid Eigen3::Eigen)
