# Pusher (docs/tasks.md, "The original Pusher"): the pusher arm pushes a puck on a table to a fixed target.
# psi(s) is the tip position (the high level proposes where the tip goes); the task reward
# judges the puck: 0 if d(puck, target) <= 0.25, else -1. No gravity, as the original.
description: 7-DOF pusher arm; push the puck to (0.45, -0.05, -0.323); success within 0.25 m.
kind: arm
robot: robots/models/pusher_arm/pusher_arm.urdf
goal_dim: 3
gravity: [0, 0, 0]
table: {top_z: -0.325, center: [0, 0.5], half_size: [1, 1], friction: 0.0}
puck: {radius: 0.05, half_height: 0.05, mass: 0.04, friction: 0.0, start: [0.60, -0.30], start_sigma: 0.025}
train_goals: {sample: list, points: [[0.45, -0.05, -0.323]]}
eval_goals: [[0.45, -0.05, -0.323]]
reward: sparse
success_radius: 0.25
subgoal_box: 1
episode_steps: 100
control_period: 0.04
physics_substep: 0.01
agent: {k: 10, lambda1: 2, lambda2: 5, start_steps: 5000, eval_every: 4000}
