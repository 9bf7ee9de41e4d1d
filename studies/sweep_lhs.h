#pragma once
// Latin hypercube samples on [0,1)^dims, reproducible everywhere.
//
// Algorithm (documented so anyone can regenerate the points): one std::mt19937_64 seeded
// with `seed`; for each dimension d in order, a Fisher-Yates shuffle of 0..n-1 (for i from
// n-1 down to 1, j = draw mod (i+1) by rejection of the biased tail), then for each sample i
// in order u = (next() >> 11) * 2^-53 and x[i][d] = (perm[i] + u) / n. std::shuffle and
// std::uniform_real_distribution are not used: their output differs between libraries.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace demcal::studies {

// samples x dims; every column has exactly one value in each [k/n, (k+1)/n).
std::vector<std::vector<double>> latin_hypercube(std::size_t samples, std::size_t dims, std::uint64_t seed);

}  // namespace demcal::studies
