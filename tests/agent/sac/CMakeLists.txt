# Tests of agent/sac/ (see tests/CMakeLists.txt for brhpo_add_test).
