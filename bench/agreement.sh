#!/usr/bin/env bash
# Agreement benchmark: the same scenarios and seeds in `swarm sim` (one process) and `swarm run` (one process
# per robot over DDS), coverage side by side, then per problem the means, the median and the worst
# difference. Default: problems 1, 4 and 6, seeds 1-5, shared memory.
#
#   bench/agreement.sh [--reps R] [--transport shm|udp] [PROBLEM ...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
swarm="${SWARM_BUILD_DIR:-$root/build}/bin/swarm"
reps=5
transport=shm
problems=()
while [ $# -gt 0 ]; do
  case "$1" in
    --reps) reps="$2"; shift 2 ;;
    --transport) transport="$2"; shift 2 ;;
    *) problems+=("$1"); shift ;;
  esac
done
[ ${#problems[@]} -gt 0 ] || problems=(1 4 6)
[ -x "$swarm" ] || { echo "build first: scripts/test or ./swarm"; exit 1; }
work="$(mktemp -d /tmp/swarm-agreement.XXXXXX)"
echo "command: bench/agreement.sh --reps $reps --transport $transport ${problems[*]}"
echo "commit: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
printf "%8s %5s %12s %12s %10s %10s %10s\n" problem seed sim_cov_% run_cov_% diff_pts sim_conv run_conv
for p in "${problems[@]}"; do
  name=$(printf "paper/p%02d" "$p")
  for seed in $(seq 1 "$reps"); do
    "$swarm" sim "$name" --seed "$seed" --out "$work/sim-$p-$seed" >/dev/null
    "$swarm" run "$name" --seed "$seed" --transport "$transport" --out "$work/run-$p-$seed" --quiet --max-seconds 300 \
      >"$work/run-$p-$seed.log" 2>&1 || echo "problem $p seed $seed: swarm run failed (see $work/run-$p-$seed.log)"
    python3 - "$work/sim-$p-$seed/summary.json" "$work/run-$p-$seed/summary.json" "$p" "$seed" <<'PY'
import json, sys
sim, run, p, seed = sys.argv[1:]
s = json.load(open(sim))
try:
    r = json.load(open(run))
except Exception:
    print("%8s %5s %12.2f %12s" % (p, seed, 100 * s["coverage_rate"], "failed")); sys.exit(0)
c = lambda v: "-" if v is None else str(v)
print("%8s %5s %12.2f %12.2f %10.2f %10s %10s" % (p, seed, 100 * s["coverage_rate"], 100 * r["coverage_rate"],
      100 * (r["coverage_rate"] - s["coverage_rate"]), c(s["convergence_tick"]), c(r["convergence_tick"])))
PY
  done
done | tee "$work/table.txt"
python3 - "$work/table.txt" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1]) if l.split() and l.split()[0].isdigit()]
by = {}
for r in rows:
    by.setdefault(r[0], []).append(r)
print("\nper problem (coverage in percent; a difference is distributed minus simulated, in points):")
for p, rs in by.items():
    done = [(float(r[2]), float(r[3])) for r in rs if len(r) >= 5]
    failed = len(rs) - len(done)
    if not done:
        print("  No. %s: every distributed run failed (%d)" % (p, failed))
        continue
    sim = statistics.mean(a for a, _ in done)
    run = statistics.mean(b for _, b in done)
    diffs = [b - a for a, b in done]
    worst = max(diffs, key=abs)
    print("  No. %s: sim %.2f  distributed %.2f  difference of the means %+.2f; |difference| median %.2f, "
          "worst %+.2f (%d seeds, %d failed)" % (p, sim, run, run - sim, statistics.median(map(abs, diffs)),
                                                worst, len(done), failed))
PY
echo "runs kept in $work"
