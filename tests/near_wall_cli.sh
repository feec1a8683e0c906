#!/usr/bin/env bash
# The near-wall coupling switches (docs/near_wall.md) on, in the sets that can be on together,
# on the reduced demo
# (the layer at 2 % solid fraction, the gas from rest, the accelerated frame, 0.03 s): the
# run is bitwise the same on 1 and 2 threads (particles_final.csv, runout.csv and the state
# hash), and a run stopped at 0.017 s (inside a coupling interval) and continued with --restart
# ends with the same bits as the uninterrupted one. The third set runs on gas cells graded
# towards the floor and ceiling (grid.grading.z, first cell 1 mm: docs/gas.md), with
# cloud-in-cell and the pressure-gradient force.
set -euo pipefail
pollen=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
case_file="$(dirname "$0")/../cases/demo.toml"
# Two sets, since the diffusion smoothing has the particles see its own (cell) velocity; the
# DEM's rolling resistance and cohesion (docs/dem.md) in both.
check() {
  local name=$1
  shift
  local common=(--set particles.layer.solid_fraction=0.02 --set output.runout_interval=0.005
                --set output.checkpoint_interval=0.01 --set 'coupling.initial_gas="at_rest"'
                --set 'body.frame_acceleration=[-2.0, 0.0, 0.0]' "$@")
  local w="$work/$name"
  "$pollen" run "$case_file" "${common[@]}" --set time.t_end=0.03 --threads 1 --out "$w/one" \
    > /dev/null
  "$pollen" run "$case_file" "${common[@]}" --set time.t_end=0.03 --threads 2 --out "$w/two" \
    > /dev/null
  "$pollen" run "$case_file" "${common[@]}" --set time.t_end=0.017 --threads 2 --out "$w/cut" \
    > /dev/null
  "$pollen" run "$case_file" "${common[@]}" --set time.t_end=0.03 --threads 2 --restart "$w/cut" \
    > /dev/null
  for run in two cut; do
    cmp "$w/one/particles_final.csv" "$w/$run/particles_final.csv"
    cmp "$w/one/runout.csv" "$w/$run/runout.csv"
    test "$(grep state_hash "$w/one/summary.json")" = "$(grep state_hash "$w/$run/summary.json")"
  done
  echo "near-wall switches ($*): 1 and 2 threads and a restart give the same bits"
}
dispersion=(--set 'coupling.dispersion="eddy_interaction"' --set coupling.dispersion_drift_correction=true
            --set coupling.dispersion_wall_damping=true --set gas.kato_launder=true
            --set coupling.saffman_lift=true --set coupling.magnus_lift=true
            --set coupling.fluid_torque=true --set coupling.wall_drag_correction=true
            --set contact.rolling_friction=0.05 --set contact.surface_energy=0.01)
check wall_law --set 'coupling.gas_velocity="wall_law"' "${dispersion[@]}"
check diffusion --set 'coupling.void_fraction="diffusion"' --set coupling.diffusion_bandwidth=0.004 \
  "${dispersion[@]}"
check graded --set grid.grading.z.first_cell=0.001 --set 'coupling.gas_velocity="wall_law"' \
  --set 'coupling.void_fraction="smoothed"' --set coupling.pressure_gradient_force=true \
  --set 'gas.wall_treatment="two_layer"' "${dispersion[@]}"
