# agent/sac: Eigen networks (dense layers, MLPs, tanh-Gaussian policy), Adam, SAC, the replay
# buffer and the checkpoint container. Float32, allocation-free updates. Never links sim/Bullet.
add_library(brhpo_sac STATIC
  adam.cc
  checkpoint.cc
  gaussian_policy.cc
  gemm.cc
  mlp.cc
  obs_normalizer.cc
  parallel_pair.cc
  replay_buffer.cc
  sac.cc
  sac_checkpoint.cc
)
target_include_directories(brhpo_sac PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(brhpo_sac PUBLIC brhpo_common Eigen3::Eigen PRIVATE Threads::Threads)
brhpo_target_defaults(brhpo_sac)
