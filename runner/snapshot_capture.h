#pragma once
// The runner's side of the solver's frame-capture seam (solver/scenarios/scenario.h,
// FrameSink): copies each captured Simulation frame into db::SnapshotFrame buffers that are
// allocated at the first frame and reused, and appends it to the point's snapshot file.
#include <optional>
#include <string>

#include "db/snapshot_file.h"
#include "solver/scenarios/scenario.h"

namespace demcal::runner {

// "every=N" / "frames=N" (the points.snapshots column) -> a schedule; nullopt when malformed.
std::optional<solver::SnapshotSchedule> parse_snapshot_schedule(const std::string& text);
std::string to_string(const solver::SnapshotSchedule& schedule);

class SnapshotCapture final : public solver::FrameSink {
 public:
  SnapshotCapture(db::SnapshotWriter writer, std::string schedule)
      : writer_(std::move(writer)), schedule_(std::move(schedule)) {}
  std::string capture(const solver::Simulation& simulation) override;
  db::Status finish() { return writer_.finish(); }
  [[nodiscard]] std::size_t frames() const noexcept { return writer_.frames(); }

 private:
  db::SnapshotWriter writer_;
  std::string schedule_;
  db::SnapshotStatic constants_;
  db::SnapshotFrame frame_;
  bool have_constants_ = false;
};

}  // namespace demcal::runner
