# Tests of sim/physics/ (see tests/CMakeLists.txt for brhpo_add_test).
