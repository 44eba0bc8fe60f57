#include "hairfab/appearance/appearance_database.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "hairfab/appearance/earth_movers_distance.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/testing/hairstyles.h"
#include "hairfab/util/error.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

namespace fs = std::filesystem;

// A small database: a short straight hairstyle on the parametric head, a
// 64x48 back view, a few configurations.
struct SmallDatabase {
  Strands strands = testing::generated_hairstyle(HairStyle::kStraight, 2000, 12);
  TriMesh head = ParametricHead().mesh(12);

  AppearanceDatabase fresh(int samples = 24, int configurations = 4) const {
    AppearanceDatabase db;
    db.options.samples = samples;
    db.options.configurations = configurations;
    db.options.width = 64;
    db.options.height = 48;
    db.options.samples_per_pixel = 1;
    db.options.feature.clusters = 12;
    db.options.feature.min_pixels = 100;  // 64x48 renders
    db.hairstyle.name = "straight";
    db.hairstyle.strands = strands.num_strands();
    db.hairstyle.points = strands.num_points();
    db.hairstyle.fingerprint = appearance_fingerprint(strands);
    return db;
  }
  AppearanceDatabase built(int samples = 24, int configurations = 4) const {
    AppearanceDatabase db = fresh(samples, configurations);
    build_appearance_database(db, strands, &head);
    return db;
  }
};

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

fs::path temp_path(const std::string& name) {
  return fs::temp_directory_path() / ("hairfab_appearance_db_" + name + ".hfdb");
}

TEST(AppearanceDatabase, SamplesFollowTheSectionFourTwoRanges) {
  AppearanceDatabaseOptions o;
  o.samples = 2000;
  o.configurations = 20;
  for (std::size_t i = 0; i < std::size_t(o.samples); ++i) {
    const AppearanceParams p = appearance_sample_params(o, i);
    for (float lobe : {p.alpha_r_deg, p.alpha_tt_deg, p.alpha_trt_deg}) {
      EXPECT_GE(lobe, 2.f);
      EXPECT_LE(lobe, 20.f);
    }
    EXPECT_GE(p.eumelanin_hat, 0.f);
    EXPECT_LE(p.eumelanin_hat, 1.f);
    // The noise is the configuration's, and configurations are consecutive blocks.
    const int c = appearance_sample_configuration(o, i);
    EXPECT_EQ(p.noise, appearance_configuration(o, c).noise);
    if (i > 0) {
      EXPECT_GE(c, appearance_sample_configuration(o, i - 1));
    }
  }
  EXPECT_EQ(appearance_sample_configuration(o, 0), 0);
  EXPECT_EQ(appearance_sample_configuration(o, std::size_t(o.samples) - 1), o.configurations - 1);
  // Stratified noise: configuration c in the c-th slice of [0.3, 1]; jitter within 2.5 deg.
  for (int c = 0; c < o.configurations; ++c) {
    const AppearanceConfiguration k = appearance_configuration(o, c);
    const float slice = 0.7f / float(o.configurations);
    EXPECT_GE(k.noise, 0.3f + slice * float(c) - 1e-6f);
    EXPECT_LE(k.noise, 0.3f + slice * float(c + 1) + 1e-6f);
    EXPECT_LE(std::abs(k.view_yaw_deg), 2.5f);
    EXPECT_LE(std::abs(k.flash_azimuth_deg), 2.5f);
    EXPECT_LE(std::abs(k.flash_elevation_deg - o.flash_elevation_deg), 2.5f);
  }
  // The melanins cover [0, 1] roughly uniformly (sec. 4.2's U[0, 1]).
  double mean = 0;
  for (std::size_t i = 0; i < 2000; ++i) mean += appearance_sample_params(o, i).pheomelanin_hat;
  EXPECT_NEAR(mean / 2000, 0.5, 0.03);
}

TEST(AppearanceDatabase, WritesAndReadsBackEverySample) {
  const SmallDatabase s;
  AppearanceDatabase db = s.fresh(12, 3);
  db.options.thumbnails = true;
  db.options.thumbnail_width = 16;
  build_appearance_database(db, s.strands, &s.head);
  ASSERT_TRUE(db.complete());
  ASSERT_EQ(db.thumbnails.size(), 12u);
  const fs::path path = temp_path("roundtrip");
  write_appearance_database(db, path);
  const AppearanceDatabase back = read_appearance_database(path);
  EXPECT_EQ(back.hairstyle.fingerprint, db.hairstyle.fingerprint);
  EXPECT_EQ(back.options.samples, 12);
  ASSERT_EQ(back.samples.size(), db.samples.size());
  for (std::size_t i = 0; i < db.samples.size(); ++i) {
    EXPECT_EQ(back.samples[i].configuration, db.samples[i].configuration);
    EXPECT_EQ(back.samples[i].params.alpha_trt_deg, db.samples[i].params.alpha_trt_deg);
    EXPECT_EQ(earth_movers_distance(back.samples[i].feature, db.samples[i].feature), 0.0);
    EXPECT_EQ(back.thumbnails[i], db.thumbnails[i]);
  }
  // Different materials give different features: the database is not constant.
  EXPECT_GT(earth_movers_distance(db.samples[0].feature, db.samples[1].feature), 1.0);
  fs::remove(path);
}

// An interrupted build, resumed from its last checkpoint, gives the bytes of
// an uninterrupted one.
TEST(AppearanceDatabase, ResumedBuildEqualsAnUninterruptedOne) {
  const SmallDatabase s;
  const fs::path whole = temp_path("whole"), part = temp_path("part");
  write_appearance_database(s.built(), whole);

  struct Interrupted {};
  AppearanceDatabase db = s.fresh();
  AppearanceBuildCallbacks callbacks;
  callbacks.checkpoint_seconds = 0;  // a checkpoint after every sample
  callbacks.checkpoint = [&](const AppearanceDatabase& d) {
    write_appearance_database(d, part);
    if (d.samples.size() == 9) throw Interrupted{};  // "killed" mid-configuration
  };
  EXPECT_THROW(build_appearance_database(db, s.strands, &s.head, callbacks), Interrupted);
  AppearanceDatabase resumed = read_appearance_database(part);
  EXPECT_EQ(resumed.samples.size(), 9u);
  EXPECT_FALSE(resumed.complete());
  Report report;
  build_appearance_database(resumed, s.strands, &s.head, {}, &report);
  EXPECT_TRUE(report.has_event("appearance.resumed"));
  write_appearance_database(resumed, part);
  EXPECT_EQ(file_bytes(part), file_bytes(whole));
  fs::remove(whole);
  fs::remove(part);
}

TEST(AppearanceDatabase, RefusesAnotherHairstyle) {
  const SmallDatabase s;
  AppearanceDatabase db = s.fresh();
  const Strands other = testing::generated_hairstyle(HairStyle::kWavy, 400, 12);
  EXPECT_THROW(build_appearance_database(db, other, &s.head), InvalidData);
  db.options.configurations = 100;  // more configurations than samples
  EXPECT_THROW(build_appearance_database(db, s.strands, &s.head), InvalidArgument);
}

TEST(AppearanceDatabase, RefusesOtherVersions) {
  const SmallDatabase s;
  AppearanceDatabase db = s.built(4, 2);
  const fs::path path = temp_path("version");
  db.format_version = kAppearanceDatabaseFormatVersion + 1;
  write_appearance_database(db, path);
  try {
    read_appearance_database(path);
    ADD_FAILURE() << "another format version was read";
  } catch (const InvalidData& e) {
    EXPECT_NE(std::string(e.what()).find("format version"), std::string::npos) << e.what();
  }
  db.format_version = kAppearanceDatabaseFormatVersion;
  db.renderer_version = kHairRendererVersion + 1;
  write_appearance_database(db, path);
  try {
    read_appearance_database(path);
    ADD_FAILURE() << "another renderer version was read";
  } catch (const InvalidData& e) {
    EXPECT_NE(std::string(e.what()).find("renderer version"), std::string::npos) << e.what();
  }
  fs::remove(path);
}

// Mutations: every truncation, bit flips anywhere and absurd counts give an
// hairfab::Error (IoError / InvalidData), never a crash or a huge allocation.
TEST(AppearanceDatabase, ReaderSurvivesTruncationsBitFlipsAndAbsurdCounts) {
  const SmallDatabase s;
  const fs::path good = temp_path("good"), bad = temp_path("bad");
  write_appearance_database(s.built(6, 2), good);
  const std::string bytes = file_bytes(good);
  const auto write_bytes = [&](const std::string& b) {
    std::ofstream out(bad, std::ios::binary);
    out.write(b.data(), std::streamsize(b.size()));
  };
  for (std::size_t n = 0; n < bytes.size(); n += std::max<std::size_t>(1, bytes.size() / 300)) {
    write_bytes(bytes.substr(0, n));
    EXPECT_THROW(read_appearance_database(bad), Error) << "truncated to " << n;
  }
  Rng rng(7);
  int accepted = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::string b = bytes;
    const std::size_t at = std::size_t(rng.uniform() * double(b.size()));
    b[at] = char(b[at] ^ (1 << int(rng.uniform() * 8)));
    write_bytes(b);
    try {
      const AppearanceDatabase db = read_appearance_database(bad);
      // A flip the reader cannot see (a low mantissa bit of a colour) must
      // still leave a valid database.
      for (const AppearanceSample& smp : db.samples) validate_signature(smp.feature, "flipped");
      ++accepted;
    } catch (const Error&) {
    }
  }
  EXPECT_LT(accepted, 400);
  // Absurd counts: the header length and the sample count.
  const std::size_t header_at = 8, header_length = *reinterpret_cast<const std::uint32_t*>(&bytes[8]);
  std::string b = bytes;
  const std::uint32_t huge = 0xfffffff0u;
  std::memcpy(&b[header_at], &huge, 4);
  write_bytes(b);
  EXPECT_THROW(read_appearance_database(bad), IoError);
  b = bytes;
  const std::uint64_t many = std::uint64_t(1) << 60;
  std::memcpy(&b[header_at + 4 + header_length], &many, 8);
  write_bytes(b);
  EXPECT_THROW(read_appearance_database(bad), IoError);
  write_bytes("not a database at all");
  EXPECT_THROW(read_appearance_database(bad), IoError);
  fs::remove(good);
  fs::remove(bad);
}

// The re-shaded database render and a fresh render of the same sample are
// the same image (DualReshader's promise), so a database sample's render has
// exactly the stored feature.
TEST(AppearanceDatabase, ASampleRenderedAfreshHasItsStoredFeature) {
  const SmallDatabase s;
  const AppearanceDatabase db = s.built(8, 2);
  for (std::size_t i : {std::size_t(0), std::size_t(5)}) {
    const AppearanceSample& smp = db.samples[i];
    const HairImage image =
        render_appearance_sample(db, s.strands, &s.head, smp.configuration, smp.params);
    const ColorSignature f = appearance_render_feature(image, db.options.feature);
    EXPECT_EQ(earth_movers_distance(f, smp.feature), 0.0) << "sample " << i;
  }
}

}  // namespace
}  // namespace hairfab
