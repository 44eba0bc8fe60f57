#!/usr/bin/env bash
# Side by side on one machine: io_bench, render_bench and printable_bench of
# two builds (NEW_BENCH_DIR BASE_BENCH_DIR, e.g. build/bench and the bench/
# folder of a build of an older commit in a git worktree), alternating the
# builds in two rounds of 3 repetitions, then the median of the 6 runs and
# the ratio new / base per benchmark. docs/benchmarks.md has a result.
set -u
new=${1:?usage: bench-compare.sh NEW_BENCH_DIR BASE_BENCH_DIR} base=${2:?usage: bench-compare.sh NEW_BENCH_DIR BASE_BENCH_DIR}
out=$(mktemp -d)
mkdir -p $out
for prog in io_bench render_bench printable_bench; do
  for round in 1 2; do
    for side in new base; do
      dir=$new; [ $side = base ] && dir=$base
      $dir/$prog --benchmark_repetitions=3 \
        --benchmark_format=json > $out/${prog}_${side}_$round.json 2>/dev/null
    done
  done
done
python3 - "$out" <<'PY'
import json,glob,statistics,collections
import sys
out=sys.argv[1]
for prog in ['io_bench','render_bench','printable_bench']:
    vals=collections.defaultdict(lambda: collections.defaultdict(list))
    for side in ['new','base']:
        for f in sorted(glob.glob(f'{out}/{prog}_{side}_*.json')):
            for b in json.load(open(f))['benchmarks']:
                if b.get('run_type')=='iteration' and not b.get('error_occurred'):
                    vals[b['run_name']][side].append(b['real_time'])
    print('==',prog)
    for name,d in vals.items():
        if 'new' in d and 'base' in d:
            n=statistics.median(d['new']); b=statistics.median(d['base'])
            print(f'{name:45s} base {b:10.3f} new {n:10.3f} ratio {n/b:6.3f}  (n={len(d["new"])}/{len(d["base"])})')
PY
rm -rf "$out"
