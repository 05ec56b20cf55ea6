// Order statistics (common/base/order_statistics.h): the rank rules the
// reports rely on.
#include "common/base/order_statistics.h"

#include <gtest/gtest.h>

#include <vector>

namespace motiongraph {
namespace {

TEST(OrderStatisticsTest, ValueAtRankIsTheSortedValueAndClamps) {
  std::vector<double> v = {5, 1, 4, 2, 3};
  EXPECT_EQ(ValueAtRank(v, 0), 1);
  EXPECT_EQ(ValueAtRank(v, 3), 4);
  EXPECT_EQ(ValueAtRank(v, 99), 5);
  std::vector<float> empty;
  EXPECT_EQ(ValueAtRank(empty, 0), 0.0f);
}

TEST(OrderStatisticsTest, QuantileRoundsItsRankOverTheRange) {
  const std::vector<double> v = {10, 40, 20, 30};  // sorted 10 20 30 40
  EXPECT_EQ(Quantile(v, 0.0), 10);
  EXPECT_EQ(Quantile(v, 1.0), 40);
  EXPECT_EQ(Quantile(v, 0.5), 30);   // rank round(1.5) = 2
  EXPECT_EQ(Quantile(v, 0.16), 10);  // rank round(0.48) = 0
  EXPECT_EQ(Quantile(v, 0.17), 20);  // rank round(0.51) = 1
  EXPECT_EQ(Quantile(v, 2.0), 40);   // p clamped
  EXPECT_EQ(Quantile(std::vector<double>{}, 0.5), 0);
}

TEST(OrderStatisticsTest, PercentileIsNearestRank) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);  // 1..100, reversed
  EXPECT_EQ(Percentile(v, 50), 50);
  EXPECT_EQ(Percentile(v, 95), 95);
  EXPECT_EQ(Percentile(v, 100), 100);
  EXPECT_EQ(Percentile(v, 0), 1);  // at least the smallest
  EXPECT_EQ(Percentile(v, 0.5), 1);
  EXPECT_EQ(Percentile({7.0, 3.0}, 50), 3);
  EXPECT_EQ(Percentile({}, 50), 0);
}

}  // namespace
}  // namespace motiongraph
