#include "perception/invariant.h"

#include <gtest/gtest.h>

namespace conchrc::perception::internal {
namespace {

TEST(InvariantDeathTest, ABrokenInvariantAbortsNamingIt) {
  Demand(true, "holds");  // nothing happens
  EXPECT_DEATH(Demand(false, "covariance is symmetric"),
               "conchrc::perception: invariant failed: covariance is symmetric");
}

}  // namespace
}  // namespace conchrc::perception::internal
