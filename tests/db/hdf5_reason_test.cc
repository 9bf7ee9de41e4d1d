#include "db/hdf5_reason.h"

#include <gtest/gtest.h>
#include <hdf5.h>

namespace demcal::db {
namespace {

TEST(Hdf5Reason, EmptyWhenHdf5ReportedNothing) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  H5Eclear2(H5E_DEFAULT);
  EXPECT_EQ(hdf5_reason(), "");
}

TEST(Hdf5Reason, NamesTheInnermostMessageOnOneLineAndClearsTheStack) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  H5Eclear2(H5E_DEFAULT);
  const hid_t file = H5Fopen("/nonexistent-dir/no-such-file.h5", H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_LT(file, 0);
  const std::string reason = hdf5_reason();
  EXPECT_EQ(reason.rfind(" (HDF5: ", 0), 0u) << reason;
  EXPECT_EQ(reason.back(), ')') << reason;
  EXPECT_EQ(reason.find('\n'), std::string::npos) << reason;
  EXPECT_EQ(hdf5_reason(), "");  // the stack was cleared
}

}  // namespace
}  // namespace demcal::db
