# AntBigMaze: not in the released code; the layout of docs/tasks.md ("Maze tasks"), S = 8.
# One winding corridor: 56 m of cell path to B (32, 8) and 130 m to (66, 0) inside A.
description: Big maze, S = 8; reach (32, 8) or (66, 0), one picked at random per episode.
robot: robots/models/ant/ant.urdf
cell_size: 8
layout: |
  ###########
  #S..#...#A#
  ###.#B#.#.#
  #.....#...#
  ###########
train_goals: free
train_starts: free
eval_goals: {points: [[32, 8], [66, 0]], pick: random}
success_radius: 5
episode_steps: 1000
agent: {k: 20, lambda1: 2, lambda2: 10, start_steps: 5000, eval_every: 25000}
