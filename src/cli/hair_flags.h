// Flags shared by `hairfab render` and `hairfab capture`: how the hair
// looks (model, colour, lobes, noise, fibre radius and primitive) and how it
// is lit (flash, sun, environment, exposure), plus the small parsers they
// need. One place, so both commands accept and check the same things.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "hairfab/core/strands.h"
#include "hairfab/render/hair_renderer.h"
#include "hairfab/render/hair_scene.h"

namespace hairfab::cli {

// "WIDTHxHEIGHT", each side in [1, 16384]; UsageError naming `flag`.
std::pair<int, int> parse_resolution(const std::string& text, const std::string& flag = "--res");
// "#rrggbb" (sRGB, as colour pickers give it) -> linear RGB.
Eigen::Vector3f parse_color(const std::string& text, const std::string& flag);
// Exactly `count` finite comma-separated numbers.
std::vector<float> parse_floats(const std::string& text, std::size_t count,
                                const std::string& flag);

// The look flags that are not one declared field each: hair colour as
// melanin concentrations or #rrggbb (both fibre models' sigma_a), the three
// Marschner lobe widths, geometric noise (Bonneel et al. eq. 1; none unless
// given), a sun direction and an environment colour. The declared look and
// light options (--model, --integrator, --spp, --bounces, --exposure,
// --flash-elevation, --seed of HairRenderOptions; --radius, --curve of
// HairSceneOptions) are bound from their declarations by the command, with
// bind_option_flags on a settings struct holding both (render and capture
// alike).
struct HairLookFlags {
  std::string melanin, color, lobes, sun, environment;
  float noise = 0;  // N_g of GeometricNoiseOptions; 0: none

  void add(CLI::App& app);
  // Names of the strand-only flags given (for commands that reject them, e.g.
  // on meshes): these and the declared --radius.
  std::vector<std::string> given(const CLI::App& app) const;
  // The colour, lobes and lights into `options`, then options.validate()
  // (flags checked: UsageError naming the flag or the option's path).
  void apply(HairRenderOptions& options) const;
  // The strands as rendered: with the geometric noise (seeded by `seed`) when
  // --noise > 0.
  Strands prepare(Strands strands, std::uint64_t seed) const;
};

}  // namespace hairfab::cli
