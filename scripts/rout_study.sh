#!/usr/bin/env bash
# The whole R_out study of docs/fidelity.md in one command, about 3 h alone on 2 cores:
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

# The single runs (scripts/rout_single_runs.sh: graded floor cells, 1 mm cells, alpha = 2 and 4,
# the top-face outlets' long switches, the shipped reading to 1 s) and their table.
POLLEN=$pollen scripts/rout_single_runs.sh
/usr/bin/python3 scripts/rout_figure.py
git add -- docs/fidelity
if ! git diff --cached --quiet -- docs/fidelity; then
  git commit -q -m "R_out study: single runs and figures" -- docs/fidelity
fi
echo "rout_study.sh: done; docs/fidelity.md reads the tables and figures of docs/fidelity/"
