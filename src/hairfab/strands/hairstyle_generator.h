// Procedural hairstyles: hair grown from a head's scalp (the embedded default
// data of hairfab, and the ground truth of printable-mesh, rendering and
// multi-view tests).
//
// Per strand, from a root sampled uniformly by area on the scalp:
//  1. Growth: the centreline leaves the root along the scalp normal tilted
//     towards a combing direction (the scalp tangent nearest to back and a
//     little down: over the crown from the forehead, back along the sides,
//     down at the nape, so the face stays free) and bends towards gravity
//     (-y) with a stiffness that is high at the root and falls off within
//     ~1 cm: d(dir)/ds = G(s) (down - (down.dir) dir) with
//     G(s) = gravity / 2.5 cm * (1 - exp(-s / 1 cm)).
//     Whenever a point comes closer to the head than head_margin it is
//     projected back out along the distance gradient and the direction is
//     made tangent to the head, so hair drapes over the head.
//  2. Style: waves (a sinusoidal offset along the parallel-transport normal)
//     and curls (a helix of curl_radius about the centreline), both ramped in
//     over the first 1.5 cm and scaled per strand by a factor uniform in
//     [0.8, 1.2]; clumping (points pulled towards the nearest of num_clumps
//     guide strands, grown the same way, with a weight rising from 0 at the
//     root to `clumping` at the tip, times exp(-(d / 0.4 length)^2) for
//     centrelines d apart there, so strands whose guide went another way,
//     as across a parting, are not dragged through the head); frizz
//     (per-point jitter, uniform per axis, of RMS length `frizz`).
//  3. Collision, point by point from the root: each point follows the
//     previous resolved one by its styled segment (drifting back towards its
//     styled position once deflected) and is projected out of the head when
//     closer than head_margin / 2. Strands slide over the head where their
//     style would enter it, every point keeps signed_distance >= 0, and a
//     segment stays within about 1.5 times its styled length plus
//     head_margin (no jumps across the head).
// Units are centimetres and the head convention is that of
// spatial/parametric_head.h (+y up, +z front).
//
// Determinism: strand s draws from Rng::for_item(seed, s) and guide c from
// its own stream, so the output is bit-identical for a seed whatever the
// thread count.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/spatial/mesh_head.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/util/fields.h"

namespace hairfab {

enum class HairStyle { kStraight, kWavy, kCurly, kLong, kShort };

template <>
struct EnumNames<HairStyle> {
  static constexpr std::array<std::pair<HairStyle, std::string_view>, 5> kNames{
      {{HairStyle::kStraight, "straight"},
       {HairStyle::kWavy, "wavy"},
       {HairStyle::kCurly, "curly"},
       {HairStyle::kLong, "long"},
       {HairStyle::kShort, "short"}}};
};

// "straight", "wavy", "curly", "long", "short".
std::string_view hair_style_name(HairStyle style);
// Parses the names above (case-sensitive); nullopt otherwise.
std::optional<HairStyle> parse_hair_style(std::string_view name);
// Every style, in enum order.
std::span<const HairStyle> all_hair_styles();

// The parameters a style sets (all lengths in cm).
struct StyleParameters {
  float length = 22.f;         // centreline arc length of a strand, cm
  float gravity = 0.9f;        // 0 = strands keep growing along the scalp normal, 1 = full droop
  float wave_amplitude = 0.f;  // wave offset amplitude, cm
  float wave_length = 6.f;     // wave period along the strand, cm
  float curl_radius = 0.f;     // helix radius, cm
  float curl_frequency = 0.f;  // helix turns per 10 cm of strand
  float frizz = 0.02f;         // RMS length of the per-point jitter, cm
  float clumping = 0.3f;       // pull towards the clump guide at the tip, 0..1
};

// Preset values: straight 22 cm; wavy 28 cm with 0.8 cm waves of 6 cm;
// curly 20 cm, curls of radius 0.7 cm at 3 turns / 10 cm, stronger clumping;
// long 45 cm; short 5 cm with little gravity.
StyleParameters style_preset(HairStyle style);

struct HairstyleOptions {
  HairStyle style = HairStyle::kStraight;
  std::size_t count = 10000;
  std::size_t points_per_strand = 64;
  std::uint64_t seed = 1;

  // Style fields; unset ones take the style's preset (style_preset).
  std::optional<float> length;
  std::optional<float> gravity;
  std::optional<float> wave_amplitude;
  std::optional<float> wave_length;
  std::optional<float> curl_radius;
  std::optional<float> curl_frequency;
  std::optional<float> frizz;
  std::optional<float> clumping;

  float length_variation = 0.15f;
  std::size_t num_clumps = 300;
  float head_margin = 0.1f;
  float root_tilt = 2.5f;
  float thickness = 0.008f;
  // nullopt: no colors.
  std::optional<Vec3f> color = Vec3f(0.13f, 0.055f, 0.018f);
  float color_variation = 0.15f;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("style", s.style, {.help = "preset for the style fields that are not set", .flag = "style"});
    v("count", s.count, {.min = 1, .max = 2e6, .help = "Number of strands", .flag = "count"});
    v("points_per_strand", s.points_per_strand,
      {.min = 2,
       .max = 1e4,
       .help = "Points per strand (count x points at most 5e7)",
       .flag = "points"});
    v("seed", s.seed, {.help = "Random seed (same seed, same hair)", .flag = "seed"});
    v("length", s.length,
      {.min = 0,
       .max = 1000,
       .min_exclusive = true,
       .unit = "cm",
       .help = "Strand centreline length; auto: the style's",
       .flag = "length"});
    v("gravity", s.gravity,
      {.min = 0,
       .max = 1,
       .help = "0: strands follow the scalp normal, 1: full droop; auto: the style's",
       .flag = "gravity"});
    v("wave_amplitude", s.wave_amplitude,
      {.min = 0,
       .max = 20,
       .unit = "cm",
       .help = "Wave amplitude; auto: the style's",
       .flag = "wave-amplitude"});
    v("wave_length", s.wave_length,
      {.min = 0.1,
       .max = 1000,
       .unit = "cm",
       .help = "Wave period along the strand; auto: the style's",
       .flag = "wave-length"});
    v("curl_radius", s.curl_radius,
      {.min = 0,
       .max = 10,
       .unit = "cm",
       .help = "Curl (helix) radius; auto: the style's",
       .flag = "curl-radius"});
    v("curl_frequency", s.curl_frequency,
      {.min = 0,
       .max = 100,
       .help = "Curl turns per 10 cm of strand; auto: the style's",
       .flag = "curl-frequency"});
    v("frizz", s.frizz,
      {.min = 0,
       .max = 5,
       .unit = "cm",
       .help = "RMS per-point jitter; auto: the style's",
       .flag = "frizz"});
    v("clumping", s.clumping,
      {.min = 0,
       .max = 1,
       .help = "Pull towards the clump guide strands at the tip; auto: the style's",
       .flag = "clumping"});
    v("length_variation", s.length_variation,
      {.min = 0,
       .max = 0.95,
       .help = "Relative length spread: lengths uniform in length * (1 -+ v)",
       .flag = "length-variation"});
    v("num_clumps", s.num_clumps,
      {.min = 1,
       .max = 1e5,
       .help = "Number of clump guide strands (at most count)",
       .flag = "clumps"});
    v("head_margin", s.head_margin,
      {.min = 0, .max = 5, .unit = "cm", .help = "clearance of non-root points from the head"});
    v("root_tilt", s.root_tilt,
      {.min = 0,
       .max = 10,
       .help = "tangent/normal ratio of the initial direction (combing back)"});
    v("thickness", s.thickness,
      {.min = 0,
       .max = 1,
       .min_exclusive = true,
       .unit = "cm",
       .help = "Fibre diameter written to the strands",
       .flag = "thickness"});
    v("color", s.color,
      {.min = 0,
       .max = 1,
       .help = "linear RGB written to the strands (a medium brown); auto: no colors"});
    v("color_variation", s.color_variation,
      {.min = 0, .max = 1, .help = "per-strand relative brightness variation"});
  }

  // The style parameters in force: the preset of `style` overridden by the
  // fields that are set.
  StyleParameters style_parameters() const;
  // The ranges above and count * points_per_strand <= 50'000'000; throws
  // InvalidArgument naming the field and the allowed range.
  void validate() const;
};

// Grows a hairstyle on `head`. Returns count strands of points_per_strand
// points each (root first), unit cm, with thickness (#P), colors (#P, when
// options.color is set) and root_uv (#S). Throws InvalidArgument on bad
// options.
Strands generate_hairstyle(const HairstyleOptions& options, const HeadModel& head);
// The same on a head mesh (see MeshHead; throws InvalidData for an invalid
// or empty mesh and InvalidArgument when it has no scalp face).
Strands generate_hairstyle(const HairstyleOptions& options, const TriMesh& head,
                           const MeshHeadOptions& head_options = {});

}  // namespace hairfab
