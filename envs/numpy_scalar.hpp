// The few NumPy scalar operations whose rounding differs from the obvious C++ expression.
//
// Gymnasium's step functions run on NumPy float64 scalars (and Python floats). Most operations
// are single IEEE roundings that C++ reproduces as written (with -ffp-contract=off); these are not:
//   x**2   Python's float power and NumPy's scalar power call the C library's pow(x, 2.0), and
//          glibc's pow is not always the correctly rounded x*x (about 1 value in 1 200 differs).
//          Which of the two a Gymnasium expression needs is settled by its reference file.
//   a % b  Python/NumPy floored modulo: fmod, then one period added when the signs differ.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

namespace micarl::numpy {

// pow(x, 2.0) as glibc computes it, without paying for the call in most cases.
//
// glibc's pow is accurate to 0.52 ulp (its documented worst case), so it returns the correctly
// rounded square whenever the exact square lies more than 0.02 ulp away from a rounding
// midpoint. The exact square is hi + lo (fma gives lo exactly); when |lo| <= 0.4 ulp(hi) the
// midpoints are at least 0.1 ulp away and hi = x*x is pow's answer. Otherwise (and near powers
// of two, zero, subnormals and overflow) the real pow is called. The exponent is read from a
// volatile, because the compiler would otherwise fold pow(x, 2.0) into x*x.
inline double power2(double x) {
  const double hi = x * x;
  if (hi > 0x1p-900 && hi < 0x1p+900) {
    std::uint64_t bits;
    std::memcpy(&bits, &hi, sizeof bits);
    if ((bits & 0x000fffffffffffffULL) != 0) {  // not a power of two: both neighbours 1 ulp away
      const std::uint64_t exponent_bits = bits & 0x7ff0000000000000ULL;
      double binade;  // 2^floor(log2(hi))
      std::memcpy(&binade, &exponent_bits, sizeof binade);
      const double lo = std::fma(x, x, -hi);
      if (std::fabs(lo) <= 0.4 * 0x1p-52 * binade) return hi;
    }
  }
  static volatile double two = 2.0;
  return std::pow(x, two);
}

// `a % b` for float64 scalars (npy_remainder, Python's float_rem), b != 0.
inline double remainder(double a, double b) {
  if (b > 0 && a > -b && a < 2 * b) {  // fmod(a, b) is a or a - b, both exact: skip the call
    if (a >= b) return a - b;
    if (a > 0) return a;
    if (a < 0) return a + b;
    return 0.0;  // +0 or -0: copysign(0, b)
  }
  double mod = std::fmod(a, b);
  if (mod != 0) {
    if ((b < 0) != (mod < 0)) mod += b;
  } else {
    mod = std::copysign(0.0, b);
  }
  return mod;
}

}  // namespace micarl::numpy
