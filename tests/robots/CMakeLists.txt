# Tests of robots/ (see tests/CMakeLists.txt for brhpo_add_test).
brhpo_add_test(robots_models_test SOURCES models_test.cc LIBS brhpo_robots)
brhpo_add_test(robots_urdf_loader_test SOURCES urdf_loader_test.cc LIBS brhpo_robots)
# `brhpo robot info` wired as in the binary (app/cmd_robot.cc), run in-process.
brhpo_add_test(robots_robot_info_test
  SOURCES robot_info_test.cc ${PROJECT_SOURCE_DIR}/app/cmd_robot.cc
  LIBS brhpo_robots CLI11::CLI11 nlohmann_json::nlohmann_json)
brhpo_add_test(robots_merge_and_repair_test SOURCES merge_and_repair_test.cc LIBS brhpo_robots)
find_package(tinyxml2 REQUIRED)
# Bullet's own public URDFs (../shared/testdata/bullet_data, read in place; skipped without it).
brhpo_add_test(robots_bullet_data_test SOURCES bullet_data_test.cc
  LIBS brhpo_robots tinyxml2::tinyxml2)
