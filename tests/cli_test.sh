#!/usr/bin/env bash
# End-to-end tests of the hairfab binary: exit codes, error messages, and the
# round trip generate -> convert (every format) -> info. Usage: cli_test.sh HAIRFAB [SHARED_DATA]
set -uo pipefail
HF=$1
DATA=${2:-}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0 fail=0

check() {  # check NAME EXPECTED_RC PATTERN -- CMD...
  local name=$1 want=$2 pattern=$3; shift 4
  local out rc
  out=$("$@" 2>&1); rc=$?
  if [ "$rc" != "$want" ]; then
    echo "FAIL $name: exit $rc, expected $want"; echo "$out" | tail -5; fail=$((fail+1)); return
  fi
  if [ -n "$pattern" ] && ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAIL $name: output lacks /$pattern/"; echo "$out" | tail -5; fail=$((fail+1)); return
  fi
  pass=$((pass+1))
}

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
check check_head 0 'printable' -- "$HF" check "$T/head.obj"
check check_json 0 '"closed": true' -- "$HF" check --json "$T/head.3mf"
# Overlapping tubes are the naive baseline's failure (Chen Fig. 2b): not printable.
check check_tubes 1 'self_intersecting_pairs +[1-9]' -- "$HF" check "$T/tubes.ply"
check penetration 0 'points inside +0' -- "$HF" penetration "$T/g.data" --head "$T/head.obj"
check penetration_fix_needs_o 2 'needs -o' -- "$HF" penetration "$T/g.data" --head "$T/head.obj" --fix
# Hair pushed into the head (scaled to 60%) is found and fixed.
check shrink 0 '' -- "$HF" transform "$T/g.data" --scale 0.6 -o "$T/in.data"
check penetration_found 0 'points inside +[1-9]' -- "$HF" penetration "$T/in.data" --head "$T/head.obj"
check penetration_fixed 0 'points moved +[1-9]' -- "$HF" penetration "$T/in.data" --head "$T/head.obj" --fix -o "$T/out.data"
check penetration_after 0 'points inside +0' -- "$HF" penetration "$T/out.data" --head "$T/head.obj"

check demo 0 'wrote' -- "$HF" demo -o "$T/demo" --count 500 --points 16
for f in hair.data hair.hair hair.tfx hair.bin hair.ply hair.obj hair.npy head.obj head.ply tubes.stl stats.txt stats.json; do
  if [ -s "$T/demo/$f" ]; then pass=$((pass+1)); else echo "FAIL demo output $f missing"; fail=$((fail+1)); fi
done

if [ -n "$DATA" ] && [ -d "$DATA" ]; then
  for f in harolongo.data sintel.tfx ratboy_mohawk.tfx testhair1.tfx Bangs_100.data Bangs_100.hair \
           Bangs_100.bin Bangs_100_ascii.ply Bangs_100_binary.ply Bangs_head.ply sintel_head.obj wig_head.obj; do
    [ -f "$DATA/$f" ] && check "real_$f" 0 '' -- "$HF" info "$DATA/$f"
  done
fi

echo "cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
