# agent: Eigen networks, SAC, replay, checkpoints (agent/sac), BrHPO and the trainer
# (agent/brhpo). Depends only on the GoalEnv interface and Eigen: never on Bullet.
add_subdirectory(sac)
add_subdirectory(brhpo)
