// A small synthetic multi-view hair capture with its ground truth, for the
// mvs tests: a generated hairstyle on the parametric head, the cameras of a
// rig, and per view the truth mask, depth and orientation
// (render/synthetic_capture.h) without photographs (fast), or with them.
#pragma once

#include <vector>

#include "hairfab/render/capture_rig.h"
#include "hairfab/render/hair_scene.h"
#include "hairfab/render/synthetic_capture.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/hairstyle_generator.h"

namespace hairfab::testing {

struct HairCapture {
  Strands strands;
  TriMesh head;
  Scene scene;
  std::vector<SyntheticView> views;
};

inline HairCapture make_hair_capture(CaptureRig rig, int width, int height, HairStyle style = HairStyle::kWavy,
                                     std::size_t strands = 3000, bool photos = false,
                                     const std::vector<int>& only_views = {}, float fibre_radius = 0) {
  HairCapture c;
  const ParametricHead head;
  HairstyleOptions ho;
  ho.style = style;
  ho.count = strands;
  ho.points_per_strand = 32;
  c.strands = generate_hairstyle(ho, head);
  c.head = head.mesh(24);
  HairSceneOptions so;
  if (fibre_radius > 0) so.radius = fibre_radius;
  const HairScene scene(c.strands, &c.head, so);
  CaptureRigOptions ro;
  ro.width = width;
  ro.height = height;
  const auto [lo, hi] = scene.bounds();
  c.scene = make_capture_rig(rig, lo.cast<double>(), hi.cast<double>(), ro);
  SyntheticCaptureOptions co;
  co.render_images = photos;
  co.render.samples_per_pixel = 1;
  c.views.resize(c.scene.views.size());
  for (std::size_t v = 0; v < c.scene.views.size(); ++v) {
    if (!only_views.empty() && std::find(only_views.begin(), only_views.end(), int(v)) == only_views.end()) continue;
    c.views[v] = render_synthetic_view(scene, c.scene.views[v].camera, co, v);
  }
  return c;
}

}  // namespace hairfab::testing
