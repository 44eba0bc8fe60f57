#!/usr/bin/env bash
# End-to-end tests of the hairfab binary: exit codes, error messages, and the
# round trip generate -> convert (every format) -> info. Usage: cli_test.sh HAIRFAB [SHARED_DATA]
set -uo pipefail
source "$(dirname "$0")/check_lib.sh" "$@"

check version 0 'hairfab [0-9]' -- "$HF" version
check help 0 'generate' -- "$HF" help
check help_cmd 0 '--segment-length' -- "$HF" help resample
check cmd_help 0 'Tube radius' -- "$HF" tubify --help
check no_command 2 'hairfab:' -- "$HF"
check unknown_command 2 'unknown command .frobnicate' -- "$HF" frobnicate
check help_unknown 2 'unknown command' -- "$HF" help frobnicate
check missing_file 1 'nope.data' -- "$HF" info "$T/nope.data"
check bad_extension 2 'extension' -- "$HF" convert "$T/x.abc" -o "$T/y.data"
check bad_flag_value 2 'count' -- "$HF" generate -o "$T/g.data" --count 0
check bad_flag_type 2 'hairfab:' -- "$HF" generate -o "$T/g.data" --count lots
check bad_style 2 'style' -- "$HF" generate -o "$T/g.data" --style bald
# Flags, help and --set come from the options' one declaration (docs/options.md).
check dotted_error 2 'hairstyle.count must be in \[1, 2000000\], got 0' -- "$HF" generate -o "$T/g.data" --count 0
check help_declared 0 'Number of strands in \[1, 2000000\] \(default 10000\)' -- "$HF" help generate
check set_unknown 2 'nope is not an option here' -- "$HF" generate -o "$T/g.data" --set nope=1
check set_range 2 'parametric_head.mesh_resolution must be in \[4, 512\], got 2' -- "$HF" generate -o "$T/g.data" --set parametric_head.mesh_resolution=2

check generate 0 'wrote' -- "$HF" generate --style curly --count 300 --points 24 -o "$T/g.data" --head-out "$T/head.obj"
check info_strands 0 'strands' -- "$HF" info "$T/g.data"
check info_json 0 '"num_strands": 300' -- "$HF" info --json "$T/g.data"
check info_mesh 0 'closed_2_manifold +true' -- "$HF" info "$T/head.obj"
for ext in hair tfx bin ply obj npy data; do
  check "convert_$ext" 0 '' -- "$HF" convert "$T/g.data" -o "$T/c.$ext"
  check "info_$ext" 0 '"num_strands": 300' -- "$HF" info --json "$T/c.$ext"
done
check convert_to_flag 0 '' -- "$HF" convert "$T/g.data" -o "$T/odd.name" --to ply
check info_from_flag 0 '"num_points": 7200' -- "$HF" info --json --from ply "$T/odd.name"
check points_per_strand 0 '"num_strands": 2' -- bash -c "printf 'v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\n' > '$T/cloud.obj' && '$HF' info --json --points-per-strand 3 '$T/cloud.obj'"
# Every command that reads strands takes the read flags (render and compare too).
check points_per_strand_render 0 'wrote' -- "$HF" render --points-per-strand 3 "$T/cloud.obj" --res 8x8 --spp 1 -o "$T/cloud.png"
check points_per_strand_flags 0 'tfx-follow-hairs' -- bash -c "'$HF' help printable | grep -- --points-per-strand && '$HF' help compare | grep -- --points-per-strand && '$HF' help render | grep -- --tfx-follow-hairs"
check convert_mesh 0 'faces' -- "$HF" convert "$T/head.obj" -o "$T/head.3mf"
check info_3mf 0 'closed_2_manifold +true' -- "$HF" info "$T/head.3mf"

# Truncated and garbage files: exit 1, file name and offset in the message.
head -c 1000 "$T/c.tfx" > "$T/trunc.tfx"
check truncated 1 'trunc.tfx.*byte' -- "$HF" info "$T/trunc.tfx"
printf 'garbage!' > "$T/garbage.hair"
check garbage 1 'garbage.hair' -- "$HF" info "$T/garbage.hair"
: > "$T/empty.data"
check empty 1 'empty' -- "$HF" info "$T/empty.data"
printf 'ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nend_header\n' > "$T/absurd.ply"
check absurd_count 1 'absurd.ply' -- "$HF" info "$T/absurd.ply"

check resample 0 'wrote' -- "$HF" resample "$T/g.data" --points 10 -o "$T/r.ply"
check resample_json 0 '"num_points": 3000' -- "$HF" info --json "$T/r.ply"
check resample_none 2 'segment-length' -- "$HF" resample "$T/g.data" -o "$T/r.ply"
check smooth 0 'wrote' -- "$HF" smooth "$T/g.data" --iterations 3 -o "$T/s.hair"
check smooth_bad 2 'strength' -- "$HF" smooth "$T/g.data" --strength 7 -o "$T/s.hair"
check subsample 0 '30 strands' -- "$HF" subsample "$T/g.data" --count 30 -o "$T/few.obj"
check filter 0 'kept' -- "$HF" filter "$T/g.data" --key length --min 1 -o "$T/f.data"
check filter_bad_key 2 'key' -- "$HF" filter "$T/g.data" --key colour -o "$T/f.data"
check transform 0 'wrote' -- "$HF" transform "$T/g.data" --to-unit mm --rotate 0,1,0,90 -o "$T/t.bin"
check transform_bad 2 'translate' -- "$HF" transform "$T/g.data" --translate 1,x,2 -o "$T/t.bin"
check autofix 0 'autofix' -- "$HF" autofix "$T/g.data" -o "$T/a.data"
check tubify 0 'faces' -- "$HF" tubify "$T/few.obj" --radius 0.05 -o "$T/tubes.ply"
check tubify_info 0 'closed_2_manifold +true' -- "$HF" info "$T/tubes.ply"
# Strands without thickness (OBJ) get a default radius, 0.1% of their size
# (the README tour's `tubify few.obj --sides 6`): closed tubes, not an error.
check tubify_default_radius 0 'tube radius 0\.0[0-9]+ ' -- "$HF" tubify "$T/few.obj" --sides 6 -o "$T/tubes_auto.stl"
check tubify_default_closed 0 'closed_2_manifold +true' -- "$HF" info "$T/tubes_auto.stl"
check tubify_default_check 0 'printable' -- "$HF" check "$T/tubes_auto.stl" --no-self-intersections
check tubify_zero_radius 2 '--radius: radius must be > 0, got 0' -- "$HF" tubify "$T/few.obj" --radius 0 -o "$T/x.stl"
check check_head 0 'printable' -- "$HF" check "$T/head.obj"
check check_json 0 '"closed": true' -- "$HF" check --json "$T/head.3mf"
# Two disjoint cubes: printable as two solids, not as one (--single-shell).
check two_cubes 0 '' -- bash -c "for dx in 0 3; do for v in '0 0 0' '1 0 0' '1 1 0' '0 1 0' '0 0 1' '1 0 1' '1 1 1' '0 1 1'; do set -- \$v; echo \"v \$((\$1 + dx)) \$2 \$3\"; done; done > '$T/two.obj'; for o in 0 8; do for f in '1 3 2' '1 4 3' '5 6 7' '5 7 8' '1 2 6' '1 6 5' '2 3 7' '2 7 6' '3 4 8' '3 8 7' '4 1 5' '4 5 8'; do set -- \$f; echo \"f \$((\$1 + o)) \$((\$2 + o)) \$((\$3 + o))\"; done; done >> '$T/two.obj'"
check check_two_shells 0 '"shells": 2' -- "$HF" check --json --no-self-intersections "$T/two.obj"
check check_single_shell 1 '2 shells, one required' -- "$HF" check --single-shell --no-self-intersections "$T/two.obj"
# Overlapping tubes are the naive baseline's failure (Chen Fig. 2b): not printable.
check check_tubes 1 'self_intersecting_pairs +[1-9]' -- "$HF" check "$T/tubes.ply"
# Wall thickness at print size: the head at 20 cm is solid; shrunk to half a
# millimetre every wall is thinner than 0.8 mm.
check check_height 0 'min_thickness_mm +[0-9]' -- "$HF" check "$T/head.obj" --height 200mm
check check_height_json 0 '"print_height_mm": 200' -- "$HF" check --json "$T/head.obj" --height 20cm
check check_height_bare 0 'thick_enough +true' -- "$HF" check "$T/head.obj" --height 200 --min-wall 1.2
check check_thin 1 'thinner than 0.8 mm at 0.5 mm height' -- "$HF" check "$T/head.obj" --height 0.5mm
check check_thin_json 1 '"thick_enough": false' -- "$HF" check --json "$T/head.obj" --height 0.5mm
check check_thin_allowed 0 'printable' -- "$HF" check "$T/head.obj" --height 0.5mm --max-thin 1
check check_height_negative 2 'height' -- "$HF" check "$T/head.obj" --height -5mm
check check_height_zero 2 'height' -- "$HF" check "$T/head.obj" --height 0
check check_height_nan 2 'height' -- "$HF" check "$T/head.obj" --height nan
check check_height_unit 2 'unknown unit' -- "$HF" check "$T/head.obj" --height 20furlongs
check check_height_garbage 2 'height' -- "$HF" check "$T/head.obj" --height tall
check check_min_wall_zero 2 'min-wall' -- "$HF" check "$T/head.obj" --height 200mm --min-wall 0mm
check check_min_wall_garbage 2 'min-wall' -- "$HF" check "$T/head.obj" --height 200mm --min-wall thin
check check_max_thin_range 2 'max-thin' -- "$HF" check "$T/head.obj" --height 200mm --max-thin 1.5
check check_max_thin_nan 2 'max-thin' -- "$HF" check "$T/head.obj" --height 200mm --max-thin nan
check check_max_thin_garbage 2 'max-thin' -- "$HF" check "$T/head.obj" --height 200mm --max-thin some
check check_min_wall_needs_height 2 'need --height' -- "$HF" check "$T/head.obj" --min-wall 1mm
check penetration 0 'points inside +0' -- "$HF" penetration "$T/g.data" --head "$T/head.obj"
check penetration_fix_needs_o 2 'needs -o' -- "$HF" penetration "$T/g.data" --head "$T/head.obj" --fix
# Hair pushed into the head (scaled to 60%) is found and fixed.
check shrink 0 '' -- "$HF" transform "$T/g.data" --scale 0.6 -o "$T/in.data"
check penetration_found 0 'points inside +[1-9]' -- "$HF" penetration "$T/in.data" --head "$T/head.obj"
check penetration_fixed 0 'points moved +[1-9]' -- "$HF" penetration "$T/in.data" --head "$T/head.obj" --fix -o "$T/out.data"
check penetration_after 0 'points inside +0' -- "$HF" penetration "$T/out.data" --head "$T/head.obj"

check demo 0 'wrote' -- "$HF" demo -o "$T/demo" --count 500 --points 16
for f in hair.data hair.hair hair.tfx hair.bin hair.ply hair.obj hair.npy head.obj head.ply tubes.stl stats.txt stats.json \
         hair_printable.stl hair_printable.ply hair_printable.dir hair_printable_report.json; do
  if [ -s "$T/demo/$f" ]; then pass=$((pass+1)); else echo "FAIL demo output $f missing"; fail=$((fail+1)); fi
done

# hairfab printable: every method gives a printable mesh that hairfab check,
# PrusaSlicer and admesh accept; bad input and flags get clear errors.
check pr_gen 0 'wrote' -- "$HF" generate --style wavy --count 600 --points 32 -o "$T/p.data" --head-out "$T/phead.obj"
for m in chen wrap voxel sdf; do
  # The paper-like sdf resolution: at the strong default this sparse
  # hairstyle becomes thin tubes whose remeshing fails twice (~70 s).
  extra=(); [ $m = sdf ] && extra=(--set sdf.grid.diagonal_divisions=100)
  check "printable_$m" 0 'printable' -- "$HF" printable "$T/p.data" --method $m "${extra[@]}" --faces 20000 -o "$T/p_$m.stl" --report "$T/p_$m.json" --dir
  check "printable_${m}_check" 0 'printable' -- "$HF" check "$T/p_$m.stl" --height 200mm
  check "printable_${m}_report" 0 '"std_distance"' -- cat "$T/p_$m.json"
  check "printable_${m}_dir" 0 '^0 [0-9]+' -- head -2 "$T/p_$m.dir"
  if command -v prusa-slicer >/dev/null; then
    check "printable_${m}_prusa" 0 'manifold = yes' -- env QT_QPA_PLATFORM=offscreen prusa-slicer --info "$T/p_$m.stl"
  fi
  if command -v admesh >/dev/null; then
    check "printable_${m}_admesh" 0 'Degenerate facets +: +0' -- admesh "$T/p_$m.stl"
  fi
done
check printable_ply_dir 0 'wrote' -- "$HF" printable "$T/p.data" --method wrap --faces 5000 -o "$T/p.ply"
check printable_ply_has_dirs 0 'property float dx' -- head -c 2000 "$T/p.ply"
check printable_merge 0 '1 shell' -- "$HF" printable "$T/p.data" --method chen --faces 20000 --head "$T/phead.obj" --merge-head -o "$T/merged.stl"
# One solid by default: the wrap's floating pieces are dropped and counted
# (a 2k-strand wavy hairstyle united with its head: ~70 pieces).
check pr_gen_2k 0 'wrote' -- "$HF" generate --style wavy --count 2000 --points 32 -o "$T/w2k.data" --head-out "$T/w2khead.obj"
check printable_wrap_merge 0 '1 shell' -- "$HF" printable "$T/w2k.data" --method wrap --faces 30000 --head "$T/w2khead.obj" --merge-head -o "$T/wmerged.stl" --report "$T/wmerged.json"
check printable_wrap_merge_counted 0 '"dropped_shells": [1-9][0-9]*' -- cat "$T/wmerged.json"
check printable_wrap_merge_one_shell 0 'printable' -- "$HF" check --single-shell --no-self-intersections "$T/wmerged.stl"
# Eq. 2 measures dis in metres: a file without a unit says what it assumed.
check printable_assumed_unit 0 'takes them to be in cm' -- "$HF" printable "$T/c.tfx" --method chen --faces 5000 -o "$T/tfx.stl"
check compare 0 'std_distance' -- "$HF" compare "$T/p_chen.stl" "$T/p.data"
check compare_json 0 '"hausdorff"' -- "$HF" compare --json "$T/p_wrap.stl" "$T/p.data"
check printable_no_input 2 'input file or --batch' -- "$HF" printable -o "$T/x.stl"
check printable_bad_method 2 'unknown method' -- "$HF" printable "$T/p.data" --method poisson -o "$T/x.stl"
check printable_bad_height 2 '--height' -- "$HF" printable "$T/p.data" --height -3mm -o "$T/x.stl"
check printable_bad_unit 2 'unknown unit' -- "$HF" printable "$T/p.data" --height 20furlong -o "$T/x.stl"
check printable_bad_faces 2 '--faces' -- "$HF" printable "$T/p.data" --faces 5 -o "$T/x.stl"
check printable_faces_and_edge 2 'not both' -- "$HF" printable "$T/p.data" --faces 5000 --edge 1mm -o "$T/x.stl"
check printable_merge_no_head 2 'needs --head' -- "$HF" printable "$T/p.data" --merge-head -o "$T/x.stl"
check printable_bad_up 2 'up' -- "$HF" printable "$T/p.data" --up sideways -o "$T/x.stl"
printf '' > "$T/empty.data"
check printable_empty 1 'empty.data' -- "$HF" printable "$T/empty.data" -o "$T/x.stl"
check one_strand 0 'wrote' -- "$HF" subsample "$T/p.data" --count 1 -o "$T/one.data"
# One strand wrapped at 200 mm is a closed tube thinner than the wall: refused, nothing written.
check printable_one_strand_thin 1 'thinner than 0.8 mm' -- "$HF" printable "$T/one.data" --method wrap --faces 2000 -o "$T/one.stl"
check printable_one_strand_not_written 1 '' -- test -e "$T/one.stl"
check printable_one_strand_no_thickness 0 'printable' -- "$HF" printable "$T/one.data" --method wrap --faces 2000 --no-thickness -o "$T/one.stl"
# Batch: continues past a failing file and records why.
mkdir -p "$T/db"
cp "$T/p.data" "$T/db/a.data"; cp "$T/one.data" "$T/db/b.data"; printf 'garbage' > "$T/db/c.data"; cp "$T/phead.obj" "$T/db/head.obj"
check batch 1 '1 converted, 2 failed, 1 skipped' -- "$HF" printable --batch "$T/db" --method wrap --faces 5000 -o "$T/dbout"
check batch_report 0 '"status": "failed"' -- cat "$T/dbout/batch_report.json"
check batch_outputs 0 '' -- test -s "$T/dbout/a.stl" -a ! -e "$T/dbout/b.stl" -a ! -e "$T/dbout/c.stl"

# hairfab render: strands (path-traced hair) and meshes (previews) to PNG/EXR;
# bad flags get usage errors naming the flag.
check render_hair 0 'wrote .*r.png' -- "$HF" render "$T/p.data" --res 64x48 --spp 2 --view back -o "$T/r.png" --mask "$T/r_mask.png"
check render_hair_info 0 '"width": 64' -- "$HF" info --json "$T/r.png"
check render_hair_mask 0 '"channels": 1' -- "$HF" info --json "$T/r_mask.png"
check render_hair_path_noise 0 'wrote' -- "$HF" render "$T/p.data" --res 32x24 --spp 2 --integrator path --noise 0.5 -o "$T/rp.png"
check render_bad_integrator 2 'integrator' -- "$HF" render "$T/p.data" --integrator raster -o "$T/x.png"
check render_bad_noise 2 '--noise' -- "$HF" render "$T/p.data" --noise -1 -o "$T/x.png"
check render_hair_chiang_exr 0 'wrote' -- "$HF" render "$T/p.data" --res 32x32 --spp 1 --model chiang --melanin 0.3,0.1 -o "$T/r.exr"
check render_hair_color_head 0 'wrote' -- "$HF" render "$T/p.data" --head "$T/phead.obj" --res 32x32 --spp 1 --color '#a0703c' -o "$T/rh.png"
check render_hair_lobes 0 'wrote' -- "$HF" render "$T/p.data" --res 16x16 --spp 1 --lobes 8,4,16 -o "$T/rl.png"
check render_mesh 0 'faces' -- "$HF" render "$T/p_wrap.stl" --res 80x60 --view left -o "$T/m.png"
check render_mesh_camera 0 'faces' -- "$HF" render "$T/phead.obj" --res 40x30 --camera 0,20,60 --color '#c08080' -o "$T/m2.png"
check render_bad_res 2 '--res' -- "$HF" render "$T/p.data" --res 0x10 -o "$T/x.png"
check render_bad_res_text 2 '--res' -- "$HF" render "$T/p.data" --res big -o "$T/x.png"
check render_bad_view 2 '--view' -- "$HF" render "$T/p.data" --view under -o "$T/x.png"
check render_bad_spp 2 '--spp' -- "$HF" render "$T/p.data" --spp 0 -o "$T/x.png"
check render_bad_color 2 '--color' -- "$HF" render "$T/p.data" --color red -o "$T/x.png"
check render_bad_melanin 2 '--melanin' -- "$HF" render "$T/p.data" --melanin 1 -o "$T/x.png"
check render_nan_melanin 2 '--melanin' -- "$HF" render "$T/p.data" --melanin nan,0 -o "$T/x.png"
check render_bad_lobes_model 2 'marschner' -- "$HF" render "$T/p.data" --model chiang --lobes 8,4,16 -o "$T/x.png"
check render_bad_lobes_value 2 'beta_r' -- "$HF" render "$T/p.data" --lobes 0,4,16 -o "$T/x.png"
check render_bad_model 2 'model' -- "$HF" render "$T/p.data" --model phong -o "$T/x.png"
check render_bad_extension 1 'x.bmp' -- "$HF" render "$T/p_wrap.stl" --res 8x8 -o "$T/x.bmp"
check render_mesh_strand_flag 2 'applies to strands' -- "$HF" render "$T/p_wrap.stl" --melanin 1,0 -o "$T/x.png"
check render_empty 1 'empty.data' -- "$HF" render "$T/empty.data" -o "$T/x.png"
mkdir -p "$T/scene"
printf '1 PINHOLE 32 24 30 30 16 12\n' > "$T/scene/cameras.txt"
printf '1 1 0 0 0 0 0 40 1 front.png\n\n' > "$T/scene/images.txt"
check render_hair_sun_env_flat 0 'wrote' -- "$HF" render "$T/p.data" --res 24x24 --spp 1 --curve flat --sun 1,1,0 --environment '#202020' -o "$T/rs.png"
check render_hair_smooth 0 'wrote' -- "$HF" render "$T/p.data" --res 24x24 --spp 1 --curve smooth -o "$T/rc.png"
# Library defaults are the CLI's: 4 samples per pixel with dual scattering, 16 path-traced.
check render_auto_spp_dual 0 ', 4 spp' -- "$HF" render "$T/p.data" --res 8x8 -o "$T/ra.png"
check render_auto_spp_path 0 ', 16 spp' -- "$HF" render "$T/p.data" --res 8x8 --integrator path --bounces 2 -o "$T/ra.png"
check render_set 0 'wrote' -- "$HF" render "$T/p.data" --res 8x8 --spp 1 --set render.marschner.eta=1.6 --set scene.radius=0.02 -o "$T/rset.png"
check render_set_bad 2 'render.marschner.eta must be > 1, got 0.5' -- "$HF" render "$T/p.data" --set render.marschner.eta=0.5 -o "$T/x.png"
check render_bad_curve 2 'curve' -- "$HF" render "$T/p.data" --curve bezier -o "$T/x.png"
check render_bad_sun 2 '--sun' -- "$HF" render "$T/p.data" --sun 0,0,0 -o "$T/x.png"
check render_absurd_res 2 '--res' -- "$HF" render "$T/p.data" --res 100000x10 -o "$T/x.png"
check render_nan_exposure 2 '--exposure' -- "$HF" render "$T/p.data" --exposure nan -o "$T/x.png"
mkdir -p "$T/fisheye"
printf '1 FISHEYE 32 24 30 16 12\n' > "$T/fisheye/cameras.txt"
printf '1 1 0 0 0 0 0 40 1 front.png\n\n' > "$T/fisheye/images.txt"
check render_unknown_camera_model 1 'FISHEYE' -- "$HF" render "$T/phead.obj" --scene "$T/fisheye" --view 0 -o "$T/x.png"
check render_scene_view 0 'wrote' -- "$HF" render "$T/phead.obj" --scene "$T/scene" --view 0 -o "$T/s.png"
check render_scene_bad_view 2 'out of range' -- "$HF" render "$T/phead.obj" --scene "$T/scene" --view 3 -o "$T/s.png"

# stylize-image: the 2D filter on a render, with its mask; the orientation map
# is a 3-channel EXR; bad input gets a message naming it.
check stylize_image 0 'wrote .*st.png' -- "$HF" stylize-image "$T/r.png" --mask "$T/r_mask.png" --iterations 2 \
  --orientation "$T/st_orient.exr" --report "$T/st.json" -o "$T/st.png"
check stylize_image_size 0 '"width": 64' -- "$HF" info --json "$T/st.png"
check stylize_image_orient 0 '"channels": 3' -- "$HF" info --json "$T/st_orient.exr"
check stylize_image_report 0 '"lic_2"' -- cat "$T/st.json"
check stylize_image_set 0 'wrote' -- "$HF" stylize-image "$T/r.png" --set lic.sigma_t=4 --set shock.radius=2 -o "$T/st2.png"
check stylize_image_bad_set 2 'lic.sigma_t must be in \[0, 200\], got -1' -- "$HF" stylize-image "$T/r.png" --set lic.sigma_t=-1 -o "$T/x.png"
check stylize_image_bad_iterations 2 'iterations' -- "$HF" stylize-image "$T/r.png" --iterations 0 -o "$T/x.png"
check stylize_image_missing 1 'nope.png' -- "$HF" stylize-image "$T/nope.png" -o "$T/x.png"
check stylize_image_mask_size 2 'mask' -- "$HF" stylize-image "$T/r.png" --mask "$T/rp.png" -o "$T/x.png"

if [ -n "$DATA" ] && [ -d "$DATA" ]; then
  for f in harolongo.data sintel.tfx ratboy_mohawk.tfx testhair1.tfx Bangs_100.data Bangs_100.hair \
           Bangs_100.bin Bangs_100_ascii.ply Bangs_100_binary.ply Bangs_head.ply sintel_head.obj wig_head.obj; do
    [ -f "$DATA/$f" ] && check "real_$f" 0 '' -- "$HF" info "$DATA/$f"
  done
fi

echo "cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
