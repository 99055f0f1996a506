// Networks: GEMM wrapper, dense layers / MLP gradients, tanh-Gaussian policy, Adam.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "agent/sac/adam.h"
#include "agent/sac/gaussian_policy.h"
#include "agent/sac/gemm.h"
#include "agent/sac/mlp.h"
#include "agent/sac/parallel_pair.h"
#include "tests/agent/sac/reference.h"

namespace brhpo {
namespace {

using detail::Mlp;
using detail::MlpWork;

Eigen::MatrixXf Normals(Rng& rng, int rows, int cols) {
  Eigen::MatrixXf m(rows, cols);
  for (int64_t i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(rng.Normal());
  return m;
}

// Central difference in double of f at p along coordinate i.
double Fd(const std::function<double(const Eigen::VectorXd&)>& f, Eigen::VectorXd p, int64_t i,
          double h = 1e-6) {
  const double x = p[i];
  p[i] = x + h;
  const double up = f(p);
  p[i] = x - h;
  const double down = f(p);
  return (up - down) / (2 * h);
}

void ExpectGradClose(double analytic, double numeric, const std::string& what) {
  EXPECT_NEAR(analytic, numeric, 2e-4 + 2e-3 * std::abs(numeric)) << what;
}

TEST(SacGemmTest, MatchesEigenForAllTransposesAndAccumulation) {
  Rng rng(1);
  const int m = 37, n = 29, k = 41;
  detail::GemmWorkspace ws(m * k, k * n);
  for (int ta = 0; ta < 2; ++ta) {
    for (int tb = 0; tb < 2; ++tb) {
      const Eigen::MatrixXf a = ta ? Normals(rng, k, m) : Normals(rng, m, k);
      const Eigen::MatrixXf b = tb ? Normals(rng, n, k) : Normals(rng, k, n);
      const Eigen::MatrixXf opa = ta ? Eigen::MatrixXf(a.transpose()) : a;
      const Eigen::MatrixXf opb = tb ? Eigen::MatrixXf(b.transpose()) : b;
      Eigen::MatrixXf c = Normals(rng, m, n);
      const Eigen::MatrixXf c0 = c;
      detail::Gemm(ta, tb, m, n, k, a.data(), a.rows(), b.data(), b.rows(), false, c.data(), m, ws);
      EXPECT_LT((c - opa * opb).cwiseAbs().maxCoeff(), 1e-4) << ta << tb;
      c = c0;
      detail::Gemm(ta, tb, m, n, k, a.data(), a.rows(), b.data(), b.rows(), true, c.data(), m, ws);
      EXPECT_LT((c - c0 - opa * opb).cwiseAbs().maxCoeff(), 1e-4) << ta << tb;
    }
  }
  EXPECT_DOUBLE_EQ(ws.flops, 8.0 * 2 * m * n * k);
}

// Every kernel path (row tails of 1-4 vectors, full and partial, for the AVX-512 kernel's
// 64-row tiles and the AVX2 kernel's 16-row ones; column tails, m == 1, all transposes) with
// leading dimensions larger than the matrices, overwrite and accumulate, and each epilogue,
// against a double-precision product. C's padding rows must stay untouched.
TEST(SacGemmTest, KernelShapesStridesAndEpiloguesMatchDoubleReference) {
  Rng rng(9);
  for (int m : {1, 5, 16, 17, 29, 40, 48, 57, 64, 65, 130}) {
    for (int n : {1, 2, 6, 7, 13}) {
      for (int k : {1, 3, 16, 39, 70}) {
        detail::GemmWorkspace ws(m * k, k * n);
        for (int t = 0; t < 4; ++t) {
          const bool ta = t & 1, tb = t & 2;
          const int ar = ta ? k : m, ac = ta ? m : k, br = tb ? n : k, bc = tb ? k : n;
          const Eigen::MatrixXf a = Normals(rng, ar + 3, ac), b = Normals(rng, br + 2, bc);
          const Eigen::MatrixXd opa = ta ? Eigen::MatrixXd(a.topRows(ar).cast<double>().transpose())
                                         : Eigen::MatrixXd(a.topRows(ar).cast<double>());
          const Eigen::MatrixXd opb = tb ? Eigen::MatrixXd(b.topRows(br).cast<double>().transpose())
                                         : Eigen::MatrixXd(b.topRows(br).cast<double>());
          const Eigen::MatrixXd prod = opa * opb;
          const Eigen::VectorXf bias = Normals(rng, m, 1);
          const Eigen::MatrixXf gate = Normals(rng, m + 1, n);
          const Eigen::MatrixXf c0 = Normals(rng, m + 4, n);
          const std::string what = std::to_string(m) + "x" + std::to_string(n) + "x" +
                                   std::to_string(k) + " ta " + std::to_string(ta) + " tb " +
                                   std::to_string(tb);
          for (int mode = 0; mode < 4; ++mode) {
            // 0: overwrite, 1: accumulate, 2: bias + ReLU, 3: gate.
            detail::GemmEpilogue epi;
            if (mode == 2) {
              epi.row_bias = bias.data();
              epi.relu = true;
            }
            if (mode == 3) {
              epi.gate = gate.data();
              epi.ldg = gate.rows();
            }
            Eigen::MatrixXf c = c0;
            detail::Gemm(ta, tb, m, n, k, a.data(), a.rows(), b.data(), b.rows(), mode == 1,
                         c.data(), c.rows(), ws, epi);
            Eigen::MatrixXd want = prod;
            if (mode == 1) want += c0.topRows(m).cast<double>();
            if (mode == 2) {
              want = (want.colwise() + bias.cast<double>()).cwiseMax(0.0);
            }
            if (mode == 3) {
              want = (gate.topRows(m).array() > 0.0f).select(want, 0.0);
            }
            const double err = (c.topRows(m).cast<double>() - want).cwiseAbs().maxCoeff();
            ASSERT_LT(err, 1e-5 * (k + 1)) << what << " mode " << mode;
            ASSERT_EQ(c.bottomRows(4), c0.bottomRows(4)) << what << " mode " << mode;
          }
        }
      }
    }
  }
}

// input_grad_from computes only the bottom rows of dLoss/dX, equal to the full computation's
// and leaves the rows above as they were.
TEST(SacMlpTest, PartialInputGradientMatchesTheFullOne) {
  Rng rng(10);
  Mlp net(39, {70}, 1);
  net.InitXavier(rng);
  const int batch = 13;
  MlpWork full(net, batch), part(net, batch);
  full.input() = Normals(rng, 39, batch);
  part.input() = full.input();
  detail::Forward(net, full, batch);
  detail::Forward(net, part, batch);
  EXPECT_EQ(full.output(), part.output());
  full.output_grad().setOnes();
  part.output_grad().setOnes();
  detail::Backward(net, full, batch, false, true);
  const Eigen::MatrixXf before = part.input_grad();
  detail::Backward(net, part, batch, false, true, nullptr, nullptr, /*input_grad_from=*/31);
  // (Equal up to rounding: Eigen's kernel, used without AVX-512, sums in an order that depends
  // on the product's size.)
  EXPECT_LT(
      (part.input_grad().bottomRows(8) - full.input_grad().bottomRows(8)).cwiseAbs().maxCoeff(),
      1e-6f);
  EXPECT_EQ(part.input_grad().topRows(31), before.topRows(31));
}

TEST(SacMlpTest, XavierInitHasBoundsAndZeroBiases) {
  Mlp net(20, {30}, 10);
  Rng rng(2);
  net.InitXavier(rng);
  const float r0 = std::sqrt(6.0f / 50), r1 = std::sqrt(6.0f / 40);
  EXPECT_LE(net.W(0).cwiseAbs().maxCoeff(), r0);
  EXPECT_GT(net.W(0).cwiseAbs().maxCoeff(), 0.9f * r0);
  EXPECT_LE(net.W(1).cwiseAbs().maxCoeff(), r1);
  EXPECT_EQ(net.b(0).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_EQ(net.b(1).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_NEAR(net.W(0).mean(), 0.0f, 0.05f);
}

// Forward against the double reference, and every parameter and input gradient of
// L = sum(C .* Y) against central differences of the reference, for nets of 1 to 3 layers.
TEST(SacMlpTest, ForwardAndBackwardMatchFiniteDifferences) {
  for (const std::vector<int>& hidden : {std::vector<int>{}, {7}, {6, 5}}) {
    Rng rng(3);
    Mlp net(4, hidden, 3);
    net.InitXavier(rng);
    for (int64_t i = 0; i < net.num_params(); ++i) net.params()[i] += 0.1f * rng.Normal();
    const int batch = 5;
    MlpWork work(net, batch + 2);  // larger capacity than the batch used
    const Eigen::MatrixXf x = Normals(rng, 4, batch);
    const Eigen::MatrixXf c = Normals(rng, 3, batch);
    work.input().leftCols(batch) = x;
    detail::Forward(net, work, batch);
    const Eigen::MatrixXd ref =
        testing::RefForward(net.dims(), net.params().cast<double>(), x.cast<double>());
    EXPECT_LT((work.output().leftCols(batch).cast<double>() - ref).cwiseAbs().maxCoeff(), 1e-5);

    work.output_grad().leftCols(batch) = c;
    detail::Backward(net, work, batch, true, true);
    auto loss_p = [&](const Eigen::VectorXd& p) {
      return (testing::RefForward(net.dims(), p, x.cast<double>()).array() *
              c.cast<double>().array())
          .sum();
    };
    const Eigen::VectorXd p0 = net.params().cast<double>();
    for (int64_t i = 0; i < net.num_params(); ++i) {
      ExpectGradClose(net.grads()[i], Fd(loss_p, p0, i), "param " + std::to_string(i));
    }
    Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXf>(x.data(), x.size()).cast<double>();
    auto loss_x = [&](const Eigen::VectorXd& xx) {
      const Eigen::MatrixXd xm = Eigen::Map<const Eigen::MatrixXd>(xx.data(), 4, batch);
      return (testing::RefForward(net.dims(), p0, xm).array() * c.cast<double>().array()).sum();
    };
    for (int64_t i = 0; i < xv.size(); ++i) {
      ExpectGradClose(work.input_grad().data()[i], Fd(loss_x, xv, i), "input " + std::to_string(i));
    }
  }
}

TEST(SacMlpTest, BatchOneForwardMatchesBatched) {
  Rng rng(4);
  Mlp net(6, {8, 8}, 4);
  net.InitXavier(rng);
  MlpWork work(net, 3);
  work.input() = Normals(rng, 6, 3);
  detail::Forward(net, work, 3);
  auto scratch = detail::MakeScratch(net);
  Eigen::VectorXf y(4);
  for (int b = 0; b < 3; ++b) {
    detail::ForwardOne(net, work.input().col(b), scratch, y);
    EXPECT_LT((y - work.output().col(b)).cwiseAbs().maxCoeff(), 1e-5);
  }
}

detail::PolicyShape Shape(int a) {
  detail::PolicyShape s;
  s.action_dim = a;
  s.center = Eigen::VectorXf::LinSpaced(a, -0.5f, 1.0f);
  s.half_range = Eigen::VectorXf::LinSpaced(a, 0.5f, 3.0f);
  s.log_std_min = -20;
  s.log_std_max = 2;
  return s;
}

TEST(SacPolicyTest, SampleAndLogProbMatchTheDensityFormula) {
  Rng rng(5);
  const int a = 3, batch = 6;
  Mlp net(4, {10}, 2 * a);
  net.InitXavier(rng);
  const auto shape = Shape(a);
  detail::PolicySample s(net, a, batch);
  s.work.input() = Normals(rng, 4, batch);
  s.eps = Normals(rng, a, batch);
  detail::SampleForward(net, shape, s, batch);
  const auto ref = testing::RefPolicy(net, net.params().cast<double>(), shape,
                                      s.work.input().cast<double>(), s.eps.cast<double>());
  EXPECT_LT((s.action.cast<double>() - ref.action).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT((s.log_prob.cast<double>() - ref.log_prob).cwiseAbs().maxCoeff(), 1e-4);
  // Every action lies inside the box.
  for (int b = 0; b < batch; ++b) {
    for (int i = 0; i < a; ++i) {
      EXPECT_LE(std::abs(s.action(i, b) - shape.center[i]), shape.half_range[i]);
    }
  }
}

TEST(SacPolicyTest, LogStdIsClampedWithoutGradient) {
  Rng rng(6);
  Mlp net(2, {}, 2);  // one action: mean and log-std straight from a linear layer
  net.W(0).setZero();
  net.b(0) << 0.3f, 5.0f;  // raw log-std 5 > max 2
  auto shape = Shape(1);
  shape.center[0] = 0;
  shape.half_range[0] = 1;
  detail::PolicySample s(net, 1, 1);
  s.work.input().setOnes();
  s.eps(0, 0) = 0.7f;
  detail::SampleForward(net, shape, s, 1);
  EXPECT_FLOAT_EQ(s.log_std(0, 0), 2.0f);
  EXPECT_NEAR(s.action(0, 0), std::tanh(0.3 + std::exp(2.0) * 0.7), 1e-6);
  s.action_grad.setOnes();
  s.log_prob_grad.setOnes();
  detail::SampleBackward(net, shape, s, 1);
  EXPECT_EQ(net.db(0)[1], 0.0f);
  EXPECT_NE(net.db(0)[0], 0.0f);
}

// Gradient of L = sum(Ca .* action) + sum(cl .* log_prob) through the reparameterized sample
// and the tanh-corrected log-prob, against central differences of the density formula.
TEST(SacPolicyTest, ReparameterizedGradientsMatchFiniteDifferences) {
  Rng rng(7);
  const int a = 2, batch = 4;
  Mlp net(3, {6}, 2 * a);
  net.InitXavier(rng);
  const auto shape = Shape(a);
  detail::PolicySample s(net, a, batch);
  s.work.input() = Normals(rng, 3, batch);
  s.eps = Normals(rng, a, batch);
  const Eigen::MatrixXf ca = Normals(rng, a, batch);
  const Eigen::RowVectorXf cl = Normals(rng, 1, batch);
  detail::SampleForward(net, shape, s, batch);
  s.action_grad = ca;
  s.log_prob_grad = cl;
  detail::SampleBackward(net, shape, s, batch);
  auto loss = [&](const Eigen::VectorXd& p) {
    const auto r =
        testing::RefPolicy(net, p, shape, s.work.input().cast<double>(), s.eps.cast<double>());
    return (r.action.array() * ca.cast<double>().array()).sum() +
           (r.log_prob.array() * cl.cast<double>().array()).sum();
  };
  const Eigen::VectorXd p0 = net.params().cast<double>();
  for (int64_t i = 0; i < net.num_params(); ++i) {
    ExpectGradClose(net.grads()[i], Fd(loss, p0, i), "param " + std::to_string(i));
  }
}

TEST(SacPolicyTest, DeterministicActionIsScaledTanhOfMean) {
  Eigen::VectorXf out(4);
  out << 0.5f, -1.0f, 0.3f, 0.1f;  // means, log-stds
  const auto shape = Shape(2);
  Eigen::VectorXf eps = Eigen::VectorXf::Constant(2, 3.0f), action(2);
  detail::ActionFromOutput(shape, out, true, eps, action);
  EXPECT_FLOAT_EQ(action[0], shape.center[0] + shape.half_range[0] * std::tanh(0.5f));
  EXPECT_FLOAT_EQ(action[1], shape.center[1] + shape.half_range[1] * std::tanh(-1.0f));
  detail::ActionFromOutput(shape, out, false, eps, action);
  EXPECT_NEAR(action[0], shape.center[0] + shape.half_range[0] * std::tanh(0.5 + std::exp(0.3) * 3),
              1e-5);
}

// Each task of each Run runs exactly once and Run returns only after both, whichever thread
// claims the worker's task (sometimes the caller is slower, sometimes the worker). The pair's
// counters agree with where the worker's tasks really ran.
TEST(SacParallelPairTest, EachTaskRunsExactlyOnceOnEitherThread) {
  // One round is 20,000 hand-offs of uneven tasks, about 30 ms. Every round must run each task
  // exactly once; that the worker takes some of them is judged over up to 20 rounds, since on
  // a loaded machine (ctest -j beside training runs) it can be kept off the CPU for a whole
  // round, and the caller then rightly runs every task itself.
  for (int threads : {1, 2}) {
    detail::ParallelPair pair(threads);
    const std::thread::id caller = std::this_thread::get_id();
    int64_t offered = 0, caller_ran = 0;
    bool worker_ran = false;
    const int rounds = threads == 2 ? 20 : 1;
    for (int round = 0; round < rounds && !worker_ran; ++round) {
      std::vector<int> a(20000, 0), b(20000, 0);
      long sum = 0;
      int64_t on_caller = 0;  // worker tasks that ran on this thread
      for (int i = 0; i < 20000; ++i) {
        const int spin = (i * 7919) % 300;  // uneven task lengths
        pair.Run(
            [&] {
              volatile int x = 0;
              for (int s = 0; s < spin; ++s) x = x + 1;
              ++a[i];
            },
            [&] {
              volatile int x = 0;
              for (int s = 0; s < 300 - spin; ++s) x = x + 1;
              ++b[i];
              if (std::this_thread::get_id() == caller) ++on_caller;  // read after Run returns
            });
        sum += a[i] + b[i];  // both visible here
      }
      EXPECT_EQ(sum, 40000) << threads;
      EXPECT_EQ(std::count(a.begin(), a.end(), 1), 20000) << threads;
      EXPECT_EQ(std::count(b.begin(), b.end(), 1), 20000) << threads;
      offered += 20000;
      caller_ran += on_caller;
      EXPECT_EQ(pair.offered(), threads == 2 ? offered : 0);
      EXPECT_EQ(pair.caller_ran(), threads == 2 ? caller_ran : 0);
      if (on_caller < 20000) worker_ran = true;
    }
    if (threads == 2) {
      EXPECT_TRUE(worker_ran) << "the worker never ran a task in 20 rounds";
    }
  }
}

// The sleeping hand-off: with a pause before each Run the worker has gone to sleep on its
// futex, and each Run must still return at once (a lost wake-up here once left a training run
// crawling at a few steps per second with all its threads asleep).
// Judged by the median of 400 timed groups of 10 hand-offs, not by their total: a lost wake-up
// makes every hand-off wait for the 2 ms futex bound (a median of 20 ms a group), while other
// tests running beside this one under ctest -j only delay some groups.
TEST(SacParallelPairTest, HandOffAfterTheWorkerSleptIsPrompt) {
  detail::ParallelPair low(2), high(2);  // as the two levels of BrHPO
  std::vector<double> group_seconds;
  std::atomic<int> ran{0};  // both halves count, on two threads
  for (int i = 0; i < 400; ++i) {
    std::this_thread::sleep_for(std::chrono::microseconds(i % 2 == 0 ? 300 : 20));
    const auto start = std::chrono::steady_clock::now();
    detail::ParallelPair& pair = i % 5 == 0 ? high : low;
    for (int j = 0; j < 10; ++j) pair.Run([&] { ++ran; }, [&] { ++ran; });
    group_seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  EXPECT_EQ(ran.load(), 8000);
  std::sort(group_seconds.begin(), group_seconds.end());
  const double median = group_seconds[group_seconds.size() / 2];
  EXPECT_LT(median, 0.010) << "median of 10 hand-offs: " << median << " s";
}

TEST(SacAdamTest, MatchesHandComputedSteps) {
  const double lr = 0.1, b1 = 0.9, b2 = 0.999, eps = 1e-8;
  detail::Adam adam(2, lr, b1, b2, eps);
  Eigen::VectorXf p(2), g(2);
  p << 1.0f, -2.0f;
  g << 0.5f, -0.1f;
  adam.Step(p, g);
  // First step: m_hat = g, v_hat = g^2, so each parameter moves by lr * sign(g).
  EXPECT_NEAR(p[0], 0.9, 1e-6);
  EXPECT_NEAR(p[1], -1.9, 1e-6);
  // Second step by hand.
  Eigen::VectorXf g2(2);
  g2 << 0.2f, 0.3f;
  adam.Step(p, g2);
  for (int i = 0; i < 2; ++i) {
    const double m = b1 * (1 - b1) * g[i] + (1 - b1) * g2[i];
    const double v = b2 * (1 - b2) * g[i] * g[i] + (1 - b2) * g2[i] * g2[i];
    const double mhat = m / (1 - b1 * b1), vhat = v / (1 - b2 * b2);
    const double expected = (i == 0 ? 0.9 : -1.9) - lr * mhat / (std::sqrt(vhat) + eps);
    EXPECT_NEAR(p[i], expected, 1e-6) << i;
  }
  EXPECT_EQ(adam.step(), 2);
}

TEST(SacAdamTest, SplitRangesGiveTheSameResult) {
  Rng rng(8);
  Eigen::VectorXf p = Normals(rng, 101, 1), g = Normals(rng, 101, 1);
  Eigen::VectorXf q = p;
  detail::Adam a(101, 1e-3f, 0.9f, 0.999f, 1e-8f), b(101, 1e-3f, 0.9f, 0.999f, 1e-8f);
  for (int s = 0; s < 3; ++s) {
    a.Step(p, g);
    b.BeginStep();
    b.Apply(q, g, 50, 101);
    b.Apply(q, g, 0, 50);
  }
  EXPECT_EQ((p - q).cwiseAbs().maxCoeff(), 0.0f);
}

}  // namespace
}  // namespace brhpo
