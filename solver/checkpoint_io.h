#pragma once
// Plain binary writing and reading of the solver's state for checkpoints: native-endian
// doubles and integers, each vector preceded by its length. A checkpoint is read back by the
// same build on the same kind of machine (it is for resuming a killed run, not an archive).
#include <cstdint>
#include <istream>
#include <ostream>
#include <type_traits>
#include <vector>

namespace demcal::solver::checkpoint {

template <class T>
void put(std::ostream& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}

template <class T>
void put(std::ostream& out, const std::vector<T>& v) {
  put<std::uint64_t>(out, v.size());
  if (!v.empty()) out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}

template <class T>
bool get(std::istream& in, T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&v), sizeof(T)));
}

template <class T>
bool get(std::istream& in, std::vector<T>& v) {
  std::uint64_t n = 0;
  if (!get(in, n) || n > (std::uint64_t{1} << 34)) return false;
  v.resize(n);
  if (n == 0) return true;
  return static_cast<bool>(in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))));
}

}  // namespace demcal::solver::checkpoint
