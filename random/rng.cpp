#include "random/rng.hpp"

#include <algorithm>
#include <cmath>

namespace sylva::random {
namespace {

std::uint64_t SplitMix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

std::uint64_t HashName(std::string_view name) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (unsigned char c : name) {
    h ^= c;
    h *= 0x100000001B3ull;
  }
  return h;
}

Rng::Rng(std::uint64_t seed, std::string_view stream_name)
    : seed_(seed ^ Rotl(HashName(stream_name), 17)) {
  std::uint64_t sm = seed_;
  for (auto& s : s_) s = SplitMix64(&sm);
}

Rng Rng::Fork(std::string_view child_name) const {
  // Mix the parent seed first, so that a.Fork(b) differs from b.Fork(a).
  std::uint64_t sm = seed_;
  return Rng(SplitMix64(&sm), child_name);
}

std::uint64_t Rng::NextU64() {
  const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return result;
}

double Rng::Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

double Rng::Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

int Rng::UniformInt(int lo, int hi) {
  const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
  return lo + static_cast<int>(NextU64() % span);
}

double Rng::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = Uniform(-1.0, 1.0);
    v = Uniform(-1.0, 1.0);
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

double Rng::Normal(double mean, double sigma) { return mean + sigma * Normal(); }

double Rng::TruncatedNormal(double mean, double sigma, double lo, double hi) {
  for (int i = 0; i < 64; ++i) {
    const double x = Normal(mean, sigma);
    if (x >= lo && x <= hi) return x;
  }
  return std::clamp(mean, lo, hi);
}

bool Rng::Bernoulli(double p) { return Uniform() < p; }

}  // namespace sylva::random
