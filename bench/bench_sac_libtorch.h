// The LibTorch comparator of `brhpo bench sac` (compiled only where CMake finds Torch):
// the same SAC update as agent/sac (twin critics, targets, tanh-Gaussian policy, Adam, Polyak
// every second step) written with LibTorch autograd, timed in this process. It is a loadable
// module (libbrhpo_bench_sac_libtorch.so) that `brhpo bench sac` opens with dlopen, so the
// `brhpo` program itself does not load LibTorch's few hundred shared libraries at start.
#pragma once

namespace brhpo::bench {

struct LibTorchSacResult {
  double updates_per_s = 0;  // best over the repetitions
  double worst_updates_per_s = 0;
  double updates_per_cpu_s = 0;  // best over the repetitions, per CPU-second of the process
  int threads = 1;               // torch intra-op threads used
};

// Runs `reps` timed repetitions of about `seconds` each at the given sizes, with `threads`
// intra-op threads, after a short warm-up.
LibTorchSacResult RunLibTorchSac(int obs_dim, int goal_dim, int action_dim, int hidden, int batch,
                                 double seconds, int reps, int threads);

// The module's one exported entry point (C linkage, looked up by name with dlsym); it calls
// RunLibTorchSac. Returns 0 on success, 1 when LibTorch threw (message in error, NUL-ended).
using RunLibTorchSacFn = int (*)(int obs_dim, int goal_dim, int action_dim, int hidden, int batch,
                                 double seconds, int reps, int threads, LibTorchSacResult* out,
                                 char* error, int error_size);
inline constexpr const char* kRunLibTorchSacSymbol = "brhpo_run_libtorch_sac";

}  // namespace brhpo::bench
