#!/usr/bin/env bash
# Throughput and memory of pollen's DEM against LIGGGHTS 3.8 on the same workloads.
#
# usage: bench/compare_liggghts.sh [N] [STEPS]        (defaults: 1000000 200)
#
# For each workload (bed, suspension):
#   1. pollen bench dem --workload W --particles N --steps 0 --export-lammps FILE
#      (the initial state, so that both codes start from the same particles)
#   2. pollen bench dem --workload W --particles N --steps S --threads T
#      -> one JSON line: particles, steps, seconds, particle_steps_per_second,
#         peak_rss_bytes, contacts, state_hash ...
#   3. mpirun -np NP liggghts -in bench/liggghts/dem.in -var DATA FILE ...
#      -> "Loop time of X ..." of the timed run: particle-steps/s = N*S/X;
#         memory = peak RSS of every rank (/usr/bin/time %M), summed over ranks.
# and prints a table (pollen / LIGGGHTS throughput ratio, bytes per particle).
#
# Environment (all optional):
#   POLLEN            pollen binary            (default: build/release/pollen in the repo)
#   POLLEN_ARGS       extra arguments for the timed pollen run
#   THREADS           pollen threads           (default 2)
#   NP                LIGGGHTS MPI ranks       (default 2)
#   LIGGGHTS_1RANK=1  also run LIGGGHTS on 1 rank (throughput and bytes/particle)
#   STEPS_BED, STEPS_SUSPENSION   steps per workload (default: STEPS)
#   WORKLOADS         default "bed suspension"
#   WARMUP            untimed LIGGGHTS steps before the timed run (default 10)
#   SKIN              neighbour skin [m] of both codes.  Default: pollen's own skin for
#                     the workload (the "skin" of its JSON line, e.g. 0.1 d for the bed,
#                     0.25 d for the suspension), which LIGGGHTS then uses too.  If set,
#                     pollen gets --skin SKIN/d and LIGGGHTS SKIN.
#   LIGGGHTS_SKIN     LIGGGHTS's skin [m] alone (default: as above), to run each code at
#                     its own best setting
#   LIGGGHTS_BINSIZE_BED         LIGGGHTS bin size [m], 0 = LIGGGHTS default (default 0)
#   LIGGGHTS_BINSIZE_SUSPENSION  default "auto" = 2*(d+skin); 0 = LIGGGHTS default
#                     (the default bins, half the cutoff, cover the whole dilute box:
#                      ~1.3 GB/rank and 5-10x slower at N=1e6; see bench/liggghts/README.md)
#   LIGGGHTS_CONTACTS=0  skip LIGGGHTS's contact census after the timed run
#   LIGGGHTS, MPIRUN  executables              (default: liggghts, mpirun)
#   KEEP_TMP=1        keep the temporary folder (data files, logs)
#   RESULTS           if set, a file to which one JSON line per workload is appended
#   WAIT_IDLE         seconds to wait, before each timed run, for other processes to
#                     leave the CPUs idle (default 0: only warn)
#   REPEAT            rounds (default 1). With R > 1 the whole comparison runs R times, so
#                     that pollen and LIGGGHTS alternate (pollen, LIGGGHTS, pollen, ...), and
#                     a last table gives per workload the median throughput of each code, the
#                     median of the R ratios and their range. The speed of a shared machine
#                     drifts by tens of percent within an hour: one round is one sample.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
input="$here/liggghts/dem.in"

N="${1:-1000000}"
STEPS="${2:-200}"
STEPS_BED="${STEPS_BED:-$STEPS}"
STEPS_SUSPENSION="${STEPS_SUSPENSION:-$STEPS}"
WORKLOADS="${WORKLOADS:-bed suspension}"
POLLEN="${POLLEN:-$root/build/release/pollen}"
POLLEN_GIVEN="$POLLEN"
POLLEN_ARGS="${POLLEN_ARGS:-}"
THREADS="${THREADS:-2}"
NP="${NP:-2}"
LIGGGHTS_1RANK="${LIGGGHTS_1RANK:-0}"
WARMUP="${WARMUP:-10}"
SKIN="${SKIN:-}"
LIGGGHTS_BINSIZE_BED="${LIGGGHTS_BINSIZE_BED:-0}"
LIGGGHTS_BINSIZE_SUSPENSION="${LIGGGHTS_BINSIZE_SUSPENSION:-auto}"
LIGGGHTS_CONTACTS="${LIGGGHTS_CONTACTS:-1}"
LIGGGHTS="${LIGGGHTS:-liggghts}"
MPIRUN="${MPIRUN:-mpirun}"
KEEP_TMP="${KEEP_TMP:-0}"
RESULTS="${RESULTS:-}"

die() { echo "compare_liggghts: error: $*" >&2; exit 2; }
say() { echo "compare_liggghts: $*" >&2; }

REPEAT="${REPEAT:-1}"
[[ "$REPEAT" =~ ^[0-9]+$ && "$REPEAT" -gt 0 ]] || die "REPEAT must be a positive integer (got '$REPEAT')"
if [[ "$REPEAT" -gt 1 ]]; then
  rounds="$(mktemp "${TMPDIR:-/tmp}/compare_liggghts_rounds.XXXXXX")"
  trap 'rm -f "$rounds"' EXIT
  for ((round = 1; round <= REPEAT; ++round)); do
    say "round $round of $REPEAT"
    REPEAT=1 RESULTS="$rounds" "${BASH_SOURCE[0]}" "$@"
  done
  [[ -z "${RESULTS:-}" ]] || cat "$rounds" >>"$RESULTS"
  python3 - "$rounds" "$REPEAT" <<'EOF'
import json, statistics, sys
recs = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
print()
print("medians over %s rounds (pollen and LIGGGHTS alternating)" % sys.argv[2])
print("%10s  %16s  %18s  %12s  %13s" % ("workload", "pollen p-steps/s", "LIGGGHTS p-steps/s",
                                         "median ratio", "ratio range"))
for w in dict.fromkeys(r["workload"] for r in recs):
    rs = [r for r in recs if r["workload"] == w]
    ratios = [r["ratio"] for r in rs]
    print("%10s  %16.4g  %18.4g  %12.3g  %6.3g-%-6.3g" % (
        w, statistics.median(r["pollen_particle_steps_per_second"] for r in rs),
        statistics.median(r["liggghts_particle_steps_per_second"] for r in rs),
        statistics.median(ratios), min(ratios), max(ratios)))
EOF
  exit 0
fi

# ---- prerequisites ---------------------------------------------------------
[[ "$N" =~ ^[0-9]+$ && "$N" -gt 0 ]] || die "N must be a positive integer (got '$N')"
for s in "$STEPS_BED" "$STEPS_SUSPENSION"; do
  [[ "$s" =~ ^[0-9]+$ && "$s" -gt 0 ]] || die "STEPS must be positive integers (got '$s')"
done
if [[ "$POLLEN" != */* ]]; then
  POLLEN="$(command -v "$POLLEN" || true)"
elif [[ "$POLLEN" != /* && ! -e "$POLLEN" && -e "$root/$POLLEN" ]]; then
  POLLEN="$root/$POLLEN"          # relative to the repository root
fi
[[ -n "$POLLEN" && -x "$POLLEN" && ! -d "$POLLEN" ]] ||
  die "pollen binary not found or not executable: '$POLLEN_GIVEN' (build it first, or set POLLEN=/path/to/pollen)"
command -v "$LIGGGHTS" >/dev/null 2>&1 ||
  die "LIGGGHTS executable '$LIGGGHTS' not found (Debian/Ubuntu: apt-get install liggghts, or set LIGGGHTS=...)"
command -v "$MPIRUN" >/dev/null 2>&1 ||
  die "'$MPIRUN' not found (LIGGGHTS runs under MPI: apt-get install openmpi-bin, or set MPIRUN=...)"
command -v python3 >/dev/null 2>&1 || die "python3 is needed to parse pollen's JSON output"
[[ -f "$input" ]] || die "missing LIGGGHTS input $input"
TIME_BIN=""
if [[ -x /usr/bin/time ]] && /usr/bin/time -f "%M" true >/dev/null 2>&1; then
  TIME_BIN=/usr/bin/time
else
  say "warning: GNU /usr/bin/time not available: LIGGGHTS memory falls back to its own"
  say "         'Memory usage per processor' estimate (arrays only, smaller than RSS)"
fi

[[ -z "$SKIN" ]] || python3 -c "import sys; sys.exit(0 if float('$SKIN') >= 0 else 1)" 2>/dev/null ||
  die "SKIN must be a length in metres (got '$SKIN')"

mpi_flags=()
if "$MPIRUN" --version 2>&1 | grep -qi "open mpi"; then
  [[ "$(id -u)" == 0 ]] && mpi_flags+=(--allow-run-as-root)
fi

tmp="$(mktemp -d "${TMPDIR:-/tmp}/compare_liggghts.XXXXXX")"
cleanup() {
  if [[ "$KEEP_TMP" == 1 ]]; then say "kept temporary files in $tmp"; else rm -rf "$tmp"; fi
}
trap cleanup EXIT

ncores="$(nproc 2>/dev/null || echo '?')"
say "pollen: $POLLEN"
say "liggghts: $(command -v "$LIGGGHTS") ($("$LIGGGHTS" -log none </dev/null 2>&1 | grep -m1 -o 'Version [^,]*' || echo 'version ?'))"
say "N=$N steps: bed=$STEPS_BED suspension=$STEPS_SUSPENSION; pollen $THREADS threads, LIGGGHTS $NP ranks; $ncores cores"
say "temporary folder: $tmp"

# busy_cores: CPU cores kept busy by other processes, sampled over 1 s (/proc/stat)
busy_cores() {
  python3 - <<'EOF'
import time
def snap():
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    return sum(v), v[3] + v[4]          # total, idle + iowait
try:
    t0, i0 = snap(); time.sleep(1.0); t1, i1 = snap()
    ncpu = sum(1 for l in open("/proc/stat") if l[:3] == "cpu" and l[3:4].isdigit())
    print("%.2f" % (ncpu * (1.0 - (i1 - i0) / max(1, t1 - t0))))
except Exception:
    print("0")
EOF
}
# busy_jiffies: total busy CPU time of the machine so far, in clock ticks
busy_jiffies() { awk '/^cpu /{print $2 + $3 + $4 + $7 + $8 + $9; exit}' /proc/stat 2>/dev/null || echo 0; }
CLK_TCK="$(getconf CLK_TCK 2>/dev/null || echo 100)"
# others_cores J0 J1 T0 T1 OWN_CPU_SECONDS: average cores used by other processes
others_cores() {
  python3 -c "print('%.2f' % max(0.0, (($2 - $1) / $CLK_TCK - $5) / max(1e-9, $4 - $3)))"
}
warn_others() {
  if python3 -c "import sys; sys.exit(0 if $1 > 0.25 else 1)"; then
    say "warning: other processes used $1 cores on average during the $2 run: its timing is skewed"
  fi
}

# check_idle WHAT: warn (or, with WAIT_IDLE=seconds, first wait up to that long)
# when other processes keep more than 0.25 of a core busy before a timed run
check_idle() {
  local b waited=0
  b="$(busy_cores)"
  while python3 -c "import sys; sys.exit(0 if $b > 0.25 else 1)" && (( waited < ${WAIT_IDLE:-0} )); do
    sleep 4; waited=$((waited + 5)); b="$(busy_cores)"
  done
  if python3 -c "import sys; sys.exit(0 if $b > 0.25 else 1)"; then
    say "warning: other processes keep $b cores busy before the $1 run: timings will be skewed"
    say "         (set WAIT_IDLE=seconds to wait for an idle machine)"
  fi
}

# json_get FILE KEY -> value (empty if absent) from the last JSON object line
json_get() {
  python3 - "$1" "$2" <<'EOF'
import json, sys
obj = None
for line in open(sys.argv[1], errors="replace"):
    line = line.strip()
    if line.startswith("{") and line.endswith("}"):
        try:
            obj = json.loads(line)
        except ValueError:
            pass
if obj is None:
    sys.exit(3)
v = obj.get(sys.argv[2], "")
print(v if not isinstance(v, float) else repr(v))
EOF
}

# run_liggghts DATA STEPS NRANKS BINSIZE SKIN LOG -> runs, leaves the log
# (uses $d and $rho, the first particle's diameter and density, for the dashpots)
run_liggghts() {
  local data="$1" steps="$2" np="$3" binsize="$4" skin="$5" log="$6"
  local -a bounds
  read -r -a bounds < <(awk '/xlo xhi/{x=$1" "$2} /ylo yhi/{y=$1" "$2}
                            /zlo zhi/{print x, y, $1, $2; exit}' "$data")
  [[ ${#bounds[@]} == 6 ]] || die "cannot read the box bounds from $data"
  local -a cmd=("$LIGGGHTS" -echo none -in "$input" -log none
    -var DATA "$data" -var STEPS "$steps" -var WARMUP "$WARMUP" -var SKIN "$skin"
    -var BINSIZE "$binsize" -var CONTACTS "$LIGGGHTS_CONTACTS" -var DIAM "$d" -var DENS "$rho"
    -var XLO "${bounds[0]}" -var XHI "${bounds[1]}" -var YLO "${bounds[2]}"
    -var YHI "${bounds[3]}" -var ZLO "${bounds[4]}" -var ZHI "${bounds[5]}")
  # each rank under GNU time, writing its own file (no interleaved stderr lines)
  local tprefix="$log.rank"
  rm -f "$tprefix".*
  # shellcheck disable=SC2016  # expanded by the per-rank sh, not here
  [[ -n "$TIME_BIN" ]] &&
    cmd=(sh -c 'p="$1"; shift; exec "$0" -o "$p.${OMPI_COMM_WORLD_RANK:-${PMI_RANK:-$$}}" -f "%M %U %S" "$@"' \
         "$TIME_BIN" "$tprefix" "${cmd[@]}")
  { printf 'command:'; printf ' %q' "$MPIRUN" "${mpi_flags[@]}" -np "$np" "${cmd[@]}"; echo; } >"$log.cmd"
  check_idle "LIGGGHTS ($np ranks)"
  local j0 j1 t0 t1
  j0="$(busy_jiffies)"; t0="$(date +%s.%N)"
  local -a launch=("$MPIRUN")
  # mpirun under GNU time too: its CPU time includes the ranks it waited for
  [[ -n "$TIME_BIN" ]] && launch=("$TIME_BIN" -o "$log.mpirun" -f "%U %S" "$MPIRUN")
  if ! (cd "$tmp" && "${launch[@]}" "${mpi_flags[@]}" -np "$np" "${cmd[@]}") >"$log" 2>&1; then
    tail -n 30 "$log" >&2
    die "LIGGGHTS failed (log: $log; rerun with KEEP_TMP=1 to keep it)"
  fi
  j1="$(busy_jiffies)"; t1="$(date +%s.%N)"
  local f
  for f in "$tprefix".*; do
    [[ -f "$f" ]] && echo "LIGGGHTS_RANK_MAXRSS_KB $(tail -n 1 "$f")" >>"$log"
  done
  [[ -s "$log.mpirun" ]] && echo "COMPARE_OWN_CPU $(tail -n 1 "$log.mpirun")" >>"$log"
  echo "COMPARE_WALL $j0 $j1 $t0 $t1" >>"$log"
}

# parse_liggghts LOG NP -> "loop_seconds steps atoms rss_bytes_sum est_bytes_sum npair nwall
#                           j0 j1 t0 t1 own_cpu_seconds"
parse_liggghts() {
  awk -v np="$2" '
    /POLLEN_BENCH timed run/ { timed = 1 }
    timed && /^Memory usage per processor/ && est == "" { est = $6 * 1048576 * np }
    timed && /^Loop time of/ && loop == "" { loop = $4; steps = $9; atoms = $12 }
    /^LIGGGHTS_RANK_MAXRSS_KB/ { rss += $2 * 1024; cpu += $3 + $4; nr++ }
    /^POLLEN_BENCH contacts:/ { npair = $4; nwall = $6 }
    /^COMPARE_WALL/ { wall = $2 " " $3 " " $4 " " $5 }
    /^COMPARE_OWN_CPU/ { owncpu = $2 + $3; haveown = 1 }
    END {
      if (loop == "") exit 1
      printf "%s %s %s %s %s %s %s %s %s\n", loop, steps, atoms, (nr ? rss : "NA"),
             (est == "" ? "NA" : est), (npair == "" ? "NA" : npair), (nwall == "" ? "NA" : nwall),
             wall, (haveown ? owncpu : (nr ? cpu : "NA"))
    }' "$1"
}

rows=()
for W in $WORKLOADS; do
  case "$W" in
    bed) S="$STEPS_BED"; BIN="$LIGGGHTS_BINSIZE_BED" ;;
    suspension) S="$STEPS_SUSPENSION"; BIN="$LIGGGHTS_BINSIZE_SUSPENSION" ;;
    *) die "unknown workload '$W' (bed or suspension)" ;;
  esac
  data="$tmp/$W.data"

  # (a) initial state for LIGGGHTS, then the timed pollen run
  say "[$W] exporting the initial state ($N particles) ..."
  "$POLLEN" bench dem --workload "$W" --particles "$N" --steps 0 --export-lammps "$data" \
    >"$tmp/$W.export.log" 2>&1 || { tail -n 20 "$tmp/$W.export.log" >&2; die "pollen --export-lammps failed"; }
  [[ -s "$data" ]] || die "pollen did not write $data"
  natoms="$(awk '/ atoms$/{print $1; exit}' "$data")"
  [[ -n "$natoms" ]] || die "no atom count in $data"
  read -r d rho < <(awk '/^Atoms/{a=1; next} a && NF>=7 {print $3, $4; exit}' "$data")
  [[ -n "$d" && -n "$rho" ]] || die "no particle diameter/density in $data"

  say "[$W] pollen: $S steps, $THREADS threads ..."
  check_idle "pollen"
  pcmd=("$POLLEN" bench dem --workload "$W" --particles "$N" --steps "$S" --threads "$THREADS")
  [[ -n "$SKIN" ]] && pcmd+=(--skin "$(python3 -c "print(repr($SKIN / $d))")")
  # shellcheck disable=SC2206  # POLLEN_ARGS is split into words on purpose
  [[ -n "$POLLEN_ARGS" ]] && pcmd+=($POLLEN_ARGS)
  [[ -n "$TIME_BIN" ]] && pcmd=("$TIME_BIN" -o "$tmp/$W.pollen.time" -f "%M %U %S" "${pcmd[@]}")
  j0="$(busy_jiffies)"; t0="$(date +%s.%N)"
  "${pcmd[@]}" >"$tmp/$W.pollen.json" 2>"$tmp/$W.pollen.err" || {
      tail -n 20 "$tmp/$W.pollen.err" >&2; die "pollen bench dem --workload $W failed"; }
  j1="$(busy_jiffies)"; t1="$(date +%s.%N)"
  p_oth=NA; p_time_rss=NA
  if [[ -s "$tmp/$W.pollen.time" ]]; then
    read -r p_time_rss_kb pu ps < <(tail -n 1 "$tmp/$W.pollen.time")
    p_time_rss=$((p_time_rss_kb * 1024))
    p_oth="$(others_cores "$j0" "$j1" "$t0" "$t1" "$(python3 -c "print($pu + $ps)")")"
    warn_others "$p_oth" "pollen"
  fi
  if ! json_get "$tmp/$W.pollen.json" particles >/dev/null; then
    # not on stdout: maybe on stderr
    json_get "$tmp/$W.pollen.err" particles >/dev/null ||
      die "no JSON line in pollen's output (KEEP_TMP=1 keeps $tmp/$W.pollen.json)"
    cp "$tmp/$W.pollen.err" "$tmp/$W.pollen.json"
  fi
  p_particles="$(json_get "$tmp/$W.pollen.json" particles)"
  p_steps="$(json_get "$tmp/$W.pollen.json" steps)"
  p_pss="$(json_get "$tmp/$W.pollen.json" particle_steps_per_second)"
  p_rss="$(json_get "$tmp/$W.pollen.json" peak_rss_bytes)"
  p_contacts="$(json_get "$tmp/$W.pollen.json" contacts)"
  p_hash="$(json_get "$tmp/$W.pollen.json" state_hash)"
  p_seconds="$(json_get "$tmp/$W.pollen.json" seconds)"
  p_skin="$(json_get "$tmp/$W.pollen.json" skin)"
  [[ -n "$p_pss" ]] || die "pollen's JSON has no particle_steps_per_second"
  [[ "$p_particles" == "$natoms" ]] ||
    say "warning: pollen ran $p_particles particles but its data file has $natoms"
  [[ "$p_steps" == "$S" ]] || say "warning: pollen reports $p_steps steps, asked for $S"
  say "[$W] pollen: ${p_seconds}s, $p_pss particle-steps/s, peak RSS $p_rss B" \
      "(GNU time: $p_time_rss B), contacts $p_contacts, hash $p_hash, other processes: $p_oth cores"

  # (b) LIGGGHTS on the same particles, with the same skin
  if [[ -n "${LIGGGHTS_SKIN:-}" ]]; then
    skin="$LIGGGHTS_SKIN"   # each code at its own best skin
  elif [[ -n "$SKIN" ]]; then
    skin="$SKIN"
    [[ -z "$p_skin" ]] || python3 -c "import sys; sys.exit(0 if abs($p_skin - $SKIN) <= 1e-6 * $SKIN else 1)" ||
      say "warning: pollen reports skin $p_skin m, not SKIN=$SKIN"
  elif [[ -n "$p_skin" ]]; then
    skin="$p_skin"
  else
    skin=1.75e-5
    say "warning: pollen's JSON has no skin; LIGGGHTS uses $skin m"
  fi
  if [[ "$BIN" == auto ]]; then
    BIN="$(python3 -c "print('%.6g' % (2.0*($d + $skin)))")"
  fi
  declare -A l_pss=() l_bpp=()
  ranks=("$NP"); [[ "$LIGGGHTS_1RANK" == 1 && "$NP" != 1 ]] && ranks+=(1)
  for np in "${ranks[@]}"; do
    log="$tmp/$W.liggghts.np$np.log"
    say "[$W] LIGGGHTS: $S steps (+$WARMUP warm-up), $np rank(s), skin $skin m, binsize ${BIN} ..."
    run_liggghts "$data" "$S" "$np" "$BIN" "$skin" "$log"
    read -r loop lsteps latoms rss est npair nwall j0 j1 t0 t1 own < <(parse_liggghts "$log" "$np") ||
      die "no 'Loop time' line for the timed run in $log"
    if [[ "$own" != NA ]]; then
      oth="$(others_cores "$j0" "$j1" "$t0" "$t1" "$own")"; warn_others "$oth" "LIGGGHTS ($np ranks)"
    else oth=NA; fi
    [[ "$lsteps" == "$S" ]] || die "LIGGGHTS ran $lsteps steps, expected $S ($log)"
    [[ "$latoms" == "$natoms" ]] || die "LIGGGHTS has $latoms atoms, the data file $natoms ($log)"
    mem="$rss"; [[ "$mem" == NA ]] && mem="$est"
    if [[ "$np" == "$NP" ]]; then l_npair="$npair"; l_nwall="$nwall"; l_rss="$rss"; l_est="$est"; fi
    l_pss[$np]="$(python3 -c "print(repr($latoms*$S/$loop))")"
    l_bpp[$np]="$(python3 -c "print('NA' if '$mem'=='NA' else repr($mem/$latoms))")"
    say "[$W] LIGGGHTS $np rank(s): loop ${loop}s, ${l_pss[$np]} particle-steps/s," \
        "peak RSS (sum over ranks) $rss B, own estimate $est B, contacts: pair $npair wall $nwall," \
        "other processes: $oth cores"
  done

  ratio="$(python3 -c "print(repr($p_pss/${l_pss[$NP]}))")"
  p_bpp="$(python3 -c "print('NA' if '$p_rss' in ('', 'None') else repr($p_rss/$p_particles))")"
  one_pss="${l_pss[1]:-NA}"; one_bpp="${l_bpp[1]:-NA}"
  rows+=("$W $natoms $S $p_pss ${l_pss[$NP]} $ratio $p_bpp ${l_bpp[$NP]} $one_pss $one_bpp ${p_contacts:-NA} $l_npair $l_nwall")

  if [[ -n "$RESULTS" ]]; then
    python3 - "$RESULTS" "$W" "$natoms" "$S" "$THREADS" "$NP" "$p_pss" "${l_pss[$NP]}" "$ratio" \
      "$p_rss" "$l_rss" "$l_est" "$one_pss" "$one_bpp" "$p_contacts" "$l_npair" "$l_nwall" "$p_hash" <<'EOF'
import json, sys
a = sys.argv[1:]
def num(x):
    try: return float(x)
    except ValueError: return None
rec = dict(workload=a[1], particles=int(a[2]), steps=int(a[3]), pollen_threads=int(a[4]),
           liggghts_ranks=int(a[5]), pollen_particle_steps_per_second=num(a[6]),
           liggghts_particle_steps_per_second=num(a[7]), ratio=num(a[8]),
           pollen_peak_rss_bytes=num(a[9]), liggghts_peak_rss_bytes_sum=num(a[10]),
           liggghts_own_memory_estimate_bytes=num(a[11]),
           liggghts_1rank_particle_steps_per_second=num(a[12]),
           liggghts_1rank_bytes_per_particle=num(a[13]), pollen_contacts=a[14],
           liggghts_pair_contacts=a[15], liggghts_wall_contacts=a[16], pollen_state_hash=a[17])
with open(a[0], "a") as f:
    f.write(json.dumps(rec) + "\n")
EOF
  fi
done

# ---- table -------------------------------------------------------------------
python3 - "$THREADS" "$NP" "$LIGGGHTS_1RANK" "$WARMUP" "${rows[@]}" <<'EOF'
import sys
threads, np, one = sys.argv[1], sys.argv[2], sys.argv[3] == "1" and sys.argv[2] != "1"
warmup = sys.argv[4]
def f(x, fmt):
    try: return fmt % float(x)
    except ValueError: return str(x)
hdr = ["workload", "N", "steps", "pollen p-steps/s", "LIGGGHTS p-steps/s", "ratio",
       "pollen B/particle", "LIGGGHTS B/particle"]
if one: hdr += ["LIGGGHTS 1-rank p-steps/s", "LIGGGHTS 1-rank B/particle"]
hdr += ["pollen pair contacts", "LIGGGHTS pair+wall contacts (+%s steps)" % warmup]
rows = []
for r in sys.argv[5:]:
    w, n, s, pp, lp, ratio, pb, lb, op, ob, pc, npair, nwall = r.split()
    row = [w, n, s, f(pp, "%.4g"), f(lp, "%.4g"), f(ratio, "%.3g"), f(pb, "%.0f"), f(lb, "%.0f")]
    if one: row += [f(op, "%.4g"), f(ob, "%.0f")]
    row += [pc, "%s+%s" % (npair, nwall)]
    rows.append(row)
w = [max(len(str(x)) for x in col) for col in zip(hdr, *rows)]
print()
print("pollen (%s threads) vs LIGGGHTS 3.8 (%s MPI ranks); ratio = pollen / LIGGGHTS throughput" % (threads, np))
print("  ".join(h.rjust(k) for h, k in zip(hdr, w)))
for row in rows:
    print("  ".join(str(x).rjust(k) for x, k in zip(row, w)))
print("memory: pollen = its peak_rss_bytes / particles; LIGGGHTS = peak RSS of each rank"
      " (GNU time %M) summed over ranks / particles")
print("contacts: pollen's after its S steps; LIGGGHTS's after WARMUP (%s) + S steps"
      " (WARMUP=0 gives the same step)" % warmup)
EOF
