#include "hairfab/util/options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hairfab/util/json.h"
#include "hairfab/util/report.h"

namespace hairfab {

enum class Shape { kRound, kFlat };
template <>
struct EnumNames<Shape> {
  static constexpr std::array<std::pair<Shape, std::string_view>, 2> kNames{
      {{Shape::kRound, "round"}, {Shape::kFlat, "flat"}}};
};

namespace {

struct InnerOptions {
  int depth = 8;
  double scale = 1.1;
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("depth", s.depth, {.min = 5, .max = 12, .help = "octree depth", .ref = "Chen sec. 4.3"});
    v("scale", s.scale, {.min = 1, .max = 2});
  }
};

struct OuterOptions {
  double offset_mm = 0.56;
  std::optional<double> alpha_mm;  // auto
  Shape shape = Shape::kRound;
  bool remesh = true;
  std::string name = "x";
  std::size_t faces = 100000;
  std::array<double, 3> up{0, 1, 0};
  InnerOptions poisson;
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("offset_mm", s.offset_mm, {.min = 0, .min_exclusive = true, .unit = "mm", .flag = "offset"});
    v("alpha_mm", s.alpha_mm, {.min = 0, .min_exclusive = true, .unit = "mm"});
    v("shape", s.shape);
    v("remesh", s.remesh);
    v("name", s.name);
    v("faces", s.faces, {.min = 100, .max = 1e7});
    v("up", s.up, {.min = -1, .max = 1});
    v("poisson", s.poisson);
  }
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(Options, DefaultsValidate) { EXPECT_NO_THROW(validate_fields(OuterOptions{}, "chen")); }

TEST(Options, ValidationNamesTheDottedPathAndTheRange) {
  OuterOptions o;
  o.poisson.depth = 14;
  EXPECT_EQ(error_of([&] { validate_fields(o, "chen"); }), "chen.poisson.depth must be in [5, 12], got 14");
  o = {};
  o.offset_mm = 0;
  EXPECT_EQ(error_of([&] { validate_fields(o); }), "offset_mm must be > 0, got 0");
  o = {};
  o.poisson.scale = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of([&] { validate_fields(o); }), "poisson.scale must be a number, got nan");
  o = {};
  o.alpha_mm = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(error_of([&] { validate_fields(o); }), "alpha_mm must be finite, got -inf");
  o = {};
  o.up = {0, 2, 0};
  EXPECT_EQ(error_of([&] { validate_fields(o); }), "up must be in [-1, 1], got 2");
}

TEST(Options, SetFieldParsesChecksAndRejects) {
  OuterOptions o;
  set_field(o, "poisson.depth", "10");
  EXPECT_EQ(o.poisson.depth, 10);
  set_field(o, "shape", "flat");
  EXPECT_EQ(o.shape, Shape::kFlat);
  set_field(o, "alpha_mm", "3");
  ASSERT_TRUE(o.alpha_mm);
  EXPECT_DOUBLE_EQ(*o.alpha_mm, 3);
  set_field(o, "alpha_mm", "auto");
  EXPECT_FALSE(o.alpha_mm);
  set_field(o, "up", "0,0,1");
  EXPECT_EQ(o.up[2], 1);
  set_field(o, "remesh", "false");
  EXPECT_FALSE(o.remesh);
  EXPECT_EQ(error_of([&] { set_field(o, "poisson.depth", "14", "chen"); }),
            "chen.poisson.depth must be in [5, 12], got 14");
  EXPECT_EQ(error_of([&] { set_field(o, "poisson.depth", "8.5"); }),
            "poisson.depth expects an integer, got '8.5'");
  EXPECT_EQ(error_of([&] { set_field(o, "shape", "square"); }), "shape expects round or flat, got 'square'");
  EXPECT_EQ(error_of([&] { set_field(o, "poisson.dept", "8"); }), "poisson.dept is not an option here");
  EXPECT_EQ(error_of([&] { set_field(o, "faces", "-5"); }), "faces expects an integer in the type's range, got '-5'");
  EXPECT_EQ(error_of([&] { set_field(o, "up", "1,2"); }), "up expects 3 comma-separated numbers, got '1,2'");
  EXPECT_EQ(o.poisson.depth, 10);  // a rejected value leaves the field as it was
}

TEST(Options, DescriptionsComeFromTheOneDeclaration) {
  const auto fields = describe_fields<OuterOptions>("chen");
  ASSERT_EQ(fields.size(), 9u);
  EXPECT_EQ(fields[0].path, "chen.offset_mm");
  EXPECT_EQ(fields[0].default_value, "0.56");
  EXPECT_EQ(fields[0].range, "> 0");
  EXPECT_EQ(fields[0].info.unit, "mm");
  EXPECT_EQ(fields[1].default_value, "auto");
  EXPECT_TRUE(fields[1].optional);
  EXPECT_EQ(fields[2].range, "round or flat");
  EXPECT_EQ(fields[7].path, "chen.poisson.depth");
  EXPECT_EQ(fields[7].range, "in [5, 12]");
  EXPECT_EQ(fields[7].info.ref, "Chen sec. 4.3");
  EXPECT_EQ(fields[7].type, "int");
}

TEST(Options, JsonRoundTripAndUnknownKeys) {
  OuterOptions o;
  o.poisson.depth = 11;
  o.alpha_mm = 2.5;
  o.shape = Shape::kFlat;
  o.offset_mm = 0.1 + 0.2;  // not exactly representable: the round trip must keep every bit
  const Json j = to_json(o);
  EXPECT_EQ(j["poisson"]["depth"], 11);
  EXPECT_EQ(j["shape"], "flat");
  OuterOptions back;
  options_from_json(back, j);
  EXPECT_EQ(to_json(back), j);
  EXPECT_EQ(back.offset_mm, o.offset_mm);
  // Dotted keys work as nested objects do; null unsets an optional.
  options_from_json(back, Json::parse(R"({"poisson.depth": 6, "alpha_mm": null})"));
  EXPECT_EQ(back.poisson.depth, 6);
  EXPECT_FALSE(back.alpha_mm);
  EXPECT_EQ(error_of([&] { options_from_json(back, Json::parse(R"({"poisson": {"deep": 6}})"), "chen"); }),
            "chen.poisson.deep is not an option here");
  EXPECT_EQ(error_of([&] { options_from_json(back, Json::parse("[1]"), "chen"); }),
            "chen must be a JSON object");
}

TEST(Report, EventsAreCodesWithTypedFields) {
  Report r;
  r.add_event("rewrap.applied", {{"offset_mm", 0.84}, {"reason", std::string("self_intersections")}});
  r.add_event("remesh.retry", {{"attempt", std::int64_t{2}}});
  r.add_event("remesh.retry", {{"attempt", std::int64_t{3}}});
  EXPECT_TRUE(r.has_event("rewrap.applied"));
  EXPECT_FALSE(r.has_event("rewrap"));
  EXPECT_EQ(r.count_events("remesh.retry"), 2u);
  EXPECT_DOUBLE_EQ(r.find_event("rewrap.applied")->number("offset_mm"), 0.84);
  EXPECT_TRUE(std::isnan(r.find_event("rewrap.applied")->number("reason")));
  EXPECT_EQ(describe(*r.find_event("rewrap.applied")), "rewrap.applied (offset_mm=0.84, reason=self_intersections)");
  const Json j = to_json(r);
  EXPECT_EQ(j["events"][0]["code"], "rewrap.applied");
  EXPECT_EQ(j["events"][2]["attempt"], 3);
}

TEST(Report, StagesCountersMetrics) {
  Report r;
  {
    ScopedStage s(&r, "reconstruct");
  }
  r.add_stage("remesh", 0.5);
  r.add_stage("remesh", 0.25);
  EXPECT_EQ(r.stages.size(), 3u);
  EXPECT_EQ(r.stages[0].name, "reconstruct");
  EXPECT_GE(r.stages[0].seconds, 0.0);
  EXPECT_DOUBLE_EQ(r.stage_seconds("remesh"), 0.75);
  r.add_counter("faces", 10);
  r.add_counter("faces", 5);
  EXPECT_EQ(r.counter("faces"), 15);
  EXPECT_EQ(r.counter("none"), 0);
  r.set_metric("mean_mm", 1.5);
  r.set_metric("nan", std::numeric_limits<double>::quiet_NaN());
  EXPECT_DOUBLE_EQ(r.metric("mean_mm"), 1.5);
  const Json j = to_json(r);
  EXPECT_EQ(j["counters"]["faces"], 15);
  EXPECT_TRUE(j["metrics"]["nan"].is_null());
  EXPECT_EQ(j["stages"][1]["name"], "remesh");
}

}  // namespace
}  // namespace hairfab
