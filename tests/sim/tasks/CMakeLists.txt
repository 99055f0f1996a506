# Tests of sim/tasks/ (see tests/CMakeLists.txt for brhpo_add_test).
