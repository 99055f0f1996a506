#include "agent/sac/gemm.h"

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>

#include "common/check.h"

#if defined(__AVX512F__) || (defined(__AVX2__) && defined(__FMA__))
#define BRHPO_GEMM_SIMD 1
#include <immintrin.h>
#else
#define BRHPO_GEMM_SIMD 0
#endif

namespace brhpo::detail {

namespace {

[[noreturn]] void TooSmall(int m, int n, int k) {
  char message[96];
  std::snprintf(message, sizeof message, "GemmWorkspace too small for a %d x %d x %d product", m, n,
                k);
  InternalError(__FILE__, __LINE__, message);
}

#if BRHPO_GEMM_SIMD

// ---- Register-tiled kernels (AVX-512, or AVX2 with FMA) -------------------------------------
//
// C (column-major) is computed in tiles of Isa::kMV vectors of Isa::kW rows x kNR columns held
// in registers, each entry summed over k = 0 .. K-1 in order with fused multiply-adds, onto 0 or
// onto C. op(A) must be contiguous down its columns (element (i, k) at a[k * aks + i]): true for
// A itself; op(A) = A^T is first transposed into the workspace. op(B) is read in place, element
// (k, j) at b[k * bks + j] (kRows, op(B) = B^T) or b[j * bks + k] (B itself), one scalar
// broadcast per entry. Each C entry's sum does not depend on the tiling, so results are the
// same whichever thread runs a product (and the same for both instruction sets, except DotRow's
// lane count).
constexpr int kNR = 6;  // columns per tile

#if defined(__AVX512F__)
// 4 vectors x 6 columns = 24 accumulators of the 32 zmm registers.
struct Isa {
  using V = __m512;
  using Mask = __mmask16;
  static constexpr int kW = 16;
  static constexpr int kMV = 4;
  static Mask FirstRows(int rows) {  // the first `rows` (1 .. kW) lanes
    return rows >= kW ? static_cast<Mask>(0xFFFF) : static_cast<Mask>((1u << rows) - 1);
  }
  static V Zero() { return _mm512_setzero_ps(); }
  static V Set1(float x) { return _mm512_set1_ps(x); }
  static V Load(const float* p) { return _mm512_loadu_ps(p); }
  static V LoadMasked(Mask m, const float* p) { return _mm512_maskz_loadu_ps(m, p); }
  static void Store(float* p, V x) { _mm512_storeu_ps(p, x); }
  static void StoreMasked(float* p, Mask m, V x) { _mm512_mask_storeu_ps(p, m, x); }
  static V Fmadd(V a, V b, V c) { return _mm512_fmadd_ps(a, b, c); }
  static V Relu(V x) { return _mm512_max_ps(x, _mm512_setzero_ps()); }
  static V WhereGatePositive(V gate, V x) {
    return _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(gate, _mm512_setzero_ps(), _CMP_GT_OQ), x);
  }
  static float ReduceAdd(V x) { return _mm512_reduce_add_ps(x); }
};
#else
// 2 vectors x 6 columns = 12 accumulators of the 16 ymm registers (2 loads of op(A) and one
// broadcast besides). Masked stores are slow on some cores, so only a tile's last, partial row
// vector uses them.
struct Isa {
  using V = __m256;
  using Mask = __m256i;
  static constexpr int kW = 8;
  static constexpr int kMV = 2;
  static Mask FirstRows(int rows) {
    return _mm256_cmpgt_epi32(_mm256_set1_epi32(rows), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  }
  static V Zero() { return _mm256_setzero_ps(); }
  static V Set1(float x) { return _mm256_set1_ps(x); }
  static V Load(const float* p) { return _mm256_loadu_ps(p); }
  static V LoadMasked(Mask m, const float* p) { return _mm256_maskload_ps(p, m); }
  static void Store(float* p, V x) { _mm256_storeu_ps(p, x); }
  static void StoreMasked(float* p, Mask m, V x) { _mm256_maskstore_ps(p, m, x); }
  static V Fmadd(V a, V b, V c) { return _mm256_fmadd_ps(a, b, c); }
  static V Relu(V x) { return _mm256_max_ps(x, _mm256_setzero_ps()); }
  static V WhereGatePositive(V gate, V x) {
    return _mm256_and_ps(_mm256_cmp_ps(gate, _mm256_setzero_ps(), _CMP_GT_OQ), x);
  }
  static float ReduceAdd(V x) {
    __m128 s = _mm_add_ps(_mm256_castps256_ps128(x), _mm256_extractf128_ps(x, 1));
    s = _mm_add_ps(s, _mm_movehl_ps(s, s));
    s = _mm_add_ss(s, _mm_movehdup_ps(s));
    return _mm_cvtss_f32(s);
  }
};
#endif

constexpr int kMV = Isa::kMV;
constexpr int kW = Isa::kW;
constexpr int kMR = kW * kMV;  // rows per full tile (64 with AVX-512, 16 with AVX2)
using V = Isa::V;
using Mask = Isa::Mask;

// Row vector v of a tile of MV vectors: every vector but a masked last one (kMaskLast) is full.
template <int MV, bool kMaskLast>
inline __attribute__((always_inline)) V LoadRows(int v, const float* p, Mask last) {
  return kMaskLast && v == MV - 1 ? Isa::LoadMasked(last, p) : Isa::Load(p);
}
template <int MV, bool kMaskLast>
inline __attribute__((always_inline)) void StoreRows(int v, float* p, Mask last, V x) {
  if (kMaskLast && v == MV - 1) {
    Isa::StoreMasked(p, last, x);
  } else {
    Isa::Store(p, x);
  }
}

template <int MV, int NR, bool kRows, bool kMaskLast>
inline __attribute__((always_inline)) void Tile(int k, const float* __restrict a, int64_t aks,
                                                const float* __restrict b, int64_t bks, float* c,
                                                int64_t ldc, Mask last, bool accumulate,
                                                const GemmEpilogue& epi, int64_t row0,
                                                int64_t col0) {
  // Start from C, from the row bias or from zero.
  V r[MV][NR];
#pragma GCC unroll 16
  for (int v = 0; v < MV; ++v) {
    const V init = epi.row_bias != nullptr
                       ? LoadRows<MV, kMaskLast>(v, epi.row_bias + row0 + kW * v, last)
                       : Isa::Zero();
#pragma GCC unroll 16
    for (int j = 0; j < NR; ++j) {
      r[v][j] = accumulate ? LoadRows<MV, kMaskLast>(v, c + j * ldc + kW * v, last) : init;
    }
  }
  // The k loop: MV vector loads of op(A) and NR broadcasts of op(B) per step.
  const float* col[NR];  // column j of B (when not kRows)
#pragma GCC unroll 16
  for (int j = 0; j < NR; ++j) col[j] = b + (kRows ? j : j * bks);
  for (int p = 0; p < k; ++p) {
    V av[MV];
#pragma GCC unroll 16
    for (int v = 0; v < MV; ++v) av[v] = LoadRows<MV, kMaskLast>(v, a + kW * v, last);
    a += aks;
#pragma GCC unroll 16
    for (int j = 0; j < NR; ++j) {
      const V bv = Isa::Set1(kRows ? b[j] : col[j][p]);
#pragma GCC unroll 16
      for (int v = 0; v < MV; ++v) r[v][j] = Isa::Fmadd(av[v], bv, r[v][j]);
    }
    if (kRows) b += bks;
  }
// Epilogue (ReLU, gate) and store.
#pragma GCC unroll 16
  for (int j = 0; j < NR; ++j) {
#pragma GCC unroll 16
    for (int v = 0; v < MV; ++v) {
      V x = r[v][j];
      if (epi.relu) x = Isa::Relu(x);
      if (epi.gate != nullptr) {
        const V g =
            LoadRows<MV, kMaskLast>(v, epi.gate + (col0 + j) * epi.ldg + row0 + kW * v, last);
        x = Isa::WhereGatePositive(g, x);
      }
      StoreRows<MV, kMaskLast>(v, c + j * ldc + kW * v, last, x);
    }
  }
}

// One row panel (MV vectors of rows) across all n columns.
template <int MV, bool kRows, bool kMaskLast>
void Panel(int n, int k, const float* a, int64_t aks, const float* b, int64_t bks, float* c,
           int64_t ldc, Mask last, bool accumulate, const GemmEpilogue& epi, int64_t row0) {
  const int64_t bstep = kRows ? 1 : bks;  // from column j to j + 1 of op(B)
  int j = 0;
  for (; j + kNR <= n; j += kNR) {
    Tile<MV, kNR, kRows, kMaskLast>(k, a, aks, b + j * bstep, bks, c + j * ldc, ldc, last,
                                    accumulate, epi, row0, j);
  }
  const float* bj = b + j * bstep;
  float* cj = c + j * ldc;
  static_assert(kNR == 6, "the column tail below covers 1 .. 5 columns");
  switch (n - j) {
    case 1:
      Tile<MV, 1, kRows, kMaskLast>(k, a, aks, bj, bks, cj, ldc, last, accumulate, epi, row0, j);
      break;
    case 2:
      Tile<MV, 2, kRows, kMaskLast>(k, a, aks, bj, bks, cj, ldc, last, accumulate, epi, row0, j);
      break;
    case 3:
      Tile<MV, 3, kRows, kMaskLast>(k, a, aks, bj, bks, cj, ldc, last, accumulate, epi, row0, j);
      break;
    case 4:
      Tile<MV, 4, kRows, kMaskLast>(k, a, aks, bj, bks, cj, ldc, last, accumulate, epi, row0, j);
      break;
    case 5:
      Tile<MV, 5, kRows, kMaskLast>(k, a, aks, bj, bks, cj, ldc, last, accumulate, epi, row0, j);
      break;
    default:
      break;
  }
}

// The last rows of a product: mv (1 .. MV) vectors of them, the last one partial when masked;
// MV counts down to mv, so every tail size of either instruction set has its panel.
template <int MV, bool kRows>
void TailPanel(int mv, bool masked, int n, int k, const float* a, int64_t aks, const float* b,
               int64_t bks, float* c, int64_t ldc, Mask last, bool accumulate,
               const GemmEpilogue& epi, int64_t row0) {
  if constexpr (MV > 1) {
    if (mv < MV) {
      return TailPanel<MV - 1, kRows>(mv, masked, n, k, a, aks, b, bks, c, ldc, last, accumulate,
                                      epi, row0);
    }
  }
  if (masked) {
    Panel<MV, kRows, true>(n, k, a, aks, b, bks, c, ldc, last, accumulate, epi, row0);
  } else {
    Panel<MV, kRows, false>(n, k, a, aks, b, bks, c, ldc, last, accumulate, epi, row0);
  }
}

template <bool kRows>
void Tiles(int m, int n, int k, const float* a, int64_t aks, const float* b, int64_t bks, float* c,
           int64_t ldc, bool accumulate, const GemmEpilogue& epi) {
  int i = 0;
  const Mask full = Isa::FirstRows(kW);
  for (; i + kMR <= m; i += kMR) {
    Panel<kMV, kRows, false>(n, k, a + i, aks, b, bks, c + i, ldc, full, accumulate, epi, i);
  }
  if (i == m) return;
  // The last rows: 1 .. kMV vectors (kMV only when the last is partial), the last one masked
  // unless the rows fill it.
  const int rows = m - i, mv = (rows + kW - 1) / kW;
  const bool masked = rows % kW != 0;
  const Mask last = Isa::FirstRows(masked ? rows % kW : kW);
  TailPanel<kMV, kRows>(mv, masked, n, k, a + i, aks, b, bks, c + i, ldc, last, accumulate, epi, i);
}

#if defined(__AVX512F__)
// The kW x kW block at src (leading dimension lds) transposed to dst (leading dimension ldd):
// 16 x 16 through registers.
inline void TransposeBlock(const float* src, int64_t lds, float* dst, int64_t ldd) {
  __m512 r[16], t[16];
  for (int i = 0; i < 16; ++i) r[i] = _mm512_loadu_ps(src + i * lds);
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
  for (int q = 0; q < 16; ++q) _mm512_storeu_ps(dst + q * ldd, r[q]);
}
#else
// The same for 8 x 8 (pairs of lanes interleaved, then pairs of pairs, then the 128-bit halves
// exchanged).
inline void TransposeBlock(const float* src, int64_t lds, float* dst, int64_t ldd) {
  __m256 r[8], t[8];
  for (int i = 0; i < 8; ++i) r[i] = _mm256_loadu_ps(src + i * lds);
  for (int i = 0; i < 4; ++i) {
    t[2 * i] = _mm256_unpacklo_ps(r[2 * i], r[2 * i + 1]);
    t[2 * i + 1] = _mm256_unpackhi_ps(r[2 * i], r[2 * i + 1]);
  }
  for (int i = 0; i < 2; ++i) {
    r[4 * i] = _mm256_shuffle_ps(t[4 * i], t[4 * i + 2], 0x44);
    r[4 * i + 1] = _mm256_shuffle_ps(t[4 * i], t[4 * i + 2], 0xEE);
    r[4 * i + 2] = _mm256_shuffle_ps(t[4 * i + 1], t[4 * i + 3], 0x44);
    r[4 * i + 3] = _mm256_shuffle_ps(t[4 * i + 1], t[4 * i + 3], 0xEE);
  }
  for (int i = 0; i < 4; ++i) {
    t[i] = _mm256_permute2f128_ps(r[i], r[4 + i], 0x20);
    t[i + 4] = _mm256_permute2f128_ps(r[i], r[4 + i], 0x31);
  }
  for (int q = 0; q < 8; ++q) _mm256_storeu_ps(dst + q * ldd, t[q]);
}
#endif

// dst (cols x rows, column-major, leading dimension ldd) = src^T, src rows x cols column-major
// (leading dimension lds): kW x kW blocks through registers, scalar edges.
void Transpose(int rows, int cols, const float* src, int64_t lds, float* dst, int64_t ldd) {
  int c0 = 0;
  for (; c0 + kW <= cols; c0 += kW) {
    int r0 = 0;
    for (; r0 + kW <= rows; r0 += kW)
      TransposeBlock(src + c0 * lds + r0, lds, dst + r0 * ldd + c0, ldd);
    for (; r0 < rows; ++r0) {
      for (int i = 0; i < kW; ++i) dst[r0 * ldd + c0 + i] = src[(c0 + i) * lds + r0];
    }
  }
  for (; c0 < cols; ++c0) {
    for (int r = 0; r < rows; ++r) dst[r * ldd + c0] = src[c0 * lds + r];
  }
}

// m == 1 with op(B) = B (columns contiguous) and op(A)'s single row contiguous: c[j * ldc] =
// [c +] [bias +] dot(a, B(:, j)), summed in kW interleaved lanes then reduced; then the
// epilogue.
void DotRow(int n, int k, const float* a, const float* b, int64_t ldb, float* c, int64_t ldc,
            bool accumulate, const GemmEpilogue& epi) {
  for (int j = 0; j < n; ++j) {
    const float* bj = b + j * ldb;
    V s = Isa::Zero();
    int p = 0;
    for (; p + kW <= k; p += kW) s = Isa::Fmadd(Isa::Load(a + p), Isa::Load(bj + p), s);
    if (p < k) {
      const Mask tail = Isa::FirstRows(k - p);
      s = Isa::Fmadd(Isa::LoadMasked(tail, a + p), Isa::LoadMasked(tail, bj + p), s);
    }
    const float start = accumulate ? c[j * ldc] : epi.row_bias != nullptr ? epi.row_bias[0] : 0.0f;
    float x = start + Isa::ReduceAdd(s);
    if (epi.relu) x = std::max(x, 0.0f);
    if (epi.gate != nullptr && !(epi.gate[j * epi.ldg] > 0.0f)) x = 0.0f;
    c[j * ldc] = x;
  }
}

void GemmSimd(bool trans_a, bool trans_b, int m, int n, int k, const float* a, int lda,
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

#else  // !BRHPO_GEMM_SIMD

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
#if BRHPO_GEMM_SIMD
  GemmSimd(trans_a, trans_b, m, n, k, a, lda, b, ldb, accumulate, c, ldc, ws, epilogue);
#else
  GemmEigen(trans_a, trans_b, m, n, k, a, lda, b, ldb, accumulate, c, ldc, ws, epilogue);
#endif
}

}  // namespace brhpo::detail
