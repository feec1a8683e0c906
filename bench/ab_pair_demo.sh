#!/usr/bin/env bash
# Side-by-side wall time of two pollen binaries on the reduced demo (the layer at 5 % solid
# fraction, the gas from rest, t_end 0.05 s, one thread each): both run at once pinned to CPUs
# 0 and 1, then swapped; each round prints both wall times, the geometric mean of the two B/A
# time ratios (below 1: B faster) and whether particles_final.csv came out the same bytes.
#   bench/ab_pair_demo.sh BINARY_A BINARY_B [ROUNDS] [--set key=value ...]
set -euo pipefail
if [[ $# -lt 2 ]]; then
  sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
a=$1 b=$2 rounds=${3:-2}
shift $(($# < 3 ? $# : 3))
demo="$(cd "$(dirname "$0")" && pwd)/../cases/demo.toml"
sets=(--set particles.layer.solid_fraction=0.05 --set 'coupling.initial_gas="at_rest"'
      --set time.t_end=0.05 --threads 1 "$@")
w=$(mktemp -d)
trap 'rm -rf "$w"' EXIT
wall() {
  python3 -c "import json,sys;print(json.load(open(sys.argv[1]+'/summary.json'))['timings']['wall_seconds'])" "$1"
}
for r in $(seq 1 "$rounds"); do
  taskset -c 0 "$a" run "$demo" "${sets[@]}" --out "$w/a1" > /dev/null 2>&1 &
  taskset -c 1 "$b" run "$demo" "${sets[@]}" --out "$w/b1" > /dev/null 2>&1
  wait
  taskset -c 1 "$a" run "$demo" "${sets[@]}" --out "$w/a2" > /dev/null 2>&1 &
  taskset -c 0 "$b" run "$demo" "${sets[@]}" --out "$w/b2" > /dev/null 2>&1
  wait
  same=different
  cmp -s "$w/a1/particles_final.csv" "$w/b1/particles_final.csv" && same=same
  python3 - "$r" "$(wall "$w/a1")" "$(wall "$w/b1")" "$(wall "$w/a2")" "$(wall "$w/b2")" "$same" <<'PY'
import math, sys
r, a1, b1, a2, b2, same = sys.argv[1], *map(float, sys.argv[2:6]), sys.argv[6]
print(f"round {r}: A {a1:.2f} {a2:.2f} s, B {b1:.2f} {b2:.2f} s, B/A time "
      f"{math.sqrt(b1 / a1 * b2 / a2):.3f}, particles_final.csv {same} bytes")
PY
done
