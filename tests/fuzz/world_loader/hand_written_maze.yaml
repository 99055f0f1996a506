# A maze written by hand from worlds/README.md alone (no code changes), for the acceptance
# smoke test tests/worlds/train_hand_maze_test.sh: an S-shaped corridor with two goal cells.
# The robot is the default (the ant); 4 m cells as AntMazeSmall.
name: HandS
description: Hand-written S corridor (acceptance test of the world format)
cell_size: 4
layout: |
  #######
  #S....#
  #####.#
  #A....#
  #.#####
  #....G#
  #######
train_goals: free
eval_goals: [G, A]
success_radius: 2.5
episode_steps: 200
agent: {k: 10, start_steps: 200, eval_every: 400}
