// Hair appearance and lighting flags; see hair_flags.h.
#include "hair_flags.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "command.h"
#include "hairfab/core/image.h"
#include "hairfab/render/melanin.h"
#include "hairfab/strands/geometric_noise.h"
#include "option_flags.h"

namespace hairfab::cli {

std::pair<int, int> parse_resolution(const std::string& text, const std::string& flag) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    throw UsageError(flag + ": expected WIDTHxHEIGHT such as 640x480, got '" + text + "'");
  if (w < 1 || h < 1 || w > 16384 || h > 16384)
    throw UsageError(flag + ": each side must be in [1, 16384] pixels, got '" + text + "'");
  return {w, h};
}

Eigen::Vector3f parse_color(const std::string& text, const std::string& flag) {
  unsigned r = 0, g = 0, b = 0;
  char extra = 0;
  const bool hex = text.size() == 7 && text[0] == '#' &&
                   std::all_of(text.begin() + 1, text.end(),
                               [](char c) { return std::isxdigit((unsigned char)c) != 0; });
  if (!hex || std::sscanf(text.c_str() + 1, "%2x%2x%2x%c", &r, &g, &b, &extra) != 3)
    throw UsageError(flag + ": expected a colour #rrggbb, got '" + text + "'");
  return {srgb_to_linear(r / 255.f), srgb_to_linear(g / 255.f), srgb_to_linear(b / 255.f)};
}

std::vector<float> parse_floats(const std::string& text, std::size_t count,
                                const std::string& flag) {
  std::vector<float> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const float v = std::strtof(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v)) break;
    out.push_back(v);
  }
  if (out.size() != count || ss)
    throw UsageError(flag + ": expected " + std::to_string(count) +
                     " comma-separated numbers, got '" + text + "'");
  return out;
}

void HairLookFlags::add(CLI::App& app) {
  app.add_option("--melanin", melanin,
                 "Hair colour as eumelanin,pheomelanin concentrations (Bonneel et al.'s "
                 "absorption for marschner, Chiang et al.'s for chiang)");
  app.add_option("--color", color,
                 "Hair colour #rrggbb (absorption from Chiang et al.'s fit); for meshes, the "
                 "colour of faces without vertex colours");
  app.add_option("--lobes", lobes, "Marschner lobe widths aR,aTT,aTRT in degrees");
  // GeometricNoiseOptions' amplitude, checked by its declaration; unlike the
  // library (which adds noise when asked, N_g = 0.65), none unless given.
  app.add_option_function<std::string>(
      "--noise",
      [this](const std::string& text) {
        detail::set_from_flag("--noise", [&] {
          GeometricNoiseOptions n;
          set_field(n, "amplitude", text, "noise");
          noise = n.amplitude;
        });
      },
      "Geometric noise amplitude N_g (Bonneel et al. eq. 1; their datasets use 0.3-1), 0 = none "
      "(default)");
  app.add_option("--sun", sun, "Add a directional light from direction x,y,z (towards the light)");
  app.add_option("--environment", environment, "Constant environment light #rrggbb");
}

std::vector<std::string> HairLookFlags::given(const CLI::App& app) const {
  std::vector<std::string> out;
  for (const auto& [flag, set] : {std::pair{"--melanin", !melanin.empty()},
                                  {"--lobes", !lobes.empty()},
                                  {"--radius", app.count("--radius") > 0},
                                  {"--noise", noise != 0.f},
                                  {"--sun", !sun.empty()},
                                  {"--environment", !environment.empty()}})
    if (set) out.push_back(flag);
  return out;
}

void HairLookFlags::apply(HairRenderOptions& o) const {
  if (!melanin.empty() && !color.empty())
    throw UsageError("--melanin and --color exclude each other");
  if (!melanin.empty()) {
    const auto m = parse_floats(melanin, 2, "--melanin");
    if (m[0] < 0 || m[1] < 0) throw UsageError("--melanin: concentrations must be >= 0");
    o.marschner.sigma_a = bonneel_absorption(m[0], m[1]);
    o.chiang.sigma_a = chiang_sigma_a_from_melanin(m[0], m[1]);
  }
  if (!color.empty()) {
    const Eigen::Vector3f c = parse_color(color, "--color");
    if (c.minCoeff() <= 0.f)
      throw UsageError("--color: every channel must be above 0 (black hair absorbs everything)");
    o.chiang.sigma_a = chiang_sigma_a_from_color(c, o.chiang.beta_n);
    o.marschner.sigma_a = o.chiang.sigma_a;
  }
  if (!lobes.empty()) {
    if (o.model != HairScatteringModel::kMarschner)
      throw UsageError("--lobes: the lobe widths are Marschner's (--model marschner)");
    const auto l = parse_floats(lobes, 3, "--lobes");
    o.marschner.beta_r_deg = l[0];
    o.marschner.beta_tt_deg = l[1];
    o.marschner.beta_trt_deg = l[2];
  }
  if (!sun.empty()) {
    const Eigen::Vector3d d = parse_vec3(sun, "--sun");
    if (!(d.norm() > 0)) throw UsageError("--sun: the direction must not be zero");
    o.sun_direction = d.cast<float>();
  }
  if (!environment.empty()) o.environment = parse_color(environment, "--environment");
  try {
    o.validate();
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }
}

Strands HairLookFlags::prepare(Strands strands, std::uint64_t seed) const {
  if (!(noise > 0)) return strands;
  GeometricNoiseOptions no;
  no.amplitude = noise;
  no.seed = seed;
  return add_geometric_noise(strands, no);
}

}  // namespace hairfab::cli
