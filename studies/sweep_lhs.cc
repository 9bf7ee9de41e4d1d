#include "studies/sweep_lhs.h"

#include <numeric>
#include <random>

namespace demcal::studies {
namespace {

// Uniform integer in [0, bound) without the modulo bias: draws in the incomplete last block
// of 2^64 are rejected.
std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t bound) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % bound;
  std::uint64_t draw = rng();
  while (draw >= limit) draw = rng();
  return draw % bound;
}

// 53 random bits as a double in [0, 1): every value a multiple of 2^-53, exactly.
double uniform_unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<std::vector<double>> latin_hypercube(std::size_t samples, std::size_t dims, std::uint64_t seed) {
  std::vector<std::vector<double>> points(samples, std::vector<double>(dims));
  if (samples == 0) return points;
  std::mt19937_64 rng(seed);
  std::vector<std::size_t> perm(samples);
  const double n = static_cast<double>(samples);
  for (std::size_t d = 0; d < dims; ++d) {
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    for (std::size_t i = samples - 1; i > 0; --i) {
      const std::size_t j = static_cast<std::size_t>(uniform_below(rng, i + 1));
      std::swap(perm[i], perm[j]);
    }
    for (std::size_t i = 0; i < samples; ++i) {
      points[i][d] = (static_cast<double>(perm[i]) + uniform_unit(rng)) / n;
    }
  }
  return points;
}

}  // namespace demcal::studies
