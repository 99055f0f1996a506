#include "agent/sac/gemm.h"

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace brhpo::detail {

namespace {

// level3_blocking whose packing buffers are a GemmWorkspace's (Eigen then allocates nothing).
class WorkspaceBlocking : public Eigen::internal::level3_blocking<float, float> {
 public:
  WorkspaceBlocking(int m, int n, int k, GemmWorkspace& ws) {
    Eigen::Index kc = k, mc = m, nc = n;
    Eigen::internal::computeProductBlockingSizes<float, float, 1, Eigen::Index>(kc, mc, nc, 1);
    if (kc * mc > ws.capacity_a() || kc * nc > ws.capacity_b()) {
      std::fprintf(stderr, "brhpo: GemmWorkspace too small for a %d x %d x %d product\n", m, n, k);
      std::abort();
    }
    m_kc = kc;
    m_mc = mc;
    m_nc = nc;
    m_blockA = ws.block_a();
    m_blockB = ws.block_b();
  }
};

template <int LhsOrder, int RhsOrder>
void Run(int m, int n, int k, const float* a, int lda, const float* b, int ldb, float* c, int ldc,
         GemmWorkspace& ws) {
  WorkspaceBlocking blocking(m, n, k, ws);
  Eigen::internal::general_matrix_matrix_product<Eigen::Index, float, LhsOrder, false, float,
                                                 RhsOrder, false, Eigen::ColMajor, 1>::run(m, n, k,
                                                                                           a, lda,
                                                                                           b, ldb,
                                                                                           c, 1,
                                                                                           ldc,
                                                                                           1.0f,
                                                                                           blocking,
                                                                                           nullptr);
}

}  // namespace

GemmWorkspace::GemmWorkspace(int64_t max_mk, int64_t max_kn)
    : block_a_(std::max<int64_t>(max_mk, 1)), block_b_(std::max<int64_t>(max_kn, 1)) {}

void GemmWorkspace::Reserve(int64_t m, int64_t n, int64_t k) {
  if (m * k > block_a_.size()) block_a_.resize(m * k);
  if (k * n > block_b_.size()) block_b_.resize(k * n);
}

void Gemm(bool trans_a, bool trans_b, int m, int n, int k, const float* a, int lda, const float* b,
          int ldb, bool accumulate, float* c, int ldc, GemmWorkspace& ws) {
  // Overwrite: clear C first (the kernel accumulates).
  if (!accumulate) {
    for (int j = 0; j < n; ++j) std::fill_n(c + static_cast<int64_t>(j) * ldc, m, 0.0f);
  }
  if (m == 0 || n == 0 || k == 0) return;
  ws.flops += 2.0 * m * n * k;
  // A transposed column-major matrix is the same memory read row-major.
  constexpr int kC = Eigen::ColMajor, kR = Eigen::RowMajor;
  if (!trans_a && !trans_b) Run<kC, kC>(m, n, k, a, lda, b, ldb, c, ldc, ws);
  if (trans_a && !trans_b) Run<kR, kC>(m, n, k, a, lda, b, ldb, c, ldc, ws);
  if (!trans_a && trans_b) Run<kC, kR>(m, n, k, a, lda, b, ldb, c, ldc, ws);
  if (trans_a && trans_b) Run<kR, kR>(m, n, k, a, lda, b, ldb, c, ldc, ws);
}

}  // namespace brhpo::detail
