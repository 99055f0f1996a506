// Multi-layer perceptrons: dense layers with ReLU between them and a linear output layer.
//
// An Mlp owns its parameters and their gradients as flat float vectors (so Adam, the Polyak
// update and checkpoints work on one array); layer l's weight W_l (out_l x in_l, column-major)
// and bias b_l (out_l) are views into them. Activations live in an MlpWork, sized once for a
// maximum batch, so one Mlp can run several independent forward passes (e.g. the policy at s
// and at s') on separate works, possibly on separate threads. Batches are column-per-sample.
//
//   forward:  H_0 = X,  Z_l = W_l H_{l-1} + b_l,  H_l = relu(Z_l) (l < L),  Y = Z_L
//   backward: G_L = dY,  dW_l = G_l H_{l-1}^T,  db_l = G_l 1,  dH_{l-1} = W_l^T G_l,
//             G_{l-1} = dH_{l-1} .* [H_{l-1} > 0]
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "agent/sac/gemm.h"
#include "common/rng.h"

namespace brhpo::detail {

class ParallelPair;

class Mlp {
 public:
  Mlp() = default;
  // Layer widths: input, hidden..., output. Parameters start at zero.
  Mlp(int input_dim, const std::vector<int>& hidden, int output_dim);

  // Xavier-uniform weights (U(-r, r), r = sqrt(6 / (in + out))), zero biases; layer by layer,
  // each weight matrix in column-major order.
  void InitXavier(Rng& rng);

  int input_dim() const { return dims_.front(); }
  int output_dim() const { return dims_.back(); }
  int num_layers() const { return static_cast<int>(dims_.size()) - 1; }
  const std::vector<int>& dims() const { return dims_; }
  int64_t num_params() const { return params_.size(); }

  // Views of layer l's weight (dims[l+1] x dims[l]) and bias (dims[l+1]).
  Eigen::Map<Eigen::MatrixXf> W(int l) {
    return {params_.data() + w_offset_[l], dims_[l + 1], dims_[l]};
  }
  Eigen::Map<const Eigen::MatrixXf> W(int l) const {
    return {params_.data() + w_offset_[l], dims_[l + 1], dims_[l]};
  }
  Eigen::Map<Eigen::VectorXf> b(int l) { return {params_.data() + b_offset_[l], dims_[l + 1]}; }
  Eigen::Map<const Eigen::VectorXf> b(int l) const {
    return {params_.data() + b_offset_[l], dims_[l + 1]};
  }
  Eigen::Map<Eigen::MatrixXf> dW(int l) {
    return {grads_.data() + w_offset_[l], dims_[l + 1], dims_[l]};
  }
  Eigen::Map<Eigen::VectorXf> db(int l) { return {grads_.data() + b_offset_[l], dims_[l + 1]}; }

  Eigen::VectorXf& params() { return params_; }  // all parameters (num_params)
  const Eigen::VectorXf& params() const { return params_; }
  Eigen::VectorXf& grads() { return grads_; }  // their gradients (num_params)
  const Eigen::VectorXf& grads() const { return grads_; }

 private:
  std::vector<int> dims_;          // input, hidden..., output
  std::vector<int64_t> w_offset_;  // start of W_l in params_
  std::vector<int64_t> b_offset_;  // start of b_l in params_
  Eigen::VectorXf params_;         // (num_params)
  Eigen::VectorXf grads_;          // (num_params)
};

// Activations and backward scratch of one Mlp for batches of up to max_batch samples.
class MlpWork {
 public:
  MlpWork() = default;
  MlpWork(const Mlp& mlp, int max_batch);

  // Fill input() (input_dim x B, only the first B columns are used), then run Forward.
  Eigen::MatrixXf& input() { return h_[0]; }
  // Output of the last Forward (output_dim x max_batch; first B columns valid).
  const Eigen::MatrixXf& output() const { return h_.back(); }
  // Fill output_grad() with dLoss/dY, then run Backward.
  Eigen::MatrixXf& output_grad() { return g_.back(); }
  // dLoss/dX after a Backward with input_grad = true (input_dim x max_batch).
  const Eigen::MatrixXf& input_grad() const { return g_[0]; }
  int max_batch() const { return max_batch_; }
  const Eigen::MatrixXf& activation(int l) const { return h_[l]; }  // H_l

  GemmWorkspace ws;  // packing buffers for this work's products (one per thread using it)

 private:
  friend void Forward(const Mlp&, MlpWork&, int);
  friend void Backward(Mlp&, MlpWork&, int, bool, bool, ParallelPair*, MlpWork*, int);
  int max_batch_ = 0;
  std::vector<Eigen::MatrixXf> h_;  // H_0 = input ... H_L = output, (dims[l] x max_batch)
  std::vector<Eigen::MatrixXf> g_;  // G_l = dLoss/dZ_l (dims[l] x max_batch); g_[0] = dLoss/dX
};

// Forward pass on the first `batch` columns of work.input().
void Forward(const Mlp& mlp, MlpWork& work, int batch);

// Backward pass from work.output_grad() after a Forward on the same work and batch.
// param_grads: overwrite mlp.grads() with dLoss/dparams. input_grad: compute dLoss/dX.
// pair (optional, with a second work `helper` of the same Mlp for its workspace): runs each
// layer's dW product on the worker while this thread computes dH (a layer without dH: half of
// dW's rows on each thread), the same split with one thread or two.
// input_grad_from: compute only rows input_grad_from .. input_dim-1 of dLoss/dX (the rest of
// input_grad() is left as it was), e.g. only the action rows of a critic's input.
void Backward(Mlp& mlp, MlpWork& work, int batch, bool param_grads, bool input_grad,
              ParallelPair* pair = nullptr, MlpWork* helper = nullptr, int input_grad_from = 0);

// Batch-1 forward with Eigen matrix-vector products (no allocation): x (input_dim) -> y
// (output_dim), using scratch (one vector per hidden layer, sized by MakeScratch).
std::vector<Eigen::VectorXf> MakeScratch(const Mlp& mlp);
void ForwardOne(const Mlp& mlp, const Eigen::Ref<const Eigen::VectorXf>& x,
                std::vector<Eigen::VectorXf>& scratch, Eigen::Ref<Eigen::VectorXf> y);

}  // namespace brhpo::detail
