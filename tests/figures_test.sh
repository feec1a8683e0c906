#!/usr/bin/env bash
# scripts/make_figures.py end to end (docs/figures.md): a small real run of the demo case
# (t_end 0.11 s, 1 % layer: snapshots at 0.037 and 0.1 s, PIV at 0.1 s), then the tool on it.
# Every expected figure must exist, be a PNG (signature, IHDR width and height >= 300 px,
# more than 5 kB) and be referenced by report.md. Also: a missing run folder is refused with
# exit code 2, and a run folder without run.h5 still gives the run-out figure.
set -euo pipefail
pollen=$1
here=$(cd "$(dirname "$0")" && pwd)
tool="$here/../scripts/make_figures.py"
python=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run="$work/figrun"
"$pollen" run "$here/../cases/demo.toml" --set time.t_end=0.11 \
  --set particles.layer.solid_fraction=0.01 --threads 2 --out "$run" > "$work/run.log"
test -f "$run/run.h5"

figs="$work/figs"
"$tool" "$run" --out "$figs" > "$work/tool.log"

expected=(runout.png series_figrun.png piv_figrun_0.100.png)
for t in 0.037 0.100; do
  for kind in concentration_xz concentration_yz velocity_xz absorbance; do
    expected+=("${kind}_figrun_${t}.png")
  done
done

"$python" - "$figs" "${expected[@]}" <<'EOF'
import os, struct, sys
folder, names = sys.argv[1], sys.argv[2:]
report = open(os.path.join(folder, "report.md"), encoding="utf-8").read()
bad = []
for name in names:
    path = os.path.join(folder, name)
    if not os.path.isfile(path):
        bad.append(f"{name}: missing")
        continue
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n" or data[12:16] != b"IHDR":
        bad.append(f"{name}: not a PNG")
        continue
    w, h = struct.unpack(">II", data[16:24])
    if w < 300 or h < 300:
        bad.append(f"{name}: {w} x {h} px, below 300 px")
    if len(data) <= 5000:
        bad.append(f"{name}: {len(data)} bytes, 5 kB or less")
    if f"({name})" not in report:
        bad.append(f"{name}: not referenced in report.md")
    print(f"{name}: {w} x {h} px, {len(data)} bytes")
if "reference, not a target" not in report:
    bad.append("report.md does not say the paper's plateaus are a reference, not a target")
if bad:
    print("\n".join(bad), file=sys.stderr)
    sys.exit(1)
EOF

# A missing run folder: exit code 2 and a message naming it.
set +e
"$tool" "$work/no_such_run" --out "$work/figs_missing" > "$work/missing.txt" 2>&1
rc=$?
set -e
if [ "$rc" -ne 2 ]; then
  echo "a missing run folder gave exit code $rc, not 2" >&2
  cat "$work/missing.txt" >&2
  exit 1
fi
grep -q "no_such_run" "$work/missing.txt"

# Two runs, one without run.h5: the run-out figure of both and the other run's figures.
mkdir "$work/noh5"
cp "$run/runout.csv" "$run/summary.json" "$run/case_resolved.toml" "$work/noh5/"
"$tool" "$run" "$work/noh5" --out "$work/figs2" > /dev/null
for name in "${expected[@]}"; do
  test -s "$work/figs2/$name"
done
grep -q "No run.h5 in this folder" "$work/figs2/report.md"
echo "figures: ${#expected[@]} figures written, valid PNGs, referenced by report.md"
