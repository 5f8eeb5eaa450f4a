// aegsbfn/core/random.hpp - seeded, splittable, serializable random streams.
//
// RandomStream is xoshiro256** (Blackman & Vigna) seeded through splitmix64.
// There is no global generator: every consumer owns a stream made from an
// explicit seed. Independent sub-streams come from one root seed with
// split(id), so that (say) exploration noise and task resets draw from
// separate streams and adding draws to one does not shift the other.
// Normal deviates use the Box-Muller transform implemented here, so sequences
// are identical across standard libraries and compilers.
//
// Thread safety: a stream is a plain value; use one stream per thread.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "aegsbfn/core/config.hpp"

namespace aegsbfn {

class RandomStream {
 public:
  using result_type = std::uint64_t;

  /// The complete generator state (for checkpoints).
  struct State {
    std::array<std::uint64_t, 4> words{};
    friend bool operator==(const State&, const State&) = default;
  };

  /// @param seed root seed; @param streamId selects an independent stream of that seed.
  explicit RandomStream(std::uint64_t seed, std::uint64_t streamId = 0) noexcept {
    std::uint64_t x = seed ^ (0x9E3779B97F4A7C15ULL * (streamId + 1));
    for (auto& w : state_.words) w = splitmix64(x);
    // Mix the stream id in a second time so that nearby (seed, id) pairs
    // land on unrelated states.
    std::uint64_t y = streamId + 0xD1B54A32D192ED03ULL;
    for (auto& w : state_.words) w ^= splitmix64(y);
    if ((state_.words[0] | state_.words[1] | state_.words[2] | state_.words[3]) == 0)
      state_.words[0] = 1;  // the all-zero state is the one fixed point
  }

  /// A child stream, independent of this one and of children with other ids.
  /// Does not advance this stream.
  [[nodiscard]] RandomStream split(std::uint64_t id) const noexcept {
    return RandomStream(state_.words[0] ^ rotl(state_.words[2], 17), id);
  }

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }

  /// Next 64 random bits.
  result_type operator()() noexcept {
    auto& s = state_.words;
    const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
    const std::uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
  }

  /// Uniform on [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }

  /// Uniform on [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }

  /// Uniform integer in [0, n), n > 0 (Lemire's nearly-divisionless method).
  std::uint64_t below(std::uint64_t n) noexcept {
    if (n == 0) return 0;
    for (;;) {
      const Wide m = static_cast<Wide>((*this)()) * n;
      const auto low = static_cast<std::uint64_t>(m);
      if (low >= n || low >= (0 - n) % n) return static_cast<std::uint64_t>(m >> 64);
    }
  }

  /// Standard normal deviate (Box-Muller; two uniforms per draw, no cache, so
  /// the state is exactly the four words).
  double normal() noexcept {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

  /// Normal deviate with the given mean and standard deviation.
  double normal(double mean, double sigma) noexcept { return mean + sigma * normal(); }

  [[nodiscard]] const State& state() const noexcept { return state_; }

  /// Restores a state from state(); an all-zero state is invalid and is
  /// rejected by returning false (the stream is left unchanged).
  bool setState(const State& s) noexcept {
    if ((s.words[0] | s.words[1] | s.words[2] | s.words[3]) == 0) return false;
    state_ = s;
    return true;
  }

  friend bool operator==(const RandomStream&, const RandomStream&) = default;

 private:
  __extension__ using Wide = unsigned __int128;

  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << k) | (x >> (64 - k));
  }
  static constexpr std::uint64_t splitmix64(std::uint64_t& x) noexcept {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  State state_;
};

}  // namespace aegsbfn
