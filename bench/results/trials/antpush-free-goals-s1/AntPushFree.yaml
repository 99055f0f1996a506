# AntPush with training goals on every free cell (a trial of 2026-12-24); AntPush (docs/tasks.md, "The original mazes"): push the block B (+x) out of the way, then go up to (0, 19).
# Pushing it +y blocks the goal corridor (the classic trap). The original block weighs
# 0.0002 kg; here it is heavier with low friction so Bullet handles it (docs/tasks.md). Its
# joints carry its weight, so only their damping stops it once the ant lets go: undamped it
# rebounds off the wall and glides back into the way (tests/sim/tasks/blocks_test.cc).
description: Push maze, S = 8; a movable block in the middle cell; reach (0, 19).
robot: /work/main/robots/models/ant/ant.urdf
cell_size: 8
layout: |
  #####
  #.S##
  #.B.#
  ##G##
  #####
blocks:
  B: {axes: xy, mass: 0.5, friction: 0.1, damping: 0.5}
train_goals: free
eval_goals: [[0, 19]]
success_radius: 5
episode_steps: 500
agent: {k: 20, lambda1: 0.5, lambda2: 10, start_steps: 5000, eval_every: 25000}
