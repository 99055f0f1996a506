// A minibatch of transitions, one column per sample, as the replay buffer fills it and
// Sac::Update reads it.
//
// Every matrix is sized once by the constructor (dims x batch_size) and then only overwritten,
// so sampling a batch allocates nothing. All values are float32 in env units.
#pragma once

#include <Eigen/Core>

namespace brhpo {

struct Batch {
  Batch() = default;
  // Allocates every member for batch_size samples. goal_dim and extra_dim may be 0.
  Batch(int obs_dim, int goal_dim, int action_dim, int extra_dim, int batch_size)
      : obs(obs_dim, batch_size),
        goal(goal_dim, batch_size),
        action(action_dim, batch_size),
        reward(batch_size),
        next_obs(obs_dim, batch_size),
        next_goal(goal_dim, batch_size),
        mask(batch_size),
        extra(extra_dim, batch_size) {}

  int size() const { return static_cast<int>(obs.cols()); }

  Eigen::MatrixXf obs;        // observation s (obs_dim x B)
  Eigen::MatrixXf goal;       // goal the policy was conditioned on (goal_dim x B)
  Eigen::MatrixXf action;     // action taken, env units (action_dim x B)
  Eigen::RowVectorXf reward;  // reward r (1 x B)
  Eigen::MatrixXf next_obs;   // observation s' after the step (obs_dim x B)
  Eigen::MatrixXf next_goal;  // goal for s' (goal_dim x B); usually equal to goal
  // Bootstrap mask (1 x B): 0 only for a real termination; 1 for an ordinary step and for a
  // time-limit truncation (which bootstraps).
  Eigen::RowVectorXf mask;
  // Per-sample data for an ActorExtraTerm (extra_dim x B), e.g. psi(s) and psi(s') of a
  // subtask for BrHPO's reachability term. Empty (0 x B) when extra_dim is 0.
  Eigen::MatrixXf extra;
};

}  // namespace brhpo
