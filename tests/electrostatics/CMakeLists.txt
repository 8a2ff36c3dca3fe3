clog_add_test_suite(electrostatics
  SOURCES
    test_direct_sum.cpp
  LIBS clog::electrostatics)
