# Tests of agent/sac/ (see tests/CMakeLists.txt for brhpo_add_test).
brhpo_add_test(sac_nn_test SOURCES nn_test.cc LIBS brhpo_sac)
brhpo_add_test(sac_test SOURCES sac_test.cc LIBS brhpo_sac)
brhpo_add_test(sac_alloc_test SOURCES alloc_test.cc LIBS brhpo_sac)
brhpo_count_allocations(sac_alloc_test)
brhpo_add_test(sac_learn_test SOURCES sac_learn_test.cc LIBS brhpo_sac LABEL smoke TIMEOUT 60)
brhpo_add_test(sac_obs_normalizer_test SOURCES obs_normalizer_test.cc LIBS brhpo_sac)
