#pragma once
// The store's notion of "now", as a seam: leases, heartbeats and timestamps read this
// function, so tests advance a fake clock instead of sleeping.
#include <functional>

namespace demcal::db {

// Seconds since the Unix epoch (UTC), fractional.
using Clock = std::function<double()>;

// The wall clock (std::chrono::system_clock).
Clock system_clock();

}  // namespace demcal::db
