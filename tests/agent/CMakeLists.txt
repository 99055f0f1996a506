# Tests of agent/ (see tests/CMakeLists.txt for brhpo_add_test).
