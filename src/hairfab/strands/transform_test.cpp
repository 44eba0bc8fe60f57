#include "hairfab/strands/transform.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

TEST(TransformTest, RotationPreservesSegmentLengths) {
  const Strands in = testing::make_helix_strands(20, 30, 1);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  m.topRightCorner<3, 1>() = Eigen::Vector3d(5, -2, 1);
  const Strands out = transform_strands(in, m);
  ASSERT_EQ(out.offsets, in.offsets);
  for (std::size_t s = 0; s < in.num_strands(); ++s)
    for (std::size_t i = 1; i < in.strand_size(s); ++i)
      EXPECT_NEAR((out.strand(s)[i] - out.strand(s)[i - 1]).norm(),
                  (in.strand(s)[i] - in.strand(s)[i - 1]).norm(), 1e-5);
  EXPECT_EQ(out.thickness.size(), in.thickness.size());
  for (std::size_t i = 0; i < in.thickness.size(); ++i)
    EXPECT_NEAR(out.thickness[i], in.thickness[i], 1e-7);
  EXPECT_EQ(out.colors, in.colors);
}

TEST(TransformTest, OptionsComposeScaleRotateTranslate) {
  Strands in;
  in.add_strand(std::vector<Vec3f>{Vec3f(1, 0, 0), Vec3f(0, 1, 0)});
  in.thickness = {0.1f, 0.2f};
  TransformOptions o;
  o.scale = 2;
  o.euler_degrees = Eigen::Vector3d(0, 0, 90);  // x -> y
  o.translate = Eigen::Vector3d(1, 0, 0);
  const Strands out = transform_strands(in, o);
  EXPECT_TRUE(out.points[0].isApprox(Vec3f(1, 2, 0), 1e-6f)) << out.points[0].transpose();
  EXPECT_TRUE(out.points[1].isApprox(Vec3f(-1, 0, 0), 1e-6f)) << out.points[1].transpose();
  EXPECT_NEAR(out.thickness[0], 0.2f, 1e-7);
  EXPECT_NEAR(out.thickness[1], 0.4f, 1e-7);

  TransformOptions axis;
  axis.rotate_axis = Eigen::Vector3d(2, 0, 0);  // length does not matter
  axis.rotate_degrees = 90;                     // y -> z
  EXPECT_TRUE(transform_strands(in, axis).points[1].isApprox(Vec3f(0, 0, 1), 1e-6f));

  TransformOptions per_axis;
  per_axis.scale_xyz = Eigen::Vector3d(2, 2, 2);
  EXPECT_EQ(transform_strands(in, per_axis), transform_strands(in, TransformOptions{.scale = 2}));
  per_axis.scale_xyz = Eigen::Vector3d(1, 8, 1);  // volume factor 8 -> thickness x2
  EXPECT_NEAR(transform_strands(in, per_axis).thickness[0], 0.2f, 1e-6);

  TransformOptions with_matrix;
  with_matrix.translate = Eigen::Vector3d(0, 0, 1);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 3;
  with_matrix.matrix = m;  // applied last: scales x after the translation
  EXPECT_TRUE(transform_strands(in, with_matrix).points[0].isApprox(Vec3f(3, 0, 1), 1e-6f));
}

TEST(TransformTest, RowMajorMatrix) {
  const double v[16] = {1, 0, 0, 10, 0, 1, 0, 20, 0, 0, 1, 30, 0, 0, 0, 1};
  const Eigen::Matrix4d m = matrix_from_row_major(v);
  Strands in;
  in.add_strand(std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(1, 1, 1)});
  const Strands out = transform_strands(in, m);
  EXPECT_EQ(out.points[0], Vec3f(10, 20, 30));
  EXPECT_EQ(out.points[1], Vec3f(11, 21, 31));
  EXPECT_THROW(matrix_from_row_major(std::span<const double>(v, 15)), InvalidArgument);
  double proj[16];
  std::copy(v, v + 16, proj);
  proj[12] = 0.5;
  EXPECT_THROW(matrix_from_row_major(proj), InvalidArgument);
  proj[12] = 0;
  proj[5] = NAN;
  EXPECT_THROW(matrix_from_row_major(proj), InvalidArgument);
}

TEST(TransformTest, UnitConversion) {
  Strands s = testing::make_helix_strands(3, 5, 2);  // centimetres
  const Strands cm = s;
  convert_units(s, LengthUnit::kMillimeter);
  EXPECT_EQ(s.unit, LengthUnit::kMillimeter);
  for (std::size_t i = 0; i < s.num_points(); ++i) {
    EXPECT_TRUE(s.points[i].isApprox(cm.points[i] * 10.f, 1e-6f));
    EXPECT_NEAR(s.thickness[i], cm.thickness[i] * 10.f, 1e-6);
  }
  convert_units(s, LengthUnit::kMeter);
  EXPECT_TRUE(s.points[0].isApprox(cm.points[0] * 0.01f, 1e-6f));
  EXPECT_THROW(convert_units(s, LengthUnit::kUnknown), InvalidArgument);
  s.unit = LengthUnit::kUnknown;
  EXPECT_THROW(convert_units(s, LengthUnit::kMillimeter), InvalidArgument);
}

TEST(TransformTest, BadOptionsThrow) {
  const Strands in = testing::make_helix_strands(1, 3);
  EXPECT_THROW(transform_strands(in, TransformOptions{.scale = 0}), InvalidArgument);
  EXPECT_THROW(transform_strands(in, TransformOptions{.scale = NAN}), InvalidArgument);
  TransformOptions o;
  o.rotate_degrees = 10;
  o.rotate_axis = Eigen::Vector3d::Zero();
  EXPECT_THROW(transform_strands(in, o), InvalidArgument);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(3, 3) = 2;
  EXPECT_THROW(transform_strands(in, m), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
