#include "db/rows.h"

#include <unistd.h>

#include <array>
#include <charconv>

namespace demcal::db {

const char* to_string(StudyKind kind) noexcept { return kind == StudyKind::sweep ? "sweep" : "calibration"; }

const char* to_string(PointState state) noexcept {
  switch (state) {
    case PointState::queued: return "queued";
    case PointState::running: return "running";
    case PointState::done: return "done";
    case PointState::failed: return "failed";
    case PointState::cancelled: return "cancelled";
  }
  return "queued";
}

std::optional<StudyKind> study_kind_from_string(const std::string& text) noexcept {
  if (text == "sweep") return StudyKind::sweep;
  if (text == "calibration") return StudyKind::calibration;
  return std::nullopt;
}

std::optional<PointState> point_state_from_string(const std::string& text) noexcept {
  for (PointState s : {PointState::queued, PointState::running, PointState::done, PointState::failed,
                       PointState::cancelled}) {
    if (text == to_string(s)) return s;
  }
  return std::nullopt;
}

const char* to_string(CalibrationState state) noexcept {
  switch (state) {
    case CalibrationState::running: return "running";
    case CalibrationState::done: return "done";
    case CalibrationState::failed: return "failed";
    case CalibrationState::stopped: return "stopped";
  }
  return "running";
}

std::optional<CalibrationState> calibration_state_from_string(const std::string& text) noexcept {
  for (CalibrationState s : {CalibrationState::running, CalibrationState::done, CalibrationState::failed,
                             CalibrationState::stopped}) {
    if (text == to_string(s)) return s;
  }
  return std::nullopt;
}

std::string WorkerId::to_string() const { return host + ":" + std::to_string(pid); }

WorkerId WorkerId::current() {
  std::array<char, 256> name{};
  if (gethostname(name.data(), name.size() - 1) != 0) name[0] = '\0';
  WorkerId id;
  id.host = name[0] != '\0' ? std::string(name.data()) : std::string("localhost");
  id.pid = static_cast<long>(getpid());
  return id;
}

std::optional<WorkerId> WorkerId::parse(const std::string& text) {
  // The pid follows the last ':' (a host name has none, but be lenient with IPv6-ish names).
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= text.size()) return std::nullopt;
  long pid = 0;
  const char* first = text.data() + colon + 1;
  const char* last = text.data() + text.size();
  auto [end, ec] = std::from_chars(first, last, pid);
  if (ec != std::errc() || end != last || pid <= 0) return std::nullopt;
  return WorkerId{text.substr(0, colon), pid};
}

}  // namespace demcal::db
