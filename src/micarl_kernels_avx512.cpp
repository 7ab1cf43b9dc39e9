// MicaRL's products at the machine's limit: hand-written AVX-512 kernels for float (the
// portable kernels of micarl_kernels.hpp, on Eigen's packets, are the fallback on machines
// without AVX-512; the build chooses by -march).
//
// Every product of MicaRL has the same shape: a few dozen feature columns x_b (a minibatch, a
// round of the environment copies, a group of stored states), each thousands of floats long,
// read in place from the feature store through pointers, against the columns of one block's
// weights (n + A of them, one per unit and one per action).
//
//   dot_products:        out[b, j] = <x_b, w_j>          forward passes (training, targets, acting)
//   outer_products:      out[:, j] = sum_b g[b, j] x_b    weight gradient
//   outer_products_adam: the same, then Adam's update of those weights from that gradient, while
//                        the gradient is still in registers (it is never written to memory).
//
// Register blocking, for Zen 5's two 512-bit FMA pipes (latency 4: at least 8 independent
// accumulators are needed to keep both busy):
//   dot:   4 states x up to 6 weight columns = 24 accumulators of 16 partial sums; per 16 rows
//          10 loads feed 24 FMAs. Rows go in chunks of kRows (4 KB of each column), so that one
//          chunk of all the columns stays in the second-level cache while every tile reads it.
//   outer: 4 packets (64 rows) x up to 6 columns = 24 accumulators; per state 4 loads and 6
//          broadcasts feed 24 FMAs. The 64 rows of all the states (16 KB for a minibatch) stay in
//          the first-level cache across the column tiles.
// Only the order of summation differs from the plain formulas (tests/test_kernels.cpp compares
// with double-precision references).
#include "micarl_kernels.hpp"

#ifdef MICARL_AVX512_KERNELS
// GCC 12 reports its own AVX-512 reduction intrinsics' "undefined" operands as uninitialized.
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>

#include <algorithm>
#include <cmath>

namespace micarl::kernels {

namespace {

using Index = Eigen::Index;
constexpr Index kRows = 1024;  // rows per chunk of the dot products
constexpr int kStates = 4;     // states per tile (dot)
constexpr int kColumns = 6;    // weight columns per tile (dot and outer)
constexpr int kPackets = 4;    // packets of 16 rows per tile (outer)

inline __mmask16 tail_mask(Index rows) { return static_cast<__mmask16>((1u << rows) - 1u); }

// Keeps a loaded packet in a register: without it GCC folds the load into every FMA that uses
// it (a memory operand each time), which makes the kernels load-bound (28 loads for 24 FMAs
// instead of 10).
inline void in_register(__m512& v) { __asm__("" : "+v"(v)); }

// BB states x JB columns over rows [r0, r1); out[b*sb + j*sj] = (add ? out : 0) + sum.
template <int BB, int JB>
inline void dot_tile(Index r0, Index r1, const float* const* x, const float* w, Index ldw, float* out, Index sb,
                     Index sj, bool add, const float* const* prefetch) {
  __m512 acc[BB][JB];
  for (int i = 0; i < BB; ++i)
    for (int j = 0; j < JB; ++j) acc[i][j] = _mm512_setzero_ps();
  Index r = r0;
  for (; r + 16 <= r1; r += 16) {
    __m512 xv[BB];
    for (int i = 0; i < BB; ++i) xv[i] = _mm512_loadu_ps(x[i] + r);
    if (prefetch)
      for (int i = 0; i < BB; ++i) _mm_prefetch(reinterpret_cast<const char*>(prefetch[i] + r), _MM_HINT_T0);
    for (int j = 0; j < JB; ++j) {
      __m512 wv = _mm512_loadu_ps(w + j * ldw + r);
      in_register(wv);
      for (int i = 0; i < BB; ++i) acc[i][j] = _mm512_fmadd_ps(xv[i], wv, acc[i][j]);
    }
  }
  if (r < r1) {  // the last rows: a masked packet (the other lanes read as zero)
    const __mmask16 k = tail_mask(r1 - r);
    __m512 xv[BB];
    for (int i = 0; i < BB; ++i) xv[i] = _mm512_maskz_loadu_ps(k, x[i] + r);
    for (int j = 0; j < JB; ++j) {
      const __m512 wv = _mm512_maskz_loadu_ps(k, w + j * ldw + r);
      for (int i = 0; i < BB; ++i) acc[i][j] = _mm512_fmadd_ps(xv[i], wv, acc[i][j]);
    }
  }
  for (int i = 0; i < BB; ++i)
    for (int j = 0; j < JB; ++j) {
      const float s = _mm512_reduce_add_ps(acc[i][j]);
      float& o = out[i * sb + j * sj];
      o = add ? o + s : s;
    }
}

template <int BB>
inline void dot_tile_columns(int jb, Index r0, Index r1, const float* const* x, const float* w, Index ldw, float* out,
                             Index sb, Index sj, bool add, const float* const* prefetch) {
  switch (jb) {
    case 6: dot_tile<BB, 6>(r0, r1, x, w, ldw, out, sb, sj, add, prefetch); break;
    case 5: dot_tile<BB, 5>(r0, r1, x, w, ldw, out, sb, sj, add, prefetch); break;
    case 4: dot_tile<BB, 4>(r0, r1, x, w, ldw, out, sb, sj, add, prefetch); break;
    case 3: dot_tile<BB, 3>(r0, r1, x, w, ldw, out, sb, sj, add, prefetch); break;
    case 2: dot_tile<BB, 2>(r0, r1, x, w, ldw, out, sb, sj, add, prefetch); break;
    default: dot_tile<BB, 1>(r0, r1, x, w, ldw, out, sb, sj, add, prefetch); break;
  }
}

// The widths of the column tiles: as even as possible, at most kColumns (52 = 6*7 + 5*2, not
// 6*8 + 4, so no tile is much narrower than the others).
inline int tile_width(int count, int first) {
  const int tiles = (count + kColumns - 1) / kColumns;
  const int base = count / tiles, wider = count % tiles;  // the first `wider` tiles get one more
  const int index = first < wider * (base + 1) ? first / (base + 1) : wider + (first - wider * (base + 1)) / base;
  return index < wider ? base + 1 : base;
}

// The fused update of AdamStep (adam.hpp), on one packet.
inline void adam_packet(const AdamStep& c, __m512 g, float* p, float* m, float* v) {
  const __m512 b1 = _mm512_set1_ps(c.b1), b2 = _mm512_set1_ps(c.b2);
  const __m512 mv = _mm512_add_ps(_mm512_mul_ps(b1, _mm512_loadu_ps(m)), _mm512_mul_ps(_mm512_set1_ps(c.one_minus_b1), g));
  const __m512 vv = _mm512_add_ps(_mm512_mul_ps(b2, _mm512_loadu_ps(v)),
                                  _mm512_mul_ps(_mm512_set1_ps(c.one_minus_b2), _mm512_mul_ps(g, g)));
  const __m512 denom = _mm512_add_ps(_mm512_div_ps(_mm512_sqrt_ps(vv), _mm512_set1_ps(c.sqrt_bc2)), _mm512_set1_ps(c.eps));
  const __m512 update = _mm512_div_ps(_mm512_mul_ps(_mm512_set1_ps(c.step_size), mv), denom);
  _mm512_storeu_ps(m, mv);
  _mm512_storeu_ps(v, vv);
  _mm512_storeu_ps(p, _mm512_sub_ps(_mm512_loadu_ps(p), update));
}

// RP packets of rows x JB columns, summed over the states. Without `kAdam`, out[r + j*ldo] =
// the sum; with it, Adam's step on p (= out), m, v at those places. (No masked packets here: with
// a mask GCC keeps the 24 accumulators in memory and stores them at every state; the rows past
// the last whole packet go through outer_rows_scalar.)
template <int RP, int JB, bool kAdam>
inline void outer_tile(Index r, int count_x, const float* const* x, const float* g, Index ldg, float* out, Index ldo,
                       const AdamStep* adam, float* m, float* v, bool prefetch) {
  __m512 acc[RP][JB];
  for (int i = 0; i < RP; ++i)
    for (int j = 0; j < JB; ++j) acc[i][j] = _mm512_setzero_ps();
  for (int b = 0; b < count_x; ++b) {
    const float* xb = x[b] + r;
    __m512 xv[RP];
    for (int i = 0; i < RP; ++i) xv[i] = _mm512_loadu_ps(xb + 16 * i);
    if (prefetch)  // the next rows of this state, for the next row block
      for (int i = 0; i < RP; ++i) _mm_prefetch(reinterpret_cast<const char*>(xb + 16 * (RP + i)), _MM_HINT_T0);
    for (int j = 0; j < JB; ++j) {
      __m512 gv = _mm512_set1_ps(g[b + j * ldg]);
      in_register(gv);
      for (int i = 0; i < RP; ++i) acc[i][j] = _mm512_fmadd_ps(xv[i], gv, acc[i][j]);
    }
  }
  for (int j = 0; j < JB; ++j)
    for (int i = 0; i < RP; ++i) {
      const Index at = r + 16 * i + j * ldo;
      if constexpr (kAdam)
        adam_packet(*adam, acc[i][j], out + at, m + at, v + at);
      else
        _mm512_storeu_ps(out + at, acc[i][j]);
    }
}

template <int RP, bool kAdam>
inline void outer_tile_columns(int jb, Index r, int count_x, const float* const* x, const float* g, Index ldg,
                               float* out, Index ldo, const AdamStep* adam, float* m, float* v, bool prefetch) {
  switch (jb) {
    case 6: outer_tile<RP, 6, kAdam>(r, count_x, x, g, ldg, out, ldo, adam, m, v, prefetch); break;
    case 5: outer_tile<RP, 5, kAdam>(r, count_x, x, g, ldg, out, ldo, adam, m, v, prefetch); break;
    case 4: outer_tile<RP, 4, kAdam>(r, count_x, x, g, ldg, out, ldo, adam, m, v, prefetch); break;
    case 3: outer_tile<RP, 3, kAdam>(r, count_x, x, g, ldg, out, ldo, adam, m, v, prefetch); break;
    case 2: outer_tile<RP, 2, kAdam>(r, count_x, x, g, ldg, out, ldo, adam, m, v, prefetch); break;
    default: outer_tile<RP, 1, kAdam>(r, count_x, x, g, ldg, out, ldo, adam, m, v, prefetch); break;
  }
}

// Rows [r0, length) one at a time (fewer than 16 of them), with the same update.
void outer_rows_scalar(Index r0, Index length, int count_x, const float* const* x, int count_g, const float* g,
                       Index ldg, float* out, Index ldo, const AdamStep* adam, float* m, float* v) {
  for (int j = 0; j < count_g; ++j)
    for (Index r = r0; r < length; ++r) {
      float s = 0;
      for (int b = 0; b < count_x; ++b) s = std::fma(x[b][r], g[b + j * ldg], s);
      const Index at = r + j * ldo;
      if (!adam) {
        out[at] = s;
        continue;
      }
      const AdamStep& c = *adam;
      m[at] = c.b1 * m[at] + c.one_minus_b1 * s;
      v[at] = c.b2 * v[at] + c.one_minus_b2 * (s * s);
      out[at] -= c.step_size * m[at] / (std::sqrt(v[at]) / c.sqrt_bc2 + c.eps);
    }
}

template <bool kAdam>
void outer(Index length, int count_x, const float* const* x, int count_g, const float* g, Index ldg, float* out,
           Index ldo, const AdamStep* adam, float* m, float* v) {
  const Index whole = length / 16 * 16;
  for (Index r = 0; r < whole; r += 16 * kPackets) {
    const int packets = static_cast<int>(std::min<Index>(kPackets, (whole - r) / 16));
    const bool more = r + 16 * packets < whole;
    for (int j = 0; j < count_g;) {
      const int jb = tile_width(count_g, j);
      const float* gj = g + j * ldg;
      float* oj = out + j * ldo;
      float* mj = kAdam ? m + j * ldo : nullptr;
      float* vj = kAdam ? v + j * ldo : nullptr;
      const bool prefetch = more && j == 0;  // once per row block
      switch (packets) {
        case 4: outer_tile_columns<4, kAdam>(jb, r, count_x, x, gj, ldg, oj, ldo, adam, mj, vj, prefetch); break;
        case 3: outer_tile_columns<3, kAdam>(jb, r, count_x, x, gj, ldg, oj, ldo, adam, mj, vj, prefetch); break;
        case 2: outer_tile_columns<2, kAdam>(jb, r, count_x, x, gj, ldg, oj, ldo, adam, mj, vj, prefetch); break;
        default: outer_tile_columns<1, kAdam>(jb, r, count_x, x, gj, ldg, oj, ldo, adam, mj, vj, prefetch); break;
      }
      j += jb;
    }
  }
  if (whole < length) outer_rows_scalar(whole, length, count_x, x, count_g, g, ldg, out, ldo, adam, m, v);
}

}  // namespace

template <>
void dot_products<float>(Index length, int count_x, const float* const* x, int count_w, const float* w, Index ldw,
                         float* out, Index sb, Index sj, bool prefetch) {
  if (length == 0) {
    for (int b = 0; b < count_x; ++b)
      for (int j = 0; j < count_w; ++j) out[b * sb + j * sj] = 0;
    return;
  }
  for (Index r0 = 0; r0 < length; r0 += kRows) {
    const Index r1 = std::min(length, r0 + kRows);
    const bool add = r0 > 0;
    for (int j = 0; j < count_w;) {
      const int jb = tile_width(count_w, j);
      for (int b = 0; b < count_x; b += kStates) {
        const int bb = std::min(kStates, count_x - b);
        // On the first column tile the states come from memory: fetch the next tile's meanwhile.
        const float* const* ahead = prefetch && j == 0 && b + kStates + bb <= count_x ? x + b + kStates : nullptr;
        const float* const* xb = x + b;
        const float* wj = w + j * ldw;
        float* o = out + b * sb + j * sj;
        switch (bb) {
          case 4: dot_tile_columns<4>(jb, r0, r1, xb, wj, ldw, o, sb, sj, add, ahead); break;
          case 3: dot_tile_columns<3>(jb, r0, r1, xb, wj, ldw, o, sb, sj, add, nullptr); break;
          case 2: dot_tile_columns<2>(jb, r0, r1, xb, wj, ldw, o, sb, sj, add, nullptr); break;
          default: dot_tile_columns<1>(jb, r0, r1, xb, wj, ldw, o, sb, sj, add, nullptr); break;
        }
      }
      j += jb;
    }
  }
}

template <>
void outer_products<float>(Index length, int count_x, const float* const* x, int count_g, const float* g, Index ldg,
                           float* out, Index ldo) {
  outer<false>(length, count_x, x, count_g, g, ldg, out, ldo, nullptr, nullptr, nullptr);
}

void outer_products_adam(Index length, int count_x, const float* const* x, int count_g, const float* g, Index ldg,
                         const AdamStep& step, float* p, float* m, float* v, Index ld) {
  outer<true>(length, count_x, x, count_g, g, ldg, p, ld, &step, m, v);
}

}  // namespace micarl::kernels

#endif  // MICARL_AVX512_KERNELS
