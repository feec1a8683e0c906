#!/usr/bin/env bash
# The README's main job: the paper's two cases, reduced (cases/demo.toml), then their run-out
# rates R_out(t) (paper Eq. 8, Fig. 6) side by side. Outputs in runs/demo_case1, runs/demo_case2.
set -euo pipefail
cd "$(dirname "$0")/.."
pollen=build/release/pollen
"$pollen" run cases/demo.toml --out runs/demo_case2 "$@"
"$pollen" run cases/demo.toml --out runs/demo_case1 \
  --set 'body.frame_acceleration=[-2.0, 0.0, 0.0]' \
  --set 'case.description="demo: paper Case 1 (a_x = -2 m/s^2), coarse-grained (alpha = 8)"' "$@"
echo
echo "Run-out rate R_out [%] (paper Eq. 8; the paper's plateaus: about 91 % Case 1, 93 % Case 2)"
printf '%8s %12s %12s\n' "t [s]" "Case 1" "Case 2"
paste -d, <(cut -d, -f1,2 runs/demo_case1/runout.csv) <(cut -d, -f2 runs/demo_case2/runout.csv) |
  tail -n +2 | awk -F, '{printf "%8.3f %12.3f %12.3f\n", $1, $2, $3}'
echo
# Figures and a one-page report of both runs (docs/figures.md).
/usr/bin/python3 scripts/make_figures.py runs/demo_case1 runs/demo_case2 --out runs/demo_figures
echo "figures and report: runs/demo_figures/report.md"
