#!/usr/bin/env bash
# The coupled demo on uniform and graded gas cells: wall time per simulated second
# (bench/README.md, "Coupled demo on graded cells").
#   bench/graded_demo.sh [POLLEN] [T_END] [ROUNDS]
# Each variant runs cases/demo.toml from the established jet for T_END simulated seconds
# (default 0.01) with 2 threads; the rounds (default 2) run every variant once in turn, so a
# busy spell of the shared machine touches them all. A parcel must be no wider than the first
# cell (docs/gas.md), so the finer gradings take smaller parcels (coarse_grain alpha: 0.56 mm
# at 8, 0.49 mm at 7, 0.21 mm at 3), and each of those is also run on the uniform cells.
# Prints one line per run: cells, parcels, DEM steps per gas step, the stepping's wall time,
# its coupling share, and wall seconds per simulated second (the initial steady jet, solved
# before the stepping, is not counted).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
pollen=${1:-$here/../build/release/pollen}
t_end=${2:-0.01}
rounds=${3:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
demo="$here/../cases/demo.toml"

# name | --set arguments
variants=(
  "uniform-4mm-a8|"
  "graded-1mm-a8|--set grid.grading.z.first_cell=0.001"
  "uniform-4mm-a7|--set particles.coarse_grain=7"
  "graded-0.5mm-a7|--set grid.grading.z.first_cell=0.0005 --set particles.coarse_grain=7"
  "uniform-4mm-a3|--set particles.coarse_grain=3"
  "graded-0.25mm-a3|--set grid.grading.z.first_cell=0.00025 --set particles.coarse_grain=3"
)

printf '%-18s %6s %12s %9s %8s %9s %12s %10s\n' variant round cells parcels steps/gas wall_s \
  coupling_% wall_s/s
for round in $(seq 1 "$rounds"); do
  for v in "${variants[@]}"; do
    name=${v%%|*}
    sets=${v#*|}
    out="$work/$name-$round"
    # shellcheck disable=SC2086
    "$pollen" run "$demo" $sets --set time.t_end="$t_end" --threads 2 --out "$out" \
      > "$out.log" 2>&1 || { echo "$name: failed (see below)"; tail -5 "$out.log"; exit 1; }
    python3 - "$out" "$name" "$round" "$t_end" "$out.log" <<'PY'
import json, re, sys
out, name, rnd, t_end, log = sys.argv[1:]
s = json.load(open(out + "/summary.json"))
t = s["timings"]
cells = re.search(r"gas (\d+) x (\d+) x (\d+) cells", open(log).read())
n = int(cells[1]) * int(cells[2]) * int(cells[3])
wall = t["wall_seconds"]
print(f"{name:<18} {rnd:>6} {n:>12} {s['results']['parcels_initial']:>9} "
      f"{s['parameters']['dem_steps_per_gas_step']:>8} {wall:>9.2f} "
      f"{100 * t['coupling_seconds'] / wall:>12.1f} {wall / float(t_end):>10.0f}")
PY
  done
done
