# Tests of sim/physics/ (see tests/CMakeLists.txt for brhpo_add_test).
add_library(brhpo_physics_test_models STATIC test_models.cc)
target_link_libraries(brhpo_physics_test_models PUBLIC brhpo_robots Eigen3::Eigen)
target_include_directories(brhpo_physics_test_models PUBLIC ${PROJECT_SOURCE_DIR})
brhpo_target_defaults(brhpo_physics_test_models)

brhpo_add_test(physics_world_test
  SOURCES physics_world_test.cc
  LIBS brhpo_physics brhpo_physics_test_models)

# 100,000 control steps of random torques (about 20-30 s): smoke, not unit.
brhpo_add_test(physics_ant_random_torque_test
  SOURCES ant_random_torque_test.cc
  LIBS brhpo_physics
  LABEL smoke
  TIMEOUT 300)
