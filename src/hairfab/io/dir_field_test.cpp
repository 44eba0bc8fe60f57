#include "hairfab/io/dir_field.h"

#include <gtest/gtest.h>

#include "hairfab/testing/testing.h"

namespace hairfab::io {
namespace {

using testing::as_span;
using testing::expect_io_error;

std::vector<Vec3f> some_directions(std::size_t n) {
  std::vector<Vec3f> d;
  for (std::size_t i = 0; i < n; ++i)
    d.push_back(Vec3f(std::sin(0.7f * i), std::cos(1.3f * i), 0.1f * i - 0.37f).normalized());
  return d;
}

TEST(DirField, LayoutIsThePapersDatabaseFormat) {
  const std::string text = serialize_direction_field({Vec3f(1, 0, 0), Vec3f(0, -1, 0.5f)});
  EXPECT_EQ(text, "1\n0 2\n1 0 0\n0 -1 0.5\n");
}

TEST(DirField, RoundTripIsExact) {
  const std::vector<Vec3f> d = some_directions(200);
  EXPECT_EQ(parse_direction_field(as_span(serialize_direction_field(d)), "rt.dir"), d);
  EXPECT_TRUE(parse_direction_field(as_span(serialize_direction_field({})), "e.dir").empty());
  testing::TempDir dir;
  write_direction_field(d, dir.path() / "m.dir");
  EXPECT_EQ(read_direction_field(dir.path() / "m.dir"), d);
}

TEST(DirField, ErrorsNameTheProblem) {
  auto parse = [](const std::string& s) { return parse_direction_field(as_span(s), "x.dir"); };
  expect_io_error([&] { parse(""); }, "header line '1'");
  expect_io_error([&] { parse("2\n0 1\n"); }, "first line must be '1'");
  expect_io_error([&] { parse("1\n1 1\n"); }, "'0 <numVertices>'");
  expect_io_error([&] { parse("1\n0 -3\n"); }, "does not fit");
  expect_io_error([&] { parse("1\n0 99999999999\n0 0 1\n"); }, "does not fit");
  expect_io_error([&] { parse("1\n0 2\n0 0 1\n"); }, "unexpected end of file");
  expect_io_error([&] { parse("1\n0 1\n0 0\n"); }, "three numbers");
  expect_io_error([&] { parse("1\n0 1\n0 0 1 4\n"); }, "got more");
  expect_io_error([&] { parse("1\n0 1\n0 nan 1\n"); }, "x.dir");
  expect_io_error([&] { parse("1\n0 1\n0 0 1\n0 1 0\n"); }, "after 1 directions");
  expect_io_error([&] { read_direction_field("/nonexistent/a.dir"); }, "/nonexistent/a.dir");
}

TEST(DirField, MutationsFailCleanly) {
  const std::string text = serialize_direction_field(some_directions(20));
  auto parse = [](std::span<const char> b) { parse_direction_field(b, "m.dir"); };
  testing::expect_truncations_are_safe(as_span(text), parse);
  testing::expect_bit_flips_are_safe(as_span(text), parse);
}

}  // namespace
}  // namespace hairfab::io
