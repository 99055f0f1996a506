# Tests of worlds/ (see tests/CMakeLists.txt for brhpo_add_test).
brhpo_add_test(worlds_loader_test
  SOURCES world_loader_test.cc world_geometry_test.cc shipped_worlds_test.cc world_report_test.cc
  LIBS brhpo_worlds)
