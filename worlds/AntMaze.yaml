# AntMaze: the U maze of the original code (docs/tasks.md, "The original mazes"), S = 8, the MuJoCo ant.
description: U maze, S = 8; reach (0, 16) from the origin around the inner wall.
robot: robots/models/ant/ant.urdf
cell_size: 8
layout: |
  #####
  #S..#
  ###.#
  #G..#
  #####
# The original rejection sampler: uniform on [-4, 20]^2 minus the inner wall.
train_goals: {sample: box, low: [-4, -4], high: [20, 20]}
eval_goals: [[0, 16]]
success_radius: 5
episode_steps: 500
control_period: 0.1
subgoal_box: 10
agent: {k: 20, lambda1: 2, lambda2: 10, start_steps: 5000, eval_every: 25000}
