#!/usr/bin/env bash
# The README's "CLI tour" runs as written: every line of its ```sh block is
# run in order, as a new user would type it, in an empty folder whose
# ../shared points at the real data. A line that fails fails the test and is
# named. Usage: readme_tour_test.sh HAIRFAB README.md [SHARED_DATA]
set -uo pipefail
HF=$(realpath "$1")
README=$2
DATA=${3:-}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

# The block between "## CLI tour" and the end of its first fenced block.
tour=$(awk '/^## CLI tour/{on=1; next} on && /^```/{if (inside) exit; inside=1; next} inside' "$README")
lines=$(grep -cvE '^\s*(#|$)' <<<"$tour")
if [ "$lines" -lt 10 ]; then
  echo "FAIL: found only $lines command lines under '## CLI tour' in $README"
  exit 1
fi
if grep -q '\.\./shared' <<<"$tour"; then
  if [ -z "$DATA" ] || [ ! -d "$DATA" ]; then
    echo "SKIP: the tour reads ../shared/data/hair and it is absent"
    exit 77
  fi
  mkdir -p "$T/shared/data"
  ln -s "$(realpath "$DATA")" "$T/shared/data/hair"
fi
mkdir "$T/work"
cd "$T/work" || exit 1

hairfab() { "$HF" --quiet "$@"; }
n=0 fail=0
while IFS= read -r line; do
  [[ "$line" =~ ^[[:space:]]*(#|$) ]] && continue
  n=$((n + 1))
  start=$(date +%s.%N)
  out=$(eval "$line" 2>&1)
  rc=$?
  printf "%6.1f s  %s\n" "$(awk "BEGIN{print $(date +%s.%N) - $start}")" "$line"
  if [ $rc -ne 0 ]; then
    echo "FAIL (exit $rc): $line"
    echo "$out" | tail -5
    fail=$((fail + 1))
  fi
done <<<"$tour"
echo "readme tour: $((n - fail)) of $n lines ran"
[ $fail -eq 0 ]
