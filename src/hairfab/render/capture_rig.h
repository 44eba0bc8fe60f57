// Capture rigs: the calibrated pinhole views of a synthetic multi-view hair
// capture (render/synthetic_capture.h, `hairfab capture`), arranged as in the
// papers whose pipelines consume them. Every camera looks at the centre of a
// box (the hair's bounds) from one common distance, the nearest at which all
// eight corners of the box project inside every image (with a margin), and
// the rig is in hairfab's hair convention: +y up, +z front (the face).
//
//   kRing8    Echevarria, Bradley, Gutierrez, Beeler, "Capturing and
//             Stylizing Hair for 3D Fabrication", SIGGRAPH 2014, sec. 4: of
//             their 40 virtual cameras (10 SLRs in a quarter sphere, 4 subject
//             orientations 90 degrees apart) they keep "the eight views that
//             cover the hair volume from front, back, and both sides at two
//             different elevations". Here: azimuths front, left, back, right
//             at elevations 0 deg (eye level, the bottom row of the quarter
//             sphere: the silhouette and the hair's lower edge) and 45 deg
//             (its middle row: the crown and top, which eye level misses).
//             Views 0-3 are the low ring, 4-7 the high one.
//   kTPose32  Luo, Li, Yang, "Multi-View Hair Capture using Orientation
//             Fields", CVPR 2012, sec. 6: "8 groups of 32 views" of 4 cameras
//             "in a T-pose: center, left, right and bottom. Each position is
//             10 degrees apart from the neighboring position in terms of
//             gantry arm rotation" (the bottom camera extends the baseline
//             vertically against the "orientation blindness" of horizontal
//             strands); "Three of these groups are in the upper hemisphere,
//             while a further five are positioned in a ring configuration on
//             the middle horizontal plane". Here: five group centres at
//             elevation 0 and azimuths 0, 72, ..., 288 deg (0 = front), three
//             at elevation 45 deg and azimuths 36, 156, 276 deg (between the
//             ring's); left / right are the centre rotated by -/+10 deg about
//             the centre camera's image-up axis through the box centre, bottom
//             by 10 deg about its image-right axis (down), so each neighbour's
//             optical axis is exactly 10 deg from the centre's. Views 4g..4g+3
//             are group g's centre, left, right, bottom.
//   kDome40   40 views over the upper hemisphere on a Fibonacci spiral
//             (uniform in solid angle: sin(elevation) = (i + 0.5) / 40,
//             azimuth i * 137.5 deg), as dense camera domes and Echevarria's
//             full 40-camera set give; elevations 0.7 to 81 deg.
//
// Jitter imitates calibration error of a real rig, deterministically per
// seed: each camera's position is moved on its sphere about the box centre
// by an angle uniform in [0, position_jitter_deg] (random direction), then
// the camera is turned about its own centre by an angle uniform in
// [0, rotation_jitter_deg] about a random axis. The common distance is
// computed after the jitter, so every view still sees the whole box.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/util/fields.h"

namespace hairfab {

enum class CaptureRig { kRing8, kTPose32, kDome40 };

template <>
struct EnumNames<CaptureRig> {
  static constexpr std::array<std::pair<CaptureRig, std::string_view>, 3> kNames{
      {{CaptureRig::kRing8, "ring8"},
       {CaptureRig::kTPose32, "tpose32"},
       {CaptureRig::kDome40, "dome40"}}};
};

std::string_view capture_rig_name(CaptureRig rig);  // ring8, tpose32, dome40
std::optional<CaptureRig> parse_capture_rig(std::string_view name);
std::vector<CaptureRig> all_capture_rigs();
int capture_rig_size(CaptureRig rig);  // 8, 32, 40

struct CaptureRigOptions {
  int width = 1296, height = 864;
  double vertical_fov_deg = 30.0;
  double margin = 1.1;
  double position_jitter_deg = 0.0;
  double rotation_jitter_deg = 0.0;
  std::uint64_t seed = 1;
  double ring_low_elevation_deg = 0.0;
  double ring_high_elevation_deg = 45.0;
  double tpose_spacing_deg = 10.0;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("width", s.width, {.min = 1, .max = 16384, .unit = "px", .help = "image width"});
    v("height", s.height, {.min = 1, .max = 16384, .unit = "px", .help = "image height"});
    v("vertical_fov_deg", s.vertical_fov_deg,
      {.min = 0,
       .max = 170,
       .min_exclusive = true,
       .max_exclusive = true,
       .unit = "deg",
       .help = "Vertical field of view of every camera",
       .flag = "fov"});
    v("margin", s.margin, {.min = 1, .help = "the box spans at most 1 / margin of each image"});
    v("position_jitter_deg", s.position_jitter_deg,
      {.min = 0, .max = 20, .unit = "deg", .help = "bound of the position noise about the centre"});
    v("rotation_jitter_deg", s.rotation_jitter_deg,
      {.min = 0,
       .max = 20,
       .unit = "deg",
       .help = "bound of the orientation noise, below a quarter of the fov"});
    v("seed", s.seed, {.help = "seed of the jitter"});
    v("ring_low_elevation_deg", s.ring_low_elevation_deg,
      {.min = -90,
       .max = 90,
       .min_exclusive = true,
       .max_exclusive = true,
       .unit = "deg",
       .help = "ring8's lower ring",
       .ref = "Echevarria et al. 2014 sec. 4: eye level"});
    v("ring_high_elevation_deg", s.ring_high_elevation_deg,
      {.min = -90,
       .max = 90,
       .min_exclusive = true,
       .max_exclusive = true,
       .unit = "deg",
       .help = "ring8's upper ring",
       .ref = "Echevarria et al. 2014 sec. 4"});
    v("tpose_spacing_deg", s.tpose_spacing_deg,
      {.min = 0,
       .max = 45,
       .min_exclusive = true,
       .unit = "deg",
       .help = "tpose32's T spacing",
       .ref = "Luo et al. 2012 sec. 6: 10"});
  }
  // The ranges above; rotation_jitter_deg below a quarter of the smaller
  // field of view (so every view still sees the box).
  void validate() const;
};

// One View per camera, image_name view_000.png, view_001.png, ... and
// mask_name the same name (masks/ of a capture folder); PINHOLE cameras with
// the principal point at the image centre. Throws InvalidArgument for bad
// options or an empty / non-finite box.
Scene make_capture_rig(CaptureRig rig, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                       const CaptureRigOptions& options = {});

// The unit directions from the box centre towards each camera of a rig
// before jitter (for tests and previews), in view order.
std::vector<Eigen::Vector3d> capture_rig_directions(CaptureRig rig,
                                                    const CaptureRigOptions& options = {});

// "view_007.png" for index 7 with extension ".png".
std::string capture_view_name(std::size_t index, std::string_view extension = ".png");

}  // namespace hairfab
