#include "hairfab/core/strands.h"

#include <gtest/gtest.h>

#include "hairfab/core/trimesh.h"
#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

TEST(Strands, ValidateCatchesNanEmptyAndSizes) {
  Strands s = testing::make_helix_strands(5, 8);
  EXPECT_NO_THROW(s.validate());
  Strands nan = s;
  nan.points[11].y() = std::nanf("");
  EXPECT_THROW(nan.validate(), InvalidData);
  Strands sizes = s;
  sizes.colors.pop_back();
  EXPECT_THROW(sizes.validate(), InvalidData);
  Strands empty = s;
  empty.offsets.push_back(empty.offsets.back());
  EXPECT_THROW(empty.validate(), InvalidData);
  EXPECT_NO_THROW(empty.validate({.allow_empty_strands = true}));
}

TEST(Strands, SelectKeepsAttributesAligned) {
  Strands s = testing::make_helix_strands(6, 5, 3, true);
  std::vector<bool> keep = {true, false, true, false, false, true};
  Strands t = s.select(keep);
  ASSERT_EQ(t.num_strands(), 3u);
  EXPECT_NO_THROW(t.validate());
  for (std::size_t k = 0; k < t.strand_size(1); ++k) {
    EXPECT_EQ(t.strand(1)[k], s.strand(2)[k]);
    EXPECT_EQ(t.colors[t.begin(1) + k], s.colors[s.begin(2) + k]);
  }
}

TEST(TriMesh, BoxVolumeAreaAndNormals) {
  TriMesh box = testing::make_box_mesh({0, 0, 0}, {1, 2, 3});
  EXPECT_NO_THROW(box.validate());
  EXPECT_NEAR(box.signed_volume(), 6.0, 1e-9);
  EXPECT_NEAR(box.area(), 2 * (2 + 3 + 6), 1e-9);
  box.compute_vertex_normals();
  // Corner 7 = (1,2,3): normal points away from the centre.
  EXPECT_GT(box.normals[7].dot(Vec3f(1, 1, 1)), 0.9f);
  box.faces.push_back({0, 1, 99});
  EXPECT_THROW(box.validate(), InvalidData);
}

TEST(Units, Conversions) {
  EXPECT_DOUBLE_EQ(unit_scale(LengthUnit::kCentimeter, LengthUnit::kMillimeter), 10.0);
  EXPECT_DOUBLE_EQ(unit_scale(LengthUnit::kMeter, LengthUnit::kCentimeter), 100.0);
  EXPECT_EQ(parse_unit("in"), LengthUnit::kInch);
  EXPECT_FALSE(parse_unit("furlong").has_value());
}

}  // namespace
}  // namespace hairfab
