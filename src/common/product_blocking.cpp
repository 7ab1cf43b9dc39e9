#include "common/product_blocking.hpp"

#include <Eigen/Core>

namespace micarl {

ProductBlocking pinned_product_blocking() {
  // The same test as src/micarl/micarl_kernels.hpp's choice of kernels.
#if defined(__AVX512F__) && !defined(MICARL_PORTABLE_KERNELS)
  return {48 * 1024, 1024 * 1024, 32 * 1024 * 1024};
#else
  return {32 * 1024, 512 * 1024, 32 * 1024 * 1024};
#endif
}

namespace {
bool pinned = false;
}

void pin_product_blocking() {
  const ProductBlocking b = pinned_product_blocking();
  Eigen::setCpuCacheSizes(b.l1, b.l2, b.l3);
  pinned = true;
}

bool product_blocking_pinned() { return pinned; }

}  // namespace micarl
