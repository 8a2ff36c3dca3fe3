clog_add_test_suite(analysis
  SOURCES
    test_capture_efficiency.cpp
    test_deposit.cpp
    test_dimensionless.cpp
    test_fits.cpp
    test_permeability.cpp
    test_pore_clogging.cpp
    test_pore_crossing.cpp
    test_voronoi.cpp
  LIBS clog::analysis)
