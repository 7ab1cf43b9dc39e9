// MicaRL's matrix kernels, portable version (on Eigen's SIMD packets): the products of training
// when the trainable part is narrow (n + |A| < 24 columns: n = 10 or 20), where a general matrix
// product spends most of its time packing its operands. On machines with AVX-512 the float
// versions are the hand-written kernels of micarl_kernels_avx512.cpp (MICARL_AVX512_KERNELS),
// used for every size; these templates remain for double (the tests' references). Both read the states' feature columns in place, through pointers (the
// minibatch's columns are scattered over the iteration's store, so nothing is gathered), and
// both are register-blocked on Eigen's SIMD packets with fused multiply-adds.
//
//   dot_products:     out[b*sb + j*sj] = <x_b, w_j>                 (block and delta head, forward)
//   outer_products:   out[:, j]        = sum_b g[b + j*ldg] x_b     (their weight gradient)
//
// Vectors have `length` entries; the tail beyond the last full packet is done in scalar code.
#pragma once
#include <Eigen/Core>

#include "optim/adam.hpp"

#if defined(__AVX512F__) && !defined(MICARL_PORTABLE_KERNELS)
#define MICARL_AVX512_KERNELS 1
#endif

namespace micarl::kernels {

// GCC 12 reports the "undefined" operand inside its own AVX-512 reduction intrinsics (which
// Eigen's predux uses) as uninitialized, once per instantiation.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"

namespace detail {

template <class Scalar>
using Packet = typename Eigen::internal::packet_traits<Scalar>::type;
template <class Scalar>
constexpr int kPacket = Eigen::internal::unpacket_traits<Packet<Scalar>>::size;

// BB states x JB weight vectors, accumulated in BB*JB packets over the whole length. When
// `prefetch` is given, the next states' columns are prefetched during the pass (they come from
// main memory; each state is read from there once, then from the cache for the next JB).
template <class Scalar, int BB, int JB>
inline void dot_block(Eigen::Index length, const Scalar* const* x, const Scalar* w, Eigen::Index ldw, Scalar* out,
                      Eigen::Index sb, Eigen::Index sj, const Scalar* const* prefetch) {
  using namespace Eigen::internal;
  using P = Packet<Scalar>;
  constexpr int kP = kPacket<Scalar>;
  P acc[BB][JB];
  for (int i = 0; i < BB; ++i)
    for (int j = 0; j < JB; ++j) acc[i][j] = pset1<P>(Scalar(0));
  Eigen::Index r = 0;
  for (; r + kP <= length; r += kP) {
    P xv[BB];
    for (int i = 0; i < BB; ++i) xv[i] = ploadu<P>(x[i] + r);
    if (prefetch)
      for (int i = 0; i < BB; ++i) __builtin_prefetch(prefetch[i] + r, 0, 3);
    for (int j = 0; j < JB; ++j) {
      const P wv = ploadu<P>(w + j * ldw + r);
      for (int i = 0; i < BB; ++i) acc[i][j] = pmadd(xv[i], wv, acc[i][j]);
    }
  }
  for (int i = 0; i < BB; ++i)
    for (int j = 0; j < JB; ++j) {
      Scalar s = predux(acc[i][j]);
      for (Eigen::Index t = r; t < length; ++t) s += x[i][t] * w[j * ldw + t];
      out[i * sb + j * sj] = s;
    }
}

template <class Scalar, int BB>
inline void dot_row(Eigen::Index length, const Scalar* const* x, int count_w, const Scalar* w, Eigen::Index ldw,
                    Scalar* out, Eigen::Index sb, Eigen::Index sj, const Scalar* const* prefetch) {
  int j = 0;
  for (; j + 6 <= count_w; j += 6, prefetch = nullptr)
    dot_block<Scalar, BB, 6>(length, x, w + j * ldw, ldw, out + j * sj, sb, sj, prefetch);
  const Scalar* wj = w + j * ldw;
  Scalar* oj = out + j * sj;
  switch (count_w - j) {
    case 5: dot_block<Scalar, BB, 5>(length, x, wj, ldw, oj, sb, sj, prefetch); break;
    case 4: dot_block<Scalar, BB, 4>(length, x, wj, ldw, oj, sb, sj, prefetch); break;
    case 3: dot_block<Scalar, BB, 3>(length, x, wj, ldw, oj, sb, sj, prefetch); break;
    case 2: dot_block<Scalar, BB, 2>(length, x, wj, ldw, oj, sb, sj, prefetch); break;
    case 1: dot_block<Scalar, BB, 1>(length, x, wj, ldw, oj, sb, sj, prefetch); break;
    default: break;
  }
}

// RP packets of rows x JB columns of the result, accumulated over the B states.
template <class Scalar, int RP, int JB>
inline void outer_block(Eigen::Index row, int count_x, const Scalar* const* x, const Scalar* g, Eigen::Index ldg,
                        Scalar* out, Eigen::Index ldo) {
  using namespace Eigen::internal;
  using P = Packet<Scalar>;
  constexpr int kP = kPacket<Scalar>;
  P acc[RP][JB];
  for (int i = 0; i < RP; ++i)
    for (int j = 0; j < JB; ++j) acc[i][j] = pset1<P>(Scalar(0));
  for (int b = 0; b < count_x; ++b) {
    P xv[RP];
    for (int i = 0; i < RP; ++i) xv[i] = ploadu<P>(x[b] + row + i * kP);
    for (int j = 0; j < JB; ++j) {
      const P gv = pset1<P>(g[b + j * ldg]);
      for (int i = 0; i < RP; ++i) acc[i][j] = pmadd(xv[i], gv, acc[i][j]);
    }
  }
  for (int i = 0; i < RP; ++i)
    for (int j = 0; j < JB; ++j) pstoreu(out + row + i * kP + j * ldo, acc[i][j]);
}

template <class Scalar, int JB>
inline void outer_columns(Eigen::Index length, int count_x, const Scalar* const* x, const Scalar* g, Eigen::Index ldg,
                          Scalar* out, Eigen::Index ldo) {
  constexpr int kP = kPacket<Scalar>;
  Eigen::Index r = 0;
  for (; r + 2 * kP <= length; r += 2 * kP) outer_block<Scalar, 2, JB>(r, count_x, x, g, ldg, out, ldo);
  for (; r + kP <= length; r += kP) outer_block<Scalar, 1, JB>(r, count_x, x, g, ldg, out, ldo);
  for (; r < length; ++r)
    for (int j = 0; j < JB; ++j) {
      Scalar s = 0;
      for (int b = 0; b < count_x; ++b) s += x[b][r] * g[b + j * ldg];
      out[r + j * ldo] = s;
    }
}

}  // namespace detail

// out[b*sb + j*sj] = sum_r x[b][r] * w[j*ldw + r], b < count_x, j < count_w. With `prefetch`,
// x[b] is prefetched while x[b-4] is read (for a long run of states read from main memory).
template <class Scalar>
void dot_products(Eigen::Index length, int count_x, const Scalar* const* x, int count_w, const Scalar* w,
                  Eigen::Index ldw, Scalar* out, Eigen::Index sb, Eigen::Index sj, bool prefetch = false) {
  int b = 0;
  for (; b + 4 <= count_x; b += 4) {
    const Scalar* const* ahead = prefetch && b + 8 <= count_x ? x + b + 4 : nullptr;
    detail::dot_row<Scalar, 4>(length, x + b, count_w, w, ldw, out + b * sb, sb, sj, ahead);
  }
  switch (count_x - b) {
    case 3: detail::dot_row<Scalar, 3>(length, x + b, count_w, w, ldw, out + b * sb, sb, sj, nullptr); break;
    case 2: detail::dot_row<Scalar, 2>(length, x + b, count_w, w, ldw, out + b * sb, sb, sj, nullptr); break;
    case 1: detail::dot_row<Scalar, 1>(length, x + b, count_w, w, ldw, out + b * sb, sb, sj, nullptr); break;
    default: break;
  }
}

// out[r + j*ldo] = sum_b x[b][r] * g[b + j*ldg], r < length, j < count_g (overwrites out).
template <class Scalar>
void outer_products(Eigen::Index length, int count_x, const Scalar* const* x, int count_g, const Scalar* g,
                    Eigen::Index ldg, Scalar* out, Eigen::Index ldo) {
  int j = 0;
  for (; j + 12 <= count_g; j += 12) detail::outer_columns<Scalar, 12>(length, count_x, x, g + j * ldg, ldg, out + j * ldo, ldo);
  const Scalar* gj = g + j * ldg;
  Scalar* oj = out + j * ldo;
  switch (count_g - j) {
#define MICARL_OUTER_CASE(k) \
  case k: detail::outer_columns<Scalar, k>(length, count_x, x, gj, ldg, oj, ldo); break;
    MICARL_OUTER_CASE(11) MICARL_OUTER_CASE(10) MICARL_OUTER_CASE(9) MICARL_OUTER_CASE(8) MICARL_OUTER_CASE(7)
    MICARL_OUTER_CASE(6) MICARL_OUTER_CASE(5) MICARL_OUTER_CASE(4) MICARL_OUTER_CASE(3) MICARL_OUTER_CASE(2)
    MICARL_OUTER_CASE(1)
#undef MICARL_OUTER_CASE
    default: break;
  }
}

#pragma GCC diagnostic pop

// True when the float products are the hand-written AVX-512 kernels: then they are used for
// every shape, and the weight gradient can be fused with Adam's step (outer_products_adam).
#ifdef MICARL_AVX512_KERNELS
constexpr bool kHandKernels = true;
template <>
void dot_products<float>(Eigen::Index length, int count_x, const float* const* x, int count_w, const float* w,
                         Eigen::Index ldw, float* out, Eigen::Index sb, Eigen::Index sj, bool prefetch);
template <>
void outer_products<float>(Eigen::Index length, int count_x, const float* const* x, int count_g, const float* g,
                           Eigen::Index ldg, float* out, Eigen::Index ldo);
// outer_products into the gradient of the weights p[r + j*ld] (r < length, j < count_g), then
// Adam's step `step` on p with its moments m and v (same layout), the gradient never stored.
void outer_products_adam(Eigen::Index length, int count_x, const float* const* x, int count_g, const float* g,
                         Eigen::Index ldg, const AdamStep& step, float* p, float* m, float* v, Eigen::Index ld);
// A fan-in block's products (a few dozen rows, n units), the units along the vector lanes, so that
// no sum is reduced across lanes: out[b*sb + j*sj] = sum_r x[b][row_r] wr[r*ldw + j], j < count_w,
// over the rows [0, head) and then [first, first + recent) of x[b] in that order (r counts them),
// each sum taken in that order. wr holds the weights row after row (ldw: a multiple of 16, at least
// count_w; zero past count_w).
// With `bias` (count_w values), each sum s becomes act(s + bias[j]) before it is stored (the
// frozen blocks' units in acting): the add as a float add, then Eigen's packet tanh (or max with
// zero) on every lane, the same function of s whatever the state's place in memory.
enum class UnitActivation { tanh, relu };
void unit_products(Eigen::Index head, Eigen::Index first, Eigen::Index recent, int count_x, const float* const* x,
                   int count_w, const float* wr, Eigen::Index ldw, float* out, Eigen::Index sb, Eigen::Index sj,
                   const float* bias = nullptr, UnitActivation activation = UnitActivation::tanh);
// The gradient of those weights, the units along the lanes: out[r + j*ldo] = sum_b x[b][row_r]
// gt[b*ldg + j], j < count_g, r counting the rows as above, each sum taken over the states in
// order (so bit for bit outer_products on each range). gt holds the gradient state after state
// (ldg: a multiple of 16, at least count_g; zero past count_g).
void unit_outer_products(Eigen::Index head, Eigen::Index first, Eigen::Index recent, int count_x,
                         const float* const* x, int count_g, const float* gt, Eigen::Index ldg, float* out,
                         Eigen::Index ldo);
#else
constexpr bool kHandKernels = false;
#endif

}  // namespace micarl::kernels

// ---------------------------------------------------------------------------------------------
// The bf16 products of --precision bf16 (micarl_kernels_avx512.cpp, on CPUs with AVX512_BF16):
// the same products on bf16 columns (the feature store converted once per iteration, the
// trainable weights rounded at every step), accumulated in float by VDPBF16PS.
#include "micarl/bf16.hpp"

namespace micarl::kernels {
#ifdef MICARL_BF16_KERNELS
// out[b*sb + j*sj] = sum_r x[b][r] * w[j*ldw + r], r < length, as floats.
void dot_products_bf16(Eigen::Index length, int count_x, const bf16* const* x, int count_w, const bf16* w,
                       Eigen::Index ldw, float* out, Eigen::Index sb, Eigen::Index sj);
// out[r + j*ldo] = sum_b x[b][r] * bf16(g[b + j*ldg]), r < length. `length` is a multiple of 16
// and every column x[b] is readable (zero) up to the next multiple of 32.
void outer_products_bf16(Eigen::Index length, int count_x, const bf16* const* x, int count_g, const float* g,
                         Eigen::Index ldg, float* out, Eigen::Index ldo);
// The same gradient, then Adam's step on p, m, v (float, leading dimension ld) and the new p
// rounded into p_bf16 (leading dimension ld_bf16).
void outer_products_adam_bf16(Eigen::Index length, int count_x, const bf16* const* x, int count_g, const float* g,
                              Eigen::Index ldg, const AdamStep& step, float* p, float* m, float* v, Eigen::Index ld,
                              bf16* p_bf16, Eigen::Index ld_bf16);
#endif
}  // namespace micarl::kernels
