#pragma once
// The byte layout every message between the runner, its worker processes and MPI ranks uses
// (job_codec, outcome_codec, mpi_protocol): native-endian trivially copyable values, strings
// and double vectors preceded by their uint64 length. Both ends are the same build on the same
// kind of machine, so no byte order or versioning is needed; a reader refuses a short or
// corrupt message instead of reading past it. (Checkpoints, written by solver/, have their own
// stream form in solver/checkpoint_io.h: solver/ cannot use the runner's.)
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace demcal::runner {

class ByteWriter {
 public:
  template <typename T>
    requires std::is_trivially_copyable_v<T>
  void put(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    out_.append(s);
  }
  void put_doubles(const std::vector<double>& v) {
    put<std::uint64_t>(v.size());
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  }
  // Bytes as they are, without a length: the tail of a message, whose end is the message's.
  void append(std::string_view bytes) { out_.append(bytes); }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view in) : in_(in) {}
  template <typename T>
    requires std::is_trivially_copyable_v<T>
  bool get(T& v) {
    if (in_.size() < sizeof(T)) return false;
    std::memcpy(&v, in_.data(), sizeof(T));
    in_.remove_prefix(sizeof(T));
    return true;
  }
  bool get_string(std::string& s) {
    std::uint64_t n = 0;
    if (!get(n) || in_.size() < n) return false;
    s.assign(in_.data(), n);
    in_.remove_prefix(n);
    return true;
  }
  bool get_doubles(std::vector<double>& v) {
    std::uint64_t n = 0;
    if (!get(n) || in_.size() / sizeof(double) < n) return false;
    v.resize(n);
    std::memcpy(v.data(), in_.data(), n * sizeof(double));
    in_.remove_prefix(n * sizeof(double));
    return true;
  }
  // Guards a count read from the wire before it sizes a vector: each element takes at least
  // `min_bytes`, so a corrupt count cannot ask for more memory than the message holds.
  bool plausible_count(std::uint64_t n, std::size_t min_bytes) const { return n <= in_.size() / min_bytes; }
  [[nodiscard]] bool empty() const { return in_.empty(); }
  // What is left unread (a message's tail, or a nested message).
  [[nodiscard]] std::string_view rest() const { return in_; }

 private:
  std::string_view in_;
};

}  // namespace demcal::runner
