// Cross-format proofs: the Bangs_100 capture in five formats holds the same
// strands; every strand format round-trips through the dispatcher; format
// selection by extension and by name.
#include "hairfab/io/strand_io.h"

#include <gtest/gtest.h>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/mesh_io.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/atomic_file.h"

namespace hairfab::io {
namespace {

TEST(StrandIo, BangsFiveFormatsAgreePointForPoint) {
  const char* files[] = {"Bangs_100.data", "Bangs_100.hair", "Bangs_100.bin",
                         "Bangs_100_ascii.ply", "Bangs_100_binary.ply"};
  for (const char* f : files) HAIRFAB_REQUIRE_SHARED_DATA(f);
  Strands reference = read_strands(testing::shared_data(files[0]));
  ASSERT_EQ(reference.num_strands(), 100u);
  ASSERT_EQ(reference.num_points(), 1165u);
  for (const char* f : files) {
    SCOPED_TRACE(f);
    Strands s = read_strands(testing::shared_data(f));
    // Binary formats store the same float32 values; the ascii PLY prints
    // them with up to 9 significant digits (hapPLY), so allow one ulp-ish.
    EXPECT_TRUE(testing::strands_match(reference, s, 1e-4f));
  }
}

// Reads back what `format` wrote of `s`. Formats with a fixed unit convert
// on write (USC .data is cm, CT2Hair .bin mm); formats without one store the
// numbers as given, so the physical unit is the writer's input unit.
Strands convert_through(const Strands& s, StrandFormat format) {
  Strands back = parse_strands(serialize_strands(s, format), format, "x");
  if (back.unit == LengthUnit::kUnknown) back.unit = s.unit;
  return back;
}

Strands in_millimetres(Strands s) {
  for (auto& p : s.points) p *= static_cast<float>(unit_scale(s.unit, LengthUnit::kMillimeter));
  s.unit = LengthUnit::kMillimeter;
  return s;
}

TEST(StrandIo, EveryFormatRoundTripsThroughFiles) {
  testing::TempDir dir;
  Strands s = testing::make_helix_strands(20, 12, 5);
  for (StrandFormat f : all_strand_formats()) {
    for (bool ascii : {false, true}) {
      if (ascii && f != StrandFormat::kPly) continue;
      SCOPED_TRACE(std::string(strand_format_name(f)) + (ascii ? " ascii" : ""));
      auto path = dir / ("x." + std::string(strand_format_name(f)));
      write_strands(s, path, std::nullopt, {.ascii = ascii});
      Strands back = read_strands(path);
      if (back.unit == LengthUnit::kUnknown) back.unit = s.unit;
      EXPECT_TRUE(testing::strands_match(in_millimetres(s), in_millimetres(back), 1e-5f));
      // Writing what was read reproduces the file byte for byte.
      std::string again = serialize_strands(back, f, {.ascii = ascii});
      std::vector<char> original = read_file_bytes(path);
      EXPECT_EQ(again, std::string(original.begin(), original.end()));
    }
  }
}

TEST(StrandIo, ConversionBetweenAnyTwoFormatsPreservesStrands) {
  Strands s = testing::make_helix_strands(15, 9, 11);
  const Strands reference = in_millimetres(s);
  for (StrandFormat a : all_strand_formats()) {
    Strands via_a = convert_through(s, a);
    for (StrandFormat b : all_strand_formats()) {
      SCOPED_TRACE(std::string(strand_format_name(a)) + " -> " + std::string(strand_format_name(b)));
      Strands via_b = convert_through(via_a, b);
      // Exact when no unit conversion happened; one float rounding per
      // conversion otherwise (coordinates are about 30 mm).
      EXPECT_TRUE(testing::strands_match(reference, in_millimetres(via_b), 1e-5f));
    }
  }
}

TEST(StrandIo, FormatFromExtensionAndName) {
  EXPECT_EQ(strand_format_from_path("a/b/Hair.TFX"), StrandFormat::kTfx);
  EXPECT_EQ(parse_strand_format("bin"), StrandFormat::kCt2Hair);
  EXPECT_FALSE(strand_format_from_path("x.abc").has_value());
  EXPECT_THROW(read_strands("x.abc"), InvalidArgument);
  EXPECT_THROW(read_strands("/nonexistent/x.data"), IoError);
  testing::TempDir dir;
  write_bytes_atomically(dir / "empty.data", "");
  EXPECT_THROW(read_strands(dir / "empty.data"), IoError);
}

TEST(StrandIo, ReadsEveryRealFile) {
  struct Expect {
    const char* name;
    std::size_t strands;
  } files[] = {{"harolongo.data", 7905}, {"sintel.tfx", 11400}, {"ratboy_mohawk.tfx", 0},
               {"testhair1.tfx", 0}};
  for (const auto& f : files) HAIRFAB_REQUIRE_SHARED_DATA(f.name);
  for (const auto& f : files) {
    SCOPED_TRACE(f.name);
    Strands s = read_strands(testing::shared_data(f.name));
    EXPECT_NO_THROW(s.validate({.allow_empty_strands = true}));
    if (f.strands) {
      EXPECT_EQ(s.num_strands(), f.strands);
    }
    EXPECT_GT(s.num_points(), s.num_strands());
  }
}

TEST(MeshIo, ReadsRealHeadsAndDetectsContent) {
  const char* heads[] = {"Bangs_head.ply", "sintel_head.obj", "wig_head.obj"};
  for (const char* name : heads) HAIRFAB_REQUIRE_SHARED_DATA(name);
  HAIRFAB_REQUIRE_SHARED_DATA("Bangs_100_binary.ply");
  for (const char* name : heads) {
    SCOPED_TRACE(name);
    EXPECT_EQ(detect_content(testing::shared_data(name)), FileContent::kMesh);
    TriMesh m = read_mesh(testing::shared_data(name));
    EXPECT_NO_THROW(m.validate());
    EXPECT_GT(m.num_faces(), 100u);
  }
  EXPECT_EQ(detect_content(testing::shared_data("Bangs_100_binary.ply")), FileContent::kStrands);
}

TEST(MeshIo, EveryFormatRoundTripsTheBox) {
  testing::TempDir dir;
  TriMesh box = testing::make_box_mesh({-1, 0, 2}, {1, 3, 4});
  for (const char* ext : {"ply", "obj", "stl", "3mf"}) {
    SCOPED_TRACE(ext);
    auto path = dir / (std::string("box.") + ext);
    write_mesh(box, path);
    TriMesh back = read_mesh(path);
    ASSERT_EQ(back.num_faces(), box.num_faces());
    EXPECT_NEAR(back.signed_volume(), box.signed_volume(), 1e-5);
    EXPECT_NEAR(back.area(), box.area(), 1e-5);
  }
}

}  // namespace
}  // namespace hairfab::io
