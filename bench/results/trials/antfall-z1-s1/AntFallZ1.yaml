# AntFall (docs/tasks.md, "The original mazes"): a raised platform (elevation S/2 = 4) with a chasm '~'.
# Push the block B +y by one cell: it drops 4 m into the chasm and bridges it; then walk to
# (0, 27) on the far side. Goals are 3-D (torso x, y, z); the paper's z is 4.5 (the released
# code used 4).
description: Fall maze (a trial with a subgoal z box of +-1 m), S = 8, elevated; push the block into the chasm, cross, reach (0, 27, 4.5).
robot: robots/models/ant/ant.urdf
cell_size: 8
elevation: 4
layout: |
  ####
  #S.#
  #.B#
  #~~#
  #G.#
  ####
blocks:
  B: {axes: yz, mass: 0.5, friction: 0.1, travel: {y: [-8, 8], z: [-4, 0]}}
goal_dim: 3
train_goals: {sample: list, points: [[0, 27, 4.5]]}
eval_goals: [[0, 27, 4.5]]
success_radius: 5
subgoal_box: {low: [-10, -10, -1], high: [10, 10, 1]}
episode_steps: 500
agent: {k: 20, lambda1: 0.5, lambda2: 10, start_steps: 5000, eval_every: 25000}
