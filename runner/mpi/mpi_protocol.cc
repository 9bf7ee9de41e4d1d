#include "runner/mpi/mpi_protocol.h"

#include "runner/byte_codec.h"
#include "runner/outcome_codec.h"

namespace demcal::runner::mpi {

std::string encode_hello(const Hello& h) {
  ByteWriter w;
  w.put(h.cores);
  w.put(h.pid);
  w.append(h.host);
  return w.take();
}

std::optional<Hello> decode_hello(std::string_view in) {
  ByteReader r(in);
  Hello h;
  if (!r.get(h.cores) || !r.get(h.pid)) return std::nullopt;
  h.host = std::string(r.rest());
  return h;
}

std::string encode_config(std::int32_t slots) {
  ByteWriter w;
  w.put(slots);
  return w.take();
}

std::optional<std::int32_t> decode_config(std::string_view in) {
  ByteReader r(in);
  std::int32_t slots = 0;
  if (!r.get(slots) || !r.empty() || slots < 1) return std::nullopt;
  return slots;
}

std::string encode_heartbeat(const std::vector<PointProgress>& progress) {
  ByteWriter w;
  w.put<std::uint32_t>(static_cast<std::uint32_t>(progress.size()));
  for (const auto& p : progress) w.put(p.point_id), w.put(p.simulated_time), w.put(p.end_time);
  return w.take();
}

std::optional<std::vector<PointProgress>> decode_heartbeat(std::string_view in) {
  ByteReader r(in);
  std::uint32_t n = 0;
  if (!r.get(n) || r.rest().size() != static_cast<std::size_t>(n) * 24) return std::nullopt;
  std::vector<PointProgress> out(n);
  for (auto& p : out) r.get(p.point_id), r.get(p.simulated_time), r.get(p.end_time);
  return out;
}

std::string encode_completion(const PointCompletion& c) {
  ByteWriter w;
  w.put(c.point_id);
  w.put(c.wall_time_s);
  w.append(encode_result(c.result));
  return w.take();
}

std::optional<PointCompletion> decode_completion(std::string_view in, std::string* error) {
  ByteReader r(in);
  PointCompletion c;
  if (!r.get(c.point_id) || !r.get(c.wall_time_s)) {
    if (error != nullptr) *error = "malformed result message: header";
    return std::nullopt;
  }
  auto result = decode_result(r.rest(), error);
  if (!result) return std::nullopt;
  c.result = std::move(*result);
  return c;
}

}  // namespace demcal::runner::mpi
