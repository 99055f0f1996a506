# HumanoidMaze: the U maze at S = 4 with the humanoid. Goals are AntMaze's scaled by 4/8:
# train uniform on [-2, 10]^2 minus walls, eval (0, 8), success 2.5, subgoal box +-5.
# Walls are S/2 = 2 m high. A humanoid needs a faster control loop than the ant: 0.05 s
# control period (10 substeps of 5 ms), 1000 steps = 50 s per episode, as long as AntMaze's.
description: U maze, S = 4, humanoid; reach (0, 8); success within 2.5.
robot: robots/models/humanoid/humanoid.urdf
cell_size: 4
layout: |
  #####
  #S..#
  ###.#
  #G..#
  #####
train_goals: {sample: box, low: [-2, -2], high: [10, 10]}
eval_goals: [[0, 8]]
success_radius: 2.5
subgoal_box: 5
episode_steps: 1000
control_period: 0.05
physics_substep: 0.005
# A step with the torso below 1 m counts as a fall (gym's humanoid is healthy above 1 m); the
# episode goes on, train.csv and eval.csv count the falls.
fall_height: 1.0
agent: {k: 20, lambda1: 2, lambda2: 10, start_steps: 5000, eval_every: 25000}
