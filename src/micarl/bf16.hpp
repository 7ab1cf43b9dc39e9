// bfloat16 storage for MicaRL's --precision bf16: the upper 16 bits of a float (8 exponent bits,
// 7 mantissa bits), rounded to nearest even as AVX512_BF16's VCVTNEPS2BF16 rounds. Products of
// bf16 inputs accumulate in float (VDPBF16PS), so only the inputs lose precision (relative
// error 2^-9 each); master weights, heads and Adam stay in float.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <cstring>

namespace micarl {

using bf16 = std::uint16_t;

// True when this binary has the bf16 kernels (built for a CPU with AVX512_BF16).
#if defined(__AVX512BF16__) && defined(__AVX512BW__) && !defined(MICARL_PORTABLE_KERNELS)
#define MICARL_BF16_KERNELS 1
constexpr bool kBf16Kernels = true;
#else
constexpr bool kBf16Kernels = false;
#endif

// One value, as VCVTNEPS2BF16 converts it: round to nearest even, NaN kept quiet, and input
// denormals as zero (the instruction treats them so).
inline bf16 to_bf16(float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, 4);
  if ((u & 0x7f800000u) == 0x7f800000u && (u & 0x007fffffu)) return static_cast<bf16>((u >> 16) | 0x40);  // NaN
  if ((u & 0x7f800000u) == 0) u &= 0x80000000u;  // denormal -> signed zero
  u += 0x7fffu + ((u >> 16) & 1u);
  return static_cast<bf16>(u >> 16);
}

inline float from_bf16(bf16 h) {
  const std::uint32_t u = std::uint32_t(h) << 16;
  float x;
  std::memcpy(&x, &u, 4);
  return x;
}

// dst[0..count) = bf16(src[0..count)), with the vector instruction where there is one.
void to_bf16(const float* src, bf16* dst, Eigen::Index count);

}  // namespace micarl
