// Procedural test hairstyles on the parametric head (cm, +y up, +z front),
// for the tests of layers that link hairfab::strands.
#pragma once

#include "hairfab/geometry/parametric_head.h"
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

}  // namespace hairfab::testing
