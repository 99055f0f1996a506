// LibTorch version of one SAC update, for the comparison in bench_sac.cc. Its own target,
// because including torch/torch.h costs ~23 s and 1.2 GB to compile.
#include "bench/bench_sac_libtorch.h"

#include <time.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>

#include "bench/bench.h"

namespace brhpo::bench {
namespace {

torch::nn::Sequential MakeMlp(int in, int hidden, int out) {
  torch::nn::Sequential net(torch::nn::Linear(in, hidden), torch::nn::ReLU(),
                            torch::nn::Linear(hidden, hidden), torch::nn::ReLU(),
                            torch::nn::Linear(hidden, out));
  for (auto& p : net->named_parameters()) {
    if (p.key().find("weight") != std::string::npos) {
      torch::nn::init::xavier_uniform_(p.value());
    } else {
      torch::nn::init::zeros_(p.value());
    }
  }
  return net;
}

struct TorchSac {
  int a_dim;
  torch::nn::Sequential policy, q1, q2, t1, t2;
  std::unique_ptr<torch::optim::Adam> policy_opt, q_opt;
  int64_t updates = 0;

  TorchSac(int in, int a, int hidden)
      : a_dim(a),
        policy(MakeMlp(in, hidden, 2 * a)),
        q1(MakeMlp(in + a, hidden, 1)),
        q2(MakeMlp(in + a, hidden, 1)),
        t1(MakeMlp(in + a, hidden, 1)),
        t2(MakeMlp(in + a, hidden, 1)) {
    torch::NoGradGuard g;
    for (auto [t, q] : {std::pair{t1, q1}, std::pair{t2, q2}}) {
      auto tp = t->parameters(), qp = q->parameters();
      for (size_t i = 0; i < tp.size(); ++i) tp[i].copy_(qp[i]);
    }
    policy_opt =
        std::make_unique<torch::optim::Adam>(policy->parameters(), torch::optim::AdamOptions(1e-4));
    std::vector<torch::Tensor> qp = q1->parameters();
    for (auto& p : q2->parameters()) qp.push_back(p);
    q_opt = std::make_unique<torch::optim::Adam>(qp, torch::optim::AdamOptions(1e-3));
  }

  // Tanh-Gaussian sample (batch x A) and log-prob (batch x 1).
  std::pair<torch::Tensor, torch::Tensor> Sample(const torch::Tensor& x) {
    auto out = policy->forward(x);
    auto mean = out.narrow(1, 0, a_dim);
    auto log_std = out.narrow(1, a_dim, a_dim).clamp(-20, 2);
    auto eps = torch::randn_like(mean);
    auto u = mean + log_std.exp() * eps;
    auto a = torch::tanh(u);
    auto lp = (-0.5 * eps.pow(2) - log_std - 0.5 * std::log(2 * M_PI) -
               2 * (std::log(2.0) - u - torch::softplus(-2 * u)))
                  .sum(1, true);
    return {a, lp};
  }

  void Update(const torch::Tensor& s, const torch::Tensor& a, const torch::Tensor& r,
              const torch::Tensor& s2, const torch::Tensor& mask) {
    const double alpha = 0.2, gamma = 0.99, tau = 0.005;
    torch::Tensor y;
    {
      torch::NoGradGuard g;
      auto [a2, lp2] = Sample(s2);
      auto in2 = torch::cat({s2, a2}, 1);
      y = r + gamma * mask * (torch::min(t1->forward(in2), t2->forward(in2)) - alpha * lp2);
    }
    auto in = torch::cat({s, a}, 1);
    auto q_loss = (q1->forward(in) - y).pow(2).mean() + (q2->forward(in) - y).pow(2).mean();
    q_opt->zero_grad();
    q_loss.backward();
    q_opt->step();

    auto [ap, lp] = Sample(s);
    auto inp = torch::cat({s, ap}, 1);
    auto pi_loss = (alpha * lp - torch::min(q1->forward(inp), q2->forward(inp))).mean();
    policy_opt->zero_grad();
    pi_loss.backward();
    policy_opt->step();

    if (++updates % 2 == 0) {
      torch::NoGradGuard g;
      for (auto [t, q] : {std::pair{t1, q1}, std::pair{t2, q2}}) {
        auto tp = t->parameters(), qp = q->parameters();
        for (size_t i = 0; i < tp.size(); ++i) tp[i].mul_(1 - tau).add_(qp[i], tau);
      }
    }
  }
};

}  // namespace

LibTorchSacResult RunLibTorchSac(int obs_dim, int goal_dim, int action_dim, int hidden, int batch,
                                 double seconds, int reps, int threads) {
  torch::set_num_threads(threads);
  torch::manual_seed(0);
  const int in = obs_dim + goal_dim;
  TorchSac sac(in, action_dim, hidden);
  auto s = torch::randn({batch, in}), s2 = torch::randn({batch, in});
  auto a = torch::rand({batch, action_dim}) * 2 - 1;
  auto r = torch::randn({batch, 1}), mask = torch::ones({batch, 1});
  for (int i = 0; i < 20; ++i) sac.Update(s, a, r, s2, mask);  // warm-up
  LibTorchSacResult res;
  res.threads = threads;
  res.worst_updates_per_s = 1e300;
  using Clock = std::chrono::steady_clock;
  for (int rep = 0; rep < reps; ++rep) {
    const auto t0 = Clock::now();
    const double cpu0 = ProcessCpuSeconds();
    int n = 0;
    double elapsed = 0;
    while (elapsed < seconds) {
      sac.Update(s, a, r, s2, mask);
      ++n;
      elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    }
    res.updates_per_s = std::max(res.updates_per_s, n / elapsed);
    res.worst_updates_per_s = std::min(res.worst_updates_per_s, n / elapsed);
    res.updates_per_cpu_s = std::max(res.updates_per_cpu_s, n / (ProcessCpuSeconds() - cpu0));
  }
  return res;
}

}  // namespace brhpo::bench

extern "C" __attribute__((visibility("default"))) int brhpo_run_libtorch_sac(
    int obs_dim, int goal_dim, int action_dim, int hidden, int batch, double seconds, int reps,
    int threads, brhpo::bench::LibTorchSacResult* out, char* error, int error_size) {
  try {
    *out = brhpo::bench::RunLibTorchSac(obs_dim, goal_dim, action_dim, hidden, batch, seconds, reps,
                                        threads);
    return 0;
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "%s", e.what());
    return 1;
  }
}
