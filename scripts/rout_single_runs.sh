#!/usr/bin/env bash
# The R_out study's single runs (docs/fidelity.md, stage 4): the variants too long or too
# different for a sweep's shared table, each in its own folder sweeps/single/NAME, two threads,
# one after the other; then their table docs/fidelity/single/ (scripts/rout_single_report.py).
# A finished run (summary.json) is skipped; one that stopped continues from its checkpoint.
#
# usage: scripts/rout_single_runs.sh [NAME ...]   (no NAME: all of them, in the order below)
# Environment: POLLEN (the binary, default build/release/pollen).
set -euo pipefail
cd "$(dirname "$0")/.."
pollen=${POLLEN:-build/release/pollen}

common=(--set output.runout_interval=0.01 --set 'results.fraction_above=[0.004, 0.02]')
# The stage 2 base: outlets low on the end walls, two-way, Case 2.
low=(--set 'patches.outlet_left.face="x_min"' --set 'patches.outlet_left.centre=[0.0, 0.04, 0.010]'
  --set 'patches.outlet_right.face="x_max"' --set 'patches.outlet_right.centre=[0.20, 0.04, 0.010]')
two_layer=(--set 'gas.wall_treatment="two_layer"')

# NAME: the run's --set options. Graded grids use the two-layer wall treatment (a first cell
# centre at y+ of a few, docs/gas.md); the parcels must fit in the first cell (alpha = 8 parcels
# are 0.56 mm across, alpha = 4 0.28 mm, alpha = 2 0.14 mm).
options() {  # sets opts to NAME's options; fails for an unknown NAME
  case $1 in
    graded_0.6mm_low_two_way)
      opts=("${low[@]}" --set time.t_end=0.3 --set 'output.times=[0.037, 0.1]'
        --set grid.grading.z.first_cell=0.0006 "${two_layer[@]}") ;;
    graded_0.5mm_alpha4_low_two_way)
      opts=("${low[@]}" --set time.t_end=0.3 --set 'output.times=[0.037, 0.1]'
        --set grid.grading.z.first_cell=0.0005 "${two_layer[@]}" --set particles.coarse_grain=4) ;;
    graded_0.25mm_alpha2_low_two_way)
      opts=("${low[@]}" --set time.t_end=0.037 --set 'output.times=[0.037]'
        --set grid.grading.z.first_cell=0.00025 "${two_layer[@]}" --set particles.coarse_grain=2) ;;
    # Uniform 1 mm cells (1.28 M) from the gas at rest: establishing the jet on them first
    # would take hours of steady iterations and time steps (docs/fidelity.md); its 4 mm
    # counterpart is stage 1's low / two-way / at rest / Case 2 variant.
    cells_1mm_low_at_rest)
      opts=("${low[@]}" --set time.t_end=0.037 --set 'output.times=[0.037]'
        --set 'grid.cells=[200, 80, 80]' --set 'coupling.initial_gas="at_rest"') ;;
    alpha2_low_two_way)
      opts=("${low[@]}" --set particles.coarse_grain=2 --set time.t_end=0.037
        --set 'output.times=[0.037]') ;;
    # Stage 2's two long switches on the top-face outlets (the shipped reading).
    alpha4_top_two_way)
      opts=(--set particles.coarse_grain=4 --set time.t_end=0.3
        --set 'output.times=[0.037, 0.1]') ;;
    cells_2mm_top_two_way)
      opts=(--set 'grid.cells=[100, 40, 40]' --set time.t_end=0.3
        --set 'output.times=[0.037, 0.1]') ;;
    # The shipped reading in both cases to 1 s (the Fig. 6 of docs/fidelity.md).
    shipped_case2_1s) opts=(--set time.t_end=1.0 --set 'output.times=[0.037, 0.1, 0.33]') ;;
    shipped_case1_1s)
      opts=(--set time.t_end=1.0 --set 'output.times=[0.037, 0.1, 0.33]'
        --set 'body.frame_acceleration=[-2.0, 0.0, 0.0]') ;;
    *) return 1 ;;
  esac
}
all=(graded_0.6mm_low_two_way alpha2_low_two_way shipped_case2_1s shipped_case1_1s
  cells_1mm_low_at_rest graded_0.5mm_alpha4_low_two_way alpha4_top_two_way cells_2mm_top_two_way
  graded_0.25mm_alpha2_low_two_way)

single() {
  local name=$1 dir=sweeps/single/$1 opts=()
  if ! options "$name"; then
    echo "rout_single_runs.sh: no single run named '$name' (one of: ${all[*]})" >&2
    exit 2
  fi
  if [[ -f $dir/summary.json ]] && grep -q '"status": "finished"' "$dir/summary.json"; then
    echo "rout_single_runs.sh: $name finished"
    return
  fi
  local from=()
  [[ -f $dir/checkpoint.bin ]] && from=(--restart "$dir")
  echo "rout_single_runs.sh: $name ($(date -u +%H:%M) UTC)"
  "$pollen" run cases/demo.toml --out "$dir" --threads 2 "${common[@]}" "${opts[@]}" "${from[@]}"
}

mkdir -p sweeps/single
names=("$@")
((${#names[@]})) || names=("${all[@]}")
for name in "${names[@]}"; do single "$name"; done

runs=()
for name in "${all[@]}"; do
  [[ -f sweeps/single/$name/summary.json ]] && runs+=("$name=sweeps/single/$name")
done
scripts/rout_single_report.py "${runs[@]}" --out docs/fidelity/single
