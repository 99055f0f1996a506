# Tests of agent/brhpo/ (see tests/CMakeLists.txt for brhpo_add_test).
