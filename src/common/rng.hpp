// The package's own random generator: xoshiro256** seeded through splitmix64.
// Every random draw of a run (resets, actions, initialisation, minibatches) comes from an Rng
// built from the run's --seed, so the same seed gives the same bytes on every machine.
#pragma once
#include <array>
#include <cstdint>

namespace micarl {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& word : state_) word = splitmix64(x);
  }

  // The generator's whole state (a checkpoint saves and restores it).
  std::array<std::uint64_t, 4> state() const { return {state_[0], state_[1], state_[2], state_[3]}; }
  void set_state(const std::array<std::uint64_t, 4>& s) {
    for (int k = 0; k < 4; ++k) state_[k] = s[k];
  }

  // An independent stream for a sub-component (environment copy, evaluation, ...).
  Rng split() { return Rng(next() ^ 0x9E3779B97F4A7C15ULL); }

  std::uint64_t next() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  // Uniform in [low, high).
  double uniform(double low, double high) { return low + (high - low) * uniform(); }

  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias below 2^-32 for small n).
  int uniform_int(int n) {
    return static_cast<int>((static_cast<unsigned __int128>(next()) * static_cast<unsigned>(n)) >> 64);
  }

  // Index drawn from unnormalised non-negative weights w[0..n).
  template <class Weights>
  int categorical(const Weights& w, int n) {
    double total = 0;
    for (int k = 0; k < n; ++k) total += w[k];
    double u = uniform() * total;
    for (int k = 0; k < n - 1; ++k) {
      u -= w[k];
      if (u < 0) return k;
    }
    return n - 1;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_[4];
};

}  // namespace micarl
