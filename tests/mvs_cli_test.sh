#!/usr/bin/env bash
# End-to-end tests of `hairfab orient` and `hairfab mvs` (Luo et al. 2012):
# generate -> capture (tpose32, small) -> mvs with --truth and
# --grow-strands, its outputs read back by hairfab (EXR sizes, the points
# PLY, the Poisson mesh, the strands fed to printable), the oracle and NCC
# baselines, the ablation flags, and bad input.
# Usage: mvs_cli_test.sh HAIRFAB [SHARED_DATA]
set -uo pipefail
source "$(dirname "$0")/check_lib.sh" "$@"

check gen 0 'wrote' -- "$HF" generate --style wavy --count 3000 --points 32 -o "$T/h.data" --head-out "$T/head.obj"
check capture 0 'wrote .*32 views' -- "$HF" capture "$T/h.data" --head "$T/head.obj" --rig tpose32 --res 216x144 \
  --spp 1 -o "$T/cap"

# Orientation fields of one photo and of the whole capture.
check orient_image 0 'wrote' -- "$HF" orient "$T/cap/images/view_000.png" --mask "$T/cap/masks/view_000.png" \
  -o "$T/or1"
check orient_image_exr 0 '"width": 216' -- "$HF" info --json "$T/or1/view_000.exr"
check orient_capture 0 'wrote' -- "$HF" orient "$T/cap" -o "$T/or32" --levels 2
check orient_capture_levels 0 '' -- test -f "$T/or32/view_031_l1.exr"

# The full pipeline with the truth, strands and a report.
check mvs 0 'wrote .*8 depth maps' -- "$HF" mvs "$T/cap" -o "$T/out" --labels 48 --truth "$T/cap" \
  --grow-strands --head "$T/head.obj" --report "$T/out.json"
check mvs_report_metrics 0 '"points.median_mm"' -- cat "$T/out.json"
check mvs_report_stages 0 '"depth.expansion"' -- cat "$T/out.json"
# mesh.ply is the Poisson template fitted to the depth maps, scored like them.
check mvs_report_template 0 '"template.round"' -- cat "$T/out.json"
check mvs_report_template_depth 0 '"depth_template.median_mm"' -- cat "$T/out.json"
check mvs_report_poisson_depth 0 '"depth_poisson.median_mm"' -- cat "$T/out.json"
check mvs_help_mesh 0 'fitted to the depth maps' -- "$HF" help mvs
check mvs_depth_exr 0 '"width": 216' -- "$HF" info --json "$T/out/depth/view_000.exr"
check mvs_orientation_exr 0 '"channels": 3' -- "$HF" info --json "$T/out/orientation/view_017.exr"
check mvs_points_ply 0 'element vertex' -- head -c 400 "$T/out/points.ply"
check mvs_points_direction 0 'property float dx' -- head -c 600 "$T/out/points.ply"
check mvs_mesh 0 'faces +[1-9]' -- "$HF" info "$T/out/mesh.ply"
check mvs_strands 0 'strands' -- "$HF" info "$T/out/strands.data"
# The grown strands feed printable directly.
check mvs_strands_printable 0 'printable' -- "$HF" printable "$T/out/strands.data" -o "$T/grown.stl" --faces 20000
# Rows of the evaluation: the oracle and the NCC baseline, an ablation.
check mvs_oracle 0 'truth: depth mean' -- "$HF" mvs "$T/cap" -o "$T/oracle" --labels 48 --oracle "$T/cap" \
  --truth "$T/cap" --views 0,1,2,3,4,5,6,7
check mvs_ncc 0 'wrote .*2 depth maps' -- "$HF" mvs "$T/cap" -o "$T/ncc" --method ncc --views 0,1,2,3,4,5,6,7 \
  --set patchmatch.iterations=2
check mvs_ablate 0 'wrote' -- "$HF" mvs "$T/cap" -o "$T/noagg" --labels 32 --ablate noagg --views 0,1,2,3
check mvs_notemplate 0 'mesh depth mean' -- "$HF" mvs "$T/cap" -o "$T/notemplate" --labels 32 --ablate notemplate \
  --views 0,1,2,3 --truth "$T/cap" --report "$T/notemplate.json"
check mvs_notemplate_report 1 '' -- grep -q '"template.round"' "$T/notemplate.json"
check mvs_notemplate_mesh 0 'faces +[1-9]' -- "$HF" info "$T/notemplate/mesh.ply"
# Same input, same bytes.
check mvs_again 0 'wrote' -- "$HF" mvs "$T/cap" -o "$T/again" --labels 32 --ablate noagg --views 0,1,2,3
check mvs_deterministic 0 '' -- cmp "$T/noagg/points.ply" "$T/again/points.ply"
check mvs_deterministic_mesh 0 '' -- cmp "$T/noagg/mesh.ply" "$T/again/mesh.ply"

# Bad input: one clear line and an exit code.
check bad_no_head 2 'needs --head' -- "$HF" mvs "$T/cap" -o "$T/x" --grow-strands
check bad_range 2 '0 < NEAR < FAR' -- "$HF" mvs "$T/cap" -o "$T/x" --depth-range 5,2
check bad_range_zero 2 '0 < NEAR < FAR' -- "$HF" mvs "$T/cap" -o "$T/x" --depth-range 0,100
check bad_range_text 2 'NEAR,FAR' -- "$HF" mvs "$T/cap" -o "$T/x" --depth-range far
check bad_template 2 'template.stiffness_end' -- "$HF" mvs "$T/cap" -o "$T/x" --set template.stiffness_end=1e7
check bad_ablate 2 'noagg' -- "$HF" mvs "$T/cap" -o "$T/x" --ablate everything
check bad_views 2 'not a view index' -- "$HF" mvs "$T/cap" -o "$T/x" --views 0,99
check bad_one_view 2 'at least 2 views' -- "$HF" mvs "$T/cap" -o "$T/x" --views 3
check bad_method 2 'luo' -- "$HF" mvs "$T/cap" -o "$T/x" --method sgm
check bad_labels 2 'labels' -- "$HF" mvs "$T/cap" -o "$T/x" --labels 1
check bad_memory 2 'memory cap' -- "$HF" mvs "$T/cap" -o "$T/x" --set max_pixels=1000
# No masks: refused.
mkdir -p "$T/nomask"
cp -r "$T/cap/sparse" "$T/cap/images" "$T/nomask/"
check bad_no_masks 2 'hair mask per view' -- "$HF" mvs "$T/nomask" -o "$T/x"
# Missing image.
mkdir -p "$T/missing"
cp -r "$T/cap/sparse" "$T/cap/images" "$T/cap/masks" "$T/missing/"
rm "$T/missing/images/view_005.png"
check bad_missing_image 1 'view_005.png' -- "$HF" mvs "$T/missing" -o "$T/x"
# A mask of the wrong size.
mkdir -p "$T/wrongmask"
cp -r "$T/cap/sparse" "$T/cap/images" "$T/cap/masks" "$T/wrongmask/"
"$HF" capture "$T/h.data" --rig ring8 --res 100x80 --no-images -o "$T/small" >/dev/null 2>&1
cp "$T/small/masks/view_000.png" "$T/wrongmask/masks/view_002.png"
check bad_mask_size 1 'masks/view_002.png' -- "$HF" mvs "$T/wrongmask" -o "$T/x"
# Empty masks everywhere.
mkdir -p "$T/empty"
cp -r "$T/cap/sparse" "$T/cap/images" "$T/empty/"
mkdir -p "$T/empty/masks"
/usr/bin/python3 - "$T/cap/masks" "$T/empty/masks" <<'PY'
import os, sys
import numpy as np
import matplotlib.image as mi
for n in os.listdir(sys.argv[1]):
    m = mi.imread(os.path.join(sys.argv[1], n))
    mi.imsave(os.path.join(sys.argv[2], n), np.zeros(m.shape[:2]), cmap="gray", vmin=0, vmax=1)
PY
check bad_empty_masks 1 'mask is empty|masks is empty|every hair mask is empty' -- "$HF" mvs "$T/empty" -o "$T/x"
# A flat photo set (no orientation confidence).
mkdir -p "$T/flat"
cp -r "$T/cap/sparse" "$T/cap/masks" "$T/flat/"
mkdir -p "$T/flat/images"
/usr/bin/python3 - "$T/cap/images" "$T/flat/images" <<'PY'
import os, sys
import numpy as np
import matplotlib.image as mi
for n in os.listdir(sys.argv[1]):
    m = mi.imread(os.path.join(sys.argv[1], n))
    mi.imsave(os.path.join(sys.argv[2], n), np.full(m.shape[:2] + (3,), 0.4))
PY
check bad_flat 1 'orientation confidence' -- "$HF" mvs "$T/flat" -o "$T/x"
# A distorted camera (SIMPLE_RADIAL with k1) without undistortion.
mkdir -p "$T/dist/sparse/0"
cp -r "$T/cap/images" "$T/cap/masks" "$T/dist/"
cp "$T/cap/sparse/0/images.txt" "$T/cap/sparse/0/points3D.txt" "$T/dist/sparse/0/" 2>/dev/null
awk '/^#/ {print; next} {if (NR == 5) {print $1, "SIMPLE_RADIAL", $3, $4, $5, $7, $8, 0.05} else print}' \
  "$T/cap/sparse/0/cameras.txt" > "$T/dist/sparse/0/cameras.txt"
check bad_distorted 2 'undistort' -- "$HF" mvs "$T/dist" -o "$T/x"
# An oracle folder without the truth maps.
check bad_oracle_missing 1 'view_000.exr: no such file' -- "$HF" mvs "$T/cap" -o "$T/x" --oracle "$T/nomask"

echo "mvs_cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
