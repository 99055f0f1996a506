# Tests of render/ (see tests/CMakeLists.txt for brhpo_add_test).
