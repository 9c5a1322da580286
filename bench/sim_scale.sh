#!/usr/bin/env bash
# Scale benchmark of the simulator: N robots on a disc map sized for them (1,000 on 320 x 320 cells, 10,000
# on 1000 x 1000, 100,000 on 4096 x 4096: about the same density), the quick start's parameters, until
# convergence or --max-ticks 300, R runs each without and with --out (every record and picture). Per N and
# mode it prints the median and the worst run of: wall time, ticks per second, times real time (ticks x 100
# ms / wall), peak memory (max RSS), and what --out costs over the median run without it.
#
#   bench/sim_scale.sh [--runs R] [--threads T] [N ...]      (N among 1000 10000 100000; default all three)
#   e.g. bench/sim_scale.sh --runs 5 10000
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
swarm="${SWARM_BUILD_DIR:-$root/build}/bin/swarm"
runs=3
threads=0
sizes=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    -*) echo "sim_scale.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    1000|10000|100000) sizes+=("$1"); shift ;;
    *) echo "sim_scale.sh: $1 is not one of 1000, 10000, 100000 robots" >&2; exit 2 ;;
  esac
done
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || { echo "sim_scale.sh: --runs takes a positive number" >&2; exit 2; }
[ ${#sizes[@]} -gt 0 ] || sizes=(1000 10000 100000)
[ -x "$swarm" ] || { echo "build first: scripts/test or ./swarm" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "sim_scale.sh needs GNU time (Debian package time)" >&2; exit 1; }
work="$(mktemp -d /tmp/swarm-sim-scale.XXXXXX)"
trap 'rm -rf "$work"' EXIT

side_for() { case "$1" in 1000) echo 320 ;; 10000) echo 1000 ;; 100000) echo 4096 ;; esac; }

echo "command: bench/sim_scale.sh --runs $runs --threads $threads ${sizes[*]}"
echo "commit: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)  threads: $threads (0: one per core, $(nproc) here)"
results="$work/results.tsv"
for n in "${sizes[@]}"; do
  side=$(side_for "$n")
  map="$work/disc$side.pgm"
  python3 "$root/scripts/make_maps.py" --disc "$side" "$map"
  for mode in plain out; do
    for r in $(seq 1 "$runs"); do
      flags=(--map "$map" --agents "$n" --max-ticks 300 --threads "$threads")
      [ "$mode" = plain ] || { rm -rf "$work/run"; flags+=(--out "$work/run"); }
      if ! /usr/bin/time -f "%e %M" -o "$work/time" "$swarm" sim circle "${flags[@]}" >"$work/log" 2>&1; then
        cat "$work/log" >&2; echo "sim_scale.sh: swarm sim failed (above)" >&2; exit 1
      fi
      ticks=$(sed -n -e 's/.*converged at tick \([0-9]*\).*/\1/p' -e 's/.*not converged after \([0-9]*\) ticks.*/\1/p' "$work/log")
      read -r wall rss_kb < "$work/time"
      printf '%s\t%s\t%s\t%s\t%s\n' "$n" "$mode" "$ticks" "$wall" "$rss_kb" >>"$results"
    done
  done
done

python3 - "$results" <<'EOF'
import statistics, sys
rows = [line.split("\t") for line in open(sys.argv[1]).read().splitlines()]
print("%7s %-7s %6s  %17s %21s %19s %19s %15s" % ("robots", "mode", "ticks", "wall s med/worst",
      "ticks/s med/worst", "x real time m/w", "peak MB med/worst", "--out costs"))
plain = {}
for n in dict.fromkeys(r[0] for r in rows):
    for mode in ("plain", "out"):
        runs = [r for r in rows if r[0] == n and r[1] == mode]
        ticks = int(runs[0][2])
        walls = [float(r[3]) for r in runs]
        mb = [int(r[4]) / 1024 for r in runs]
        med, worst = statistics.median(walls), max(walls)
        cost = "-"
        if mode == "plain":
            plain[n] = med
        else:
            cost = "%+.0f %%" % (100 * (med / plain[n] - 1))
        print("%7s %-7s %6d  %8.2f / %6.2f %10.0f / %8.0f %9.1f / %7.1f %9.0f / %7.0f %15s" % (
            n, "--out" if mode == "out" else "no out", ticks, med, worst, ticks / med, ticks / worst,
            ticks * 0.1 / med, ticks * 0.1 / worst, statistics.median(mb), max(mb), cost))
EOF
