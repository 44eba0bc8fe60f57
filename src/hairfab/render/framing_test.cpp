#include "hairfab/render/framing.h"

#include <gtest/gtest.h>

#include <random>

#include "hairfab/util/error.h"

namespace hairfab {
namespace {

TEST(Framing, BoxCornersAreInsideTheImageFromEveryView) {
  const Eigen::Vector3d lo(-1, 0, -2), hi(3, 5, 1);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> directions;
  for (const char* name : {"front", "back", "left", "right", "top"})
    directions.push_back(*view_direction(name));
  for (int i = 0; i < 20; ++i) directions.emplace_back(g(rng), g(rng), g(rng));
  for (const auto& d : directions) {
    for (const auto& [w, h] : {std::pair{640, 480}, std::pair{300, 900}}) {
      const Camera c = frame_box(lo, hi, d, w, h);
      EXPECT_NO_THROW(c.validate());
      const auto centre = c.project(0.5 * (lo + hi));
      ASSERT_TRUE(centre);
      EXPECT_NEAR(centre->x(), 0.5 * w, 1e-6);
      EXPECT_NEAR(centre->y(), 0.5 * h, 1e-6);
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d corner(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                                     k & 4 ? hi.z() : lo.z());
        const auto p = c.project(corner);
        ASSERT_TRUE(p) << "corner behind the camera";
        EXPECT_GE(p->x(), 0.0);
        EXPECT_LE(p->x(), double(w));
        EXPECT_GE(p->y(), 0.0);
        EXPECT_LE(p->y(), double(h));
      }
      // The camera sits on the requested side.
      EXPECT_GT((c.center() - 0.5 * (lo + hi)).dot(d), 0.0);
    }
  }
}

TEST(Framing, FrontViewKeepsUpUpAndTheSubjectsLeftOnTheRight) {
  const Camera c = frame_box({-1, -1, -1}, {1, 1, 1}, *view_direction("front"), 100, 100);
  const auto top = c.project({0, 1, 0}), left = c.project({1, 0, 0});
  ASSERT_TRUE(top && left);
  EXPECT_LT(top->y(), 50.0);   // +y is up in the image
  EXPECT_GT(left->x(), 50.0);  // the subject's left (+x) on the image's right
}

TEST(Framing, BadInputThrows) {
  EXPECT_FALSE(view_direction("sideways"));
  const Eigen::Vector3d lo(0, 0, 0), hi(1, 1, 1), d(0, 0, 1);
  EXPECT_THROW(frame_box(lo, hi, d, 0, 10), InvalidArgument);
  EXPECT_THROW(frame_box(lo, hi, Eigen::Vector3d::Zero(), 10, 10), InvalidArgument);
  EXPECT_THROW(frame_box(hi, lo, d, 10, 10), InvalidArgument);
  FramingOptions o;
  o.vertical_fov_deg = 0;
  EXPECT_THROW(frame_box(lo, hi, d, 10, 10, o), InvalidArgument);
  o = {};
  o.margin = 0.5;
  EXPECT_THROW(o.validate(), InvalidArgument);
  // The field of view's range is open at both ends (declared max_exclusive):
  // 170 degrees is out, with the dotted path and the range in the message.
  o = {};
  o.vertical_fov_deg = 170;
  try {
    o.validate();
    ADD_FAILURE() << "fov 170 accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "framing.vertical_fov_deg must be in (0, 170), got 170");
  }
  o.vertical_fov_deg = 169.9;
  EXPECT_NO_THROW(o.validate());
  o.up = Eigen::Vector3d::Zero();
  EXPECT_THROW(o.validate(), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
