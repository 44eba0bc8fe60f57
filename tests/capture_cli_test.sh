#!/usr/bin/env bash
# End-to-end tests of `hairfab capture`: every rig on a small generated
# hairstyle at a tiny resolution, the files a capture folder holds, the
# COLMAP model read back by COLMAP itself (when `colmap` is on PATH) and by
# hairfab, and bad input. Usage: capture_cli_test.sh HAIRFAB [SHARED_DATA]
set -uo pipefail
source "$(dirname "$0")/check_lib.sh" "$@"

# Compares two COLMAP text models: same image names, intrinsics and camera
# centres (-R^T t) to 1e-6 of the scene size; prints "same N cameras".
same_model() {  # same_model DIR_A DIR_B
  python3 - "$1" "$2" <<'EOF'
import sys, math
def read(d):
    cams = {}
    for line in open(d + "/cameras.txt"):
        if line.startswith("#") or not line.strip(): continue
        f = line.split(); cams[f[0]] = (f[1], int(f[2]), int(f[3]), [float(x) for x in f[4:]])
    imgs = {}
    lines = [l for l in open(d + "/images.txt") if not l.startswith("#")]
    for i in range(0, len(lines), 2):
        f = lines[i].split()
        if not f: continue
        qw, qx, qy, qz, tx, ty, tz = map(float, f[1:8])
        n = math.sqrt(qw*qw + qx*qx + qy*qy + qz*qz); qw, qx, qy, qz = qw/n, qx/n, qy/n, qz/n
        R = [[1-2*(qy*qy+qz*qz), 2*(qx*qy-qz*qw), 2*(qx*qz+qy*qw)],
             [2*(qx*qy+qz*qw), 1-2*(qx*qx+qz*qz), 2*(qy*qz-qx*qw)],
             [2*(qx*qz-qy*qw), 2*(qy*qz+qx*qw), 1-2*(qx*qx+qy*qy)]]
        t = (tx, ty, tz)
        c = [-sum(R[r][k] * t[r] for r in range(3)) for k in range(3)]
        imgs[f[9]] = (cams[f[8]], c)
    return imgs
a, b = read(sys.argv[1]), read(sys.argv[2])
if sorted(a) != sorted(b): sys.exit("different image names")
scale = max(max(abs(x) for x in v[1]) for v in a.values())
for name in a:
    (ma, wa, ha, pa), ca = a[name]; (mb, wb, hb, pb), cb = b[name]
    if (ma, wa, ha) != (mb, wb, hb) or any(abs(x - y) > 1e-9 * max(1, abs(x)) for x, y in zip(pa, pb)):
        sys.exit("intrinsics of %s differ" % name)
    if max(abs(x - y) for x, y in zip(ca, cb)) > 1e-6 * scale:
        sys.exit("centre of %s differs: %s vs %s" % (name, ca, cb))
print("same %d cameras" % len(a))
EOF
}

check generate 0 'wrote' -- "$HF" generate --count 300 --points 16 -o "$T/g.data" --head-out "$T/head.obj"

for rig in ring8:8 tpose32:32 dome40:40; do
  name=${rig%%:*} n=${rig##*:}
  D="$T/$name"
  check "capture_$name" 0 "wrote .*$n views" -- \
    "$HF" capture "$T/g.data" --head "$T/head.obj" -o "$D" --rig "$name" --res 64x48 --spp 1
  last=$(printf 'view_%03d' $((n - 1)))
  for f in images/$last.png masks/$last.png depth/$last.exr normals/$last.exr \
           orientation/$last.exr sparse/0/cameras.txt sparse/0/images.txt sparse/0/points3D.txt \
           strands.data head.obj; do
    if [ -s "$D/$f" ] || [ "$f" = sparse/0/points3D.txt -a -f "$D/$f" ]; then pass=$((pass+1))
    else echo "FAIL capture_$name: $f missing"; fail=$((fail+1)); fi
  done
  check "images_$name" 0 '' -- test "$(ls "$D/images" | wc -l)" -eq "$n"
  check "cameras_$name" 0 "Number of cameras: $n" -- cat "$D/sparse/0/cameras.txt"
  check "truth_$name" 0 '"num_strands": 300' -- "$HF" info --json "$D/strands.data"
  # hairfab reads its own model back and renders one of its views.
  check "render_view_$name" 0 'wrote' -- \
    "$HF" render "$D/strands.data" --scene "$D/sparse/0" --view $((n - 1)) --spp 1 -o "$T/v.png"
  if command -v colmap >/dev/null; then
    mkdir -p "$D/bin" "$D/txt"
    check "colmap_to_bin_$name" 0 '' -- colmap model_converter --input_path "$D/sparse/0" \
      --output_path "$D/bin" --output_type BIN
    check "colmap_to_txt_$name" 0 '' -- colmap model_converter --input_path "$D/bin" \
      --output_path "$D/txt" --output_type TXT
    check "colmap_analyzer_cameras_$name" 0 "Cameras: $n\$" -- colmap model_analyzer --path "$D/bin"
    check "colmap_analyzer_images_$name" 0 "Registered images: $n\$" -- \
      colmap model_analyzer --path "$D/bin"
    check "colmap_poses_$name" 0 "same $n cameras" -- same_model "$D/sparse/0" "$D/txt"
    check "hairfab_reads_colmap_$name" 0 'wrote' -- \
      "$HF" render "$D/strands.data" --scene "$D/txt" --view 0 --spp 1 -o "$T/c.png"
    check "hairfab_reads_colmap_bin_$name" 0 'wrote' -- \
      "$HF" render "$D/strands.data" --scene "$D/bin" --view 0 --spp 1 -o "$T/c.png"
    check "info_colmap_bin_$name" 0 "\"views\": $n" -- "$HF" info --json "$D/bin"
  fi
done

# Jitter: deterministic per seed, different across seeds, still a valid model.
check jitter_a 0 'wrote' -- "$HF" capture "$T/g.data" -o "$T/ja" --rig ring8 --res 32x24 --no-images --jitter 3 --seed 7
check jitter_b 0 'wrote' -- "$HF" capture "$T/g.data" -o "$T/jb" --rig ring8 --res 32x24 --no-images --jitter 3 --seed 7
check jitter_c 0 'wrote' -- "$HF" capture "$T/g.data" -o "$T/jc" --rig ring8 --res 32x24 --no-images --jitter 3 --seed 8
check jitter_same_seed 0 '' -- cmp "$T/ja/sparse/0/images.txt" "$T/jb/sparse/0/images.txt"
check jitter_other_seed 1 '' -- cmp -s "$T/ja/sparse/0/images.txt" "$T/jc/sparse/0/images.txt"
check no_images 0 '' -- test ! -e "$T/ja/images/view_000.png" -a -s "$T/ja/masks/view_000.png"
check melanin 0 'wrote' -- "$HF" capture "$T/g.data" -o "$T/mel" --rig ring8 --res 32x24 --spp 1 --melanin 0.3,0.1
# The look and light flags are render's: model, noise (the written ground truth is the noisy hair), sun.
check look_flags 0 'wrote' -- "$HF" capture "$T/g.data" -o "$T/look" --rig ring8 --res 32x24 --spp 1 --model chiang --color '#8a5a30' --noise 0.5 --sun 0,1,0 --flash-elevation -15
check look_noisy_truth 1 '' -- cmp -s "$T/look/strands.data" "$T/mel/strands.data"
check bad_lobes_chiang 2 'marschner' -- "$HF" capture "$T/g.data" -o "$T/x" --model chiang --lobes 8,4,16

# The studio (issue 12): a fixed light and a textured backdrop change the
# photographs only; the ground truth and cameras stay those of the plain flash capture.
check studio_help 0 'light.*flash.*fixed' -- "$HF" capture --help
check studio_help_backdrop 0 'backdrop.*plain.*textured' -- "$HF" capture --help
check studio_plain 0 'wrote' -- "$HF" capture "$T/g.data" --head "$T/head.obj" -o "$T/sp" --rig ring8 --res 48x32 --spp 1
check studio_textured 0 'wrote' -- "$HF" capture "$T/g.data" --head "$T/head.obj" -o "$T/st" --rig ring8 --res 48x32 --spp 1 \
  --light fixed --backdrop textured
check studio_textured_again 0 'wrote' -- "$HF" capture "$T/g.data" --head "$T/head.obj" -o "$T/st2" --rig ring8 --res 48x32 --spp 1 \
  --light fixed --backdrop textured
for f in masks/view_003.png depth/view_003.exr normals/view_003.exr orientation/view_003.exr sparse/0/images.txt; do
  check "studio_same_truth_${f%%/*}" 0 '' -- cmp "$T/sp/$f" "$T/st/$f"
done
check studio_other_image 1 '' -- cmp -s "$T/sp/images/view_003.png" "$T/st/images/view_003.png"
check studio_deterministic 0 '' -- cmp "$T/st/images/view_003.png" "$T/st2/images/view_003.png"
check studio_set_light 0 'wrote' -- "$HF" capture "$T/g.data" -o "$T/sl" --rig ring8 --res 32x24 --spp 1 --light fixed \
  --set capture.fixed_light.elevation_deg=-20 --set capture.fixed_light.angular_radius_deg=5
check bad_light 2 '--light.*flash.*fixed' -- "$HF" capture "$T/g.data" -o "$T/x" --light lamp
check bad_backdrop 2 '--backdrop.*plain.*textured' -- "$HF" capture "$T/g.data" -o "$T/x" --backdrop wood
check studio_path 2 'integrator' -- "$HF" capture "$T/g.data" -o "$T/x" --backdrop textured --integrator path
check backdrop_inside 2 'backdrop_radius' -- "$HF" capture "$T/g.data" -o "$T/x" --res 32x24 --backdrop textured \
  --set capture.backdrop_radius=1.5
check bad_light_size 2 'angular_radius_deg' -- "$HF" capture "$T/g.data" -o "$T/x" --light fixed \
  --set capture.fixed_light.angular_radius_deg=0

# Bad input: usage errors exit 2 and name the flag; unreadable input exits 1.
check bad_rig 2 'rig.*ring8, tpose32 or dome40' -- "$HF" capture "$T/g.data" -o "$T/x" --rig ring9
check bad_res 2 '--res' -- "$HF" capture "$T/g.data" -o "$T/x" --res 64by48
check zero_res 2 '--res' -- "$HF" capture "$T/g.data" -o "$T/x" --res 0x48
check huge_res 2 '--res' -- "$HF" capture "$T/g.data" -o "$T/x" --res 100000x48
check bad_spp 2 '--spp' -- "$HF" capture "$T/g.data" -o "$T/x" --spp 0
check bad_jitter 2 'jitter' -- "$HF" capture "$T/g.data" -o "$T/x" --jitter 50
check jitter_vs_fov 2 'rotation_jitter' -- "$HF" capture "$T/g.data" -o "$T/x" --jitter 10
check bad_melanin 2 '--melanin' -- "$HF" capture "$T/g.data" -o "$T/x" --melanin 0.3
check nan_melanin 2 '--melanin' -- "$HF" capture "$T/g.data" -o "$T/x" --melanin nan,1
check bad_fov 2 '--fov' -- "$HF" capture "$T/g.data" -o "$T/x" --fov 0
check no_output 2 'output' -- "$HF" capture "$T/g.data"
check missing_input 1 'nope.data' -- "$HF" capture "$T/nope.data" -o "$T/x"
check missing_head 1 'nope.obj' -- "$HF" capture "$T/g.data" --head "$T/nope.obj" -o "$T/x"

echo "capture_cli_test: $pass passed, $fail failed"
[ "$fail" = 0 ]
