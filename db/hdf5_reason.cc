#include "db/hdf5_reason.h"

#include <hdf5.h>

namespace demcal::db {
namespace {

// The innermost entry is the one that says what went wrong (e.g. "unable to open file"); the
// outer ones only name the API calls it went through.
herr_t take_innermost(unsigned n, const H5E_error2_t* entry, void* out) {
  if (n == 0 && entry->desc != nullptr) *static_cast<std::string*>(out) = entry->desc;
  return 0;
}

}  // namespace

std::string hdf5_reason() {
  std::string reason;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, take_innermost, &reason);
  H5Eclear2(H5E_DEFAULT);
  for (char& c : reason) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return reason.empty() ? std::string() : " (HDF5: " + reason + ")";
}

}  // namespace demcal::db
