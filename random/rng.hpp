#pragma once
// Deterministic random streams. Every draw in Sylva comes from a stream seeded by
// (scenario seed, component name), so that adding a component never shifts another's numbers and
// results do not depend on the standard library's distribution implementations.

#include <cstdint>
#include <string_view>

namespace sylva::random {

// xoshiro256** seeded through SplitMix64 from (seed, name). Not thread-safe: one per consumer.
class Rng {
 public:
  Rng(std::uint64_t seed, std::string_view stream_name);

  // A child stream, independent of this one's position: seeded by (this seed, name).
  Rng Fork(std::string_view child_name) const;

  std::uint64_t NextU64();
  double Uniform();                      // [0, 1)
  double Uniform(double lo, double hi);  // [lo, hi)
  int UniformInt(int lo, int hi);        // [lo, hi], inclusive
  double Normal();                       // standard normal (Marsaglia polar method)
  double Normal(double mean, double sigma);
  // Normal truncated to [lo, hi] by rejection (falls back to clamping after 64 tries).
  double TruncatedNormal(double mean, double sigma, double lo, double hi);
  bool Bernoulli(double p);

  std::uint64_t seed() const { return seed_; }

 private:
  std::uint64_t seed_;
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0;
};

// FNV-1a 64-bit hash, used to turn stream names into seeds.
std::uint64_t HashName(std::string_view name);

}  // namespace sylva::random
