#include "hairfab/mvs/depth_labels.h"

#include <gtest/gtest.h>

#include "hairfab/util/error.h"

namespace hairfab {
namespace {

TEST(DepthLabels, EvenlySpacedInInverseDepthFromNearToFar) {
  const auto z = inverse_depth_labels(2.0, 8.0, 5);
  ASSERT_EQ(z.size(), 5u);
  EXPECT_DOUBLE_EQ(z.front(), 2.0);
  EXPECT_DOUBLE_EQ(z.back(), 8.0);
  for (int i = 1; i < 5; ++i) {
    EXPECT_GT(z[i], z[i - 1]);
    EXPECT_NEAR(1 / z[i - 1] - 1 / z[i], (1 / 2.0 - 1 / 8.0) / 4, 1e-12);
  }
}

TEST(DepthLabels, LabelOfDepthInvertsDepthOfLabel) {
  for (double label : {0.0, 0.5, 3.25, 63.0, 127.0})
    EXPECT_NEAR(depth_to_label(label_to_depth(label, 30, 60, 128), 30, 60, 128), label, 1e-9);
}

TEST(DepthLabels, RefusesBadRanges) {
  EXPECT_THROW(inverse_depth_labels(0, 1, 8), InvalidArgument);
  EXPECT_THROW(inverse_depth_labels(-1, 1, 8), InvalidArgument);
  EXPECT_THROW(inverse_depth_labels(2, 2, 8), InvalidArgument);
  EXPECT_THROW(inverse_depth_labels(3, 2, 8), InvalidArgument);
  EXPECT_THROW(inverse_depth_labels(1, 2, 1), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
