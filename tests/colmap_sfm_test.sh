#!/usr/bin/env bash
# A synthetic capture that a real client can calibrate (issue 12): a wavy
# hairstyle with its head, `hairfab capture --rig tpose32 --backdrop textured`,
# then COLMAP's own structure from motion on the photographs alone (CPU SIFT,
# exhaustive matching, incremental mapper). Checks COLMAP's outputs, not its
# exit codes: all 32 images registered in one model, and its cameras, after a
# similarity (Umeyama on the camera centres), close to the truth in
# capture/sparse/0. The issue's target is 0.5 deg and 1 % of the camera
# distance (printed as "target met" or not); what is checked is what this
# setup reaches today with room for COLMAP's run-to-run spread (its
# multi-threaded SfM is not deterministic): worst view < 3 deg and < 10 %,
# means < 1.5 deg and < 5 % (measured: worst 0.9 to 1.74 deg, 3.2 to
# 6.5 %), see docs/render.md. Features are not taken on the hair (COLMAP's mask_path,
# from the capture's hair masks, dilated): the fibres' rendered texture and
# highlights move between views and bias the bundle adjustment.
#
# Then `hairfab mvs` runs on COLMAP's cameras (the aligned model with the
# capture's photos and masks), scored against the capture's truth.
# Skips (exit 77) when colmap is not on PATH.
# Usage: colmap_sfm_test.sh HAIRFAB [SHARED_DATA]
set -uo pipefail
if ! command -v colmap >/dev/null; then
  echo "SKIP: colmap is not on PATH"
  exit 77
fi
source "$(dirname "$0")/check_lib.sh" "$@"
export QT_QPA_PLATFORM=offscreen  # no display
SECONDS=0

check gen 0 'wrote' -- "$HF" generate --style wavy --count 3000 --points 32 -o "$T/h.data" --head-out "$T/head.obj"
check capture 0 'wrote .*32 views' -- "$HF" capture "$T/h.data" --head "$T/head.obj" --rig tpose32 \
  --backdrop textured --res 480x320 --spp 2 -o "$T/cap"
echo "capture: $SECONDS s"

S="$T/sfm"
mkdir -p "$S/sparse" "$S/txt" "$S/aligned" "$S/masks"
# COLMAP masks: IMAGE.png.png, 0 where no feature may be taken (the hair, 2 px more).
check sfm_masks 0 '' -- /usr/bin/python3 -c "
import os, sys
from PIL import Image, ImageFilter
d, out = sys.argv[1], sys.argv[2]
for n in os.listdir(d):
    m = Image.open(os.path.join(d, n)).convert('L').filter(ImageFilter.MaxFilter(5))
    m.point(lambda v: 0 if v > 0 else 255).save(os.path.join(out, n + '.png'))
" "$T/cap/masks" "$S/masks"
check colmap_features 0 '' -- colmap feature_extractor --database_path "$S/db.db" --image_path "$T/cap/images" \
  --ImageReader.mask_path "$S/masks" --ImageReader.camera_model PINHOLE --ImageReader.single_camera 1 \
  --SiftExtraction.use_gpu 0 --SiftExtraction.num_threads 2 --SiftExtraction.max_num_features 1024
check colmap_matches 0 '' -- colmap exhaustive_matcher --database_path "$S/db.db" \
  --SiftMatching.use_gpu 0 --SiftMatching.num_threads 2
echo "features and matches: $SECONDS s"
check colmap_mapper 0 '' -- colmap mapper --database_path "$S/db.db" --image_path "$T/cap/images" \
  --output_path "$S/sparse" --Mapper.num_threads 2 --Mapper.init_min_tri_angle 4
echo "mapper: $SECONDS s"
# One model holding every view.
check sfm_one_model 0 '' -- test -d "$S/sparse/0" -a ! -d "$S/sparse/1"
check sfm_registered 0 'Registered images: 32$' -- colmap model_analyzer --path "$S/sparse/0"
check sfm_to_txt 0 '' -- colmap model_converter --input_path "$S/sparse/0" --output_path "$S/txt" \
  --output_type TXT

# Umeyama similarity from COLMAP's camera centres to the truth's, then the
# per-view rotation and centre errors; writes the aligned model (truth frame).
align() {  # align TRUTH_DIR SFM_TXT_DIR ALIGNED_DIR
  /usr/bin/python3 - "$1" "$2" "$3" <<'EOF'
import sys, os
import numpy as np
def quat_to_R(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1-2*(y*y+z*z), 2*(x*y-z*w), 2*(x*z+y*w)],
                     [2*(x*y+z*w), 1-2*(x*x+z*z), 2*(y*z-x*w)],
                     [2*(x*z-y*w), 2*(y*z+x*w), 1-2*(x*x+y*y)]])
def R_to_quat(R):
    w = np.sqrt(max(0.0, 1 + np.trace(R))) / 2
    x = np.copysign(np.sqrt(max(0.0, 1 + R[0,0] - R[1,1] - R[2,2])) / 2, R[2,1] - R[1,2])
    y = np.copysign(np.sqrt(max(0.0, 1 - R[0,0] + R[1,1] - R[2,2])) / 2, R[0,2] - R[2,0])
    z = np.copysign(np.sqrt(max(0.0, 1 - R[0,0] - R[1,1] + R[2,2])) / 2, R[1,0] - R[0,1])
    return np.array([w, x, y, z])
def read(d):
    cams = {}
    for line in open(os.path.join(d, "cameras.txt")):
        if line.startswith("#") or not line.strip(): continue
        f = line.split(); cams[f[0]] = (f[1], [float(v) for v in f[4:]], f[2], f[3])
    imgs = {}
    lines = [l for l in open(os.path.join(d, "images.txt")) if not l.startswith("#")]
    for i in range(0, len(lines), 2):
        f = lines[i].split()
        if not f: continue
        R = quat_to_R(np.array([float(v) for v in f[1:5]]))
        t = np.array([float(v) for v in f[5:8]])
        imgs[f[9]] = (R, t, -R.T @ t, cams[f[8]])
    return cams, imgs
_, truth = read(sys.argv[1])
cams, sfm = read(sys.argv[2])
names = sorted(set(truth) & set(sfm))
print("registered %d of %d truth views" % (len(names), len(truth)))
if len(names) < 3: sys.exit("too few views to align")
X = np.array([sfm[n][2] for n in names]).T    # COLMAP centres
Y = np.array([truth[n][2] for n in names]).T  # truth centres
mx, my = X.mean(1, keepdims=True), Y.mean(1, keepdims=True)
Xc, Yc = X - mx, Y - my
U, D, Vt = np.linalg.svd(Yc @ Xc.T / X.shape[1])
S = np.eye(3)
if np.linalg.det(U) * np.linalg.det(Vt) < 0: S[2, 2] = -1
Ra = U @ S @ Vt
s = np.trace(np.diag(D) @ S) / (Xc ** 2).sum(0).mean()
ta = my - s * Ra @ mx
dist = np.linalg.norm(Yc, axis=0).mean()  # the rig's camera distance (the box centre is the centres' mean)
rot_err, cen_err = [], []
out = open(os.path.join(sys.argv[3], "images.txt"), "w")
for n in names:
    Rt, _, ct, _ = truth[n]
    Rs, _, cs, cam = sfm[n]
    R = Rs @ Ra.T                              # world(truth) -> camera
    c = (s * Ra @ cs.reshape(3, 1) + ta).ravel()
    cos = (np.trace(Rt.T @ R) - 1) / 2
    rot_err.append(np.degrees(np.arccos(np.clip(cos, -1, 1))))
    cen_err.append(np.linalg.norm(c - ct) / dist)
    q = R_to_quat(R); t = -R @ c
    out.write("%d %s %s 1 %s\n\n" % (names.index(n) + 1, " ".join("%.12g" % v for v in q),
                                     " ".join("%.12g" % v for v in t), n))
out.close()
with open(os.path.join(sys.argv[3], "cameras.txt"), "w") as f:
    for cid, (model, params, w, h) in cams.items():
        f.write("1 %s %s %s %s\n" % (model, w, h, " ".join("%.12g" % v for v in params)))
open(os.path.join(sys.argv[3], "points3D.txt"), "w").close()
tp = list(read(sys.argv[1])[0].values())[0][1]
fp = list(cams.values())[0][1]
print("focal: COLMAP %.2f, truth %.2f (%.3f %%)" % (fp[0], tp[0], 100 * abs(fp[0] - tp[0]) / tp[0]))
print("rotation error: max %.4f deg, mean %.4f deg" % (max(rot_err), np.mean(rot_err)))
print("centre error: max %.4f %%, mean %.4f %% of the camera distance" %
      (100 * max(cen_err), 100 * np.mean(cen_err)))
target = len(names) == len(truth) and max(rot_err) < 0.5 and max(cen_err) < 0.01
print("issue 12's target (0.5 deg, 1 %):", "met" if target else "not met")
# COLMAP's multi-threaded SfM is not deterministic: over runs the worst
# view measured 0.90-1.74 deg and 3.2-6.5 %, the means 0.50-1.06 deg and
# 1.5-3.2 %; the bounds leave room for that spread.
ok = (len(names) == len(truth) and max(rot_err) < 3.0 and max(cen_err) < 0.10 and np.mean(rot_err) < 1.5
      and np.mean(cen_err) < 0.05)
print("ALIGNED" if ok else "NOT ALIGNED")
EOF
}
check sfm_aligned 0 '^ALIGNED$' -- align "$T/cap/sparse/0" "$S/txt" "$S/aligned"
align "$T/cap/sparse/0" "$S/txt" "$S/aligned" | sed 's/^/  /'
# The aligned model is one hairfab reads.
check sfm_aligned_reads 0 '"views": 32' -- "$HF" info --json "$S/aligned"
# mvs on COLMAP's cameras, not ours: the aligned model (truth frame, so
# that --truth scores it) with the capture's photos and masks.
mkdir -p "$T/colmapcap/sparse"
cp -r "$S/aligned" "$T/colmapcap/sparse/0"
ln -s "$T/cap/images" "$T/colmapcap/images"
ln -s "$T/cap/masks" "$T/colmapcap/masks"
check mvs_on_colmap 0 'wrote .*8 depth maps' -- "$HF" mvs "$T/colmapcap" -o "$T/mvs" --scale 0.5 --labels 48 \
  --truth "$T/cap" --report "$T/mvs.json"
check mvs_on_colmap_metrics 0 '"points.median_mm"' -- cat "$T/mvs.json"
echo "colmap_sfm_test: $pass passed, $fail failed in $SECONDS s"
[ "$fail" = 0 ]
