#include "db/clock.h"

#include <chrono>

namespace demcal::db {

Clock system_clock() {
  return [] {
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    return std::chrono::duration<double>(now).count();
  };
}

}  // namespace demcal::db
