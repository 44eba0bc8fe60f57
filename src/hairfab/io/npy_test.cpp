#include "hairfab/io/npy.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "hairfab/io/byte_reader.h"
#include "hairfab/testing/testing.h"

namespace hairfab::io {
namespace {

using testing::as_span;

const std::string kSource = "fixture.npy";

IoError expect_io_error(const std::string& bytes, const std::string& needle) {
  return testing::expect_binary_io_error([](std::span<const char> b) { parse_npy_strands(b, kSource); }, bytes,
                                         kSource, needle);
}

// A hand-made .npy: magic, version, header length, the dict text, the data.
std::string make_npy(const std::string& dict, const std::string& data, int major = 1) {
  std::string out = "\x93NUMPY";
  out.push_back(static_cast<char>(major));
  out.push_back('\0');
  const std::string header = dict + "\n";
  if (major == 1)
    append_pod(out, static_cast<std::uint16_t>(header.size()));
  else
    append_pod(out, static_cast<std::uint32_t>(header.size()));
  return out + header + data;
}

template <typename T>
std::string raw(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

Strands geometry_only(Strands s) {
  s.thickness.clear();
  s.colors.clear();
  s.unit = LengthUnit::kUnknown;
  return s;
}

TEST(Npy, RoundTripIsBitExact) {
  const Strands s = testing::make_helix_strands(20, 11, 8);
  const std::string bytes = serialize_npy_strands(s);
  EXPECT_EQ(parse_npy_strands(as_span(bytes), kSource), geometry_only(s));
}

TEST(Npy, HeaderIsNumpyStyle) {
  const std::string bytes = serialize_npy_strands(testing::make_helix_strands(2, 3));
  ASSERT_GT(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  std::uint16_t len;
  std::memcpy(&len, bytes.data() + 8, 2);
  EXPECT_EQ((10u + len) % 64, 0u);  // data aligned as numpy aligns it
  const std::string header = bytes.substr(10, len);
  EXPECT_EQ(header.rfind("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3, 3), }", 0), 0u);
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(bytes.size(), 10u + len + 2 * 3 * 12);
}

TEST(Npy, EmptyStrandSetRoundTrips) {
  const Strands none;
  EXPECT_EQ(parse_npy_strands(as_span(serialize_npy_strands(none)), kSource), none);
  // (0, P, 3) is an empty set too.
  EXPECT_EQ(
      parse_npy_strands(
          as_span(make_npy("{'descr': '<f4', 'fortran_order': False, 'shape': (0, 7, 3)}", "")),
          kSource)
          .num_strands(),
      0u);
}

TEST(Npy, ReadsFloat64AndVersion2AndLooseDicts) {
  const std::vector<double> d = {1, 2, 3, 4, 5, 6, 7.5, 8, 9, -1, -2, -3};
  const Strands a = parse_npy_strands(
      as_span(make_npy("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2, 3), }", raw(d))),
      kSource);
  ASSERT_EQ(a.num_strands(), 2u);
  EXPECT_EQ(a.strand(1)[0], Vec3f(7.5f, 8, 9));
  // Another key order, double quotes, no spaces, version 2.0 (uint32 length).
  const std::vector<float> f = {1, 2, 3, 4, 5, 6};
  const Strands b = parse_npy_strands(
      as_span(
          make_npy("{\"shape\":(1,2,3),\"fortran_order\":False,\"descr\":\"<f4\"}   ", raw(f), 2)),
      kSource);
  ASSERT_EQ(b.num_strands(), 1u);
  EXPECT_EQ(b.strand(0)[1], Vec3f(4, 5, 6));
  // A float64 value beyond float range is not finite once converted.
  const std::vector<double> big = {1e300, 0, 0};
  expect_io_error(
      make_npy("{'descr': '<f8', 'fortran_order': False, 'shape': (1, 1, 3), }", raw(big)),
      "strand 0 point 0 is not finite");
}

TEST(Npy, RejectsWhatItCannotRepresent) {
  const std::vector<float> f(6, 1.f);
  auto with = [&](const std::string& dict) { return make_npy(dict, raw(f)); };
  expect_io_error(with("{'descr': '>f4', 'fortran_order': False, 'shape': (1, 2, 3), }"),
                  "unsupported dtype '>f4'");
  expect_io_error(with("{'descr': '<i4', 'fortran_order': False, 'shape': (1, 2, 3), }"),
                  "unsupported dtype");
  expect_io_error(with("{'descr': '<f4', 'fortran_order': True, 'shape': (1, 2, 3), }"),
                  "fortran_order");
  expect_io_error(with("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }"),
                  "shape (2, 3) is not");
  expect_io_error(with("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 3, 2), }"),
                  "is not (#strands, #points, 3)");
  expect_io_error(with("{'descr': '<f4', 'fortran_order': False, 'shape': (6,), }"), "shape (6,)");
  expect_io_error(with("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 0, 3), }"),
                  "without points");
  expect_io_error(with("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 3, 3), }"), "remain");
  expect_io_error(with("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 1, 3), }"),
                  "trailing");
}

TEST(Npy, RejectsMalformedHeaders) {
  const std::vector<float> f(6, 1.f);
  auto with = [&](const std::string& dict) { return make_npy(dict, raw(f)); };
  expect_io_error("", "empty file");
  expect_io_error("\x93NUMPZ", "magic");
  std::string v4 = serialize_npy_strands(testing::make_helix_strands(1, 2));
  v4[6] = 4;
  EXPECT_EQ(*expect_io_error(v4, "version 4.0").where().byte_offset, 6u);
  expect_io_error(with("{'descr': '<f4', 'shape': (1, 2, 3), }"), "no 'fortran_order'");
  expect_io_error(
      with("{'descr': '<f4', 'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 3)}"),
      "duplicate key 'descr'");
  expect_io_error(with("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 3), 'x': 1}"),
                  "unexpected key 'x'");
  expect_io_error(with("{'descr': '<f4', 'fortran_order': Maybe, 'shape': (1, 2, 3)}"),
                  "True or False");
  expect_io_error(with("{'descr': '<f4', 'fortran_order': False, 'shape': (1, -2, 3)}"),
                  "non-negative integer");
  expect_io_error(
      with("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 99999999999999999999999, 3)}"),
      "too large");
  expect_io_error(with("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 3)} x"),
                  "after the header dict");
  expect_io_error(with("{'descr: '<f4'}"), "npy header");
  // Shapes whose product overflows or dwarfs the file never allocate.
  expect_io_error(with("{'descr': '<f4', 'fortran_order': False, 'shape': "
                       "(4294967296, 4294967296, 3)}"),
                  "overflows");
  expect_io_error(with("{'descr': '<f4', 'fortran_order': False, 'shape': (2147483647, 1000, 3)}"),
                  "remain");
  // The header length itself past the end.
  std::string len = serialize_npy_strands(testing::make_helix_strands(1, 2));
  len[8] = '\xff';
  len[9] = '\xff';
  expect_io_error(len, "header dict");
}

TEST(Npy, RejectsNonFinitePointNamingIt) {
  std::string bytes = serialize_npy_strands(testing::make_helix_strands(3, 4));
  const std::size_t data = bytes.size() - 3 * 4 * 12;
  const std::size_t at = data + (2 * 4 + 1) * 12;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(bytes.data() + at + 8, &nan, 4);
  EXPECT_EQ(*expect_io_error(bytes, "strand 2 point 1 is not finite").where().byte_offset, at);
}

TEST(Npy, WriterNeedsUniformStrands) {
  const Strands s = testing::make_helix_strands(5, 6, 3, /*vary_counts=*/true);
  std::size_t first = 1;
  while (s.strand_size(first) == s.strand_size(0)) ++first;
  try {
    serialize_npy_strands(s);
    FAIL() << "non-uniform strands were written";
  } catch (const InvalidData& e) {
    EXPECT_NE(std::string(e.what()).find("strand " + std::to_string(first) + " has"),
              std::string::npos)
        << e.what();
  }
}

TEST(Npy, MutatedInputIsSafe) {
  const std::string bytes = serialize_npy_strands(testing::make_helix_strands(3, 3));
  auto parse = [](std::span<const char> b) { parse_npy_strands(b, kSource); };
  testing::expect_truncations_are_safe(as_span(bytes), parse);
  testing::expect_bit_flips_are_safe(as_span(bytes), parse, 3000, 2);
}

}  // namespace
}  // namespace hairfab::io
