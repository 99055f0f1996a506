// Matrix products for the networks without heap allocation.
//
// Eigen's own `C.noalias() = A * B` mallocs its packing buffers when they exceed
// EIGEN_STACK_ALLOCATION_LIMIT (it does at 256 x 256 x 128), and at these sizes (at most
// 256 x 256 x 256) its kernel reaches ~70% of what a register-tiled AVX-512 kernel does (and
// about 65% of an AVX2 one), so the hot path runs our own kernel (or, without AVX-512 or
// AVX2 + FMA, Eigen's GEBP kernel) with buffers owned by a GemmWorkspace that is sized once. Each
// thread uses its own workspace. The workspace also counts the floating-point operations it ran (2
// m n k per product) for the benchmark's GFLOP/s figure.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace brhpo::detail {

class GemmWorkspace {
 public:
  // Room for every product with m * k <= max_mk and k * n <= max_kn (allocates once).
  GemmWorkspace(int64_t max_mk, int64_t max_kn);
  GemmWorkspace() : GemmWorkspace(1, 1) {}

  // Grows the buffers so that an m x n x k product fits (call at construction time only).
  void Reserve(int64_t m, int64_t n, int64_t k);

  float* block_a() { return block_a_.data(); }
  float* block_b() { return block_b_.data(); }
  int64_t capacity_a() const { return block_a_.size(); }
  int64_t capacity_b() const { return block_b_.size(); }

  double flops = 0;  // floating-point operations of the products run so far

 private:
  Eigen::VectorXf block_a_;  // packed lhs panels (capacity_a floats)
  Eigen::VectorXf block_b_;  // packed rhs panels (capacity_b floats)
};

// What a product does to its result before storing it (fused into the kernel's store).
struct GemmEpilogue {
  const float* row_bias = nullptr;  // (m) start from bias 1^T instead of 0 (not with accumulate)
  bool relu = false;                // then C = max(C, 0)
  const float* gate = nullptr;      // then C = 0 where gate <= 0 (m x n, leading dimension ldg)
  int64_t ldg = 0;
};

// C = op(A) * op(B) (accumulate = false) or C += op(A) * op(B) (accumulate = true), all
// column-major with leading dimensions lda, ldb, ldc; op(A) is m x k, op(B) is k x n; op(X) is
// X^T when the flag is set; then the epilogue. Each entry is summed over k in order (one FMA
// chain per entry), so a product's result does not depend on the thread that runs it. With
// AVX-512, or AVX2 with FMA, our own register-tiled kernel runs (op(A) = A^T is transposed into
// the workspace first); without, Eigen's GEBP kernel on the workspace's packing buffers. Aborts (a
// programming error) if the workspace is too small.
void Gemm(bool trans_a, bool trans_b, int m, int n, int k, const float* a, int lda, const float* b,
          int ldb, bool accumulate, float* c, int ldc, GemmWorkspace& ws,
          const GemmEpilogue& epilogue = {});

}  // namespace brhpo::detail
