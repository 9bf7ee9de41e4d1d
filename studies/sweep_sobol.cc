#include "studies/sweep_sobol.h"

#include <array>
#include <random>

namespace demcal::studies {
namespace {

// Direction numbers of S. Joe and F. Y. Kuo, "Constructing Sobol sequences with better
// two-dimensional projections", SIAM J. Sci. Comput. 30 (2008) 2635-2654, file
// new-joe-kuo-6.21201 (https://web.maths.unsw.edu.au/~fkuo/sobol/), rows d = 2..32:
// degree s of the primitive polynomial, its coefficients a, and the initial m_1..m_s.
// Dimension 1 is the van der Corput sequence (all m_k = 1) and has no row.
struct DirectionRow {
  unsigned s;
  unsigned a;
  std::array<std::uint32_t, 8> m;
};

constexpr std::array<DirectionRow, kSobolMaxDimensions - 1> kJoeKuo{{
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
    {6, 19, {1, 1, 1, 15, 7, 5}},
    {6, 22, {1, 3, 1, 15, 13, 25}},
    {6, 25, {1, 1, 5, 5, 19, 61}},
    {7, 1, {1, 3, 7, 11, 23, 15, 103}},
    {7, 4, {1, 3, 7, 13, 13, 15, 69}},
    {7, 7, {1, 1, 3, 13, 7, 35, 63}},
    {7, 8, {1, 3, 5, 9, 1, 25, 53}},
    {7, 14, {1, 3, 1, 13, 9, 35, 107}},
    {7, 19, {1, 3, 1, 5, 27, 61, 31}},
    {7, 21, {1, 1, 5, 11, 19, 41, 61}},
    {7, 28, {1, 3, 5, 3, 3, 13, 69}},
    {7, 31, {1, 1, 7, 13, 1, 19, 1}},
    {7, 32, {1, 3, 7, 5, 13, 19, 59}},
    {7, 37, {1, 1, 3, 9, 25, 29, 41}},
    {7, 41, {1, 3, 5, 13, 23, 1, 55}},
    {7, 42, {1, 3, 7, 3, 13, 59, 17}},
}};

constexpr unsigned kBits = 32;  // 2^32 points before the sequence would repeat

// V[k-1] = m_k * 2^(32-k), k = 1..32, with Bratley and Fox's recurrence for k > s
// (the same loop as Joe and Kuo's reference program).
std::array<std::uint32_t, kBits> direction_numbers(std::size_t dim) {
  std::array<std::uint32_t, kBits> v{};
  if (dim == 0) {
    for (unsigned k = 1; k <= kBits; ++k) v[k - 1] = std::uint32_t{1} << (kBits - k);
    return v;
  }
  const DirectionRow& row = kJoeKuo[dim - 1];
  for (unsigned k = 1; k <= row.s; ++k) v[k - 1] = row.m[k - 1] << (kBits - k);
  for (unsigned k = row.s + 1; k <= kBits; ++k) {
    std::uint32_t x = v[k - row.s - 1] ^ (v[k - row.s - 1] >> row.s);
    for (unsigned j = 1; j + 1 <= row.s; ++j) {
      if ((row.a >> (row.s - 1 - j)) & 1u) x ^= v[k - j - 1];
    }
    v[k - 1] = x;
  }
  return v;
}

}  // namespace

std::vector<std::vector<double>> sobol_points(std::size_t samples, std::size_t dims, bool scramble,
                                              std::uint64_t seed) {
  std::vector<std::vector<double>> points(samples, std::vector<double>(dims));
  std::mt19937_64 rng(seed);
  for (std::size_t d = 0; d < dims && d < kSobolMaxDimensions; ++d) {
    const std::array<std::uint32_t, kBits> v = direction_numbers(d);
    const std::uint32_t shift = scramble ? static_cast<std::uint32_t>(rng() >> 32) : 0u;
    std::uint32_t x = 0;
    for (std::size_t i = 0; i < samples; ++i) {
      points[i][d] = static_cast<double>(x ^ shift) * 0x1.0p-32;
      // Gray-code step (Antonov-Saleev): point i+1 differs from point i by the direction
      // number of the lowest zero bit of i.
      unsigned c = 0;
      for (std::size_t n = i; n & 1u; n >>= 1) ++c;
      if (c < kBits) x ^= v[c];
    }
  }
  return points;
}

}  // namespace demcal::studies
