#!/usr/bin/env bash
# End-to-end tests of `hairfab stylize`: generate -> capture (ring8) -> proxy
# (printable --method wrap --merge-head) -> stylize, the outputs checked by
# hairfab's own check, by PrusaSlicer (when installed) and read back; a COLMAP
# binary model of the same capture; bad input.
# Usage: stylize_cli_test.sh HAIRFAB [SHARED_DATA]
set -uo pipefail
source "$(dirname "$0")/check_lib.sh" "$@"

check gen 0 'wrote' -- "$HF" generate --style wavy --count 2000 --points 32 -o "$T/h.data" --head-out "$T/head.obj"
check capture 0 'wrote' -- "$HF" capture "$T/h.data" --head "$T/head.obj" --rig ring8 --res 200x150 -o "$T/cap"
check proxy 0 'printable' -- "$HF" printable "$T/h.data" --method wrap --faces 30000 --head "$T/head.obj" \
  --merge-head -o "$T/proxy.ply"
check stylize 0 'wrote .*s.ply .*printable' -- "$HF" stylize --mesh "$T/proxy.ply" --scene "$T/cap" --iterations 2 \
  --phi 3mm --profile sine -o "$T/s.ply" --preview "$T/s_preview.png" --report "$T/s.json"
check stylize_report_counts 0 '"hair_vertices"' -- cat "$T/s.json"
check stylize_report_printable 0 '"printable": true' -- cat "$T/s.json"
check stylize_report_stages 0 '"gathering"' -- cat "$T/s.json"
check stylize_check 0 'printable' -- "$HF" check "$T/s.ply"
check stylize_colors 0 '"colors"' -- "$HF" info --json "$T/s.ply"
check stylize_preview 0 '"channels": 3' -- "$HF" info --json "$T/s_preview.png"
# 3MF with the colors (a color group), read back colored and closed.
check stylize_3mf 0 'wrote' -- "$HF" stylize --mesh "$T/proxy.ply" --scene "$T/cap" --iterations 1 --no-geometry \
  -o "$T/s.3mf"
check stylize_3mf_info 0 '"colors"' -- "$HF" info --json "$T/s.3mf"
check stylize_3mf_closed 0 'closed_2_manifold +true' -- "$HF" info "$T/s.3mf"
if command -v prusa-slicer >/dev/null; then
  "$HF" convert "$T/s.ply" -o "$T/s.stl" >/dev/null 2>&1
  check stylize_prusa 0 'manifold = yes' -- env QT_QPA_PLATFORM=offscreen prusa-slicer --info "$T/s.stl"
fi
# A user wisp profile (a triangle) and the mask taken from the views.
printf '# triangle\n0 0.5 1 0.5 0\n' > "$T/tri.txt"
check stylize_profile_file 0 'wrote' -- "$HF" stylize --mesh "$T/proxy.ply" --scene "$T/cap" --iterations 1 \
  --profile "$T/tri.txt" --hair-mask-from-views -o "$T/s2.ply"
# The same capture as a COLMAP binary model (what COLMAP writes by default),
# converted by COLMAP itself.
if command -v colmap >/dev/null; then
  mkdir -p "$T/capbin/sparse/0"
  cp -r "$T/cap/images" "$T/cap/masks" "$T/capbin/"
  check colmap_binary 0 '' -- colmap model_converter --input_path "$T/cap/sparse/0" --output_path "$T/capbin/sparse/0" \
    --output_type BIN
  check colmap_binary_files 0 'cameras.bin' -- ls "$T/capbin/sparse/0"
  check stylize_binary_model 0 'wrote' -- "$HF" stylize --mesh "$T/proxy.ply" --scene "$T/capbin" --iterations 1 \
    --no-geometry -o "$T/s3.ply"
fi

# Bad input: a clear message naming what is wrong.
check bad_no_model 1 'holds no COLMAP model' -- "$HF" stylize --mesh "$T/proxy.ply" --scene "$T" -o "$T/x.ply"
check bad_missing_mesh 1 'nope.ply' -- "$HF" stylize --mesh "$T/nope.ply" --scene "$T/cap" -o "$T/x.ply"
check bad_iterations 2 'iterations' -- "$HF" stylize --mesh "$T/proxy.ply" --scene "$T/cap" --iterations 0 -o "$T/x.ply"
check bad_phi 2 'phi' -- "$HF" stylize --mesh "$T/proxy.ply" --scene "$T/cap" --phi -2mm -o "$T/x.ply"
check bad_profile 1 'nope.txt' -- "$HF" stylize --mesh "$T/proxy.ply" --scene "$T/cap" --profile "$T/nope.txt" -o "$T/x.ply"
check bad_masks_dir 1 'masks folder does not exist' -- "$HF" stylize --mesh "$T/proxy.ply" --scene "$T/cap" \
  --masks "$T/nomasks" -o "$T/x.ply"
grep -v '^f' "$T/head.obj" > "$T/open.obj"; grep '^f' "$T/head.obj" | tail -n +2 >> "$T/open.obj"
check open_mesh 1 'not closed' -- "$HF" stylize --mesh "$T/open.obj" --scene "$T/cap" -o "$T/x.ply"
mkdir -p "$T/capsmall/sparse/0" "$T/capsmall/images"
cp "$T/cap/sparse/0/"* "$T/capsmall/sparse/0/"
for f in "$T/cap/images/"*.png; do cp "$f" "$T/capsmall/images/"; done
"$HF" render "$T/h.data" --res 20x20 --spp 1 -o "$T/capsmall/images/view_003.png" >/dev/null 2>&1
check bad_image_size 1 'view_003.png.*is 20x20, its camera 200x150' -- "$HF" stylize --mesh "$T/proxy.ply" \
  --scene "$T/capsmall" -o "$T/x.ply"
cp "$T/cap/images/view_003.png" "$T/capsmall/images/"
rm "$T/capsmall/images/view_005.png"
check missing_image 1 'view_005.png' -- "$HF" stylize --mesh "$T/proxy.ply" --scene "$T/capsmall" -o "$T/x.ply"

echo "stylize_cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
