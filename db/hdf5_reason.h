#pragma once
// HDF5's error stack as the tail of a DbError's text. Internal to db/ (the series and snapshot
// files): HDF5's own printing is turned off there, so this is the only place its reason shows.
#include <string>

namespace demcal::db {

// " (HDF5: <innermost message>)", or "" when the stack is empty. Clears the stack, so the next
// failure starts from a clean one; newlines in HDF5's text (its write failures carry a ctime()
// date) become spaces, so an error stays one line.
std::string hdf5_reason();

}  // namespace demcal::db
