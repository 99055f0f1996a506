# AntMazeSmall: the same U maze at S = 4 (docs/tasks.md, "The original mazes"), a fast sanity task.
description: U maze, S = 4; reach (0, 8); success within 2.5.
robot: robots/models/ant/ant.urdf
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
episode_steps: 500
agent: {k: 20, lambda1: 2, lambda2: 10, start_steps: 5000, eval_every: 25000}
