#pragma once
// RAII owners for HDF5 identifiers, one type per kind because each kind has its own close
// function (closing a dataset with H5Fclose is an error). Internal to db/. Destructors are
// noexcept and ignore the close status: the writer closes the file explicitly with close()
// and checks it, because that is where buffered data reaches the disk.
#include <hdf5.h>

#include <utility>

namespace demcal::db {

template <herr_t (*Close)(hid_t)>
class H5Id {
 public:
  H5Id() = default;
  explicit H5Id(hid_t id) noexcept : id_(id) {}
  H5Id(H5Id&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  H5Id& operator=(H5Id&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  ~H5Id() { reset(); }

  bool valid() const noexcept { return id_ >= 0; }
  hid_t get() const noexcept { return id_; }
  // Closes now; false if the close failed (for files: data may not have been written).
  bool close() noexcept {
    if (id_ < 0) return true;
    const herr_t status = Close(std::exchange(id_, H5I_INVALID_HID));
    return status >= 0;
  }
  void reset() noexcept { close(); }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using H5File = H5Id<H5Fclose>;
using H5Group = H5Id<H5Gclose>;
using H5Dataset = H5Id<H5Dclose>;
using H5Dataspace = H5Id<H5Sclose>;
using H5Attribute = H5Id<H5Aclose>;
using H5Datatype = H5Id<H5Tclose>;
using H5PropertyList = H5Id<H5Pclose>;

}  // namespace demcal::db
