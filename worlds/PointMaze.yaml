# PointMaze: the U maze at S = 4 with the point robot; goals as AntMazeSmall. Learns in minutes.
description: U maze, S = 4, point robot; reach (0, 8); success within 2.5.
robot: robots/models/point/point.urdf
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
agent: {k: 10, lambda1: 2, lambda2: 10, start_steps: 5000, eval_every: 25000}
