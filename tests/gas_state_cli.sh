#!/usr/bin/env bash
# coupling.initial_gas = "from_run": a coupled case starts from the particle-free flow an
# earlier gas-only run saved (gas_state.bin), and refuses one of a different case. The gas-only
# paper box (cases/gas/paper_box.toml) and the demo share [grid], [body], [walls], [patches]
# and the gas model, so the demo (Case 2) accepts its state; with another viscosity it must
# stop with exit code 1 naming the file.
set -euo pipefail
pollen=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
root="$(dirname "$0")/.."
"$pollen" run "$root/cases/gas/paper_box.toml" --out "$work/gas" > /dev/null
test -s "$work/gas/gas_state.bin"
common=(--set particles.layer.solid_fraction=0.01 --set time.t_end=0.002
        --set 'coupling.initial_gas="from_run"' --set "coupling.initial_gas_run=\"$work/gas\"")
"$pollen" run "$root/cases/demo.toml" "${common[@]}" --out "$work/coupled" > /dev/null
grep -q "initial gas: the particle-free flow of $work/gas/gas_state.bin" "$work/coupled/log.txt"
if "$pollen" run "$root/cases/demo.toml" "${common[@]}" --set gas.viscosity=1.9e-5 \
    --out "$work/refused" > "$work/refused.txt" 2>&1; then
  echo "a gas state of another viscosity was accepted" >&2
  exit 1
fi
grep -q "gas_state.bin: it holds the flow of a different case" "$work/refused.txt"
echo "initial gas from an earlier run: accepted for the same case, refused for another"
