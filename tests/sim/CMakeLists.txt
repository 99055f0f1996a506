# Tests of sim/ (see tests/CMakeLists.txt for brhpo_add_test).
