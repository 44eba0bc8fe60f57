#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "command.h"
#include "hairfab/core/units.h"
#include "hairfab/io/image_io.h"
#include "hairfab/util/log.h"

namespace hairfab::cli {

std::vector<Command> all_commands() {
  return {make_info_command(),      make_convert_command(),    make_resample_command(),
          make_smooth_command(),    make_subsample_command(),  make_filter_command(),
          make_transform_command(), make_autofix_command(),    make_penetration_command(),
          make_tubify_command(),    make_check_command(),      make_printable_command(),
          make_compare_command(),   make_generate_command(),   make_render_command(),
          make_capture_command(),   make_stylize_command(),
          make_stylize_image_command(), make_orient_command(), make_mvs_command(), make_appearance_command(),
          make_demo_command()};
}

std::optional<io::StrandFormat> strand_format_flag(const std::string& value,
                                                   const std::string& flag) {
  if (value.empty()) return std::nullopt;
  if (auto f = io::parse_strand_format(value)) return f;
  throw UsageError(flag + ": unknown strand format '" + value +
                   "' (expected data, hair, tfx, bin, ply, obj or npy)");
}

std::optional<io::MeshFormat> mesh_format_flag(const std::string& value, const std::string& flag) {
  if (value.empty()) return std::nullopt;
  if (auto f = io::parse_mesh_format(value)) return f;
  throw UsageError(flag + ": unknown mesh format '" + value + "' (expected ply, obj, stl or 3mf)");
}

void StrandReadFlags::add(CLI::App& app, const std::string& from_help) {
  app.add_option("--from", from, from_help);
  app.add_option("--points-per-strand", points_per_strand,
                 "PLY/OBJ/NPY point lists without strand structure: consecutive groups of N points "
                 "form the strands")
      ->check(CLI::Range(std::size_t{2}, std::size_t{1} << 32));
  app.add_flag("--tfx-follow-hairs", tfx_follow_hairs,
               "TressFX text files: grow the header's numFollowHairsPerGuideHair follow hairs "
               "around each guide strand, as TressFX does");
}

Strands StrandReadFlags::read(const std::filesystem::path& path) const {
  io::StrandReadOptions options;
  options.points_per_strand = points_per_strand;
  options.tfx_ascii.grow_follow_hairs = tfx_follow_hairs;
  return io::read_strands(path, strand_format_flag(from, "--from"), options);
}

void StrandInput::add(CLI::App& app, const std::string& description) {
  app.add_option("input", path, description)->required();
  flags.add(app);
}

void StrandOutput::add(CLI::App& app, bool required) {
  auto* o = app.add_option("-o,--output", path, "Output strand file (format from the extension)");
  if (required) o->required();
  app.add_option("--to", to, "Output format, overriding the extension (data|hair|tfx|bin|ply|obj|npy)");
  app.add_flag("--ascii", ascii, "Write PLY as ascii instead of binary");
}

void StrandOutput::write(const Strands& strands) const {
  io::write_strands(strands, path, strand_format_flag(to, "--to"), {.ascii = ascii});
  say("wrote " + path + " (" + std::to_string(strands.num_strands()) + " strands, " +
      std::to_string(strands.num_points()) + " points)");
}

Eigen::Vector3d parse_vec3(const std::string& text, const std::string& flag) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      double x = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(x)) throw std::invalid_argument(item);
      v.push_back(x);
    } catch (const std::exception&) {
      throw UsageError(flag + ": '" + item + "' is not a finite number");
    }
  }
  if (v.size() == 1) return Eigen::Vector3d::Constant(v[0]);
  if (v.size() != 3) throw UsageError(flag + ": expected x,y,z, got '" + text + "'");
  return {v[0], v[1], v[2]};
}

double parse_length_mm(const std::string& text, const std::string& flag) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw UsageError(flag + ": '" + text + "' is not a length (e.g. 200mm, 20cm, 0.8)");
  }
  const std::string suffix = text.substr(used);
  double mm_per = 1.0;
  if (!suffix.empty()) {
    const std::optional<LengthUnit> unit = parse_unit(suffix);
    if (!unit || *unit == LengthUnit::kUnknown)
      throw UsageError(flag + ": unknown unit '" + suffix + "' in '" + text + "' (use mm, cm, m)");
    mm_per = millimeters_per(*unit);
  }
  if (!std::isfinite(value) || !(value > 0))
    throw UsageError(flag + ": must be a positive finite length, got '" + text + "'");
  return value * mm_per;
}

void say(const std::string& message) { log_info(message); }

}  // namespace hairfab::cli
