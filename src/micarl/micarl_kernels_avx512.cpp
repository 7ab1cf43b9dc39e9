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
//          chunk of all the columns stays in the second-level cache while every tile reads it
//          (one tile: whole columns).
//   units: a fan-in block's few dozen rows against its n units, the units along the lanes (no
//          reduction across lanes: the dot kernels' reductions would cost more than their sums).
//   outer: 4 packets (64 rows) x up to 6 columns = 24 accumulators; per state 4 loads and 6
//          broadcasts feed 24 FMAs. The 64 rows of all the states (16 KB for a minibatch) stay in
//          the first-level cache across the column tiles.
// Only the order of summation differs from the plain formulas (tests/test_kernels.cpp compares
// with double-precision references).
#include "micarl/micarl_kernels.hpp"

#ifdef MICARL_AVX512_KERNELS
// GCC 12 reports its own AVX-512 reduction intrinsics' "undefined" operands as uninitialized.
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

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

// Calls f(std::integral_constant<int, K>{}) with K = k, for 1 <= k <= N: a tile's width, known at
// run time, as the compile-time parameter of the kernel template that f instantiates.
template <int N, class F>
inline void with_width(int k, F&& f) {
  if constexpr (N > 1) {
    if (k == N) return f(std::integral_constant<int, N>{});
    return with_width<N - 1>(k, f);
  } else {
    f(std::integral_constant<int, 1>{});
  }
}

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
  with_width<kColumns>(jb, [&](auto j) { dot_tile<BB, decltype(j)::value>(r0, r1, x, w, ldw, out, sb, sj, add, prefetch); });
}

// The rows of a dot product's chunks: `rows` (a chunk of every state stays in cache while each
// column tile reads it), or with a single tile of columns the whole length (nothing is read twice).
inline Index row_chunk(int count_w, Index length, Index rows) { return count_w <= kColumns ? length : rows; }

// The widths of the column tiles: as even as possible, at most kColumns (52 = 6*7 + 5*2, not
// 6*8 + 4, so no tile is much narrower than the others).
inline int tile_width(int count, int first) {
  const int tiles = (count + kColumns - 1) / kColumns;
  const int base = count / tiles, wider = count % tiles;  // the first `wider` tiles get one more
  const int index = first < wider * (base + 1) ? first / (base + 1) : wider + (first - wider * (base + 1)) / base;
  return index < wider ? base + 1 : base;
}

// Narrow products (count_w <= kNarrow weight columns: a fan-in's delta head, A columns over every
// feature, read from memory): each state's whole column in one pass, nothing read twice. The few
// accumulators per state leave registers for more states per tile (8 for one or two columns, 6
// for three), each state's packet is loaded into a register once, and each state prefetches its
// own column kAheadBytes ahead. Every sum is dot_tile's (the same packets in the same order, the
// same reduction): the tile's width only groups the states. Op: the element type's loads and
// multiply-add (FloatOps below; Bf16Ops with the bf16 kernels).
constexpr int kNarrow = 3;
constexpr Index kAheadBytes = 2048;

template <class Op, int BB, int JB>
inline void narrow_tile(Index length, const typename Op::T* const* x, const typename Op::T* w, Index ldw, float* out,
                        Index sb, Index sj, bool prefetch) {
  using V = typename Op::V;
  constexpr Index lanes = Op::kValues, ahead = kAheadBytes / sizeof(typename Op::T);
  __m512 acc[BB][JB];
  for (int i = 0; i < BB; ++i)
    for (int j = 0; j < JB; ++j) acc[i][j] = _mm512_setzero_ps();
  Index r = 0;
  for (; r + lanes <= length; r += lanes) {
    V xv[BB];
    for (int i = 0; i < BB; ++i) {
      xv[i] = Op::load(x[i] + r);
      Op::keep(xv[i]);
    }
    if (prefetch)
      for (int i = 0; i < BB; ++i) _mm_prefetch(reinterpret_cast<const char*>(x[i] + r + ahead), _MM_HINT_T0);
    for (int j = 0; j < JB; ++j) {
      V wv = Op::load(w + j * ldw + r);
      Op::keep(wv);
      for (int i = 0; i < BB; ++i) acc[i][j] = Op::madd(acc[i][j], xv[i], wv);
    }
  }
  if (r < length) {  // the last rows: a masked register (the other lanes read as zero)
    V xv[BB];
    for (int i = 0; i < BB; ++i) xv[i] = Op::load_first(x[i] + r, length - r);
    for (int j = 0; j < JB; ++j) {
      const V wv = Op::load_first(w + j * ldw + r, length - r);
      for (int i = 0; i < BB; ++i) acc[i][j] = Op::madd(acc[i][j], xv[i], wv);
    }
  }
  for (int i = 0; i < BB; ++i)
    for (int j = 0; j < JB; ++j) out[i * sb + j * sj] = _mm512_reduce_add_ps(acc[i][j]);
}

template <class Op>
void narrow_products(Index length, int count_x, const typename Op::T* const* x, int count_w, const typename Op::T* w,
                     Index ldw, float* out, Index sb, Index sj, bool prefetch) {
  const int per_tile = count_w <= 2 ? 8 : 6;
  with_width<kNarrow>(count_w, [&](auto jt) {
    for (int b = 0; b < count_x; b += per_tile)
      with_width<8>(std::min(per_tile, count_x - b), [&](auto bt) {
        narrow_tile<Op, decltype(bt)::value, decltype(jt)::value>(length, x + b, w, ldw, out + b * sb, sb, sj, prefetch);
      });
  });
}

struct FloatOps {
  using T = float;
  using V = __m512;
  static constexpr Index kValues = 16;
  static V load(const float* p) { return _mm512_loadu_ps(p); }
  static V load_first(const float* p, Index count) { return _mm512_maskz_loadu_ps(tail_mask(count), p); }
  static void keep(V& v) { in_register(v); }
  static __m512 madd(__m512 acc, V x, V w) { return _mm512_fmadd_ps(x, w, acc); }
};

// The fused update of AdamStep (adam.hpp), on one packet.
inline __m512 adam_packet(const AdamStep& c, __m512 g, float* p, float* m, float* v) {
  const __m512 b1 = _mm512_set1_ps(c.b1), b2 = _mm512_set1_ps(c.b2);
  const __m512 mv = _mm512_add_ps(_mm512_mul_ps(b1, _mm512_loadu_ps(m)), _mm512_mul_ps(_mm512_set1_ps(c.one_minus_b1), g));
  const __m512 vv = _mm512_add_ps(_mm512_mul_ps(b2, _mm512_loadu_ps(v)),
                                  _mm512_mul_ps(_mm512_set1_ps(c.one_minus_b2), _mm512_mul_ps(g, g)));
  const __m512 denom = _mm512_add_ps(_mm512_div_ps(_mm512_sqrt_ps(vv), _mm512_set1_ps(c.sqrt_bc2)), _mm512_set1_ps(c.eps));
  const __m512 update = _mm512_div_ps(_mm512_mul_ps(_mm512_set1_ps(c.step_size), mv), denom);
  const __m512 pv = _mm512_sub_ps(_mm512_loadu_ps(p), update);
  _mm512_storeu_ps(m, mv);
  _mm512_storeu_ps(v, vv);
  _mm512_storeu_ps(p, pv);
  return pv;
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
  with_width<kColumns>(jb, [&](auto j) {
    outer_tile<RP, decltype(j)::value, kAdam>(r, count_x, x, g, ldg, out, ldo, adam, m, v, prefetch);
  });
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
      adam->apply(out[at], m[at], v[at], s);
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
  // A fan-in's delta head (no stored run has such a product on these kernels: the full cascade's
  // have n + A >= 12 columns).
  if (count_w <= kNarrow) return narrow_products<FloatOps>(length, count_x, x, count_w, w, ldw, out, sb, sj, prefetch);
  const Index chunk = row_chunk(count_w, length, kRows);
  for (Index r0 = 0; r0 < length; r0 += chunk) {
    const Index r1 = std::min(length, r0 + chunk);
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
        with_width<kStates>(bb, [&](auto bt) {
          dot_tile_columns<decltype(bt)::value>(jb, r0, r1, xb, wj, ldw, o, sb, sj, add, ahead);
        });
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

// ---------------------------------------------------------------------------------------------
// unit_products: BB states x P packets of 16 units, one broadcast of x[b][row] per state and row
// against the row's P packets of weights; the rows in order, so each sum is sequential.
namespace {

template <int BB, int P>
inline void unit_tile(Index head, Index first, Index recent, const float* const* x, int units, const float* wr,
                      Index ldw, float* out, Index sb, Index sj, const float* bias, UnitActivation activation) {
  __m512 acc[BB][P];
  for (int i = 0; i < BB; ++i)
    for (int p = 0; p < P; ++p) acc[i][p] = _mm512_setzero_ps();
  // The rows [0, head), then [first, first + recent). (A lambda capturing the accumulators, or
  // in_register on the weights' packets, makes GCC keep them in memory; here the weights are
  // better as the FMAs' memory operands, from the first-level cache.)
  const float* w = wr;
  for (int range = 0; range < 2; ++range) {
    const Index from = range == 0 ? 0 : first, count = range == 0 ? head : recent;
    const float* xr[BB];
    for (int i = 0; i < BB; ++i) xr[i] = x[i] + from;
    for (Index r = 0; r < count; ++r, w += ldw) {
      __m512 wv[P];
      for (int p = 0; p < P; ++p) wv[p] = _mm512_loadu_ps(w + 16 * p);
      for (int i = 0; i < BB; ++i) {
        const __m512 xv = _mm512_set1_ps(xr[i][r]);
        for (int p = 0; p < P; ++p) acc[i][p] = _mm512_fmadd_ps(xv, wv[p], acc[i][p]);
      }
    }
  }
  if (bias) {  // act(sum + bias), on whole packets
    __m512 b[P];
    for (int p = 0; p < P; ++p) {
      const int count = std::min(16, units - 16 * p);
      b[p] = count > 0 ? _mm512_maskz_loadu_ps(tail_mask(count), bias + 16 * p) : _mm512_setzero_ps();
    }
    for (int i = 0; i < BB; ++i)
      for (int p = 0; p < P; ++p) {
        const __m512 u = _mm512_add_ps(acc[i][p], b[p]);
        acc[i][p] = activation == UnitActivation::tanh ? Eigen::internal::ptanh(u)
                                                        : Eigen::internal::pmax(u, _mm512_setzero_ps());
      }
  }
  for (int i = 0; i < BB; ++i)
    for (int p = 0; p < P; ++p) {
      const int from = 16 * p, count = std::min(16, units - from);
      if (count <= 0) continue;  // (not break: the loops must unroll)
      if (sj == 1) {
        _mm512_mask_storeu_ps(out + i * sb + from, tail_mask(count), acc[i][p]);
      } else {
        alignas(64) float lanes[16];
        _mm512_store_ps(lanes, acc[i][p]);
        for (int j = 0; j < count; ++j) out[i * sb + (from + j) * sj] = lanes[j];
      }
    }
}

}  // namespace

void unit_products(Index head, Index first, Index recent, int count_x, const float* const* x, int count_w,
                   const float* wr, Index ldw, float* out, Index sb, Index sj, const float* bias,
                   UnitActivation activation) {
  // Up to 4 packets (64 units) per pass over the rows; wider blocks in several passes.
  for (int j = 0; j < count_w; j += 64) {
    const int units = std::min(64, count_w - j), packets = (units + 15) / 16;
    const float* w = wr + j;
    const float* bj = bias ? bias + j : nullptr;
    float* o = out + j * sj;
    with_width<4>(packets, [&](auto pt) {
      for (int b = 0; b < count_x; b += kStates)
        with_width<kStates>(std::min(kStates, count_x - b), [&](auto bt) {
          unit_tile<decltype(bt)::value, decltype(pt)::value>(head, first, recent, x + b, units, w, ldw, o + b * sb, sb,
                                                              sj, bj, activation);
        });
    });
  }
}

// ---------------------------------------------------------------------------------------------
// unit_outer_products: a fan-in block's weight gradient with the units along the lanes, RB rows
// x P packets of 16 units: per state, P packets of its gradient against one broadcast of its
// value in each of the RB rows; the states in order, so each sum is the sequential one.
namespace {

template <int RB, int P>
inline void unit_outer_tile(const Index* rows, int count_x, const float* const* x, int units, const float* gt,
                            Index ldg, float* out, Index ldo) {
  __m512 acc[RB][P];
  for (int i = 0; i < RB; ++i)
    for (int p = 0; p < P; ++p) acc[i][p] = _mm512_setzero_ps();
  for (int b = 0; b < count_x; ++b, gt += ldg) {
    __m512 gv[P];
    for (int p = 0; p < P; ++p) gv[p] = _mm512_loadu_ps(gt + 16 * p);
    for (int i = 0; i < RB; ++i) {
      const __m512 xv = _mm512_set1_ps(x[b][rows[i]]);
      for (int p = 0; p < P; ++p) acc[i][p] = _mm512_fmadd_ps(xv, gv[p], acc[i][p]);
    }
  }
  for (int i = 0; i < RB; ++i)
    for (int p = 0; p < P; ++p) {
      const int from = 16 * p, count = std::min(16, units - from);
      if (count <= 0) continue;  // (not break: the loops must unroll)
      alignas(64) float lanes[16];
      _mm512_store_ps(lanes, acc[i][p]);
      for (int j = 0; j < count; ++j) out[i + (from + j) * ldo] = lanes[j];
    }
}

}  // namespace

void unit_outer_products(Index head, Index first, Index recent, int count_x, const float* const* x, int count_g,
                         const float* gt, Index ldg, float* out, Index ldo) {
  constexpr int kRowsPerTile = 4;
  const Index length = head + recent;
  Index rows[kRowsPerTile];
  for (int j = 0; j < count_g; j += 64) {  // up to 4 packets (64 units) per pass, as unit_products
    const int units = std::min(64, count_g - j), packets = (units + 15) / 16;
    for (Index r = 0; r < length; r += kRowsPerTile) {
      const int rb = static_cast<int>(std::min<Index>(kRowsPerTile, length - r));
      for (int i = 0; i < rb; ++i) rows[i] = r + i < head ? r + i : first + (r + i - head);  // x's row of r + i
      with_width<kRowsPerTile>(rb, [&](auto rt) {
        with_width<4>(packets, [&](auto pt) {
          unit_outer_tile<decltype(rt)::value, decltype(pt)::value>(rows, count_x, x, units, gt + j, ldg,
                                                                   out + r + j * ldo, ldo);
        });
      });
    }
  }
}

#ifdef MICARL_BF16_KERNELS
// ---------------------------------------------------------------------------------------------
// bf16 inputs, float accumulation: VDPBF16PS adds, in each of its 16 float lanes, the products of
// two adjacent bf16 pairs (32 bf16 values per register).
//   dot:   the pairs run along the rows (32 rows per step), as in the float kernel.
//   outer: the sum runs over the states, so the pairs are two states' values of the same row:
//          two columns interleaved (VPUNPCKLWD/HWD, within 128-bit lanes), against broadcast
//          pairs of the gradient. The lanes then hold rows in the order 0-3, 8-11, ... (low) and
//          4-7, 12-15, ... (high); two permutes restore the row order before the update.
namespace {

constexpr Index kRowsBf16 = 2048;  // rows per chunk (4 KB of each column, as for float)

inline __m512bh as_bh(__m512i v) { return reinterpret_cast<__m512bh&>(v); }
inline void in_register(__m512i& v) { __asm__("" : "+v"(v)); }
inline __mmask32 tail_mask32(Index values) { return static_cast<__mmask32>((std::uint64_t(1) << values) - 1); }

struct Bf16Ops {  // for narrow_products: 32 bf16 values per register, pairs summed by VDPBF16PS
  using T = bf16;
  using V = __m512i;
  static constexpr Index kValues = 32;
  static V load(const bf16* p) { return _mm512_loadu_si512(p); }
  static V load_first(const bf16* p, Index count) {
    return _mm512_maskz_loadu_epi16(tail_mask32(count), p);
  }
  static void keep(V& v) { in_register(v); }
  static __m512 madd(__m512 acc, V x, V w) { return _mm512_dpbf16_ps(acc, as_bh(x), as_bh(w)); }
};

template <int BB, int JB>
inline void dot_tile_bf16(Index r0, Index r1, const bf16* const* x, const bf16* w, Index ldw, float* out, Index sb,
                          Index sj, bool add, const bf16* const* prefetch) {
  __m512 acc[BB][JB];
  for (int i = 0; i < BB; ++i)
    for (int j = 0; j < JB; ++j) acc[i][j] = _mm512_setzero_ps();
  Index r = r0;
  for (; r + 32 <= r1; r += 32) {
    __m512i xv[BB];
    for (int i = 0; i < BB; ++i) xv[i] = _mm512_loadu_si512(x[i] + r);
    if (prefetch)
      for (int i = 0; i < BB; ++i) _mm_prefetch(reinterpret_cast<const char*>(prefetch[i] + r), _MM_HINT_T0);
    for (int j = 0; j < JB; ++j) {
      __m512i wv = _mm512_loadu_si512(w + j * ldw + r);
      in_register(wv);
      for (int i = 0; i < BB; ++i) acc[i][j] = _mm512_dpbf16_ps(acc[i][j], as_bh(xv[i]), as_bh(wv));
    }
  }
  if (r < r1) {
    const __mmask32 k = tail_mask32(r1 - r);
    __m512i xv[BB];
    for (int i = 0; i < BB; ++i) xv[i] = _mm512_maskz_loadu_epi16(k, x[i] + r);
    for (int j = 0; j < JB; ++j) {
      const __m512i wv = _mm512_maskz_loadu_epi16(k, w + j * ldw + r);
      for (int i = 0; i < BB; ++i) acc[i][j] = _mm512_dpbf16_ps(acc[i][j], as_bh(xv[i]), as_bh(wv));
    }
  }
  for (int i = 0; i < BB; ++i)
    for (int j = 0; j < JB; ++j) {
      const float sum = _mm512_reduce_add_ps(acc[i][j]);
      float& o = out[i * sb + j * sj];
      o = add ? o + sum : sum;
    }
}

template <int BB>
inline void dot_tile_bf16_columns(int jb, Index r0, Index r1, const bf16* const* x, const bf16* w, Index ldw,
                                  float* out, Index sb, Index sj, bool add, const bf16* const* prefetch) {
  with_width<kColumns>(jb, [&](auto j) { dot_tile_bf16<BB, decltype(j)::value>(r0, r1, x, w, ldw, out, sb, sj, add, prefetch); });
}

// RV registers of 32 rows (RV = 1 or 2) x JB columns, summed over the pairs of states.
// `pairs[q + j*ldp]` holds (bf16(g[2q, j]), bf16(g[2q+1, j])); x2[2q], x2[2q+1] are the states.
template <int RV, int JB, bool kAdam>
inline void outer_tile_bf16(Index r, Index length, int count_pairs, const bf16* const* x2, const std::uint32_t* pairs,
                            Index ldp, float* out, Index ldo, const AdamStep* adam, float* m, float* v, bf16* pb,
                            Index ldb, bool prefetch) {
  __m512 acc[2 * RV][JB];
  for (int i = 0; i < 2 * RV; ++i)
    for (int j = 0; j < JB; ++j) acc[i][j] = _mm512_setzero_ps();
  for (int q = 0; q < count_pairs; ++q) {
    const bf16* xa = x2[2 * q] + r;
    const bf16* xb = x2[2 * q + 1] + r;
    __m512i xv[2 * RV];
    if (prefetch)  // the next rows of these two states, for the next row block
      for (int u = 0; u < RV; ++u) {
        _mm_prefetch(reinterpret_cast<const char*>(xa + 32 * (RV + u)), _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(xb + 32 * (RV + u)), _MM_HINT_T0);
      }
    for (int u = 0; u < RV; ++u) {
      const __m512i a = _mm512_loadu_si512(xa + 32 * u), b = _mm512_loadu_si512(xb + 32 * u);
      xv[2 * u] = _mm512_unpacklo_epi16(a, b);      // rows 0-3, 8-11, 16-19, 24-27 of the 32
      xv[2 * u + 1] = _mm512_unpackhi_epi16(a, b);  // rows 4-7, 12-15, 20-23, 28-31
    }
    for (int j = 0; j < JB; ++j) {
      __m512i gv = _mm512_set1_epi32(static_cast<int>(pairs[q + j * ldp]));
      in_register(gv);
      for (int i = 0; i < 2 * RV; ++i) acc[i][j] = _mm512_dpbf16_ps(acc[i][j], as_bh(xv[i]), as_bh(gv));
    }
  }
  const __m512i first = _mm512_setr_epi32(0, 1, 2, 3, 16, 17, 18, 19, 4, 5, 6, 7, 20, 21, 22, 23);
  const __m512i second = _mm512_setr_epi32(8, 9, 10, 11, 24, 25, 26, 27, 12, 13, 14, 15, 28, 29, 30, 31);
  for (int j = 0; j < JB; ++j)
    for (int u = 0; u < RV; ++u)
      for (int h = 0; h < 2; ++h) {
        const Index row = r + 32 * u + 16 * h;
        if (row >= length) continue;  // the last 16 rows of a 32-row register, past the end
        const __m512 g = _mm512_permutex2var_ps(acc[2 * u][j], h == 0 ? first : second, acc[2 * u + 1][j]);
        const Index at = row + j * ldo;
        if constexpr (kAdam) {
          const __m256bh p = _mm512_cvtneps_pbh(adam_packet(*adam, g, out + at, m + at, v + at));
          _mm256_storeu_si256(reinterpret_cast<__m256i*>(pb + row + j * ldb), reinterpret_cast<const __m256i&>(p));
        } else {
          _mm512_storeu_ps(out + at, g);
        }
      }
}

template <int RV, bool kAdam>
inline void outer_tile_bf16_columns(int jb, Index r, Index length, int count_pairs, const bf16* const* x2,
                                    const std::uint32_t* pairs, Index ldp, float* out, Index ldo, const AdamStep* adam,
                                    float* m, float* v, bf16* pb, Index ldb, bool prefetch) {
  with_width<kColumns>(jb, [&](auto j) {
    outer_tile_bf16<RV, decltype(j)::value, kAdam>(r, length, count_pairs, x2, pairs, ldp, out, ldo, adam, m, v, pb, ldb, prefetch);
  });
}

template <bool kAdam>
void outer_bf16(Index length, int count_x, const bf16* const* x, int count_g, const float* g, Index ldg, float* out,
                Index ldo, const AdamStep* adam, float* m, float* v, bf16* pb, Index ldb) {
  // The states in pairs (an odd last one with a zero column), the gradient as bf16 pairs.
  thread_local std::vector<const bf16*> x2;
  thread_local std::vector<std::uint32_t> pairs;
  thread_local std::vector<bf16> zero;
  const int count_pairs = (count_x + 1) / 2;
  x2.assign(x, x + count_x);
  if (count_x % 2) {
    zero.assign(static_cast<std::size_t>((length + 31) / 32 * 32), 0);
    x2.push_back(zero.data());
  }
  pairs.resize(static_cast<std::size_t>(count_pairs) * count_g);
  for (int j = 0; j < count_g; ++j)
    for (int q = 0; q < count_pairs; ++q) {
      const bf16 lo = to_bf16(g[2 * q + j * ldg]);
      const bf16 hi = 2 * q + 1 < count_x ? to_bf16(g[2 * q + 1 + j * ldg]) : bf16(0);
      pairs[q + std::size_t(j) * count_pairs] = std::uint32_t(lo) | (std::uint32_t(hi) << 16);
    }
  for (Index r = 0; r < length; r += 64) {
    const bool two = r + 32 < length;
    const bool more = r + 64 < length;
    for (int j = 0; j < count_g;) {
      const int jb = tile_width(count_g, j);
      const std::uint32_t* pj = pairs.data() + std::size_t(j) * count_pairs;
      float* oj = out + j * ldo;
      float* mj = kAdam ? m + j * ldo : nullptr;
      float* vj = kAdam ? v + j * ldo : nullptr;
      bf16* bj = kAdam ? pb + j * ldb : nullptr;
      const bool prefetch = more && j == 0;  // once per row block
      if (two)
        outer_tile_bf16_columns<2, kAdam>(jb, r, length, count_pairs, x2.data(), pj, count_pairs, oj, ldo, adam, mj, vj, bj, ldb, prefetch);
      else
        outer_tile_bf16_columns<1, kAdam>(jb, r, length, count_pairs, x2.data(), pj, count_pairs, oj, ldo, adam, mj, vj, bj, ldb, prefetch);
      j += jb;
    }
  }
}

}  // namespace

void dot_products_bf16(Index length, int count_x, const bf16* const* x, int count_w, const bf16* w, Index ldw,
                       float* out, Index sb, Index sj) {
  if (length == 0) {
    for (int b = 0; b < count_x; ++b)
      for (int j = 0; j < count_w; ++j) out[b * sb + j * sj] = 0;
    return;
  }
  if (count_w <= kNarrow) return narrow_products<Bf16Ops>(length, count_x, x, count_w, w, ldw, out, sb, sj, true);
  const Index chunk = row_chunk(count_w, length, kRowsBf16);
  for (Index r0 = 0; r0 < length; r0 += chunk) {
    const Index r1 = std::min(length, r0 + chunk);
    const bool add = r0 > 0;
    for (int j = 0; j < count_w;) {
      const int jb = tile_width(count_w, j);
      for (int b = 0; b < count_x; b += kStates) {
        const int bb = std::min(kStates, count_x - b);
        // On the first column tile the states come from memory: fetch the next tile's meanwhile.
        const bf16* const* ahead = j == 0 && b + kStates + bb <= count_x ? x + b + kStates : nullptr;
        const bf16* const* xb = x + b;
        const bf16* wj = w + j * ldw;
        float* o = out + b * sb + j * sj;
        with_width<kStates>(bb, [&](auto bt) {
          dot_tile_bf16_columns<decltype(bt)::value>(jb, r0, r1, xb, wj, ldw, o, sb, sj, add, ahead);
        });
      }
      j += jb;
    }
  }
}

void outer_products_bf16(Index length, int count_x, const bf16* const* x, int count_g, const float* g, Index ldg,
                         float* out, Index ldo) {
  outer_bf16<false>(length, count_x, x, count_g, g, ldg, out, ldo, nullptr, nullptr, nullptr, nullptr, 0);
}

void outer_products_adam_bf16(Index length, int count_x, const bf16* const* x, int count_g, const float* g, Index ldg,
                              const AdamStep& step, float* p, float* m, float* v, Index ld, bf16* p_bf16,
                              Index ld_bf16) {
  outer_bf16<true>(length, count_x, x, count_g, g, ldg, p, ld, &step, m, v, p_bf16, ld_bf16);
}
#endif  // MICARL_BF16_KERNELS

}  // namespace micarl::kernels

#endif  // MICARL_AVX512_KERNELS

namespace micarl {

void to_bf16(const float* src, bf16* dst, Eigen::Index count) {
  Eigen::Index i = 0;
#ifdef MICARL_BF16_KERNELS
  for (; i + 16 <= count; i += 16) {
    const __m256bh h = _mm512_cvtneps_pbh(_mm512_loadu_ps(src + i));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + i), reinterpret_cast<const __m256i&>(h));
  }
#endif
  for (; i < count; ++i) dst[i] = to_bf16(src[i]);
}

}  // namespace micarl
