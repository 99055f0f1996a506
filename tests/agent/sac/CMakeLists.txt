# Tests of agent/sac/ (see tests/CMakeLists.txt for brhpo_add_test).
brhpo_add_test(sac_nn_test SOURCES nn_test.cc LIBS brhpo_sac)
brhpo_add_test(sac_test SOURCES sac_test.cc LIBS brhpo_sac)
