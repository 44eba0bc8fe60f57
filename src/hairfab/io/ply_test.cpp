#include "hairfab/io/ply.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "hairfab/testing/testing.h"

namespace hairfab::io {
namespace {

std::span<const char> as_bytes(const std::string& s) { return testing::as_span(s); }

// One element per kind of property: every scalar type, and lists with every
// integer count type and every item type.
PlyFile make_all_types(PlyFormat format) {
  PlyFile ply;
  ply.format = format;
  ply.comments = {"first comment", "second  comment with  spaces"};
  ply.obj_info = {"made by ply_test"};
  const std::size_t n = 5;
  PlyElement scalars;
  scalars.name = "scalars";
  scalars.count = n;
  std::vector<std::int8_t> i8 = {-128, -1, 0, 1, 127};
  std::vector<std::uint8_t> u8 = {0, 1, 128, 254, 255};
  std::vector<std::int16_t> i16 = {-32768, -2, 0, 3, 32767};
  std::vector<std::uint16_t> u16 = {0, 1, 1000, 65534, 65535};
  std::vector<std::int32_t> i32 = {std::numeric_limits<std::int32_t>::min(), -7, 0, 9,
                                   std::numeric_limits<std::int32_t>::max()};
  std::vector<std::uint32_t> u32 = {0, 1, 123456789, 4000000000u, 4294967295u};
  std::vector<float> f32 = {0.1f, -0.f, std::numeric_limits<float>::denorm_min(),
                            std::numeric_limits<float>::max(), -std::numeric_limits<float>::infinity()};
  std::vector<double> f64 = {0.1, -1e-310, std::numeric_limits<double>::max(), 1.0 / 3.0,
                             std::numeric_limits<double>::infinity()};
  scalars.properties.push_back(PlyProperty::scalar<std::int8_t>("i8", i8));
  scalars.properties.push_back(PlyProperty::scalar<std::uint8_t>("u8", u8));
  scalars.properties.push_back(PlyProperty::scalar<std::int16_t>("i16", i16));
  scalars.properties.push_back(PlyProperty::scalar<std::uint16_t>("u16", u16));
  scalars.properties.push_back(PlyProperty::scalar<std::int32_t>("i32", i32));
  scalars.properties.push_back(PlyProperty::scalar<std::uint32_t>("u32", u32));
  scalars.properties.push_back(PlyProperty::scalar<float>("f32", f32));
  scalars.properties.push_back(PlyProperty::scalar<double>("f64", f64));
  ply.elements.push_back(scalars);

  PlyElement lists;
  lists.name = "lists";
  lists.count = 3;
  std::vector<std::uint64_t> offsets = {0, 2, 2, 5};  // rows of 2, 0 and 3 items
  std::vector<float> items_f = {1.5f, -2.25f, 3e-20f, 4e20f, 0.3f};
  std::vector<std::int32_t> items_i = {-5, 6, 7, -8, 9};
  std::vector<std::uint8_t> items_u8 = {1, 2, 3, 4, 5};
  std::vector<double> items_d = {1e300, -2.5, 0.1, 0.2, 0.3};
  lists.properties.push_back(PlyProperty::list<float>("lf", PlyType::kUint8, items_f, offsets));
  lists.properties.push_back(PlyProperty::list<std::int32_t>("li", PlyType::kInt8, items_i, offsets));
  lists.properties.push_back(PlyProperty::scalar<std::int16_t>("between", std::vector<std::int16_t>{4, 5, 6}));
  lists.properties.push_back(PlyProperty::list<std::uint8_t>("lu", PlyType::kUint16, items_u8, offsets));
  lists.properties.push_back(PlyProperty::list<double>("ld", PlyType::kInt32, items_d, offsets));
  lists.properties.push_back(PlyProperty::list<std::int32_t>("lq", PlyType::kUint32, items_i, offsets));
  lists.properties.push_back(PlyProperty::list<std::int32_t>("ls", PlyType::kInt16, items_i, offsets));
  ply.elements.push_back(lists);

  PlyElement empty;
  empty.name = "nothing";
  empty.count = 0;
  empty.properties.push_back(PlyProperty::scalar<float>("unused", std::vector<float>{}));
  ply.elements.push_back(empty);
  return ply;
}

void expect_same(const PlyFile& a, const PlyFile& b) {
  EXPECT_EQ(a.format, b.format);
  EXPECT_EQ(a.comments, b.comments);
  EXPECT_EQ(a.obj_info, b.obj_info);
  ASSERT_EQ(a.elements.size(), b.elements.size());
  for (std::size_t e = 0; e < a.elements.size(); ++e) {
    const PlyElement& x = a.elements[e];
    const PlyElement& y = b.elements[e];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.count, y.count);
    ASSERT_EQ(x.properties.size(), y.properties.size());
    for (std::size_t p = 0; p < x.properties.size(); ++p) {
      SCOPED_TRACE(x.name + "." + x.properties[p].name);
      EXPECT_EQ(x.properties[p].name, y.properties[p].name);
      EXPECT_EQ(x.properties[p].type, y.properties[p].type);
      EXPECT_EQ(x.properties[p].is_list, y.properties[p].is_list);
      if (x.properties[p].is_list) {
        EXPECT_EQ(x.properties[p].count_type, y.properties[p].count_type);
        EXPECT_EQ(x.properties[p].list_offsets, y.properties[p].list_offsets);
        EXPECT_EQ(x.properties[p].uniform_size, y.properties[p].uniform_size);
      }
      EXPECT_EQ(x.properties[p].values, y.properties[p].values);  // bit-exact
    }
  }
}

TEST(PlyGeneric, RoundTripsEveryTypeInEveryFormat) {
  for (PlyFormat f : {PlyFormat::kAscii, PlyFormat::kBinaryLittleEndian, PlyFormat::kBinaryBigEndian}) {
    SCOPED_TRACE(std::string(ply_format_name(f)));
    PlyFile original = make_all_types(f);
    std::string bytes = serialize_ply(original);
    PlyFile back = parse_ply(as_bytes(bytes), "all.ply");
    expect_same(original, back);
    // Writing what we read gives the same bytes.
    EXPECT_EQ(serialize_ply(back), bytes);
  }
}

TEST(PlyGeneric, UniformListsNeedNoOffsets) {
  // Rows of 3 items (triangles) with a scalar and a second, uniform list.
  PlyFile ply;
  PlyElement e;
  e.name = "face";
  e.count = 4;
  std::vector<std::int32_t> idx = {0, 1, 2, 2, 1, 3, 3, 1, 0, 7, 8, 9};
  std::vector<std::uint8_t> flags = {1, 2, 3, 4};
  std::vector<float> uv = {0.f, 1.f, 2.f, 3.f, 4.f, 5.f, 6.f, 7.f};
  e.properties.push_back(PlyProperty::uniform_list<std::int32_t>("vertex_indices", PlyType::kUint8, idx, 3));
  e.properties.push_back(PlyProperty::scalar<std::uint8_t>("flags", flags));
  e.properties.push_back(PlyProperty::uniform_list<float>("uv", PlyType::kUint16, uv, 2));
  ply.elements.push_back(e);
  for (PlyFormat f : {PlyFormat::kAscii, PlyFormat::kBinaryLittleEndian, PlyFormat::kBinaryBigEndian}) {
    SCOPED_TRACE(std::string(ply_format_name(f)));
    ply.format = f;
    std::string bytes = serialize_ply(ply);
    PlyFile back = parse_ply(as_bytes(bytes), "uniform.ply");
    expect_same(ply, back);
    const PlyProperty& list = back.elements[0].properties[0];
    EXPECT_TRUE(list.list_offsets.empty());
    EXPECT_EQ(list.list_begin(2), 6u);
    EXPECT_EQ(list.list_size(2), 3u);
    if (f != PlyFormat::kAscii) {
      // Row r starts at r * (1 + 12 + 1 + 2 + 8) bytes.
      EXPECT_EQ(*back.location(back.elements[0], 3).byte_offset, back.elements[0].data_offset + 3 * 24);
    }
    // The same rows written with explicit offsets give the same bytes.
    PlyFile explicit_offsets = ply;
    explicit_offsets.elements[0].properties[0].list_offsets = {0, 3, 6, 9, 12};
    explicit_offsets.elements[0].properties[2].list_offsets = {0, 2, 4, 6, 8};
    EXPECT_EQ(serialize_ply(explicit_offsets), bytes);
  }
  PlyFile bad = ply;
  bad.elements[0].properties[0].uniform_size = 4;  // 12 items are not 4 rows of 4
  EXPECT_THROW(serialize_ply(bad), InvalidData);
  bad.elements[0].properties[0].uniform_size = 300;  // does not fit a uchar count
  EXPECT_THROW(serialize_ply(bad), InvalidData);
}

TEST(PlyGeneric, AsciiNanRoundTripsAsNan) {
  PlyFile ply;
  ply.format = PlyFormat::kAscii;
  PlyElement e;
  e.name = "v";
  e.count = 2;
  std::vector<float> v = {std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::quiet_NaN()};
  e.properties.push_back(PlyProperty::scalar<float>("a", v));
  ply.elements.push_back(e);
  PlyFile back = parse_ply(as_bytes(serialize_ply(ply)), "nan.ply");
  EXPECT_TRUE(std::isnan(back.elements[0].properties[0].value<float>(0)));
  EXPECT_TRUE(std::isnan(back.elements[0].properties[0].value<float>(1)));
}

TEST(PlyGeneric, AcceptsBothTypeSpellings) {
  const char* names[][2] = {{"char", "int8"},   {"uchar", "uint8"}, {"short", "int16"},
                            {"ushort", "uint16"}, {"int", "int32"},   {"uint", "uint32"},
                            {"float", "float32"}, {"double", "float64"}};
  for (auto& pair : names) {
    auto a = parse_ply_type(pair[0]), b = parse_ply_type(pair[1]);
    ASSERT_TRUE(a && b) << pair[0];
    EXPECT_EQ(*a, *b);
    EXPECT_EQ(ply_type_name(*a), pair[0]);
  }
  EXPECT_FALSE(parse_ply_type("int64"));
  std::string text =
      "ply\nformat ascii 1.0\nelement v 2\nproperty int8 a\nproperty uint16 b\nproperty float64 c\n"
      "property list uint8 int32 l\nend_header\n-3 65535 0.5 2 7 -8\n4 0 1e-3 0\n";
  PlyFile ply = parse_ply(as_bytes(text), "alias.ply");
  const PlyElement& e = ply.elements[0];
  EXPECT_EQ(e.find("a")->value<int>(0), -3);
  EXPECT_EQ(e.find("b")->value<int>(0), 65535);
  EXPECT_EQ(e.find("c")->value<double>(1), 1e-3);
  EXPECT_EQ(e.find("l")->list_offsets, (std::vector<std::uint64_t>{0, 2, 2}));
  EXPECT_EQ(e.find("l")->as<int>(), (std::vector<int>{7, -8}));
}

TEST(PlyGeneric, ReadsHandWrittenBigEndian) {
  // Bytes written by hand, independent of serialize_ply.
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\nelement v 1\nproperty float f\nproperty ushort u\n"
      "property list uchar int l\nend_header\n";
  const unsigned char data[] = {0x3f, 0x80, 0x00, 0x00,  // 1.0f
                                0x01, 0x02,              // 258
                                0x02, 0xff, 0xff, 0xff, 0xfe, 0x00, 0x00, 0x01, 0x00};  // [-2, 256]
  bytes.append(reinterpret_cast<const char*>(data), sizeof data);
  PlyFile ply = parse_ply(as_bytes(bytes), "be.ply");
  const PlyElement& e = ply.elements[0];
  EXPECT_EQ(e.find("f")->value<float>(0), 1.0f);
  EXPECT_EQ(e.find("u")->value<int>(0), 258);
  EXPECT_EQ(e.find("l")->as<int>(), (std::vector<int>{-2, 256}));
}

TEST(PlyGeneric, HeaderOnlyAndCrlf) {
  std::string text =
      "ply\r\nformat ascii 1.0\r\ncomment hello\r\nelement face 3\r\nproperty list uchar int "
      "vertex_indices\r\nend_header\r\n3 0 1 2\r\n3 0 2 1\r\n4 0 1 2 0\r\n";
  PlyFile h = parse_ply_header(as_bytes(text), "crlf.ply");
  ASSERT_TRUE(h.find("face"));
  EXPECT_EQ(h.find("face")->count, 3u);
  EXPECT_TRUE(h.find("face")->properties[0].values.empty());
  EXPECT_EQ(h.comments, std::vector<std::string>{"hello"});
  PlyFile full = parse_ply(as_bytes(text), "crlf.ply");
  EXPECT_EQ(full.find("face")->properties[0].num_values(), 10u);
}

TEST(PlyGeneric, LocationOfRows) {
  // Rows of variable size: the byte offset of row r follows the list lengths.
  PlyFile ply = make_all_types(PlyFormat::kBinaryLittleEndian);
  std::string bytes = serialize_ply(ply);
  PlyFile back = parse_ply(as_bytes(bytes), "loc.ply");
  const PlyElement& lists = *back.find("lists");
  // Row 0: lf (1 + 2*4) li (1 + 2*4) between 2 lu (2 + 2) ld (4 + 16) lq (4 + 8) ls (2 + 8).
  const std::uint64_t row0 = 9 + 9 + 2 + 4 + 20 + 12 + 10;
  EXPECT_EQ(*back.location(lists, 0).byte_offset, lists.data_offset);
  EXPECT_EQ(*back.location(lists, 1).byte_offset, lists.data_offset + row0);
  const PlyElement& scalars = *back.find("scalars");
  EXPECT_EQ(*back.location(scalars, 2).byte_offset, scalars.data_offset + 2 * 26);
  EXPECT_EQ(lists.data_offset, scalars.data_offset + 5 * 26);

  PlyFile ascii = parse_ply(as_bytes(serialize_ply(make_all_types(PlyFormat::kAscii))), "loc.ply");
  // Header: ply, format, 2 comments, obj_info, 3 elements with 8 + 7 + 1 properties, end_header.
  const std::uint64_t header_lines = 1 + 1 + 2 + 1 + 3 + 16 + 1;
  EXPECT_EQ(*ascii.location(*ascii.find("scalars"), 0).line, header_lines + 1);
  EXPECT_EQ(*ascii.location(*ascii.find("lists"), 2).line, header_lines + 5 + 3);
}

// Expects parse to throw IoError whose message names the source and contains `part`.
void expect_io_error(const std::string& bytes, const std::string& part) {
  try {
    parse_ply(as_bytes(bytes), "bad.ply");
    ADD_FAILURE() << "no error for: " << bytes.substr(0, 200);
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.ply"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(PlyGeneric, BadHeadersNameTheLine) {
  expect_io_error("", "first line must be 'ply'");
  expect_io_error("plx\nformat ascii 1.0\nend_header\n", "bad.ply:1: not a PLY file");
  expect_io_error("ply\nformat utf8 1.0\nend_header\n", "bad.ply:2: unknown PLY format");
  expect_io_error("ply\nformat ascii 2.0\nend_header\n", "unsupported PLY version");
  expect_io_error("ply\nformat ascii 1.0\nelement v 1\nproperty quad x\nend_header\n",
                  "bad.ply:4: unknown property type 'quad'");
  expect_io_error("ply\nformat ascii 1.0\nproperty float x\nelement v 1\nend_header\n",
                  "bad.ply:3: 'property' before any 'element'");
  expect_io_error("ply\nformat ascii 1.0\nelement v 1\nproperty float x\n", "no 'end_header'");
  expect_io_error("ply\nformat ascii 1.0\nelement v -1\nend_header\n", "non-negative row count");
  expect_io_error("ply\nformat ascii 1.0\nelement v 1\nproperty list float int l\nend_header\n",
                  "not an integer type");
  expect_io_error("ply\nelement v 1\nformat ascii 1.0\nend_header\n", "before the 'format'");
  expect_io_error("ply\nformat ascii 1.0\nbogus line\nend_header\n", "unknown header keyword 'bogus'");
  expect_io_error("ply\nend_header\n", "no 'format'");
}

TEST(PlyGeneric, AbsurdCountsFailBeforeAllocating) {
  for (const char* fmt : {"binary_little_endian", "binary_big_endian", "ascii"}) {
    std::string bytes = std::string("ply\nformat ") + fmt +
                        " 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
                        "end_header\n1 2\n";
    expect_io_error(bytes, "4000000000");
    bytes = std::string("ply\nformat ") + fmt +
            " 1.0\nelement vertex 18446744073709551615\nproperty float x\nend_header\n1\n";
    expect_io_error(bytes, "18446744073709551615");
  }
  // Rows of zero bytes: a huge count costs nothing and allocates nothing.
  PlyFile ply = parse_ply(as_bytes(std::string("ply\nformat binary_little_endian 1.0\nelement e "
                                               "4000000000\nend_header\n")),
                          "empty.ply");
  EXPECT_EQ(ply.elements[0].count, 4000000000u);
}

TEST(PlyGeneric, ListLengthPastTheEnd) {
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uchar int "
      "vertex_indices\nend_header\n";
  const std::size_t at = bytes.size();
  bytes += '\xff';  // 255 items promised
  bytes.append(8, '\0');
  expect_io_error(bytes, "(byte " + std::to_string(at) + "): element 'face' row 0: list");
  expect_io_error(bytes, "255 items");

  std::string text =
      "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "255 1 2 3\n";
  expect_io_error(text, "bad.ply:6:");
  expect_io_error(text, "does not fit on the line");
  expect_io_error("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int l\nend_header\n"
                  "256 1 2 3\n",
                  "list length of type uchar");
  std::string negative =
      "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list char int l\nend_header\n";
  negative += '\xfe';
  expect_io_error(negative, "negative length");
}

TEST(PlyGeneric, AsciiValueErrors) {
  const std::string head = "ply\nformat ascii 1.0\nelement v 2\nproperty uchar a\nproperty float b\nend_header\n";
  expect_io_error(head + "1 2\n256 3\n", "bad.ply:8: element 'v' row 1: expected a uchar for property 'a', got '256'");
  expect_io_error(head + "1 2\n-1 3\n", "got '-1'");
  expect_io_error(head + "1 2\n1 x3\n", "expected a float for property 'b'");
  expect_io_error(head + "1 2\n1      \n", "got end of line");
  expect_io_error(head + "1 2 3\n1 2\n", "bad.ply:7: element 'v' row 0: unexpected extra value '3'");
  expect_io_error(head + "1 2\n", "declares 2 rows");
  // A float beyond the range becomes inf, a tiny one 0 (as strtof).
  PlyFile ply = parse_ply(as_bytes(head + "1 1e60\n2 1e-60\n"), "range.ply");
  EXPECT_TRUE(std::isinf(ply.elements[0].find("b")->value<float>(0)));
  EXPECT_EQ(ply.elements[0].find("b")->value<float>(1), 0.f);
}

TEST(PlyGeneric, TruncatedBinaryNamesTheByte) {
  std::string bytes = serialize_ply(make_all_types(PlyFormat::kBinaryLittleEndian));
  try {
    parse_ply(as_bytes(bytes).first(bytes.size() - 3), "cut.ply");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), "cut.ply");
    ASSERT_TRUE(e.where().byte_offset.has_value());
    EXPECT_LE(*e.where().byte_offset, bytes.size());
    EXPECT_NE(std::string(e.what()).find("(byte "), std::string::npos) << e.what();
  }
}

TEST(PlyGeneric, WriterRejectsInconsistentData) {
  PlyFile ply;
  PlyElement e;
  e.name = "v";
  e.count = 3;
  e.properties.push_back(PlyProperty::scalar<float>("x", std::vector<float>{1, 2}));
  ply.elements.push_back(e);
  EXPECT_THROW(serialize_ply(ply), InvalidData);
  ply.elements[0].properties[0] = PlyProperty::scalar<float>("two words", std::vector<float>{1, 2, 3});
  EXPECT_THROW(serialize_ply(ply), InvalidData);
  std::vector<std::uint8_t> items(300, 1);
  ply.elements[0].properties[0] =
      PlyProperty::list<std::uint8_t>("l", PlyType::kUint8, items, {0, 300, 300, 300});
  EXPECT_THROW(serialize_ply(ply), InvalidData);  // 300 items do not fit a uchar count
  ply.elements[0].properties[0] =
      PlyProperty::list<std::uint8_t>("l", PlyType::kUint16, items, {0, 300, 300, 300});
  EXPECT_NO_THROW(serialize_ply(ply));
  ply.comments.push_back("two\nlines");
  EXPECT_THROW(serialize_ply(ply), InvalidData);
}

TEST(PlyGeneric, MutationsAreSafe) {
  for (PlyFormat f : {PlyFormat::kAscii, PlyFormat::kBinaryLittleEndian, PlyFormat::kBinaryBigEndian}) {
    std::string bytes = serialize_ply(make_all_types(f));
    auto parse = [](std::span<const char> b) { parse_ply(b, "mutated.ply"); };
    testing::expect_truncations_are_safe(as_bytes(bytes), parse);
    testing::expect_bit_flips_are_safe(as_bytes(bytes), parse, 300);
  }
}

TEST(PlyGeneric, LargeBinaryRoundTrips) {
  // Its speed is io_bench's BM_ParseLargeBinaryPly.
  // ~10 MB: 550k vertices (x y z float, red green blue uchar) + 110k quads.
  const std::size_t nv = 550000, nf = 110000;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  PlyFile ply;
  PlyElement v;
  v.name = "vertex";
  v.count = nv;
  std::vector<float> c(nv);
  for (const char* name : {"x", "y", "z"}) {
    for (float& x : c) x = u(rng);
    v.properties.push_back(PlyProperty::scalar<float>(name, c));
  }
  std::vector<std::uint8_t> col(nv, 7);
  for (const char* name : {"red", "green", "blue"}) v.properties.push_back(PlyProperty::scalar<std::uint8_t>(name, col));
  PlyElement f;
  f.name = "face";
  f.count = nf;
  std::vector<std::int32_t> idx(4 * nf);
  std::vector<std::uint64_t> off(nf + 1);
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::int32_t>(rng() % nv);
  for (std::size_t i = 0; i <= nf; ++i) off[i] = 4 * i;
  f.properties.push_back(PlyProperty::list<std::int32_t>("vertex_indices", PlyType::kUint8, idx, off));
  ply.elements = {v, f};
  std::string bytes = serialize_ply(ply);
  EXPECT_GT(bytes.size(), 10'000'000u);
  PlyFile back = parse_ply(as_bytes(bytes), "big.ply");
  EXPECT_EQ(back.find("face")->properties[0].num_values(), 4 * nf);
  EXPECT_EQ(back.find("vertex")->properties[1].values, ply.elements[0].properties[1].values);
  EXPECT_EQ(back.find("vertex")->properties[0].values, ply.elements[0].properties[0].values);
  EXPECT_EQ(back.find("face")->properties[0].values, ply.elements[1].properties[0].values);
}

}  // namespace
}  // namespace hairfab::io
