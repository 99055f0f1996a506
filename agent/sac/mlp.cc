#include "agent/sac/mlp.h"

#include <algorithm>
#include <cmath>

#include "agent/sac/parallel_pair.h"

namespace brhpo::detail {

Mlp::Mlp(int input_dim, const std::vector<int>& hidden, int output_dim) {
  dims_.push_back(input_dim);
  dims_.insert(dims_.end(), hidden.begin(), hidden.end());
  dims_.push_back(output_dim);
  int64_t n = 0;
  for (int l = 0; l + 1 < static_cast<int>(dims_.size()); ++l) {
    w_offset_.push_back(n);
    n += static_cast<int64_t>(dims_[l + 1]) * dims_[l];
    b_offset_.push_back(n);
    n += dims_[l + 1];
  }
  params_ = Eigen::VectorXf::Zero(n);
  grads_ = Eigen::VectorXf::Zero(n);
}

void Mlp::InitXavier(Rng& rng) {
  for (int l = 0; l < num_layers(); ++l) {
    const double r = std::sqrt(6.0 / (dims_[l] + dims_[l + 1]));
    auto w = W(l);
    for (int64_t i = 0; i < w.size(); ++i) w.data()[i] = static_cast<float>(rng.Uniform(-r, r));
    b(l).setZero();
  }
}

MlpWork::MlpWork(const Mlp& mlp, int max_batch) : max_batch_(max_batch) {
  const auto& d = mlp.dims();
  for (int dim : d) {
    h_.emplace_back(Eigen::MatrixXf::Zero(dim, max_batch));
    g_.emplace_back(Eigen::MatrixXf::Zero(dim, max_batch));
  }
  // Room for every product of a forward and a backward pass.
  for (int l = 0; l + 1 < static_cast<int>(d.size()); ++l) {
    const int in = d[l], out = d[l + 1];
    ws.Reserve(out, max_batch, in);  // Z = W H
    ws.Reserve(out, in, max_batch);  // dW = G H^T
    ws.Reserve(in, max_batch, out);  // dH = W^T G
  }
}

void Forward(const Mlp& mlp, MlpWork& work, int batch) {
  const int layers = mlp.num_layers();
  for (int l = 0; l < layers; ++l) {
    const int in = mlp.dims()[l], out = mlp.dims()[l + 1];
    const Eigen::MatrixXf& x = work.h_[l];
    Eigen::MatrixXf& z = work.h_[l + 1];
    // Z = b 1^T + W X, then ReLU below the output (both fused into the product).
    GemmEpilogue epi;
    epi.row_bias = mlp.b(l).data();
    epi.relu = l + 1 < layers;
    Gemm(false, false, out, batch, in, mlp.W(l).data(), out, x.data(), in, false, z.data(), out,
         work.ws, epi);
  }
}

void Backward(Mlp& mlp, MlpWork& work, int batch, bool param_grads, bool input_grad,
              ParallelPair* pair, MlpWork* helper, int input_grad_from) {
  const int layers = mlp.num_layers();
  for (int l = layers - 1; l >= 0; --l) {
    const int in = mlp.dims()[l], out = mlp.dims()[l + 1];
    const Eigen::MatrixXf& g = work.g_[l + 1];  // dLoss/dZ_l (out x B)
    const Eigen::MatrixXf& x = work.h_[l];      // H_{l-1} (in x B)
    Eigen::MatrixXf& gx = work.g_[l];           // dLoss/dH_{l-1} (in x B)
    const bool need_dx = l > 0 || input_grad;
    // dW = G X^T and db = G 1 (parameter gradients).
    // Rows r0 .. r1-1 of them.
    auto param_rows = [&, l, in, out](int r0, int r1, GemmWorkspace& ws) {
      if (!param_grads || r1 <= r0) return;
      Gemm(false, true, r1 - r0, in, batch, g.data() + r0, out, x.data(), in, false,
           mlp.dW(l).data() + r0, out, ws);
      mlp.db(l).segment(r0, r1 - r0) = g.middleRows(r0, r1 - r0).leftCols(batch).rowwise().sum();
    };
    auto param_task = [&, out](GemmWorkspace& ws) { param_rows(0, out, ws); };
    // dX = W^T G, then through the ReLU of the layer below (gated by H_{l-1} > 0, fused into
    // the product); at the input only rows input_grad_from .. in-1.
    auto input_task = [&, l, in, out]() {
      if (!need_dx) return;
      const int from = l == 0 ? input_grad_from : 0;
      GemmEpilogue epi;
      if (l > 0) {
        epi.gate = x.data();
        epi.ldg = in;
      }
      Gemm(true, false, in - from, batch, out, mlp.W(l).data() + static_cast<int64_t>(from) * out,
           out, g.data(), out, false, gx.data() + from, in, work.ws, epi);
    };
    if (pair != nullptr && helper != nullptr && param_grads && need_dx) {
      pair->Run(input_task, [&] { param_task(helper->ws); });
    } else if (pair != nullptr && helper != nullptr && param_grads) {
      // No dX (the input layer): split dW by rows, at a multiple of 16.
      const int half = std::min(out, (out / 2 + 15) / 16 * 16);
      pair->Run([&] { param_rows(0, half, work.ws); }, [&] { param_rows(half, out, helper->ws); });
    } else {
      param_task(work.ws);
      input_task();
    }
  }
}

std::vector<Eigen::VectorXf> MakeScratch(const Mlp& mlp) {
  std::vector<Eigen::VectorXf> s;
  for (int l = 1; l < mlp.num_layers(); ++l) s.emplace_back(Eigen::VectorXf::Zero(mlp.dims()[l]));
  return s;
}

void ForwardOne(const Mlp& mlp, const Eigen::Ref<const Eigen::VectorXf>& x,
                std::vector<Eigen::VectorXf>& scratch, Eigen::Ref<Eigen::VectorXf> y) {
  const int layers = mlp.num_layers();
  for (int l = 0; l < layers; ++l) {
    const float* in_data = l == 0 ? x.data() : scratch[l - 1].data();
    const Eigen::Map<const Eigen::VectorXf> in(in_data, mlp.dims()[l]);
    if (l + 1 == layers) {
      y.noalias() = mlp.W(l) * in;
      y += mlp.b(l);
    } else {
      Eigen::VectorXf& h = scratch[l];
      h.noalias() = mlp.W(l) * in;
      h = (h + mlp.b(l)).cwiseMax(0.0f);
    }
  }
}

}  // namespace brhpo::detail
