#include "control/ack_ring.h"

#include <gtest/gtest.h>

namespace conchrc::control {
namespace {

TEST(AckRingTest, PopsInTheOrderPushed) {
  AckRing<int, 4> ring;
  EXPECT_TRUE(ring.empty());
  EXPECT_FALSE(ring.Pop().has_value());
  ring.Push(1);
  ring.Push(2);
  ring.Push(3);
  EXPECT_EQ(ring.size(), 3u);
  EXPECT_EQ(ring.Pop(), 1);
  EXPECT_EQ(ring.Pop(), 2);
  ring.Push(4);
  ring.Push(5);
  ring.Push(6);  // wraps around the end of the storage
  EXPECT_EQ(ring.Pop(), 3);
  EXPECT_EQ(ring.Pop(), 4);
  EXPECT_EQ(ring.Pop(), 5);
  EXPECT_EQ(ring.Pop(), 6);
  EXPECT_TRUE(ring.empty());
}

TEST(AckRingTest, WhenFullTheOldestIsDroppedAndTheNewestKept) {
  AckRing<int, 3> ring;
  for (int i = 1; i <= 5; ++i) ring.Push(i);
  EXPECT_EQ(ring.size(), 3u);
  EXPECT_EQ(ring.Pop(), 3);
  EXPECT_EQ(ring.Pop(), 4);
  EXPECT_EQ(ring.Pop(), 5);
  EXPECT_FALSE(ring.Pop().has_value());
}

TEST(AckRingTest, ClearEmptiesIt) {
  AckRing<int, 2> ring;
  ring.Push(7);
  ring.Push(8);
  ring.Clear();
  EXPECT_TRUE(ring.empty());
  ring.Push(9);
  EXPECT_EQ(ring.Pop(), 9);
}

}  // namespace
}  // namespace conchrc::control
