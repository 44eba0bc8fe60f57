#include "hairfab/printable/calibration.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cctype>
#include <string>
#include <vector>

#include "hairfab/spatial/parametric_head.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

const ParametricHead& head() {
  static const ParametricHead h;
  return h;
}

Strands hairstyle(HairStyle style, std::size_t count = 400) {
  HairstyleOptions o;
  o.style = style;
  o.count = count;
  o.points_per_strand = 16;
  o.num_clumps = 50;
  return generate_hairstyle(o, head());
}

Eigen::Vector3f axis(const std::string& name) {
  Eigen::Vector3f v = Eigen::Vector3f::Zero();
  v[name[1] - 'x'] = name[0] == '-' ? -1.f : 1.f;
  return v;
}

// The rotation that takes the canonical frame to a file whose up and front
// are the given signed axes (the inverse of what calibrate() must find).
Eigen::Matrix3f to_file_frame(const std::string& up, const std::string& front) {
  Eigen::Matrix3f m;  // columns: images of canonical x, y, z
  m.col(1) = axis(up);
  m.col(2) = axis(front);
  m.col(0) = m.col(1).cross(m.col(2));
  return m;
}

TEST(CalibrationTest, CanonicalInputGivesIdentity) {
  const Calibration c = calibrate(hairstyle(HairStyle::kStraight));
  EXPECT_TRUE(c.detected);
  EXPECT_EQ(c.up, "+y");
  EXPECT_EQ(c.front, "+z");
  EXPECT_TRUE(c.rotation.isApprox(Eigen::Matrix3f::Identity()));
}

TEST(CalibrationTest, DetectsRotatedFrames) {
  // z-up/-y-front (Blender, 3ds Max), z-up/+y-front, y-up/-z-front
  // (OpenGL-style heads looking down -z), x-up, upside down, ...
  const std::vector<std::pair<std::string, std::string>> frames = {
      {"+y", "+z"}, {"+z", "-y"}, {"+z", "+y"}, {"+y", "-z"}, {"+y", "+x"},
      {"-y", "+z"}, {"+x", "+z"}, {"-z", "-x"}, {"-x", "+y"}};
  for (HairStyle style : {HairStyle::kStraight, HairStyle::kShort, HairStyle::kCurly}) {
    const Strands canonical = hairstyle(style, 300);
    for (const auto& [up, front] : frames) {
      SCOPED_TRACE(std::string(hair_style_name(style)) + " up " + up + " front " + front);
      const Eigen::Matrix3f m = to_file_frame(up, front);
      const Strands file = rotate_strands(canonical, m);
      const Calibration c = calibrate(file);
      EXPECT_EQ(c.up, up);
      EXPECT_EQ(c.front, front);
      EXPECT_NEAR(c.rotation.determinant(), 1.f, 1e-6f);
      // Calibrating the file restores the canonical strands.
      EXPECT_TRUE((c.rotation * m).isApprox(Eigen::Matrix3f::Identity(), 1e-6f));
      EXPECT_TRUE(testing::strands_match(rotate_strands(file, c.rotation), canonical, 1e-4f));
    }
  }
}

TEST(CalibrationTest, OverridesWin) {
  const Strands file = rotate_strands(hairstyle(HairStyle::kStraight), to_file_frame("+z", "-y"));
  CalibrationOptions o;
  o.up = "+z";  // front is still detected with up fixed
  Calibration c = calibrate(file, o);
  EXPECT_EQ(c.up, "+z");
  EXPECT_EQ(c.front, "-y");
  o.up.clear();
  o.front = "-y";  // up is detected among the axes perpendicular to front
  c = calibrate(file, o);
  EXPECT_EQ(c.up, "+z");
  EXPECT_EQ(c.front, "-y");
  // Both given: taken as is, even when wrong; nothing is detected.
  o.up = "+x";
  o.front = "+y";
  c = calibrate(file, o);
  EXPECT_FALSE(c.detected);
  EXPECT_EQ(c.up, "+x");
  EXPECT_EQ(c.front, "+y");
  EXPECT_TRUE((c.rotation * Eigen::Vector3f::UnitX()).isApprox(Eigen::Vector3f::UnitY()));
  EXPECT_TRUE((c.rotation * Eigen::Vector3f::UnitY()).isApprox(Eigen::Vector3f::UnitZ()));
  // assume_canonical: identity, no strands needed.
  CalibrationOptions canonical;
  canonical.assume_canonical = true;
  c = calibrate(Strands{}, canonical);
  EXPECT_FALSE(c.detected);
  EXPECT_TRUE(c.rotation.isIdentity());
  canonical.up = "+z";
  c = calibrate(Strands{}, canonical);
  EXPECT_EQ(c.front, "-y");
}

TEST(CalibrationTest, RejectsBadOptionsAndInput) {
  const Strands s = hairstyle(HairStyle::kShort, 50);
  for (const auto& [up, front] : std::vector<std::pair<std::string, std::string>>{
           {"y", ""}, {"+Y", ""}, {"up", ""}, {"", "+w"}, {"+y", "-y"}, {"+z", "+z"}}) {
    CalibrationOptions o;
    o.up = up;
    o.front = front;
    EXPECT_THROW(calibrate(s, o), InvalidArgument) << up << " " << front;
  }
  EXPECT_THROW(calibrate(Strands{}), InvalidData);
  Strands few;
  for (int i = 0; i < 3; ++i) {
    const std::vector<Vec3f> pts = {Vec3f(float(i), 0, 0), Vec3f(float(i), -1, 0)};
    few.add_strand(pts);
  }
  const std::vector<Vec3f> single = {Vec3f(5, 5, 5)};
  few.add_strand(single);  // no extent: does not count
  EXPECT_THROW(calibrate(few), InvalidData);
}

// Real files with known conventions, all y-up with the face along +z:
// harolongo (USC-HairSalon, a scalp cap centred at the origin: sphere cue
// for up, hairline tilt for front), sintel and ratboy_mohawk (TressFX
// characters standing on the ground plane; ratboy's roots are a strip
// from the head down the back, no sphere). testhair1 is a ball of fur with
// no up or front; it only has to calibrate without error.
class RealFileCalibration : public ::testing::TestWithParam<const char*> {};

TEST_P(RealFileCalibration, IsYUpWithTheFaceAlongZ) {
  HAIRFAB_REQUIRE_SHARED_DATA(GetParam());
  const Calibration c = calibrate(io::read_strands(testing::shared_data(GetParam())));
  EXPECT_EQ(c.up, "+y");
  EXPECT_EQ(c.front, "+z");
}

INSTANTIATE_TEST_SUITE_P(Files, RealFileCalibration,
                         ::testing::Values("harolongo.data", "sintel.tfx", "ratboy_mohawk.tfx"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

TEST(CalibrationTest, BallOfFurCalibratesWithoutError) {
  HAIRFAB_REQUIRE_SHARED_DATA("testhair1.tfx");
  EXPECT_NO_THROW(calibrate(io::read_strands(testing::shared_data("testhair1.tfx"))));
}

}  // namespace
}  // namespace hairfab
