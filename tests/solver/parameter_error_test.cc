#include "solver/parameter_error.h"

#include <gtest/gtest.h>

namespace demcal::solver {
namespace {

TEST(ParameterError, MessageNamesEveryParameterThenTheRule) {
  ParameterError e{{"max_strain", "yield_strain"}, "max_strain = 0.002 must exceed yield_strain = 0.00285"};
  EXPECT_EQ(e.message(), "max_strain, yield_strain: max_strain = 0.002 must exceed yield_strain = 0.00285");
}

}  // namespace
}  // namespace demcal::solver
