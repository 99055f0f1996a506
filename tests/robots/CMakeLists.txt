# Tests of robots/ (see tests/CMakeLists.txt for brhpo_add_test).
brhpo_add_test(robots_models_test SOURCES models_test.cc LIBS brhpo_robots)
brhpo_add_test(robots_urdf_loader_test SOURCES urdf_loader_test.cc LIBS brhpo_robots)
