#!/usr/bin/env bash
# Side-by-side throughput of two pollen binaries on one DEM workload, robust to a shared
# machine's drift: both run at the same time, one thread each, pinned to CPUs 0 and 1, then
# again with the CPUs swapped. Each round's ratio is the geometric mean of the two B/A ratios,
# which cancels a difference between the two CPUs (seen here: one CPU 25 % slower than the
# other for minutes). Prints each round, then the median ratio and its range.
#
# usage: bench/ab_pair.sh WORKLOAD STEPS ROUNDS BINARY_A BINARY_B
#   e.g. bench/ab_pair.sh bed 100 3 /tmp/base/build/pollen build/release/pollen
# Environment: N (particles, default 1000000), EXTRA (more `bench dem` arguments).
#
# One thread per binary measures the kernels' cost per core; it does not measure the scaling
# to two threads (run `pollen bench dem --threads 2` alternately for that).
set -euo pipefail

if [[ $# -ne 5 ]]; then
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
workload=$1 steps=$2 rounds=$3 a=$4 b=$5
particles=${N:-1000000}
extra=${EXTRA:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

run() {  # binary cpu output
  # shellcheck disable=SC2086
  taskset -c "$2" "$1" bench dem --workload "$workload" --particles "$particles" \
    --steps "$steps" --threads 1 $extra >"$3"
}
field() {  # file key
  python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"
}

ratios=()
for ((r = 1; r <= rounds; ++r)); do
  run "$a" 0 "$tmp/a0" & run "$b" 1 "$tmp/b1" & wait
  run "$a" 1 "$tmp/a1" & run "$b" 0 "$tmp/b0" & wait
  a0=$(field "$tmp/a0" particle_steps_per_second) a1=$(field "$tmp/a1" particle_steps_per_second)
  b0=$(field "$tmp/b0" particle_steps_per_second) b1=$(field "$tmp/b1" particle_steps_per_second)
  ratio=$(python3 -c "print(f'{(($b1 / $a0) * ($b0 / $a1)) ** 0.5:.4f}')")
  echo "round $r: A $a0 $a1  B $b1 $b0  B/A $ratio  hashes $(field "$tmp/a0" state_hash) $(field "$tmp/b1" state_hash)"
  ratios+=("$ratio")
done
python3 -c "
import statistics, sys
r = [float(x) for x in sys.argv[1:]]
print(f'median B/A {statistics.median(r):.4f} (range {min(r):.4f}-{max(r):.4f}, {len(r)} rounds)')
" "${ratios[@]}"
