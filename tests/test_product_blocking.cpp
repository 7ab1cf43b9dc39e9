// Eigen's product blocks follow the L1 size it is given, and with them a product's rounding: the
// trainer pins that size (src/common/product_blocking.hpp), so that a binary gives the same bytes
// on every machine that can run it, whatever cache the machine reports.
#include <doctest/doctest.h>

#include <Eigen/Core>
#include <cstring>

#include "cli_helpers.hpp"
#include "common/product_blocking.hpp"

using namespace micarl;
using namespace micarl::testing;

namespace {

// A 64 x 2000 by 2000 x 52 float product (depth 2000, as the heads' products over a large feature
// store), its bytes.
Eigen::MatrixXf product_under(std::ptrdiff_t l1, std::ptrdiff_t l2 = 512 * 1024, std::ptrdiff_t l3 = 32 * 1024 * 1024) {
  Eigen::setCpuCacheSizes(l1, l2, l3);
  Eigen::MatrixXf a(64, 2000), b(2000, 52);
  for (int j = 0; j < a.cols(); ++j)
    for (int i = 0; i < a.rows(); ++i) a(i, j) = static_cast<float>(((i * 7919LL + j * 104729LL) % 2003) - 1001) / 997.0f;
  for (int j = 0; j < b.cols(); ++j)
    for (int i = 0; i < b.rows(); ++i) b(i, j) = static_cast<float>(((i * 15485863LL + j * 32452843LL) % 1999) - 999) / 1009.0f;
  Eigen::MatrixXf c = a * b;
  return c;
}

bool same_bytes(const Eigen::MatrixXf& x, const Eigen::MatrixXf& y) {
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), sizeof(float) * x.size()) == 0;
}

}  // namespace

TEST_CASE("a product's bytes follow the L1 size Eigen blocks by, and the pinned size fixes them") {
  // Why the pin is needed: the L1 size of a Zen 3 (32 KiB) and of a Zen 5 (48 KiB) give blocks of
  // other depths, hence other sums of the same product.
  std::ptrdiff_t k = 2000, m = 64, n = 52;
  Eigen::setCpuCacheSizes(32 * 1024, 512 * 1024, 32 * 1024 * 1024);
  Eigen::internal::computeProductBlockingSizes<float, float>(k, m, n, std::ptrdiff_t(1));
  const std::ptrdiff_t depth32 = k;
  k = 2000, m = 64, n = 52;
  Eigen::setCpuCacheSizes(48 * 1024, 512 * 1024, 32 * 1024 * 1024);
  Eigen::internal::computeProductBlockingSizes<float, float>(k, m, n, std::ptrdiff_t(1));
  CHECK(depth32 < 2000);
  CHECK(k != depth32);
  CHECK_FALSE(same_bytes(product_under(32 * 1024), product_under(48 * 1024)));
  // The L2 and L3 sizes change the row and column blocks only: no sum.
  CHECK(same_bytes(product_under(32 * 1024), product_under(32 * 1024, 4 * 1024 * 1024, 256 * 1024 * 1024)));
  CHECK(same_bytes(product_under(48 * 1024), product_under(48 * 1024, 256 * 1024, 8 * 1024 * 1024)));
  // The pin: whatever size was set before, pinning gives this build's sizes and this build's bytes.
  const ProductBlocking pinned = pinned_product_blocking();
  Eigen::setCpuCacheSizes(16 * 1024, 256 * 1024, 8 * 1024 * 1024);
  pin_product_blocking();
  CHECK(Eigen::l1CacheSize() == pinned.l1);
  CHECK(Eigen::l2CacheSize() == pinned.l2);
  CHECK(Eigen::l3CacheSize() == pinned.l3);
#if defined(__AVX512F__) && !defined(MICARL_PORTABLE_KERNELS)
  CHECK(pinned.l1 == 48 * 1024);
#else
  CHECK(pinned.l1 == 32 * 1024);
#endif
  pin_product_blocking();
}

TEST_CASE("the trainer pins the L1 size before anything else and records it in its build info") {
  const std::string out = "build/test_product_blocking.out";
  REQUIRE(run_shell("build/micarl build-info > " + out) == 0);
  CHECK(read_text(out).find("\neigen_l1_cache = " + std::to_string(pinned_product_blocking().l1) + " (pinned)\n") != std::string::npos);
}
