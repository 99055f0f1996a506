# Reacher3D (docs/tasks.md, "The original Reacher3D"): the 7-DOF arm, no gravity, no contacts. Reach a target
# drawn around (0, 0.25, 0) with sigma 0.1 per axis; psi(s) is the end-effector position.
# Evaluation uses 10 fixed targets drawn once from that distribution with seed 20240612.
description: 7-DOF arm reaching a 3-D target; sparse reward, success within 0.25 m.
kind: arm
robot: robots/models/arm/arm.urdf
goal_dim: 3
gravity: [0, 0, 0]
contacts: false
train_goals: {sample: normal, mean: [0, 0.25, 0], sigma: 0.1}
eval_goals: {draw: 10, seed: 20240612}
reward: sparse
success_radius: 0.25
subgoal_box: 1
episode_steps: 100
control_period: 0.02
physics_substep: 0.01
agent: {k: 10, lambda1: 2, lambda2: 5, start_steps: 5000, eval_every: 4000}
