#!/usr/bin/env bash
# End-to-end tests of `hairfab appearance` (Bonneel et al. 2009): generate ->
# build-db (small, 96x72) -> info -> render a sample -> estimate it back
# exactly (EXR, its own mask), from a PNG with a gray card and GrabCut,
# --refine and --picture, an interrupted build resumed to the same bytes,
# and bad input.
# Usage: appearance_cli_test.sh HAIRFAB [SHARED_DATA]
set -uo pipefail
source "$(dirname "$0")/check_lib.sh" "$@"

SMALL=(--spp 1 --set width=96 --set height=72 --set feature.clusters=16 --set feature.min_pixels=100)
check gen 0 'wrote' -- "$HF" generate --style straight --count 600 --points 12 -o "$T/h.data" --head-out "$T/head.obj"
check build 0 'wrote .*40 samples' -- "$HF" appearance build-db "$T/h.data" --head "$T/head.obj" -o "$T/db.hfdb" \
  --samples 40 --configurations 4 "${SMALL[@]}" --report "$T/build.json"
check build_report 0 '"shade"' -- cat "$T/build.json"
check info 0 'samples +40 of 40, 4 configurations, 96x72' -- "$HF" appearance info "$T/db.hfdb"
check info_coverage 0 'eumelanin_hat .* ([5-9]|10)/10' -- "$HF" appearance info "$T/db.hfdb"
check exists 2 'exists: --resume' -- "$HF" appearance build-db "$T/h.data" -o "$T/db.hfdb" --samples 40 --configurations 4 "${SMALL[@]}"

# A database sample rendered afresh is estimated back exactly (delta 0).
check render 0 'wrote' -- "$HF" appearance render "$T/db.hfdb" --sample 13 -o "$T/s13.exr" --mask "$T/s13_mask.png"
check estimate_exact 0 'sample 13, delta 0.000000' -- "$HF" appearance estimate "$T/s13.exr" --db "$T/db.hfdb" \
  --mask "$T/s13_mask.png" -o "$T/est13.json"
check estimate_json 0 '"render_command": "hairfab render .*--melanin' -- cat "$T/est13.json"
check estimate_json_note 0 'no gray card' -- cat "$T/est13.json"
# The render command of the JSON runs as written.
HF_ABS=$(realpath "$HF")
cmd=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['render_command'])" "$T/est13.json")
check render_command 0 'wrote' -- bash -c "cd '$T' && ${cmd/hairfab /\"$HF_ABS\" }"
# Held-out parameters (not in the database) from a PNG with GrabCut, refined, with the picture.
check render_held_out 0 'wrote' -- "$HF" appearance render "$T/db.hfdb" --params 0.3,0.55,9,13,7,0.6 \
  --configuration 1 -o "$T/held.png"
check estimate_refine 0 'estimate: h sample' -- "$HF" appearance estimate "$T/held.png" --db "$T/db.hfdb" \
  --mask-rect 10,4,76,64 -o "$T/held.json" --refine --set refine.max_evaluations=30 --picture "$T/pic.png" \
  --top-k 3
check refine_lower 0 '' -- python3 -c "
import json,sys
j = json.load(open(sys.argv[1]))
r = j['refined']
assert r['distance'] <= r['start_distance'], r
assert r['start_distance'] == j['distance'] or abs(r['start_distance'] - j['distance']) < 1e-9, (r, j['distance'])
assert len(j['top_k']) == 3 and j['top_k'][0]['distance'] <= j['top_k'][1]['distance']
" "$T/held.json"
check picture 0 '"width": 288' -- "$HF" info --json "$T/pic.png"
# Two databases (two hairstyles): the best per hairstyle is listed.
check gen2 0 'wrote' -- "$HF" generate --style wavy --count 600 --points 12 -o "$T/w.data"
check build2 0 'wrote' -- "$HF" appearance build-db "$T/w.data" --head "$T/head.obj" -o "$T/w.hfdb" "${SMALL[@]}" --samples 8 --configurations 2
check estimate_two 0 '' -- "$HF" appearance estimate "$T/held.png" --db "$T/db.hfdb" --db "$T/w.hfdb" \
  --mask-rect 10,4,76,64 -o "$T/two.json"
check estimate_two_per 0 '"hairstyle": "w"' -- cat "$T/two.json"

# An interrupted build resumes to the bytes of an uninterrupted one: SIGTERM
# as soon as the first checkpoint (the end of the first configuration) is on disk.
"$HF" appearance build-db "$T/h.data" --head "$T/head.obj" -o "$T/part.hfdb" "${SMALL[@]}" \
  --samples 120 --configurations 6 >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 1200); do [ -f "$T/part.hfdb" ] && break; sleep 0.05; done
kill -TERM "$pid" 2>/dev/null
wait "$pid"
check part_incomplete 0 'incomplete' -- "$HF" appearance info "$T/part.hfdb"
check resume 0 'wrote .*120 samples' -- "$HF" appearance build-db "$T/h.data" --head "$T/head.obj" -o "$T/part.hfdb" --resume
check whole 0 'wrote' -- "$HF" appearance build-db "$T/h.data" --head "$T/head.obj" -o "$T/whole.hfdb" "${SMALL[@]}" \
  --samples 120 --configurations 6
check resume_same_bytes 0 '' -- cmp "$T/part.hfdb" "$T/whole.hfdb"
check resume_complete 0 'is complete' -- "$HF" appearance build-db "$T/h.data" -o "$T/whole.hfdb" --resume

# Bad input: one clear line and an exit code.
check bad_resume_missing 2 'nothing to resume' -- "$HF" appearance build-db "$T/h.data" -o "$T/none.hfdb" --resume
check bad_resume_other 2 'not the hairstyle' -- "$HF" appearance build-db "$T/w.data" -o "$T/db.hfdb" --resume
check bad_samples 2 'samples' -- "$HF" appearance build-db "$T/h.data" -o "$T/x.hfdb" --samples 0
check bad_configurations 2 'configurations' -- "$HF" appearance build-db "$T/h.data" -o "$T/x.hfdb" --samples 4 --configurations 8
check bad_no_mask 2 'mask' -- "$HF" appearance estimate "$T/held.png" --db "$T/db.hfdb" -o "$T/x.json"
check bad_mask_size 2 'same size' -- "$HF" appearance estimate "$T/held.png" --db "$T/db.hfdb" -o "$T/x.json" \
  --mask "$T/pic.png"
check bad_rect_outside 2 'not inside' -- "$HF" appearance estimate "$T/held.png" --db "$T/db.hfdb" -o "$T/x.json" \
  --mask-rect 50,50,90,90
check bad_rect_text 2 'x,y,width,height' -- "$HF" appearance estimate "$T/held.png" --db "$T/db.hfdb" -o "$T/x.json" \
  --mask-rect 1,2,3
check bad_few_pixels 2 'hair pixels' -- "$HF" appearance estimate "$T/held.png" --db "$T/db.hfdb" -o "$T/x.json" \
  --mask-rect 0,0,4,4
check bad_card_outside 2 'gray_card' -- "$HF" appearance estimate "$T/held.png" --db "$T/db.hfdb" -o "$T/x.json" \
  --mask-rect 10,4,76,64 --gray-card 90,60,20,20
check bad_params 2 'alpha_r_deg' -- "$HF" appearance render "$T/db.hfdb" --params 0.3,0.5,95,13,7,0.6 -o "$T/x.png"
check bad_params_nan 2 'eumelanin_hat' -- "$HF" appearance render "$T/db.hfdb" --params nan,0.5,9,13,7,0.6 -o "$T/x.png"
check bad_sample 2 'has 40 samples' -- "$HF" appearance render "$T/db.hfdb" --sample 40 -o "$T/x.png"
head -c 3000 "$T/db.hfdb" > "$T/trunc.hfdb"
check bad_truncated 1 'trunc.hfdb.*truncated' -- "$HF" appearance info "$T/trunc.hfdb"
echo "not a database" > "$T/text.hfdb"
check bad_magic 1 'not a hairfab appearance database' -- "$HF" appearance info "$T/text.hfdb"
# Another format version (the header's number patched).
python3 - "$T/db.hfdb" "$T/v9.hfdb" <<'EOF'
import sys
b = open(sys.argv[1], 'rb').read()
b = b.replace(b'"format_version":1', b'"format_version":9', 1)
open(sys.argv[2], 'wb').write(b)
EOF
check bad_version 1 'format version 9' -- "$HF" appearance info "$T/v9.hfdb"
check bad_hair_gone 2 'give its file' -- bash -c "cp '$T/db.hfdb' '$T/moved.hfdb' && mv '$T/h.data' '$T/h2.data' && \
  '$HF' appearance render '$T/moved.hfdb' --sample 0 -o '$T/x.png'; rc=\$?; mv '$T/h2.data' '$T/h.data'; exit \$rc"

echo "appearance_cli: $pass passed, $fail failed"
[ "$fail" = 0 ]
