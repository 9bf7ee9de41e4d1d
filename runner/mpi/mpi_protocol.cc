#include "runner/mpi/mpi_protocol.h"

#include <cstring>
#include <type_traits>

#include "runner/outcome_codec.h"

namespace demcal::runner::mpi {
namespace {

template <typename T>
  requires std::is_trivially_copyable_v<T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

template <typename T>
  requires std::is_trivially_copyable_v<T>
bool get(std::string_view& in, T& v) {
  if (in.size() < sizeof(T)) return false;
  std::memcpy(&v, in.data(), sizeof(T));
  in.remove_prefix(sizeof(T));
  return true;
}

}  // namespace

std::string encode_hello(const Hello& h) {
  std::string out;
  put(out, h.cores);
  put(out, h.pid);
  out += h.host;
  return out;
}

std::optional<Hello> decode_hello(std::string_view in) {
  Hello h;
  if (!get(in, h.cores) || !get(in, h.pid)) return std::nullopt;
  h.host.assign(in.data(), in.size());
  return h;
}

std::string encode_config(std::int32_t slots) {
  std::string out;
  put(out, slots);
  return out;
}

std::optional<std::int32_t> decode_config(std::string_view in) {
  std::int32_t slots = 0;
  if (!get(in, slots) || !in.empty() || slots < 1) return std::nullopt;
  return slots;
}

std::string encode_heartbeat(const std::vector<PointProgress>& progress) {
  std::string out;
  put<std::uint32_t>(out, static_cast<std::uint32_t>(progress.size()));
  for (const auto& p : progress) put(out, p.point_id), put(out, p.simulated_time), put(out, p.end_time);
  return out;
}

std::optional<std::vector<PointProgress>> decode_heartbeat(std::string_view in) {
  std::uint32_t n = 0;
  if (!get(in, n) || in.size() != static_cast<std::size_t>(n) * 24) return std::nullopt;
  std::vector<PointProgress> out(n);
  for (auto& p : out) get(in, p.point_id), get(in, p.simulated_time), get(in, p.end_time);
  return out;
}

std::string encode_completion(const PointCompletion& c) {
  std::string out;
  put(out, c.point_id);
  put(out, c.wall_time_s);
  out += encode_result(c.result);
  return out;
}

std::optional<PointCompletion> decode_completion(std::string_view in, std::string* error) {
  PointCompletion c;
  if (!get(in, c.point_id) || !get(in, c.wall_time_s)) {
    if (error != nullptr) *error = "malformed result message: header";
    return std::nullopt;
  }
  auto result = decode_result(in, error);
  if (!result) return std::nullopt;
  c.result = std::move(*result);
  return c;
}

}  // namespace demcal::runner::mpi
