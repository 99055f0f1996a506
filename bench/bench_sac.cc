// `brhpo bench sac`: the learner's speed at the paper's sizes (obs 29 + goal 2, action 8, two
// hidden layers of 256, batch 128).
//
// Measures, each as `reps` repetitions of seconds/reps (best and worst reported, since other
// processes share the cores): SAC updates per second with the twin critics on two threads and on
// one (the headline `sac_updates_per_s` is the better setting, `sac_threads` says which); batch-1
// stochastic actions per second; the matrix-product GFLOP/s the update achieves (counted in the
// GEMM calls) against a measured peak of this machine (the best of a large Eigen product and our
// kernel at 256^3, one core and both cores at once); and, where CMake found LibTorch, the same
// update written with LibTorch run in this process at its better thread setting, with the ratio
// ours / LibTorch.
// --set reps=N (default 5), --set obs=29, goal=2, action=8, hidden=256, batch=128.
#include <dlfcn.h>
#include <time.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "agent/sac/detail_sac.h"
#include "agent/sac/gemm.h"
#include "agent/sac/replay_buffer.h"
#include "agent/sac/sac.h"
#include "bench/bench.h"
#include "bench/bench_sac_libtorch.h"

namespace brhpo::bench {
namespace {

// The LibTorch comparator module: $BRHPO_LIBTORCH_MODULE, else the one CMake built (its path is
// compiled in). Null, with the reason, when there is none or it does not load.
RunLibTorchSacFn LoadLibTorchComparator(std::string* why_not) {
  const char* env = std::getenv("BRHPO_LIBTORCH_MODULE");
#ifdef BRHPO_LIBTORCH_MODULE
  const std::string path = env != nullptr ? env : BRHPO_LIBTORCH_MODULE;
#else
  const std::string path = env != nullptr ? env : "";
#endif
  if (path.empty()) {
    *why_not = "not found by CMake at build time (Debian libtorch-dev); no comparison";
    return nullptr;
  }
  // Kept open for the life of the process: LibTorch does not support being unloaded.
  void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (module == nullptr) {
    const char* e = dlerror();
    *why_not = "cannot load the comparator " + path + ": " + (e != nullptr ? e : "?");
    return nullptr;
  }
  auto fn = reinterpret_cast<RunLibTorchSacFn>(dlsym(module, kRunLibTorchSacSymbol));
  if (fn == nullptr) *why_not = path + " has no " + kRunLibTorchSacSymbol;
  return fn;
}

struct Rate {
  double best = 0, worst = 1e300;
  void Add(double r) {
    best = std::max(best, r);
    worst = std::min(worst, r);
  }
};

// GFLOP/s of single-precision products on `threads` threads at once (each thread its own
// products, each product single-threaded): the best of a 1024^3 Eigen product and of a 256^3
// product (the networks' largest, in cache) with the GEMM kernel the networks use.
double PeakGflops(int threads, double seconds) {
  std::vector<double> rates(threads);
  auto work = [&](int t) {
    Rng rng(t + 1);
    auto random = [&](int n) {
      Eigen::MatrixXf m(n, n);
      for (int64_t i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(rng.Uniform(-1, 1));
      return m;
    };
    double best = 0;
    // Eigen, 1024^3.
    {
      const int n = 1024;
      const Eigen::MatrixXf a = random(n), b = random(n);
      Eigen::MatrixXf c(n, n);
      c.noalias() = a * b;  // warm-up
      const double start = NowSeconds();
      while (NowSeconds() - start < 0.5 * seconds) {
        const double t0 = NowSeconds();
        c.noalias() = a * b;
        best = std::max(best, 2.0 * n * n * n / (NowSeconds() - t0) / 1e9);
      }
      best += 0 * c(0, 0);
    }
    // The networks' kernel, 256^3, 20 products per timing.
    {
      const int n = 256;
      const Eigen::MatrixXf a = random(n), b = random(n);
      Eigen::MatrixXf c(n, n);
      detail::GemmWorkspace ws(n * n, n * n);
      detail::Gemm(false, false, n, n, n, a.data(), n, b.data(), n, false, c.data(), n, ws);
      const double start = NowSeconds();
      while (NowSeconds() - start < 0.5 * seconds) {
        const double t0 = NowSeconds();
        for (int r = 0; r < 20; ++r) {
          detail::Gemm(false, false, n, n, n, a.data(), n, b.data(), n, true, c.data(), n, ws);
        }
        best = std::max(best, 20 * 2.0 * n * n * n / (NowSeconds() - t0) / 1e9);
      }
      best += 0 * c(0, 0);
    }
    rates[t] = best;
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  double total = 0;
  for (double r : rates) total += r;
  return total;
}

struct SacRun {
  Rate updates;
  Rate per_cpu_second;  // updates per CPU-second of the process
  double flops_per_update = 0;
};

SacRun MeasureUpdates(const SacConfig& config, double seconds, int reps) {
  Rng init(1), data(2), noise(3);
  Sac sac(config, init);
  Batch batch(config.obs_dim, config.goal_dim, config.action_dim, 0, config.batch_size);
  for (auto* m : {&batch.obs, &batch.goal, &batch.next_obs, &batch.next_goal, &batch.action}) {
    for (int64_t i = 0; i < m->size(); ++i) m->data()[i] = static_cast<float>(data.Uniform(-1, 1));
  }
  for (int b = 0; b < batch.size(); ++b) {
    batch.reward[b] = static_cast<float>(data.Normal());
    batch.mask[b] = 1.0f;
  }
  for (int i = 0; i < 20; ++i) sac.Update(batch, noise);  // warm-up
  SacRun run;
  const double flops0 = sac.impl().TotalFlops();
  int64_t total = 0;
  for (int r = 0; r < reps; ++r) {
    int n = 0;
    const double t0 = NowSeconds(), cpu0 = ProcessCpuSeconds();
    double elapsed = 0;
    while (elapsed < seconds / reps) {
      sac.Update(batch, noise);
      ++n;
      elapsed = NowSeconds() - t0;
    }
    total += n;
    run.updates.Add(n / elapsed);
    run.per_cpu_second.Add(n / (ProcessCpuSeconds() - cpu0));
  }
  run.flops_per_update = (sac.impl().TotalFlops() - flops0) / total;
  return run;
}

Rate MeasureAct(const SacConfig& config, double seconds, int reps) {
  Rng init(1), rng(2);
  Sac sac(config, init);
  Eigen::VectorXf obs = Eigen::VectorXf::Constant(config.obs_dim, 0.1f);
  Eigen::VectorXf goal = Eigen::VectorXf::Constant(config.goal_dim, 0.5f);
  Eigen::VectorXf action(config.action_dim);
  Rate rate;
  for (int r = 0; r < reps; ++r) {
    int n = 0;
    const double t0 = NowSeconds();
    double elapsed = 0;
    while (elapsed < seconds / reps) {
      for (int k = 0; k < 100; ++k) {
        sac.Act(obs, goal, false, rng, action);
        obs[0] = action[0];  // keep the calls dependent
      }
      n += 100;
      elapsed = NowSeconds() - t0;
    }
    rate.Add(n / elapsed);
  }
  return rate;
}

void RunSacBenchmark(const Options& opts, Report& report) {
  const int reps = std::max(1, static_cast<int>(opts.Param("reps", 5)));
  SacConfig config;
  config.obs_dim = static_cast<int>(opts.Param("obs", 29));
  config.goal_dim = static_cast<int>(opts.Param("goal", 2));
  config.action_dim = static_cast<int>(opts.Param("action", 8));
  const int hidden = static_cast<int>(opts.Param("hidden", 256));
  config.hidden = {hidden, hidden};
  config.batch_size = static_cast<int>(opts.Param("batch", 128));
  report.Line("SAC update: obs " + std::to_string(config.obs_dim) + " + goal " +
              std::to_string(config.goal_dim) + ", action " + std::to_string(config.action_dim) +
              ", hidden " + std::to_string(hidden) + "x" + std::to_string(hidden) + ", batch " +
              std::to_string(config.batch_size) + "; " + std::to_string(reps) +
              " repetitions each (best and worst, cores are shared)");

  const double peak1 = PeakGflops(1, 0.3 * opts.seconds);
  const double peak2 = PeakGflops(2, 0.3 * opts.seconds);
  report.Line(Fmt(
      "peak product rate (best of Eigen 1024^3 and our kernel 256^3): %.1f GFLOP/s on one core, "
      "%.1f on two",
      peak1, peak2));

  config.threads = 2;
  const SacRun two = MeasureUpdates(config, opts.seconds, reps);
  config.threads = 1;
  const SacRun one = MeasureUpdates(config, opts.seconds, reps);
  const Rate act = MeasureAct(config, 0.5 * opts.seconds, reps);
  const double gflops2 = two.updates.best * two.flops_per_update / 1e9;
  const double gflops1 = one.updates.best * one.flops_per_update / 1e9;
  // The headline figure is the better of the two settings (as for LibTorch below): with other
  // processes on the cores, the two-thread split can lose to one thread.
  const bool two_better = two.updates.best >= one.updates.best;
  const SacRun& best = two_better ? two : one;
  const double gflops = two_better ? gflops2 : gflops1;
  const double peak = two_better ? peak2 : peak1;
  report.Line(Fmt("updates/s, twin critics on two threads: best %.0f, worst %.0f", two.updates.best,
                  two.updates.worst));
  report.Line(
      Fmt("updates/s, one thread: best %.0f, worst %.0f", one.updates.best, one.updates.worst));
  report.Line(Fmt("updates per CPU-second (load-independent): one thread %.0f, two threads %.0f",
                  one.per_cpu_second.best, two.per_cpu_second.best));
  report.Line(Fmt("batch-1 stochastic actions/s: best %.0f, worst %.0f", act.best, act.worst));
  report.Line(Fmt("%.1f MFLOP of matrix products per update; %.1f GFLOP/s = %.0f%% of peak",
                  best.flops_per_update / 1e6, gflops, 100 * gflops / peak));
  report.Figure("sac_updates_per_s", best.updates.best, "updates/s");
  report.Figure("sac_threads", two_better ? 2 : 1);
  report.Figure("sac_updates_per_s_2threads", two.updates.best, "updates/s");
  report.Figure("sac_updates_per_s_2threads_worst", two.updates.worst, "updates/s");
  report.Figure("sac_updates_per_s_1thread", one.updates.best, "updates/s");
  report.Figure("sac_updates_per_s_1thread_worst", one.updates.worst, "updates/s");
  report.Figure("sac_updates_per_cpu_s_1thread", one.per_cpu_second.best, "updates/CPU-s");
  report.Figure("sac_updates_per_cpu_s_2threads", two.per_cpu_second.best, "updates/CPU-s");
  report.Figure("act_per_s", act.best, "actions/s");
  report.Figure("act_per_s_worst", act.worst, "actions/s");
  report.Figure("mflop_per_update", best.flops_per_update / 1e6, "MFLOP");
  report.Figure("gflops", gflops, "GFLOP/s");
  report.Figure("gflops_2threads", gflops2, "GFLOP/s");
  report.Figure("gflops_1thread", gflops1, "GFLOP/s");
  report.Figure("peak_gflops", peak, two_better ? "GFLOP/s (two cores)" : "GFLOP/s (one core)");
  report.Figure("peak_gflops_2cores", peak2, "GFLOP/s");
  report.Figure("peak_gflops_1core", peak1, "GFLOP/s");
  report.Figure("fraction_of_peak", gflops / peak);
  report.Figure("fraction_of_peak_2threads", gflops2 / peak2);
  report.Figure("fraction_of_peak_1thread", gflops1 / peak1);

  // LibTorch at its best setting here: one or two intra-op threads, whichever is faster. The
  // comparator is a module opened only now, so `brhpo` does not load LibTorch at start.
  std::string why_not;
  RunLibTorchSacFn run_torch = LoadLibTorchComparator(&why_not);
  if (run_torch == nullptr) {
    report.Note("libtorch", why_not);
    return;
  }
  LibTorchSacResult torch_best, torch_one;
  for (int threads : {1, 2}) {
    LibTorchSacResult r;
    char error[512] = "";
    if (run_torch(config.obs_dim, config.goal_dim, config.action_dim, hidden, config.batch_size,
                  opts.seconds / reps, reps, threads, &r, error, int(sizeof error)) != 0) {
      report.Note("libtorch", std::string("LibTorch failed: ") + error);
      return;
    }
    report.Line(Fmt("LibTorch, %d thread(s): best %.0f, worst %.0f updates/s", threads,
                    r.updates_per_s, r.worst_updates_per_s));
    if (r.updates_per_s > torch_best.updates_per_s) torch_best = r;
    if (threads == 1) torch_one = r;
  }
  report.Line(
      Fmt("LibTorch, one thread: %.0f updates per CPU-second; ours/LibTorch per CPU-second "
          "%.2f",
          torch_one.updates_per_cpu_s, one.per_cpu_second.best / torch_one.updates_per_cpu_s));
  report.Figure("libtorch_updates_per_s", torch_best.updates_per_s, "updates/s");
  report.Figure("libtorch_threads", torch_best.threads);
  report.Figure("ratio_vs_libtorch", best.updates.best / torch_best.updates_per_s);
  report.Figure("libtorch_updates_per_cpu_s_1thread", torch_one.updates_per_cpu_s, "updates/CPU-s");
  report.Figure("ratio_vs_libtorch_per_cpu_s_1thread",
                one.per_cpu_second.best / torch_one.updates_per_cpu_s);
}

}  // namespace

// Replay gathers: microseconds per batch of 128 drawn from a full replay of the paper's 1M
// transitions (AntMaze's sizes: obs 29, goal 2, action 8), where nearly every sample misses the
// caches, against one holding 4,096 (the few thousand of a `bench train` window, which fit in
// them). --set obs=, capacity=.
void RunReplayBenchmark(const Options& opts, Report& report) {
  const int obs = static_cast<int>(opts.Param("obs", 29)), goal = 2, action = 8, batch = 128;
  const int64_t capacity = static_cast<int64_t>(opts.Param("capacity", 1000000));
  Rng fill_rng(1);
  Eigen::VectorXf o(obs), g(goal), a(action);
  double us[2] = {0, 0};
  const int64_t sizes[2] = {capacity, std::min<int64_t>(capacity, 4096)};
  for (int which = 0; which < 2; ++which) {
    ReplayBuffer replay(capacity, obs, goal, action);
    for (int64_t i = 0; i < sizes[which]; ++i) {
      for (int j = 0; j < obs; ++j) o[j] = static_cast<float>(fill_rng.Uniform(-1, 1));
      g.setConstant(static_cast<float>(i % 7));
      a.setConstant(0.5f);
      replay.Add(o, g, a, -1.0f, o, g, 1.0f);
    }
    Batch b = replay.MakeBatch(batch);
    Rng rng(2);
    for (int i = 0; i < 200; ++i) replay.Sample(rng, &b);  // warm-up
    int64_t n = 0;
    const double start = NowSeconds();
    double now = start;
    while (now - start < opts.seconds / 2 || n < 1000) {
      for (int i = 0; i < 100; ++i) replay.Sample(rng, &b);
      n += 100;
      now = NowSeconds();
    }
    us[which] = 1e6 * (now - start) / static_cast<double>(n);
  }
  report.Line(Fmt("batch of %d from %lld transitions: %.1f us; from %lld: %.1f us", batch,
                  static_cast<long long>(capacity), us[0], static_cast<long long>(sizes[1]),
                  us[1]));
  report.Figure("sample_us_full", us[0], "us per batch");
  report.Figure("sample_us_4096", us[1], "us per batch");
  report.Figure("full_vs_4096", us[0] / us[1], "");
}

void RegisterSacBenchmarks() {
  Register({"replay",
            "microseconds per 128-sample batch from a full 1M-transition replay and from a "
            "4,096-transition one",
            RunReplayBenchmark});
  Register({"sac",
            "SAC updates/s and batch-1 actions/s at the paper's sizes, GFLOP/s vs measured peak, "
            "and the same update in LibTorch where available",
            RunSacBenchmark});
}

}  // namespace brhpo::bench
