#include "hairfab/core/strands.h"

#include <cmath>
#include <string>

#include "hairfab/util/error.h"

namespace hairfab {

std::size_t Strands::add_strand(std::span<const Vec3f> strand_points) {
  points.insert(points.end(), strand_points.begin(), strand_points.end());
  offsets.push_back(static_cast<std::uint32_t>(points.size()));
  return num_strands() - 1;
}

void Strands::reserve(std::size_t strands, std::size_t pts) {
  offsets.reserve(strands + 1);
  points.reserve(pts);
}

void Strands::clear() { *this = Strands{}; }

void Strands::validate(const StrandsValidateOptions& options) const {
  if (offsets.empty() || offsets.front() != 0)
    throw InvalidData("strands: offsets must start with 0");
  if (offsets.back() != points.size())
    throw InvalidData("strands: last offset " + std::to_string(offsets.back()) +
                      " does not match the point count " + std::to_string(points.size()));
  const std::size_t np = points.size(), ns = num_strands();
  auto check_size = [&](std::size_t actual, std::size_t expected, const char* name) {
    if (actual != 0 && actual != expected)
      throw InvalidData(std::string("strands: ") + name + " has " + std::to_string(actual) +
                        " entries, expected 0 or " + std::to_string(expected));
  };
  check_size(thickness.size(), np, "thickness");
  check_size(transparency.size(), np, "transparency");
  check_size(colors.size(), np, "colors");
  check_size(root_uv.size(), ns, "root_uv");
  for (std::size_t s = 0; s < ns; ++s) {
    if (offsets[s + 1] < offsets[s])
      throw InvalidData("strands: offsets decrease at strand " + std::to_string(s));
    std::size_t n = offsets[s + 1] - offsets[s];
    if (n == 0 && !options.allow_empty_strands)
      throw InvalidData("strands: strand " + std::to_string(s) + " is empty");
    if (n == 1 && !options.allow_single_point)
      throw InvalidData("strands: strand " + std::to_string(s) + " has a single point");
    for (std::size_t p = offsets[s]; p < offsets[s + 1]; ++p) {
      if (!points[p].allFinite())
        throw InvalidData("strands: strand " + std::to_string(s) + " point " +
                          std::to_string(p - offsets[s]) + " is not finite");
    }
  }
  for (std::size_t p = 0; p < thickness.size(); ++p)
    if (!(thickness[p] >= 0) || !std::isfinite(thickness[p]))
      throw InvalidData("strands: thickness of point " + std::to_string(p) +
                        " is negative or not finite");
  for (std::size_t p = 0; p < colors.size(); ++p)
    if (!colors[p].allFinite())
      throw InvalidData("strands: color of point " + std::to_string(p) + " is not finite");
}

Strands Strands::select(const std::vector<bool>& keep) const {
  Strands out;
  out.unit = unit;
  for (std::size_t s = 0; s < num_strands(); ++s) {
    if (s >= keep.size() || !keep[s]) continue;
    const std::uint32_t b = offsets[s], e = offsets[s + 1];
    out.points.insert(out.points.end(), points.begin() + b, points.begin() + e);
    if (!thickness.empty())
      out.thickness.insert(out.thickness.end(), thickness.begin() + b, thickness.begin() + e);
    if (!transparency.empty())
      out.transparency.insert(out.transparency.end(), transparency.begin() + b,
                              transparency.begin() + e);
    if (!colors.empty()) out.colors.insert(out.colors.end(), colors.begin() + b, colors.begin() + e);
    if (!root_uv.empty()) out.root_uv.push_back(root_uv[s]);
    out.offsets.push_back(static_cast<std::uint32_t>(out.points.size()));
  }
  return out;
}

}  // namespace hairfab
