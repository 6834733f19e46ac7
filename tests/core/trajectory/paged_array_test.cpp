#include "core/trajectory/paged_array.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace parallax::trajectory {
namespace {

TEST(PagedArrayTest, ReadsTheInitialValueUntilWrittenAndAllocatesOnlyWrittenPages) {
  const double inf = std::numeric_limits<double>::infinity();
  PagedArray<double, 4> a(100, inf);  // pages of 16
  EXPECT_EQ(a.size(), 100u);
  EXPECT_EQ(a.allocatedPages(), 0u);
  EXPECT_EQ(a.get(0), inf);
  EXPECT_EQ(a.get(99), inf);
  a.at(17) = 2.5;
  a.at(99) = -1.0;
  EXPECT_EQ(a.get(17), 2.5);
  EXPECT_EQ(a.get(16), inf);  // same page, not written
  EXPECT_EQ(a.get(18), inf);
  EXPECT_EQ(a.get(99), -1.0);
  EXPECT_EQ(a.allocatedPages(), 2u);  // pages 1 and 6 (the last, partly outside the size)
  a.at(17) += 1.0;
  EXPECT_EQ(a.get(17), 3.5);
  EXPECT_EQ(a.allocatedPages(), 2u);
}

TEST(PagedArrayTest, AnEmptyArrayIsEmpty) {
  PagedArray<std::uint16_t> a;
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(a.allocatedPages(), 0u);
}

}  // namespace
}  // namespace parallax::trajectory
