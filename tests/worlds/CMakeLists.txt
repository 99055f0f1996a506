# Tests of worlds/ (see tests/CMakeLists.txt for brhpo_add_test).
