# Tests of robots/ (see tests/CMakeLists.txt for brhpo_add_test).
