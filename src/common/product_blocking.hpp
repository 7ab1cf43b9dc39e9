// Eigen's matrix products split their inner dimension into blocks whose depth Eigen computes
// from the first-level data cache it reads from the CPU at run time (computeProductBlockingSizes
// in Eigen/src/Core/products/GeneralBlockPanelKernel.h): each block's partial sums are added to
// the others', so without this a product's rounding, and every column of a run, would depend on
// the machine's L1 size and not only on the binary. pin_product_blocking() fixes the sizes Eigen
// uses, before any product, to those of the machines that made the stored runs: 48 KiB for a build
// with the AVX-512 kernels (the Zen 5 of the paper's runs), 32 KiB for one with the portable kernels
// (the Zen 3 of the fan-in and longer runs). A binary then gives the same bytes on every machine
// that can run it. (Only the L1 size sets a block's depth; the L2 and L3 sizes set the row and
// column blocks, which change no sum, only the speed.)
#pragma once

#include <cstddef>

namespace micarl {

struct ProductBlocking {
  std::ptrdiff_t l1, l2, l3;  // bytes, as Eigen::setCpuCacheSizes takes them
};

// The sizes this build pins.
ProductBlocking pinned_product_blocking();

// Eigen::setCpuCacheSizes(pinned_product_blocking()): called by main before anything else runs.
void pin_product_blocking();
// Whether this process has pinned them (the build info says so, and a test reads it there).
bool product_blocking_pinned();

}  // namespace micarl
