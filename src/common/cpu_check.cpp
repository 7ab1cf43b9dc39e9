#include "common/cpu_check.hpp"

#include <unistd.h>

namespace micarl {

#if defined(__x86_64__)
// Code that must run on any x86-64 CPU: the check itself, compiled for the baseline instruction
// set whatever -march the rest of the build uses (so that it never executes what it tests for).
#define MICARL_BASELINE __attribute__((target("arch=x86-64")))
#define MICARL_FEATURE(name) \
  CpuFeature { name, []() MICARL_BASELINE { return __builtin_cpu_supports(name) != 0; } }

namespace {

// Every extension that -march can enable and __builtin_cpu_supports can test (GCC 12), kept when
// this build may use it.
constexpr CpuFeature kUsed[] = {
#ifdef __SSE3__
    MICARL_FEATURE("sse3"),
#endif
#ifdef __SSSE3__
    MICARL_FEATURE("ssse3"),
#endif
#ifdef __SSE4_1__
    MICARL_FEATURE("sse4.1"),
#endif
#ifdef __SSE4_2__
    MICARL_FEATURE("sse4.2"),
#endif
#ifdef __POPCNT__
    MICARL_FEATURE("popcnt"),
#endif
#ifdef __AES__
    MICARL_FEATURE("aes"),
#endif
#ifdef __PCLMUL__
    MICARL_FEATURE("pclmul"),
#endif
#ifdef __AVX__
    MICARL_FEATURE("avx"),
#endif
#ifdef __F16C__
    MICARL_FEATURE("f16c"),
#endif
#ifdef __FMA__
    MICARL_FEATURE("fma"),
#endif
#ifdef __AVX2__
    MICARL_FEATURE("avx2"),
#endif
#ifdef __BMI__
    MICARL_FEATURE("bmi"),
#endif
#ifdef __BMI2__
    MICARL_FEATURE("bmi2"),
#endif
#ifdef __LZCNT__
    MICARL_FEATURE("lzcnt"),
#endif
#ifdef __MOVBE__
    MICARL_FEATURE("movbe"),
#endif
#ifdef __ADX__
    MICARL_FEATURE("adx"),
#endif
#ifdef __SHA__
    MICARL_FEATURE("sha"),
#endif
#ifdef __GFNI__
    MICARL_FEATURE("gfni"),
#endif
#ifdef __VAES__
    MICARL_FEATURE("vaes"),
#endif
#ifdef __VPCLMULQDQ__
    MICARL_FEATURE("vpclmulqdq"),
#endif
#ifdef __AVX512F__
    MICARL_FEATURE("avx512f"),
#endif
#ifdef __AVX512CD__
    MICARL_FEATURE("avx512cd"),
#endif
#ifdef __AVX512VL__
    MICARL_FEATURE("avx512vl"),
#endif
#ifdef __AVX512BW__
    MICARL_FEATURE("avx512bw"),
#endif
#ifdef __AVX512DQ__
    MICARL_FEATURE("avx512dq"),
#endif
#ifdef __AVX512IFMA__
    MICARL_FEATURE("avx512ifma"),
#endif
#ifdef __AVX512VBMI__
    MICARL_FEATURE("avx512vbmi"),
#endif
#ifdef __AVX512VBMI2__
    MICARL_FEATURE("avx512vbmi2"),
#endif
#ifdef __AVX512VNNI__
    MICARL_FEATURE("avx512vnni"),
#endif
#ifdef __AVX512BITALG__
    MICARL_FEATURE("avx512bitalg"),
#endif
#ifdef __AVX512VPOPCNTDQ__
    MICARL_FEATURE("avx512vpopcntdq"),
#endif
#ifdef __AVX512BF16__
    MICARL_FEATURE("avx512bf16"),
#endif
#ifdef __AVX512VP2INTERSECT__
    MICARL_FEATURE("avx512vp2intersect"),
#endif
#ifdef __AVX512FP16__
    MICARL_FEATURE("avx512fp16"),
#endif
#ifdef __AMX_TILE__
    MICARL_FEATURE("amx-tile"),
#endif
    CpuFeature{nullptr, nullptr}};  // so that the array is never empty

}  // namespace

MICARL_BASELINE const CpuFeature* cpu_features_used(std::size_t& count) {
  count = sizeof kUsed / sizeof kUsed[0] - 1;
  return kUsed;
}

MICARL_BASELINE std::size_t missing_cpu_features(const CpuFeature* features, std::size_t count, const char** missing,
                                                 std::size_t capacity) {
  __builtin_cpu_init();  // needed here: the check runs before the constructor that would call it
  std::size_t n = 0;
  for (std::size_t i = 0; i < count; ++i)
    if (!features[i].present() && n < capacity) missing[n++] = features[i].name;
  return n;
}

#else  // another architecture: nothing to check
#define MICARL_BASELINE

const CpuFeature* cpu_features_used(std::size_t& count) {
  static const CpuFeature none{nullptr, nullptr};
  count = 0;
  return &none;
}

std::size_t missing_cpu_features(const CpuFeature*, std::size_t, const char**, std::size_t) { return 0; }
#endif

namespace {

// Appends `text` to out[0..size) at `used` (cut short at the end); returns the new length.
MICARL_BASELINE std::size_t append(char* out, std::size_t size, std::size_t used, const char* text) {
  while (*text && used + 1 < size) out[used++] = *text++;
  if (size) out[used < size ? used : size - 1] = '\0';
  return used;
}

}  // namespace

MICARL_BASELINE std::size_t unsupported_cpu_message(const char* const* missing, std::size_t missing_count,
                                                    const CpuFeature* features, std::size_t count, char* out,
                                                    std::size_t size) {
  std::size_t n = append(out, size, 0, "micarl: this CPU lacks");
  for (std::size_t i = 0; i < missing_count; ++i) n = append(out, size, append(out, size, n, " "), missing[i]);
  n = append(out, size, n, ", which this binary was built to use (it needs");
  for (std::size_t i = 0; i < count; ++i) n = append(out, size, append(out, size, n, " "), features[i].name);
  n = append(out, size, n, "): build it on this machine (make), or for an instruction set that every machine "
                           "running it has (make ARCH=x86-64-v3, say)\n");
  return n;
}

namespace {

// Before main and before every other static initializer (priority 101, the first one free for
// programs): a CPU without this build's instruction set gets the message and exit status 4.
MICARL_BASELINE __attribute__((constructor(101))) void refuse_unsupported_cpu() {
  std::size_t count = 0;
  const CpuFeature* used = cpu_features_used(count);
  const char* missing[64];
  const std::size_t n = missing_cpu_features(used, count, missing, 64);
  if (n == 0) return;
  char text[1024];
  const std::size_t length = unsupported_cpu_message(missing, n, used, count, text, sizeof text);
  if (::write(2, text, length) < 0) {
    // nothing more to say
  }
  ::_exit(kUnsupportedCpu);
}

}  // namespace

}  // namespace micarl
