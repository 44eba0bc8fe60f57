// Procedural test hairstyles on the parametric head (cm, +y up, +z front),
// for the tests of layers that link hairfab::strands.
#pragma once

#include <cmath>
#include <vector>

#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/hairstyle_generator.h"

namespace hairfab::testing {

inline Strands generated_hairstyle(HairStyle style, std::size_t count, std::size_t points = 16,
                                   std::size_t clumps = 30) {
  HairstyleOptions o;
  o.style = style;
  o.count = count;
  o.points_per_strand = points;
  o.num_clumps = clumps;
  return generate_hairstyle(o, ParametricHead{});
}

// A block of wavy strands along x in [-1, 1]: `columns` strands per layer
// 3 radii apart, `layers` layers 2.6 radii apart (odd layers offset by half a
// spacing), so that light crosses several fibres as in a hairstyle. For
// renderer tests.
inline Strands wavy_hair_block(int columns, int layers, float radius) {
  Strands s;
  for (int layer = 0; layer < layers; ++layer)
    for (int i = 0; i < columns; ++i) {
      const float y0 =
          (float(i) - 0.5f * float(columns)) * 3.f * radius + (layer % 2) * 1.5f * radius;
      const float z0 = -float(layer) * 2.6f * radius;
      std::vector<Vec3f> pts;
      for (int k = 0; k <= 16; ++k) {
        const float x = -1.f + 0.125f * float(k);
        const float wave = 0.6f * radius * std::sin(3.f * x + 0.7f * float(i + 3 * layer));
        pts.emplace_back(x, y0 + wave, z0 + 0.5f * wave);
      }
      s.add_strand(pts);
    }
  return s;
}

}  // namespace hairfab::testing
