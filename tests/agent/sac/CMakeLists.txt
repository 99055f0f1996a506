# Tests of agent/sac/ (see tests/CMakeLists.txt for brhpo_add_test).
brhpo_add_test(sac_nn_test SOURCES nn_test.cc LIBS brhpo_sac)
brhpo_add_test(sac_test SOURCES sac_test.cc LIBS brhpo_sac)
brhpo_add_test(sac_alloc_test SOURCES alloc_test.cc LIBS brhpo_sac)
target_link_options(sac_alloc_test PRIVATE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=posix_memalign
  -Wl,--wrap=aligned_alloc)
brhpo_add_test(sac_learn_test SOURCES sac_learn_test.cc LIBS brhpo_sac LABEL smoke TIMEOUT 60)
