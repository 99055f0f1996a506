# Tests of sim/physics/ (see tests/CMakeLists.txt for brhpo_add_test).
add_library(brhpo_physics_test_models STATIC test_models.cc)
target_link_libraries(brhpo_physics_test_models PUBLIC brhpo_robots Eigen3::Eigen)
target_include_directories(brhpo_physics_test_models PUBLIC ${PROJECT_SOURCE_DIR})
brhpo_target_defaults(brhpo_physics_test_models)

brhpo_add_test(physics_world_test
  SOURCES physics_world_test.cc
  LIBS brhpo_physics brhpo_physics_test_models)
