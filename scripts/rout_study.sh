#!/usr/bin/env bash
# The whole R_out study of docs/fidelity.md in one command, about 1 h 50 min on 2 cores:
# stages 1, 2 (on both outlet readings) and 3 (scripts/study.sh, each committing its table as
# variants finish), the single runs beside them (sweeps/single/, continued from their
# checkpoints when interrupted), their table docs/fidelity/single/ and the figures
# (scripts/rout_figure.py), committed at the end.
# Run it again after an interruption: what finished is skipped, what stopped goes on.
#
# usage: scripts/rout_study.sh      (the quick subset alone: cases/studies/rout_quick.toml)
# Environment: POLLEN (the binary, default build/release/pollen).
set -euo pipefail
cd "$(dirname "$0")/.."
pollen=${POLLEN:-build/release/pollen}

scripts/study.sh cases/studies/rout_sensitivity.toml docs/fidelity --jobs 2 --threads 1
scripts/study.sh cases/studies/rout_switches.toml docs/fidelity/switches --jobs 2 --threads 1
scripts/study.sh cases/studies/rout_switches_top.toml docs/fidelity/switches_top --jobs 2 \
  --threads 1
scripts/study.sh cases/studies/rout_combinations.toml docs/fidelity/combinations --jobs 2 \
  --threads 1

# The single runs: the stage 2 base (outlets low on the end walls, two-way, Case 2) on cells
# graded at the floor, and with parcels of alpha = 2 to 0.037 s; the shipped reading in both
# cases to 1 s (the Fig. 6 of docs/fidelity.md).
common=(--set output.runout_interval=0.01 --set 'results.fraction_above=[0.004, 0.02]')
low=(--set 'patches.outlet_left.face="x_min"' --set 'patches.outlet_left.centre=[0.0, 0.04, 0.010]'
  --set 'patches.outlet_right.face="x_max"' --set 'patches.outlet_right.centre=[0.20, 0.04, 0.010]')
single() {  # NAME, then the run's --set options
  local name=$1 dir=sweeps/single/$1
  shift
  if [[ -f $dir/summary.json ]]; then
    echo "rout_study.sh: $name finished"
    return
  fi
  local from=()
  [[ -f $dir/checkpoint.bin ]] && from=(--restart "$dir")
  "$pollen" run cases/demo.toml --out "$dir" --threads 2 "${common[@]}" "$@" "${from[@]}"
}
mkdir -p sweeps/single
single graded_0.6mm_low_two_way "${low[@]}" --set time.t_end=0.3 \
  --set 'output.times=[0.037, 0.1]' --set grid.grading.z.first_cell=0.0006 \
  --set 'gas.wall_treatment="two_layer"'
single alpha2_low_two_way "${low[@]}" --set particles.coarse_grain=2 --set time.t_end=0.037 \
  --set 'output.times=[0.037]'
single shipped_case2_1s --set time.t_end=1.0 --set 'output.times=[0.037, 0.1, 0.33]'
single shipped_case1_1s --set time.t_end=1.0 --set 'output.times=[0.037, 0.1, 0.33]' \
  --set 'body.frame_acceleration=[-2.0, 0.0, 0.0]'

runs=()
for name in graded_0.6mm_low_two_way alpha2_low_two_way shipped_case2_1s shipped_case1_1s; do
  runs+=("$name=sweeps/single/$name")
done
scripts/rout_single_report.py "${runs[@]}" --out docs/fidelity/single
/usr/bin/python3 scripts/rout_figure.py
git add -- docs/fidelity
if ! git diff --cached --quiet -- docs/fidelity; then
  git commit -q -m "R_out study: single runs and figures" -- docs/fidelity
fi
echo "rout_study.sh: done; docs/fidelity.md reads the tables and figures of docs/fidelity/"
