#pragma once
// Sobol' low-discrepancy points on [0,1)^dims (Bratley-Fox / Antonov-Saleev Gray-code order),
// with Joe and Kuo's direction numbers (new-joe-kuo-6.21201; see sweep_sobol.cc).
// Point 0 is the origin; the first 2^m points of each dimension fill its 2^m equal cells once.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace demcal::studies {

inline constexpr std::size_t kSobolMaxDimensions = 32;

// samples x dims, dims <= kSobolMaxDimensions. With `scramble`, every dimension is XORed
// with a random 32-bit digital shift drawn from std::mt19937_64(seed) (upper 32 bits of one
// draw per dimension), which keeps the net property.
std::vector<std::vector<double>> sobol_points(std::size_t samples, std::size_t dims, bool scramble,
                                              std::uint64_t seed);

}  // namespace demcal::studies
