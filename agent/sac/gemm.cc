#include "agent/sac/gemm.h"

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>

#include "common/check.h"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace brhpo::detail {

namespace {

[[noreturn]] void TooSmall(int m, int n, int k) {
  char message[96];
  std::snprintf(message, sizeof message, "GemmWorkspace too small for a %d x %d x %d product", m, n,
                k);
  InternalError(__FILE__, __LINE__, message);
}

#if defined(__AVX512F__)

// ---- AVX-512 kernels ----------------------------------------------------------------------
//
// C (column-major) is computed in tiles of kMV * 16 rows x kNR columns held in registers, each
// entry summed over k = 0 .. K-1 in order with fused multiply-adds, onto 0 or onto C. op(A) must
// be contiguous down its columns (element (i, k) at a[k * aks + i]): true for A itself; op(A) =
// A^T is first transposed into the workspace. op(B) is read in place, element (k, j) at
// b[k * bks + j] (kRows, op(B) = B^T) or b[j * bks + k] (B itself), one scalar broadcast per
// entry. Each C entry's sum does not depend on the tiling, so results are the same whichever
// thread runs a product.
constexpr int kMV = 4;  // vectors of 16 rows per tile
constexpr int kNR = 6;  // columns per tile (kMV * kNR = 24 accumulators of the 32 registers)
constexpr int kMR = 16 * kMV;

inline __mmask16 RowMask(int v, int mv, __mmask16 last) {
  return v == mv - 1 ? last : static_cast<__mmask16>(0xFFFF);
}

template <int MV, int NR, bool kRows>
inline __attribute__((always_inline)) void Tile(int k, const float* __restrict a, int64_t aks,
                                                const float* __restrict b, int64_t bks, float* c,
                                                int64_t ldc, __mmask16 last, bool accumulate,
                                                const GemmEpilogue& epi, int64_t row0,
                                                int64_t col0) {
  // Start from C, from the row bias or from zero.
  __m512 r[MV][NR];
#pragma GCC unroll 16
  for (int v = 0; v < MV; ++v) {
    const __mmask16 mask = RowMask(v, MV, last);
    const __m512 init = epi.row_bias != nullptr
                            ? _mm512_maskz_loadu_ps(mask, epi.row_bias + row0 + 16 * v)
                            : _mm512_setzero_ps();
#pragma GCC unroll 16
    for (int j = 0; j < NR; ++j) {
      r[v][j] = accumulate ? _mm512_maskz_loadu_ps(mask, c + j * ldc + 16 * v) : init;
    }
  }
  // The k loop: MV vector loads of op(A) and NR broadcasts of op(B) per step.
  const float* col[NR];  // column j of B (when not kRows)
#pragma GCC unroll 16
  for (int j = 0; j < NR; ++j) col[j] = b + (kRows ? j : j * bks);
  for (int p = 0; p < k; ++p) {
    __m512 av[MV];
#pragma GCC unroll 16
    for (int v = 0; v < MV; ++v) {
      av[v] = v == MV - 1 ? _mm512_maskz_loadu_ps(last, a + 16 * v) : _mm512_loadu_ps(a + 16 * v);
    }
    a += aks;
#pragma GCC unroll 16
    for (int j = 0; j < NR; ++j) {
      const __m512 bv = _mm512_set1_ps(kRows ? b[j] : col[j][p]);
#pragma GCC unroll 16
      for (int v = 0; v < MV; ++v) r[v][j] = _mm512_fmadd_ps(av[v], bv, r[v][j]);
    }
    if (kRows) b += bks;
  }
// Epilogue (ReLU, gate) and store.
#pragma GCC unroll 16
  for (int j = 0; j < NR; ++j) {
#pragma GCC unroll 16
    for (int v = 0; v < MV; ++v) {
      __mmask16 mask = RowMask(v, MV, last);
      __m512 x = r[v][j];
      if (epi.relu) x = _mm512_max_ps(x, _mm512_setzero_ps());
      if (epi.gate != nullptr) {
        const __m512 g =
            _mm512_maskz_loadu_ps(mask, epi.gate + (col0 + j) * epi.ldg + row0 + 16 * v);
        x = _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(g, _mm512_setzero_ps(), _CMP_GT_OQ), x);
      }
      _mm512_mask_storeu_ps(c + j * ldc + 16 * v, mask, x);
    }
  }
}

// One row panel (MV vectors of rows) across all n columns.
template <int MV, bool kRows>
void Panel(int n, int k, const float* a, int64_t aks, const float* b, int64_t bks, float* c,
           int64_t ldc, __mmask16 last, bool accumulate, const GemmEpilogue& epi, int64_t row0) {
  const int64_t bstep = kRows ? 1 : bks;  // from column j to j + 1 of op(B)
  int j = 0;
  for (; j + kNR <= n; j += kNR) {
    Tile<MV, kNR, kRows>(k, a, aks, b + j * bstep, bks, c + j * ldc, ldc, last, accumulate, epi,
                         row0, j);
  }
  const float* bj = b + j * bstep;
  float* cj = c + j * ldc;
  static_assert(kNR == 6, "the column tail below covers 1 .. 5 columns");
  switch (n - j) {
    case 1:
      Tile<MV, 1, kRows>(k, a, aks, bj, bks, cj, ldc, last, accumulate, epi, row0, j);
      break;
    case 2:
      Tile<MV, 2, kRows>(k, a, aks, bj, bks, cj, ldc, last, accumulate, epi, row0, j);
      break;
    case 3:
      Tile<MV, 3, kRows>(k, a, aks, bj, bks, cj, ldc, last, accumulate, epi, row0, j);
      break;
    case 4:
      Tile<MV, 4, kRows>(k, a, aks, bj, bks, cj, ldc, last, accumulate, epi, row0, j);
      break;
    case 5:
      Tile<MV, 5, kRows>(k, a, aks, bj, bks, cj, ldc, last, accumulate, epi, row0, j);
      break;
    default:
      break;
  }
}

template <bool kRows>
void Tiles(int m, int n, int k, const float* a, int64_t aks, const float* b, int64_t bks, float* c,
           int64_t ldc, bool accumulate, const GemmEpilogue& epi) {
  int i = 0;
  for (; i + kMR <= m; i += kMR) {
    Panel<kMV, kRows>(n, k, a + i, aks, b, bks, c + i, ldc, 0xFFFF, accumulate, epi, i);
  }
  if (i == m) return;
  // The last rows: 1 .. kMV - 1 vectors, the last one masked.
  const int rows = m - i, mv = (rows + 15) / 16;
  const __mmask16 last = rows % 16 == 0 ? static_cast<__mmask16>(0xFFFF)
                                        : static_cast<__mmask16>((1u << (rows % 16)) - 1);
  static_assert(kMV == 4, "the row tail below covers 1 .. 3 vectors");
  switch (mv) {
    case 1:
      Panel<1, kRows>(n, k, a + i, aks, b, bks, c + i, ldc, last, accumulate, epi, i);
      break;
    case 2:
      Panel<2, kRows>(n, k, a + i, aks, b, bks, c + i, ldc, last, accumulate, epi, i);
      break;
    default:
      Panel<3, kRows>(n, k, a + i, aks, b, bks, c + i, ldc, last, accumulate, epi, i);
      break;
  }
}

// dst (cols x rows, column-major, leading dimension ldd) = src^T, src rows x cols column-major
// (leading dimension lds): 16 x 16 blocks through registers, scalar edges.
void Transpose(int rows, int cols, const float* src, int64_t lds, float* dst, int64_t ldd) {
  int c0 = 0;
  for (; c0 + 16 <= cols; c0 += 16) {
    int r0 = 0;
    for (; r0 + 16 <= rows; r0 += 16) {
      __m512 r[16], t[16];
      for (int i = 0; i < 16; ++i) r[i] = _mm512_loadu_ps(src + (c0 + i) * lds + r0);
      for (int i = 0; i < 8; ++i) {
        t[2 * i] = _mm512_unpacklo_ps(r[2 * i], r[2 * i + 1]);
        t[2 * i + 1] = _mm512_unpackhi_ps(r[2 * i], r[2 * i + 1]);
      }
      for (int i = 0; i < 4; ++i) {
        const __m512d t0 = _mm512_castps_pd(t[4 * i]), t1 = _mm512_castps_pd(t[4 * i + 1]);
        const __m512d t2 = _mm512_castps_pd(t[4 * i + 2]), t3 = _mm512_castps_pd(t[4 * i + 3]);
        r[4 * i] = _mm512_castpd_ps(_mm512_unpacklo_pd(t0, t2));
        r[4 * i + 1] = _mm512_castpd_ps(_mm512_unpackhi_pd(t0, t2));
        r[4 * i + 2] = _mm512_castpd_ps(_mm512_unpacklo_pd(t1, t3));
        r[4 * i + 3] = _mm512_castpd_ps(_mm512_unpackhi_pd(t1, t3));
      }
      for (int i = 0; i < 4; ++i) {
        t[i] = _mm512_shuffle_f32x4(r[i], r[4 + i], 0x88);
        t[i + 4] = _mm512_shuffle_f32x4(r[i], r[4 + i], 0xdd);
        t[i + 8] = _mm512_shuffle_f32x4(r[8 + i], r[12 + i], 0x88);
        t[i + 12] = _mm512_shuffle_f32x4(r[8 + i], r[12 + i], 0xdd);
      }
      for (int i = 0; i < 4; ++i) {
        r[i] = _mm512_shuffle_f32x4(t[i], t[8 + i], 0x88);
        r[i + 8] = _mm512_shuffle_f32x4(t[i], t[8 + i], 0xdd);
        r[i + 4] = _mm512_shuffle_f32x4(t[4 + i], t[12 + i], 0x88);
        r[i + 12] = _mm512_shuffle_f32x4(t[4 + i], t[12 + i], 0xdd);
      }
      for (int q = 0; q < 16; ++q) _mm512_storeu_ps(dst + (r0 + q) * ldd + c0, r[q]);
    }
    for (; r0 < rows; ++r0) {
      for (int i = 0; i < 16; ++i) dst[r0 * ldd + c0 + i] = src[(c0 + i) * lds + r0];
    }
  }
  for (; c0 < cols; ++c0) {
    for (int r = 0; r < rows; ++r) dst[r * ldd + c0] = src[c0 * lds + r];
  }
}

// m == 1 with op(B) = B (columns contiguous) and op(A)'s single row contiguous: c[j * ldc] =
// [c +] [bias +] dot(a, B(:, j)), summed in 16 interleaved lanes then reduced; then the
// epilogue.
void DotRow(int n, int k, const float* a, const float* b, int64_t ldb, float* c, int64_t ldc,
            bool accumulate, const GemmEpilogue& epi) {
  for (int j = 0; j < n; ++j) {
    const float* bj = b + j * ldb;
    __m512 s = _mm512_setzero_ps();
    int p = 0;
    for (; p + 16 <= k; p += 16) {
      s = _mm512_fmadd_ps(_mm512_loadu_ps(a + p), _mm512_loadu_ps(bj + p), s);
    }
    if (p < k) {
      const __mmask16 tail = static_cast<__mmask16>((1u << (k - p)) - 1);
      s = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(tail, a + p), _mm512_maskz_loadu_ps(tail, bj + p),
                          s);
    }
    const float start = accumulate ? c[j * ldc] : epi.row_bias != nullptr ? epi.row_bias[0] : 0.0f;
    float x = start + _mm512_reduce_add_ps(s);
    if (epi.relu) x = std::max(x, 0.0f);
    if (epi.gate != nullptr && !(epi.gate[j * epi.ldg] > 0.0f)) x = 0.0f;
    c[j * ldc] = x;
  }
}

void GemmAvx512(bool trans_a, bool trans_b, int m, int n, int k, const float* a, int lda,
                const float* b, int ldb, bool accumulate, float* c, int ldc, GemmWorkspace& ws,
                const GemmEpilogue& epi) {
  if (m == 1 && (trans_a || lda == 1)) {
    // One output row; op(A)'s row is contiguous.
    if (!trans_b) return DotRow(n, k, a, b, ldb, c, ldc, accumulate, epi);
    // C^T (n x 1) = B (n x k, columns contiguous) * a (k x 1), when C is contiguous and there
    // is no epilogue (its rows would be C^T's columns).
    if (ldc == 1 && epi.row_bias == nullptr && !epi.relu && epi.gate == nullptr) {
      return Tiles<false>(n, 1, k, b, ldb, a, k, c, n, accumulate, epi);
    }
  }
  int64_t aks = lda;
  if (trans_a) {
    // op(A) = A^T: transpose it into the workspace (m x k, leading dimension m).
    if (static_cast<int64_t>(m) * k > ws.capacity_a()) TooSmall(m, n, k);
    Transpose(k, m, a, lda, ws.block_a(), m);
    a = ws.block_a();
    aks = m;
  }
  if (trans_b) {
    Tiles<true>(m, n, k, a, aks, b, ldb, c, ldc, accumulate, epi);
  } else {
    Tiles<false>(m, n, k, a, aks, b, ldb, c, ldc, accumulate, epi);
  }
}

#else  // !__AVX512F__

// ---- Portable path: Eigen's GEBP kernel with preallocated packing buffers -------------------

// level3_blocking whose packing buffers are a GemmWorkspace's (Eigen then allocates nothing).
// ReLU and gate of a finished product.
void Epilogue(int m, int n, float* c, int ldc, const GemmEpilogue& epi) {
  if (!epi.relu && epi.gate == nullptr) return;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < m; ++i) {
      float& x = c[static_cast<int64_t>(j) * ldc + i];
      if (epi.relu) x = std::max(x, 0.0f);
      if (epi.gate != nullptr && !(epi.gate[j * epi.ldg + i] > 0.0f)) x = 0.0f;
    }
  }
}

class WorkspaceBlocking : public Eigen::internal::level3_blocking<float, float> {
 public:
  WorkspaceBlocking(int m, int n, int k, GemmWorkspace& ws) {
    Eigen::Index kc = k, mc = m, nc = n;
    Eigen::internal::computeProductBlockingSizes<float, float, 1, Eigen::Index>(kc, mc, nc, 1);
    if (kc * mc > ws.capacity_a() || kc * nc > ws.capacity_b()) TooSmall(m, n, k);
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

void GemmEigen(bool trans_a, bool trans_b, int m, int n, int k, const float* a, int lda,
               const float* b, int ldb, bool accumulate, float* c, int ldc, GemmWorkspace& ws,
               const GemmEpilogue& epi) {
  // Overwrite: start C from the bias or zero (the kernel accumulates).
  if (!accumulate) {
    for (int j = 0; j < n; ++j) {
      float* cj = c + static_cast<int64_t>(j) * ldc;
      if (epi.row_bias != nullptr) {
        std::copy_n(epi.row_bias, m, cj);
      } else {
        std::fill_n(cj, m, 0.0f);
      }
    }
  }
  // A transposed column-major matrix is the same memory read row-major.
  constexpr int kC = Eigen::ColMajor, kR = Eigen::RowMajor;
  if (k == 0) return Epilogue(m, n, c, ldc, epi);
  if (!trans_a && !trans_b) Run<kC, kC>(m, n, k, a, lda, b, ldb, c, ldc, ws);
  if (trans_a && !trans_b) Run<kR, kC>(m, n, k, a, lda, b, ldb, c, ldc, ws);
  if (!trans_a && trans_b) Run<kC, kR>(m, n, k, a, lda, b, ldb, c, ldc, ws);
  if (trans_a && trans_b) Run<kR, kR>(m, n, k, a, lda, b, ldb, c, ldc, ws);
  Epilogue(m, n, c, ldc, epi);
}

#endif

}  // namespace

GemmWorkspace::GemmWorkspace(int64_t max_mk, int64_t max_kn)
    : block_a_(std::max<int64_t>(max_mk, 1)), block_b_(std::max<int64_t>(max_kn, 1)) {}

void GemmWorkspace::Reserve(int64_t m, int64_t n, int64_t k) {
  if (m * k > block_a_.size()) block_a_.resize(m * k);
  if (k * n > block_b_.size()) block_b_.resize(k * n);
}

void Gemm(bool trans_a, bool trans_b, int m, int n, int k, const float* a, int lda, const float* b,
          int ldb, bool accumulate, float* c, int ldc, GemmWorkspace& ws,
          const GemmEpilogue& epilogue) {
  if (m == 0 || n == 0) return;
  BRHPO_CHECK(!accumulate || epilogue.row_bias == nullptr,
              "Gemm: accumulate and row_bias are exclusive");
  ws.flops += 2.0 * m * n * k;
#if defined(__AVX512F__)
  GemmAvx512(trans_a, trans_b, m, n, k, a, lda, b, ldb, accumulate, c, ldc, ws, epilogue);
#else
  GemmEigen(trans_a, trans_b, m, n, k, a, lda, b, ldb, accumulate, c, ldc, ws, epilogue);
#endif
}

}  // namespace brhpo::detail
