#!/usr/bin/env bash
# The evaluation table of docs/mvs.md (issue 12): `hairfab mvs` rows against
# a synthetic capture's truth, each row one `hairfab mvs ... --truth` run
# whose --report JSON gives the metrics. Captures are generated once into
# WORK (reused when present).
#
#   bench/mvs_table.sh HAIRFAB WORK [--quick|--full] [--res WxH]
#
#   --quick  wavy tpose32 only, rows luo and oracle (a few minutes)
#   default  wavy tpose32: luo, ncc, the four ablations (notemplate: the
#            Poisson template unfitted), oracle (truth orientations); wavy
#            ring8 (max baseline 50 deg) and fixed light
#   --full   also straight and curly hairstyles
# Wall time and peak memory of each run come from /usr/bin/time.
set -euo pipefail
HF=${1:?usage: mvs_table.sh HAIRFAB WORK [--quick|--full] [--res WxH]}
WORK=${2:?work folder}
shift 2
MODE=default RES=648x432
while [ $# -gt 0 ]; do
  case $1 in
    --quick) MODE=quick ;;
    --full) MODE=full ;;
    --res) RES=$2; shift ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
mkdir -p "$WORK"

capture() {  # STYLE RIG LIGHT -> folder
  local dir="$WORK/$1_$2_$3_$RES"
  if [ ! -f "$dir/sparse/0/images.txt" ]; then
    [ -f "$WORK/$1.data" ] || "$HF" generate --style "$1" --count 10000 -o "$WORK/$1.data" \
      --head-out "$WORK/$1_head.obj" >/dev/null
    "$HF" capture "$WORK/$1.data" --head "$WORK/$1_head.obj" --rig "$2" --light "$3" --res "$RES" \
      -o "$dir" >/dev/null 2>&1
  fi
  echo "$dir"
}

ROWS="$WORK/rows.tsv"
: > "$ROWS"
run() {  # LABEL CAPTURE ARGS...
  local label=$1 cap=$2
  shift 2
  local out="$WORK/out_$(echo "$label" | tr ' /,=.' '_____')"
  if ! /usr/bin/time -f "%e %M" -o "$out.time" "$HF" mvs "$cap" -o "$out" --truth "$cap" --report "$out.json" \
       "$@" >/dev/null 2>"$out.log"; then
    echo "$label: failed (see $out.log)" >&2
    return
  fi
  echo -e "$label\t$out.json\t$(tail -1 "$out.time")" >> "$ROWS"
  echo "done: $label ($(tail -1 "$out.time"))" >&2
}

wavy=$(capture wavy tpose32 flash)
run "luo, wavy tpose32" "$wavy"
run "oracle (truth orientations), wavy tpose32" "$wavy" --oracle "$wavy"
if [ "$MODE" != quick ]; then
  run "ncc (PatchMatch), wavy tpose32" "$wavy" --method ncc
  run "luo noagg, wavy tpose32" "$wavy" --ablate noagg
  run "luo norefine, wavy tpose32" "$wavy" --ablate norefine
  run "luo onelevel, wavy tpose32" "$wavy" --ablate onelevel
  run "luo notemplate, wavy tpose32" "$wavy" --ablate notemplate
  run "luo, wavy tpose32 fixed light" "$(capture wavy tpose32 fixed)"
  run "luo, wavy ring8 (baseline <= 50 deg)" "$(capture wavy ring8 flash)" --set groups.max_baseline_deg=50 \
    --set groups.min_epipolar_span_deg=0
fi
if [ "$MODE" = full ]; then
  run "luo, straight tpose32" "$(capture straight tpose32 flash)"
  run "luo, curly tpose32" "$(capture curly tpose32 flash)"
fi

/usr/bin/python3 - "$ROWS" "$RES" <<'PY'
import json, sys
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1]) if l.strip()]
print(f"Resolution {sys.argv[2]}; lengths in mm; P/R/F1 at (2 mm, 20 deg), (3 mm, 30 deg), (4 mm, 40 deg).\n")
print("| run | depth mean / median (coverage) | before fusion | mesh depth mean / median (coverage) | points median / p90 | complete 2 / 5 mm | mesh complete 2 / 5 mm | direction median | 2D within 10 deg | F1 2/3/4 mm | time | memory |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for label, path, t in rows:
    m = dict(json.load(open(path))["metrics"])
    sec, kb = t.split()
    f1 = "/".join(f"{m.get(f'pr.{d}_{a}.f1', float('nan')):.2f}" for d, a in ((2, 20), (3, 30), (4, 40)))
    print(f"| {label} | {m['depth.mean_mm']:.1f} / {m['depth.median_mm']:.1f} ({100*m['depth.coverage']:.0f} %) "
          f"| {m['depth_raw.mean_mm']:.1f} / {m['depth_raw.median_mm']:.1f} ({100*m['depth_raw.coverage']:.0f} %) "
          f"| {m['depth_template.mean_mm']:.1f} / {m['depth_template.median_mm']:.1f} ({100*m['depth_template.coverage']:.0f} %) "
          f"| {m['points.median_mm']:.2f} / {m['points.p90_mm']:.1f} | {100*m['completeness.2mm']:.0f} / {100*m['completeness.5mm']:.0f} % "
          f"| {100*m['template.completeness.2mm']:.0f} / {100*m['template.completeness.5mm']:.0f} % "
          f"| {m['direction.median_deg']:.1f} | {100*m['orientation.within_10deg']:.0f} % | {f1} | {float(sec):.0f} s | {int(kb)/1e6:.2f} GB |")
PY
